// The plant as the simulator node runs it: the platform, its cables and eight hydraulic winches
// (model::Plant) with the scenario's initial rest state and winch uncertainties, its sensors
// (model::Sensors, seeded by the scenario), in the scenario's world (config::WorldSpec), and the
// drives' brakes (model::PlantInput::brake: a braked winch holds its drum). Packs what the
// controllers may see (hil/sensor_readings) and what only monitoring may see (hil/ground_truth).
// Reads no clock, does no I/O and does not allocate in a step: time is an argument.
#pragma once

#include <array>
#include <chrono>
#include <optional>

#include "config/params.hpp"
#include "config/scenario.hpp"
#include "hil.h"
#include "simulator/faults/fault_injector.hpp"
#include "simulator/model/plant.hpp"
#include "simulator/model/sensors.hpp"
#include "simulator/node/alarm_event.hpp"
#include "simulator/node/drive_bank.hpp"

namespace hil::sim {

/// Alarm code: the plant's state diverged (docs/icd.md, "Alarms").
inline constexpr std::uint32_t kAlarmPlantDiverged = hil_ALARM_PLANT_DIVERGED;

/// The plant, its sensors and the winch brakes, stepped with the drives' outputs.
class SimulatedPlant {
 public:
  /// At rest at the scenario's initial depth, heel and trim, with its uncertainties; the
  /// sensors are sampled once (Sample()).
  SimulatedPlant(const config::Params& p, const config::Scenario& sc);

  /// The scenario's faults move on to time `t` (call before the step and the sample of `t`):
  /// the plant takes the hydraulic, cable, buoyancy and current faults now acting; the faults
  /// that began or ended are in Transitions() (their number is returned).
  std::size_t AdvanceFaults(std::chrono::nanoseconds t);
  /// The faults that began or ended at the last AdvanceFaults.
  const std::array<FaultTransition, FaultInjector::kMaxFaults>& Transitions() const { return transitions_; }
  /// The fault plan.
  const std::vector<config::FaultSpec>& FaultPlan() const { return faults_.plan(); }
  /// True if the layer-1 sensors gave no sample at the last SampleSensors (a dropout fault):
  /// hil/sensor_readings is not published then.
  bool SensorsDropped() const { return sensors_dropped_; }

  /// One plant step from `t` to `t + dt` with the drives' outputs (as the valve and brake
  /// faults make them); a braked winch is held. An
  /// alarm (critical, kAlarmPlantDiverged) if the state diverged: the plant must stop then.
  std::optional<AlarmEvent> Step(const DriveOutputs& drives, std::chrono::nanoseconds t, std::chrono::nanoseconds dt);
  /// Samples the sensors at the current state at time `t` (draws their noise; a sensor between
  /// its samples holds its reading); Sample() returns it.
  const model::SensorReadings& SampleSensors(std::chrono::nanoseconds t);
  /// The last sensor sample.
  const model::SensorReadings& Sample() const { return sample_; }
  /// The last sensor sample as hil/sensor_readings at `sample_time`.
  hil_SensorReadings SensorMessage(std::chrono::nanoseconds sample_time) const;
  /// The current state as hil/ground_truth at `sample_time`.
  hil_GroundTruth TruthMessage(std::chrono::nanoseconds sample_time) const;
  /// The current state.
  const model::PlantState& state() const { return x_; }

 private:
  config::WinchParams winch_;
  config::Params plant_p_;  ///< the parameters in the scenario's world
  model::Plant plant_;
  model::Sensors sensors_;
  model::PlantState x_;
  model::SensorReadings sample_{};
  FaultInjector faults_;
  model::PlantInput last_input_{};  ///< what the drives applied last (a valve stuck where it was)
  std::array<FaultTransition, FaultInjector::kMaxFaults> transitions_{};
  bool sensors_dropped_ = false;
};

}  // namespace hil::sim
