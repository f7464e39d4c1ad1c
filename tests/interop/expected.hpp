// The distinctive field values of the interop samples, shared by the Cyclone side
// (samples.hpp) and the Fast DDS peer (fastdds_peer.cpp). No DDS header here.
#pragma once

#include <cstdint>

namespace hil::interop {

// Element i of an array field f is Elem(kBase_f, i): every element differs and is exact in
// binary floating point.
constexpr double Elem(double base, int i) { return base + 0.25 * i; }

constexpr std::uint64_t kSeq = 4000000000ULL + 17;  // above 2^31: exercises 64-bit seq
constexpr std::int64_t kSampleTimeNs = 1234567890123LL;
constexpr std::int64_t kPublishTimeNs = 2234567890123LL;

// SensorReadings
constexpr double kSrDepth = 12.5;
constexpr double kSrHeel = 0.0125;
constexpr double kSrTrim = -0.03125;
constexpr std::uint32_t kSrFlags = 0x12;  // depth1 + inclinometer
// GroundTruth
constexpr double kGtDepth = 41.75, kGtHeel = -0.0625, kGtTrim = 0.046875;
constexpr double kGtDepthRate = 0.025, kGtHeelRate = -0.001953125, kGtTrimRate = 0.00390625;
constexpr double kGtTension = 150000.5, kGtLength = 60.125, kGtSpeed = 1.5, kGtPressure = 1.1e7;
// WinchSpeedInstructions
constexpr double kWiSpeed = -1.75, kWiIdeal = 1.5, kWiMooring = -0.75, kWiPlanned = 33.25;
constexpr int kWiPhase = 2;  // DIVE_PHASE_CRUISING
// WinchStates
constexpr double kWsRad = 7.5, kWsMpm = 1.25, kWsPressure = 9.5e6, kWsValve = -3.5;
constexpr int kWsDriveState(int i) { return i % 4; }
constexpr std::uint32_t kWsFault(int i) { return static_cast<std::uint32_t>(i) & 0xF; }
// MissionCommand (Cyclone to Fast DDS) and the one the Fast DDS peer sends back
constexpr std::uint64_t kCmdId = 0x0123456789ABCDEFULL;
constexpr const char* kCmdIssuer = "hil-monitor@interop";
constexpr int kCmdKind = 0;  // COMMAND_START
constexpr double kCmdTarget = 47.5, kCmdSpeed = 1.75;
constexpr std::uint64_t kPeerCmdId = 0x00FEDCBA98765432ULL;
constexpr const char* kPeerCmdIssuer = "fastdds-peer";
constexpr int kPeerCmdKind = 3;  // COMMAND_ABORT
constexpr double kPeerCmdTarget = 20.25, kPeerCmdSpeed = 0.5;
// MissionAck
constexpr std::uint64_t kAckId = 77;
constexpr const char* kAckIssuer = "hil-rig";
constexpr bool kAckAccepted = true;
constexpr const char* kAckReason = "accepted: start 20 -> 47.5 m at 1.75 m/min";
// MissionStatus
constexpr int kMsState = 3;  // MISSION_HOLDING
constexpr double kMsDepth = 30.5, kMsPlanned = 30.75, kMsTarget = 50.0, kMsSpeed = 2.0;
constexpr std::uint64_t kMsActive = 99;
// Alarm
constexpr int kAlSeverity = 2;  // SEVERITY_ERROR
constexpr const char* kAlSource = "hil-speed-controller";
constexpr std::uint32_t kAlCode = 0xBEEF;
constexpr const char* kAlText = "winch 3: valve saturated for 2.0 s";
// NodeHealth
constexpr const char* kNhName = "hil-master";
constexpr int kNhRole = 1, kNhState = 1;  // ROLE_MASTER, NODE_RUNNING
constexpr std::int64_t kNhPeriod = 5000000, kNhJMin = 1200, kNhJMean = 15000, kNhJP99 = 70000, kNhJMax = 390000;
constexpr std::uint64_t kNhOverruns = 3, kNhSent = 100001, kNhReceived = 200002, kNhRejected = 4, kNhDeadline = 5,
                        kNhErrors = 6;
// CanBusLoad: one second of the drive network's cyclic traffic (docs/icd.md, "Bus load")
constexpr const char* kClName = "hil-simulator";
constexpr const char* kClBus = "udp://20800@127.0.0.1:20801";
constexpr std::int64_t kClWindow = 1000000000;
constexpr std::uint64_t kClFrames = 3490, kClBits = 418850, kClErrors = 7;
constexpr double kClBitrate = 1e6, kClLoad = 41.885;  // = 100 * kClBits / (kClBitrate * 1 s)

}  // namespace hil::interop
