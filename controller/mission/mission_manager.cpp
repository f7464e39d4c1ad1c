#include "controller/mission/mission_manager.hpp"

#include <cmath>

namespace hil::control {

const char* MissionStateName(MissionState s) {
  switch (s) {
    case MissionState::kIdle:
      return "idle";
    case MissionState::kReady:
      return "ready";
    case MissionState::kDiving:
      return "diving";
    case MissionState::kHolding:
      return "holding";
    case MissionState::kSurfacing:
      return "surfacing";
    case MissionState::kAborted:
      return "aborted";
    case MissionState::kEmergencyStop:
      return "emergency stop";
  }
  return "?";
}

MissionManager::MissionManager(const DivePlanner& planner, const MissionLimits& limits)
    : planner_(planner), limits_(limits) {}

void MissionManager::SetPlantSeen(bool seen) {
  if (seen && state_ == MissionState::kIdle) state_ = MissionState::kReady;
}

MissionDecision MissionManager::Apply(const MissionRequest& r, double d0, double t) {
  if (state_ == MissionState::kEmergencyStop) return {false, "emergency stop is latched"};
  switch (r.kind) {
    case MissionCommandKind::kEmergencyStop:
      state_ = MissionState::kEmergencyStop;
      planner_state_.active = false;
      return {true, "ok"};
    case MissionCommandKind::kStart: {
      if (!std::isfinite(r.target_depth_m) || r.target_depth_m < limits_.min_depth_m ||
          r.target_depth_m > limits_.max_depth_m)
        return {false, "target depth out of range"};
      if (!std::isfinite(r.speed_m_per_min) || r.speed_m_per_min < limits_.min_speed_m_per_min ||
          r.speed_m_per_min > limits_.max_speed_m_per_min)
        return {false, kSpeedOutOfRange};
      if (state_ == MissionState::kIdle) return {false, "not ready: plant not seen yet"};
      if (state_ == MissionState::kDiving || state_ == MissionState::kSurfacing)
        return {false, "a mission is in progress"};
      if (!std::isfinite(d0)) return {false, "no valid depth reading"};
      target_depth_m_ = r.target_depth_m;
      speed_m_per_min_ = r.speed_m_per_min;
      start_depth_m_ = d0;
      planner_state_ = planner_.Start({target_depth_m_, speed_m_per_min_}, d0, t);
      state_ = MissionState::kDiving;
      held_surfacing_ = false;
      return {true, "ok"};
    }
    case MissionCommandKind::kHold:
      if (state_ != MissionState::kDiving && state_ != MissionState::kSurfacing) return {false, "nothing to hold"};
      held_surfacing_ = state_ == MissionState::kSurfacing;
      // Decelerate on the profile's ramp and hold where it comes to rest: stopping the winch
      // instructions at once would jerk the cables (and back-drive a winch).
      planner_.Stop(planner_state_, t);
      state_ = MissionState::kHolding;
      return {true, "ok"};
    case MissionCommandKind::kResume:
      if (state_ != MissionState::kHolding) return {false, "not holding"};
      if (std::abs(d0 - target_depth_m_) < 1e-9) return {false, "already at the target"};
      planner_state_ = planner_.Start({target_depth_m_, speed_m_per_min_}, d0, t);
      // A hold during an ascent after an abort resumes the ascent, not a dive.
      state_ = held_surfacing_ ? MissionState::kSurfacing : MissionState::kDiving;
      return {true, "ok"};
    case MissionCommandKind::kAbort:
      if (state_ != MissionState::kDiving && state_ != MissionState::kHolding) return {false, "no mission to abort"};
      planner_state_ = planner_.Start({start_depth_m_, speed_m_per_min_}, d0, t);
      target_depth_m_ = start_depth_m_;
      held_surfacing_ = false;
      state_ = MissionState::kSurfacing;
      return {true, "ok"};
  }
  return {false, "unknown command"};
}

void MissionManager::Update(const PlannerOutput& out) {
  if (out.phase != DivePhase::kArrived) return;
  if (state_ == MissionState::kDiving) state_ = MissionState::kHolding;
  else if (state_ == MissionState::kSurfacing) state_ = MissionState::kAborted;
}

}  // namespace hil::control
