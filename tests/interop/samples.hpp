// One sample of every hil.idl type with the distinctive values of expected.hpp (Cyclone C
// types). Used by the interop test and the DDS unit tests.
#pragma once

#include <cstring>

#include "hil.h"
#include "tests/interop/expected.hpp"

namespace hil::interop {

template <typename T>
void Stamp(T& s) {
  s.seq = kSeq;
  s.sample_time_ns = kSampleTimeNs;
  s.publish_time_ns = kPublishTimeNs;
}

template <std::size_t N>
void Copy(char (&dst)[N], const char* src) {
  std::strncpy(dst, src, N - 1);
  dst[N - 1] = '\0';
}

inline hil_SensorReadings MakeSensorReadings() {
  hil_SensorReadings s{};
  Stamp(s);
  for (int i = 0; i < 4; ++i) s.depth_m[i] = Elem(kSrDepth, i);
  s.heel_rad = kSrHeel;
  s.trim_rad = kSrTrim;
  s.out_of_range_flags = kSrFlags;
  return s;
}

inline hil_GroundTruth MakeGroundTruth() {
  hil_GroundTruth s{};
  Stamp(s);
  s.depth_m = kGtDepth;
  s.heel_rad = kGtHeel;
  s.trim_rad = kGtTrim;
  s.depth_rate_m_per_s = kGtDepthRate;
  s.heel_rate_rad_per_s = kGtHeelRate;
  s.trim_rate_rad_per_s = kGtTrimRate;
  for (int i = 0; i < 8; ++i) {
    s.cable_tension_n[i] = Elem(kGtTension, i);
    s.cable_length_m[i] = Elem(kGtLength, i);
    s.winch_speed_m_per_min[i] = Elem(kGtSpeed, i);
    s.load_pressure_pa[i] = Elem(kGtPressure, i);
  }
  return s;
}

inline hil_WinchSpeedInstructions MakeWinchSpeedInstructions() {
  hil_WinchSpeedInstructions s{};
  Stamp(s);
  for (int i = 0; i < 8; ++i) s.speed_m_per_min[i] = Elem(kWiSpeed, i);
  s.ideal_speed_m_per_min = kWiIdeal;
  s.mooring_ideal_speed_m_per_min = kWiMooring;
  s.planned_depth_m = kWiPlanned;
  s.phase = static_cast<hil_DivePhase>(kWiPhase);
  s.adjusting_attitude = true;
  return s;
}

inline hil_WinchStates MakeWinchStates() {
  hil_WinchStates s{};
  Stamp(s);
  for (int i = 0; i < 8; ++i) {
    s.speed_rad_per_s[i] = Elem(kWsRad, i);
    s.speed_m_per_min[i] = Elem(kWsMpm, i);
    s.load_pressure_pa[i] = Elem(kWsPressure, i);
    s.valve_v[i] = Elem(kWsValve, i);
    s.drive_state[i] = static_cast<hil_DriveState>(kWsDriveState(i));
    s.fault_flags[i] = kWsFault(i);
  }
  return s;
}

inline hil_MissionCommand MakeMissionCommand() {
  hil_MissionCommand s{};
  Stamp(s);
  s.command_id = kCmdId;
  Copy(s.issuer, kCmdIssuer);
  s.kind = static_cast<hil_CommandKind>(kCmdKind);
  s.target_depth_m = kCmdTarget;
  s.speed_m_per_min = kCmdSpeed;
  return s;
}

inline hil_MissionAck MakeMissionAck() {
  hil_MissionAck s{};
  Stamp(s);
  s.command_id = kAckId;
  Copy(s.issuer, kAckIssuer);
  s.accepted = kAckAccepted;
  Copy(s.reason, kAckReason);
  return s;
}

inline hil_MissionStatus MakeMissionStatus() {
  hil_MissionStatus s{};
  Stamp(s);
  s.state = static_cast<hil_MissionState>(kMsState);
  s.depth_m = kMsDepth;
  s.planned_depth_m = kMsPlanned;
  s.target_depth_m = kMsTarget;
  s.speed_m_per_min = kMsSpeed;
  s.active_command_id = kMsActive;
  return s;
}

inline hil_Alarm MakeAlarm() {
  hil_Alarm s{};
  Stamp(s);
  s.severity = static_cast<hil_Severity>(kAlSeverity);
  Copy(s.source, kAlSource);
  s.code = kAlCode;
  Copy(s.text, kAlText);
  return s;
}

inline hil_NodeHealth MakeNodeHealth() {
  hil_NodeHealth s{};
  Stamp(s);
  Copy(s.node_name, kNhName);
  s.role = static_cast<hil_NodeRole>(kNhRole);
  s.state = static_cast<hil_NodeState>(kNhState);
  s.loop_period_ns = kNhPeriod;
  s.jitter_min_ns = kNhJMin;
  s.jitter_mean_ns = kNhJMean;
  s.jitter_p99_ns = kNhJP99;
  s.jitter_max_ns = kNhJMax;
  s.overruns = kNhOverruns;
  s.messages_sent = kNhSent;
  s.messages_received = kNhReceived;
  s.rejected_samples = kNhRejected;
  s.deadline_misses = kNhDeadline;
  s.errors = kNhErrors;
  return s;
}

inline hil_CanBusLoad MakeCanBusLoad() {
  hil_CanBusLoad s{};
  Stamp(s);
  Copy(s.node_name, kClName);
  Copy(s.bus, kClBus);
  s.window_ns = kClWindow;
  s.frames = kClFrames;
  s.bits = kClBits;
  s.bitrate_bps = kClBitrate;
  s.load_pct = kClLoad;
  s.errors = kClErrors;
  return s;
}

// Make<T>() for typed tests.
template <typename T>
T Make();
template <>
inline hil_SensorReadings Make() {
  return MakeSensorReadings();
}
template <>
inline hil_GroundTruth Make() {
  return MakeGroundTruth();
}
template <>
inline hil_WinchSpeedInstructions Make() {
  return MakeWinchSpeedInstructions();
}
template <>
inline hil_WinchStates Make() {
  return MakeWinchStates();
}
template <>
inline hil_MissionCommand Make() {
  return MakeMissionCommand();
}
template <>
inline hil_MissionAck Make() {
  return MakeMissionAck();
}
template <>
inline hil_MissionStatus Make() {
  return MakeMissionStatus();
}
template <>
inline hil_Alarm Make() {
  return MakeAlarm();
}
template <>
inline hil_NodeHealth Make() {
  return MakeNodeHealth();
}
template <>
inline hil_CanBusLoad Make() {
  return MakeCanBusLoad();
}

}  // namespace hil::interop
