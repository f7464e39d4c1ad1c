// Mission management of the master/diving controller (Section II and V: the operators start a
// dive to a depth at a speed; the rig adds hold, resume, abort and an emergency stop). A pure
// state machine over layer 1's DivePlanner: commands and time come in as arguments, nothing
// reads a clock or allocates.
//
//   IDLE --sensors and drives seen--> READY --start--> DIVING --arrived--> HOLDING (at target)
//   DIVING --hold--> HOLDING (decelerates on the profile's ramp, holds there) --resume--> DIVING
//   DIVING/HOLDING --abort--> SURFACING (back to the start depth) --arrived--> ABORTED
//   any --emergency stop--> EMERGENCY_STOP (latched: every instruction 0)
#pragma once

#include <cstdint>

#include "controller/dive/dive_planner.hpp"

namespace hil::control {

enum class MissionState : std::uint8_t { kIdle, kReady, kDiving, kHolding, kSurfacing, kAborted, kEmergencyStop };
enum class MissionCommandKind : std::uint8_t { kStart, kHold, kResume, kAbort, kEmergencyStop };

/// "idle", "ready", ...
const char* MissionStateName(MissionState s);

/// A command as the master received it.
struct MissionRequest {
  MissionCommandKind kind = MissionCommandKind::kStart;
  double target_depth_m = 0.0;   ///< start only
  double speed_m_per_min = 0.0;  ///< start only
};

/// The refusal of a start whose speed is outside the limits, and why the limits are where they are.
inline constexpr const char* kSpeedOutOfRange =
    "speed out of range: below planner.min_speed_m_per_min the platform's heave oscillation alone exceeds "
    "Section II.E's 5 % of the speed; above planner.max_speed_m_per_min the winches' rated speed";

/// The answer to a command: accepted, or refused with a reason (a static string).
struct MissionDecision {
  bool accepted = false;
  const char* reason = "ok";
};

/// Limits the master enforces on a start, whatever the issuer checked.
struct MissionLimits {
  double min_depth_m = 1.0, max_depth_m = 100.0;
  double min_speed_m_per_min = 0.1, max_speed_m_per_min = 3.5;
};

class MissionManager {
 public:
  MissionManager(const DivePlanner& planner, const MissionLimits& limits);

  /// Becomes READY from IDLE once the plant has been seen (sensors and drives).
  void SetPlantSeen(bool seen);
  /// Applies a command at time t with the measured depth d_0. Refusals leave everything as it was.
  MissionDecision Apply(const MissionRequest& r, double measured_depth_m, double t);
  /// After layer 1's step: follows arrivals (DIVING -> HOLDING, SURFACING -> ABORTED).
  void Update(const PlannerOutput& out);

  MissionState state() const { return state_; }
  /// Layer 1's state (the profile being flown).
  PlannerState& planner_state() { return planner_state_; }
  const PlannerState& planner_state() const { return planner_state_; }
  /// True when layer 1 and 2 must be bypassed: every instruction is 0.
  bool outputs_zero() const {
    return state_ == MissionState::kEmergencyStop || state_ == MissionState::kIdle || state_ == MissionState::kReady;
  }
  double target_depth_m() const { return target_depth_m_; }
  /// d_0 when the mission was started: where the profile z_d(t) begins.
  double start_depth_m() const { return start_depth_m_; }
  double speed_m_per_min() const { return speed_m_per_min_; }

 private:
  const DivePlanner& planner_;
  MissionLimits limits_;
  MissionState state_ = MissionState::kIdle;
  PlannerState planner_state_;
  double target_depth_m_ = 0.0, speed_m_per_min_ = 0.0, start_depth_m_ = 0.0;
  bool held_surfacing_ = false;  ///< HOLDING entered from SURFACING
};

}  // namespace hil::control
