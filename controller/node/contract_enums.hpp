// The control libraries' enumerations as the contract (idl/hil.idl) carries them. The values
// are the same by construction, and checked here at compile time, so a conversion is a cast
// that cannot go wrong silently if either side changes.
#pragma once

#include "controller/dive/dive_planner.hpp"
#include "controller/mission/mission_manager.hpp"
#include "hil.h"

namespace hil::control {

static_assert(static_cast<int>(DivePhase::kIdle) == hil_DIVE_PHASE_IDLE &&
                  static_cast<int>(DivePhase::kAccelerating) == hil_DIVE_PHASE_ACCELERATING &&
                  static_cast<int>(DivePhase::kCruising) == hil_DIVE_PHASE_CRUISING &&
                  static_cast<int>(DivePhase::kDecelerating) == hil_DIVE_PHASE_DECELERATING &&
                  static_cast<int>(DivePhase::kArrived) == hil_DIVE_PHASE_ARRIVED,
              "control::DivePhase and the IDL's DivePhase differ");
static_assert(static_cast<int>(MissionState::kIdle) == hil_MISSION_IDLE &&
                  static_cast<int>(MissionState::kReady) == hil_MISSION_READY &&
                  static_cast<int>(MissionState::kDiving) == hil_MISSION_DIVING &&
                  static_cast<int>(MissionState::kHolding) == hil_MISSION_HOLDING &&
                  static_cast<int>(MissionState::kSurfacing) == hil_MISSION_SURFACING &&
                  static_cast<int>(MissionState::kAborted) == hil_MISSION_ABORTED &&
                  static_cast<int>(MissionState::kEmergencyStop) == hil_MISSION_EMERGENCY_STOP,
              "control::MissionState and the IDL's MissionState differ");
static_assert(static_cast<int>(MissionCommandKind::kStart) == hil_COMMAND_START &&
                  static_cast<int>(MissionCommandKind::kHold) == hil_COMMAND_HOLD &&
                  static_cast<int>(MissionCommandKind::kResume) == hil_COMMAND_RESUME &&
                  static_cast<int>(MissionCommandKind::kAbort) == hil_COMMAND_ABORT &&
                  static_cast<int>(MissionCommandKind::kEmergencyStop) == hil_COMMAND_EMERGENCY_STOP,
              "control::MissionCommandKind and the IDL's CommandKind differ");

/// Layer 1's phase on the wire.
inline hil_DivePhase ToIdl(DivePhase p) { return static_cast<hil_DivePhase>(p); }
/// The mission state on the wire.
inline hil_MissionState ToIdl(MissionState s) { return static_cast<hil_MissionState>(s); }
/// A command kind from the wire (validated by the reader: one of the IDL's values).
inline MissionCommandKind FromIdl(hil_CommandKind k) { return static_cast<MissionCommandKind>(k); }

}  // namespace hil::control
