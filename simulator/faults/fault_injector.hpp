// What a fault insertion unit does to the simulated plant, its sensors and its drives, by a
// scenario's fault plan (config::FaultSpec, docs/scenarios.md "Faults"): it falsifies sensor
// samples, overrides the drives' valve and brake outputs, and changes the plant's hydraulics,
// cables, buoyancy and current while a fault acts. Nothing here is inside a controller: the
// controllers see only what the faulty plant and sensors give them.
// Pure: time is an argument; no clock, no I/O, no allocation after construction. Seeded: the
// same plan and seed give the same faulty samples.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "config/fault_plan.hpp"
#include "simulator/model/plant.hpp"
#include "simulator/model/sensors.hpp"

namespace hil::sim {

/// A fault that began or ended.
struct FaultTransition {
  std::size_t fault = 0;  ///< index into the plan
  bool active = false;    ///< true: it began; false: it ended
  double t_s = 0.0;       ///< when (the plan's time, s)
};

/// The plan's faults against one plant.
class FaultInjector {
 public:
  /// At most this many faults in one plan.
  static constexpr std::size_t kMaxFaults = 64;
  /// Throws std::invalid_argument for more than kMaxFaults faults. A faulty depth meter or
  /// inclinometer still reads within the range of `sensors` (it saturates there and flags it, as
  /// model::Sensors does).
  FaultInjector(const std::vector<config::FaultSpec>& plan, std::uint64_t seed,
                const config::SensorParams& sensors = {});

  /// The plan.
  const std::vector<config::FaultSpec>& plan() const { return plan_; }

  /// Moves the faults' time on to `t`: faults that begin or end at or before `t` change state,
  /// and the plant gets the hydraulic, cable, buoyancy and current faults now acting (plant
  /// setters). Writes the changes into `out` (in plan order) and returns how many there were;
  /// the CAN faults are there too (hil-faultbox acts them out on the same time), node faults not
  /// (hil-rig acts on the process and publishes their events).
  /// `last_input` is what the drives applied last: a valve stuck without a value stays there.
  std::size_t Advance(double t, model::Plant& plant, const model::PlantInput& last_input,
                      std::array<FaultTransition, kMaxFaults>& out);
  /// The drives' outputs as the faulty valves and brakes make them (valve stuck, inverted,
  /// brake stuck on or failing).
  void ApplyToInput(model::PlantInput& in) const;
  /// A sensor sample as the faulty sensors give it (SI units; heel and trim faults are given in
  /// degrees in the plan), clipped to the depth meters' and the inclinometer's ranges with
  /// their out-of-range bits set where a fault pushed a reading past them. Returns false if the layer-1 sensors give no
  /// sample now (dropout): hil/sensor_readings is not published.
  bool ApplyToSensors(model::SensorReadings& r, double t);

  /// True if a fault of the plan is acting.
  bool AnyActive() const;
  /// True if fault i is acting.
  bool Active(std::size_t i) const { return active_.at(i); }

 private:
  void Apply(const config::FaultSpec& f, std::size_t i, double& v, double t);

  std::vector<config::FaultSpec> plan_;
  double depth_max_m_, incline_max_rad_;
  std::vector<bool> active_, done_;
  std::vector<double> frozen_, stuck_valve_v_, last_sample_t_;
  std::vector<bool> frozen_taken_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

}  // namespace hil::sim
