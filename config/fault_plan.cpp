#include "config/fault_plan.hpp"

#include <cmath>
#include <cstdio>

namespace hil::config {

std::string_view FaultKindName(FaultKind k) {
  switch (k) {
    case FaultKind::kSensorBias:
      return "sensor_bias";
    case FaultKind::kSensorDrift:
      return "sensor_drift";
    case FaultKind::kSensorGain:
      return "sensor_gain";
    case FaultKind::kSensorNoise:
      return "sensor_noise";
    case FaultKind::kSensorStuck:
      return "sensor_stuck";
    case FaultKind::kSensorFrozen:
      return "sensor_frozen";
    case FaultKind::kSensorSpikes:
      return "sensor_spikes";
    case FaultKind::kSensorDropout:
      return "sensor_dropout";
    case FaultKind::kValveStuck:
      return "valve_stuck";
    case FaultKind::kValveInverted:
      return "valve_inverted";
    case FaultKind::kValveGain:
      return "valve_gain";
    case FaultKind::kLeakage:
      return "leakage";
    case FaultKind::kSupplyPressure:
      return "supply_pressure";
    case FaultKind::kBrakeStuckOn:
      return "brake_stuck_on";
    case FaultKind::kBrakeFails:
      return "brake_fails";
    case FaultKind::kDriveEmcy:
      return "drive_emcy";
    case FaultKind::kDriveHeartbeatStop:
      return "drive_heartbeat_stop";
    case FaultKind::kDriveReboot:
      return "drive_reboot";
    case FaultKind::kCableSnap:
      return "cable_snap";
    case FaultKind::kAnchorDrag:
      return "anchor_drag";
    case FaultKind::kBuoyancyChange:
      return "buoyancy_change";
    case FaultKind::kCurrentGust:
      return "current_gust";
    case FaultKind::kCanLoss:
      return "can_loss";
    case FaultKind::kCanDelay:
      return "can_delay";
    case FaultKind::kCanDuplicate:
      return "can_duplicate";
    case FaultKind::kCanReorder:
      return "can_reorder";
    case FaultKind::kCanCorrupt:
      return "can_corrupt";
    case FaultKind::kCanHold:
      return "can_hold";
    case FaultKind::kCanBusOff:
      return "can_bus_off";
    case FaultKind::kCanInject:
      return "can_inject";
    case FaultKind::kCanBabble:
      return "can_babble";
    case FaultKind::kCanBusLoad:
      return "can_bus_load";
    case FaultKind::kCanErrorFrames:
      return "can_error_frames";
    case FaultKind::kDdsLoss:
      return "dds_loss";
    case FaultKind::kDdsDelay:
      return "dds_delay";
    case FaultKind::kDdsStale:
      return "dds_stale";
    case FaultKind::kDdsOutOfRange:
      return "dds_out_of_range";
    case FaultKind::kNodeKill:
      return "node_kill";
    case FaultKind::kNodeStop:
      return "node_stop";
    case FaultKind::kNodeRestart:
      return "node_restart";
  }
  return "?";
}

const std::vector<FaultKind>& AllFaultKinds() {
  static const std::vector<FaultKind> kinds = {
      FaultKind::kSensorBias,         FaultKind::kSensorDrift,   FaultKind::kSensorGain,   FaultKind::kSensorNoise,
      FaultKind::kSensorStuck,        FaultKind::kSensorFrozen,  FaultKind::kSensorSpikes, FaultKind::kSensorDropout,
      FaultKind::kValveStuck,         FaultKind::kValveInverted, FaultKind::kValveGain,    FaultKind::kLeakage,
      FaultKind::kSupplyPressure,     FaultKind::kBrakeStuckOn,  FaultKind::kBrakeFails,   FaultKind::kDriveEmcy,
      FaultKind::kDriveHeartbeatStop, FaultKind::kDriveReboot,   FaultKind::kCableSnap,    FaultKind::kAnchorDrag,
      FaultKind::kBuoyancyChange,     FaultKind::kCurrentGust,   FaultKind::kCanLoss,      FaultKind::kCanDelay,
      FaultKind::kCanDuplicate,       FaultKind::kCanReorder,    FaultKind::kCanCorrupt,   FaultKind::kCanHold,
      FaultKind::kCanBusOff,          FaultKind::kCanInject,     FaultKind::kCanBabble,    FaultKind::kCanBusLoad,
      FaultKind::kCanErrorFrames,     FaultKind::kDdsLoss,       FaultKind::kDdsDelay,     FaultKind::kDdsStale,
      FaultKind::kDdsOutOfRange,      FaultKind::kNodeKill,      FaultKind::kNodeStop,     FaultKind::kNodeRestart};
  return kinds;
}

std::string ReactionSpec::Name(std::size_t i) const {
  char within[32];
  std::snprintf(within, sizeof(within), "%g", within_s);
  const std::string head = "reaction[" + std::to_string(i) + "] ";
  switch (kind) {
    case ReactionKind::kAlarm:
      return head + "alarm " + alarm_name + " within " + within + " s";
    case ReactionKind::kNoAlarm:
      return head + "no alarm " + alarm_name;
    case ReactionKind::kMissionState:
      return head + "mission " + state_name + " within " + within + " s";
    case ReactionKind::kNoCriticalBefore:
      return head + "no critical alarm before fault " + std::to_string(fault);
    case ReactionKind::kWinchesHeld:
      return head + "winches held within " + within + " s";
  }
  return head;
}

}  // namespace hil::config
