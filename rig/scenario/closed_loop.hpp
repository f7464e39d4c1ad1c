// The whole closed loop in one process: the plant, its sensors and the three control layers,
// each stepped at its own period on simulated time. This is what `hil-rig dive` runs. Layers 1
// and 2 are the control::DivingController that hil-master steps, layer 3 the
// control::WinchSpeedLoop that hil-speed-controller steps for each drive.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "config/params.hpp"
#include "config/world.hpp"
#include "controller/dive/diving_controller.hpp"
#include "controller/speed/winch_speed_loop.hpp"
#include "simulator/model/plant.hpp"
#include "simulator/model/sensors.hpp"

namespace hil::rig {

/// Which layer-3 law drives the winches.
using SpeedControllerKind = control::SpeedLaw;

/// Options of one closed-loop run.
struct ClosedLoopOptions {
  SpeedControllerKind controller = SpeedControllerKind::kArbfnnBsmc;
  bool sync = true;        ///< layer 2 on or off
  std::uint64_t seed = 1;  ///< sensor noise seed
  model::Pose initial_pose{10.0, 0.0, 0.0};
  config::PlantDeviation plant;  ///< how the plant differs from the controllers' model (p)
  config::WorldSpec world;       ///< the world the plant lives in (the lake by default)
};

/// A snapshot of the loop for recording.
struct LoopSnapshot {
  double t_s = 0.0;
  model::PlantState plant;
  model::SensorReadings sensors;
  control::PlannerOutput planner;
  std::array<double, 8> instruction_m_per_min{};  ///< after layer 2
  std::array<double, 8> valve_v{};
};

/// Plant + sensors + layer 1 + two layer-2 synchronizers + eight layer-3 controllers.
class ClosedLoop {
 public:
  /// Throws std::invalid_argument if a controller period is not a multiple of the plant step.
  ClosedLoop(const config::Params& p, const ClosedLoopOptions& o);

  /// Starts a mission now.
  void StartMission(const control::DiveMission& m);
  /// A hold command now: the profile decelerates to rest and layer 1 holds the depth it stops at.
  void Hold() { diving_.planner().Stop(planner_state_, Time()); }

  /// Advances one plant step (rates.plant_step_s), running each layer when its period is due.
  /// Returns false if the plant diverged (a broken invariant).
  bool Step();

  /// Simulated time since the start, s.
  double Time() const { return static_cast<double>(k_) * dt_; }
  /// The current snapshot.
  const LoopSnapshot& Snapshot() const { return snap_; }
  /// The plant (for ground truth).
  const model::Plant& PlantModel() const { return plant_; }
  /// Layer 1's state.
  const control::PlannerState& Planner() const { return planner_state_; }
  /// Alarms of the attitude watch so far: entries into the unsafe range and beyond the limits.
  std::uint64_t AttitudeAlarms() const { return attitude_alarms_; }
  /// Winch i's layer-3 state (0..7).
  const control::WinchSpeedState& SpeedState(std::size_t i) const { return speed_state_.at(i); }
  /// Alarms of the load watch so far: a cable's tension passing planner.tension_alarm_fraction.
  std::uint64_t TensionAlarms() const { return tension_alarms_; }
  /// Plant steps per layer-1 period.
  std::int64_t PlannerEvery() const { return planner_every_; }

 private:
  config::Params p_;
  ClosedLoopOptions o_;
  config::Params plant_p_;  ///< the plant's parameters: p_ in the options' world
  model::Plant plant_;
  model::Sensors sensors_;
  control::DivingController diving_;
  control::WinchSpeedLoop speed_;
  control::PlannerState planner_state_;
  std::array<control::WinchSpeedState, 8> speed_state_{};
  std::uint64_t attitude_alarms_ = 0, tension_alarms_ = 0;
  model::PlantInput input_{};
  LoopSnapshot snap_{};
  double dt_;
  std::int64_t k_ = 0;
  std::int64_t planner_every_, sync_every_, speed_every_;
  std::int64_t planner_phase_ = 0, sync_phase_ = 0, speed_phase_ = 0;  ///< k mod every, kept by counting
};

}  // namespace hil::rig
