// A scenario's fault plan and the reactions it expects (docs/scenarios.md, "Faults" and
// "Reactions"): what a fault insertion unit does to the simulated plant, its sensors and its
// drives, when, for how long, and what the controllers must do about it. Read strictly by
// ParseScenario: an unknown kind, a target that does not exist, a time past the end or two
// faults on one signal at once are errors naming the file, the key, the value and what was
// expected.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace hil::config {

/// What a fault does. Sensor faults act on one signal; winch faults on one winch's drive,
/// valve, brake or hydraulics; the others on the cables, the platform or the lake.
enum class FaultKind : std::uint8_t {
  // Sensors (target: a signal, FaultSignal).
  kSensorBias,     ///< reading + value
  kSensorDrift,    ///< reading + rate (t - start)
  kSensorGain,     ///< reading x factor
  kSensorNoise,    ///< reading + N(0, std^2), seeded
  kSensorStuck,    ///< reading = value
  kSensorFrozen,   ///< reading = the reading at the fault's start
  kSensorSpikes,   ///< reading + amplitude at random samples, rate_hz on average, seeded
  kSensorDropout,  ///< no samples: hil/sensor_readings is not published (target sensor_readings)
  // Winches (target: a winch T1..M4).
  kValveStuck,      ///< the valve stays at `value` V (or where it was at the start)
  kValveInverted,   ///< the valve acts with the opposite sign (a swapped coil)
  kValveGain,       ///< the valve's flow gain x factor (0..1: a clogged or worn spool)
  kLeakage,         ///< the motor's internal leakage x factor (>= 1: a worn motor)
  kSupplyPressure,  ///< the supply pressure x factor (0..1: a failing pump)
  kBrakeStuckOn,    ///< the brake does not release: the drum stays held
  kBrakeFails,      ///< the brake does not engage when the drive asks for it
  // Drives (target: a winch T1..M4): the CANopen drive itself, as the bus sees it.
  kDriveEmcy,           ///< the drive sends EMCY 0x5000 (device hardware) and goes to fault: valve 0 V, brake on
  kDriveHeartbeatStop,  ///< the drive stops its heartbeat (it still answers SYNCs)
  kDriveReboot,         ///< the drive is off for the fault's duration, then boots (boot-up, pre-operational)
  // Cables, platform, lake.
  kCableSnap,       ///< the cable's tension is zero from the start on (target: a cable T1..M4)
  kAnchorDrag,      ///< the cable's anchor drags: its length grows at `rate` m/min while the fault acts
  kBuoyancyChange,  ///< the net buoyancy changes by `value` percent, at once
  kCurrentGust,     ///< `value` m/s more current, from `direction_deg`
  // The CAN bus between the cabinet and the plant, acted out by hil-faultbox (target: frames
  // from one side or of one node, FaultBusTarget; injections: the side they go to).
  kCanLoss,         ///< frames lost: a `share` of them at random (seeded), or every `every_nth`
  kCanDelay,        ///< frames delayed by `delay_s` + U(0, `jitter_s`) (seeded)
  kCanDuplicate,    ///< a `share` of the frames sent twice
  kCanReorder,      ///< a `share` of the frames held back behind the next frame of their side
  kCanCorrupt,      ///< a `share` of the frames with one data bit flipped (seeded)
  kCanHold,         ///< frames held back while the fault lasts, then sent in order
  kCanBusOff,       ///< a node's frames gone while the fault lasts (it is bus-off), back after
  kCanInject,       ///< a foreign frame (`can_id`, `data`) sent `rate_hz` times a second
  kCanBabble,       ///< a babbling node: frames of one `can_id` at `rate_hz`
  kCanBusLoad,      ///< filler frames (the lowest-priority extended id) raising the load by `value` percent
  kCanErrorFrames,  ///< error frames (a bus error: a bit or stuff error seen) at `rate_hz`
  // The DDS samples between the plant and the cabinet, acted out by hil-faultbox's bridge
  // between their two domains (target: the topic, hil/sensor_readings).
  kDdsLoss,        ///< samples lost: a `share` of them at random (seeded), or every `every_nth`
  kDdsDelay,       ///< samples delivered `delay_s` late (real time only)
  kDdsStale,       ///< the sample of `age_s` ago sent again in place of each new one (real time only)
  kDdsOutOfRange,  ///< one field (`signal`, `index`) of every sample set to `value`, out of its range
  // The cabinet's nodes, acted out by hil-rig on their processes (target: master or
  // speed_controller; real time only).
  kNodeKill,     ///< SIGKILL at the start; it stays dead
  kNodeStop,     ///< SIGSTOP at the start, SIGCONT at the end (a hung process)
  kNodeRestart,  ///< SIGKILL at the start, started again at the end
};

/// What a CAN fault acts on: the frames of one side or one node, or where injected frames go.
enum class FaultBusTarget : std::uint8_t {
  kNone,         ///< not a CAN fault
  kFromCabinet,  ///< frames the controller cabinet sends (NMT, SYNC, RPDO1s, its heartbeat)
  kFromPlant,    ///< frames the drives send (TPDO1s, heartbeats, EMCYs; lockstep: TIME)
  kBus,          ///< frames of both sides; injections: to both
  kNode,         ///< one node's frames (`index`: drive 0..7, 8: the speed controller, whose are all the cabinet's)
  kToCabinet,    ///< injections: to the cabinet
  kToPlant,      ///< injections: to the drives
};

/// The signal a sensor fault acts on.
enum class FaultSignal : std::uint8_t {
  kNone,            ///< not a sensor fault
  kDepth,           ///< depth meter `index` (0..3), m
  kHeel,            ///< the inclinometer's alpha, deg in the plan (rad inside)
  kTrim,            ///< the inclinometer's beta, deg in the plan
  kSpeed,           ///< winch `index`'s motor speed signal, rad/s
  kPressure,        ///< winch `index`'s load pressure signal, Pa
  kSensorReadings,  ///< the whole hil/sensor_readings sample (dropout only)
};

/// Seconds for "until the end".
inline constexpr double kUntilTheEnd = std::numeric_limits<double>::infinity();

/// One fault of the plan. Values are in the signal's unit (m, deg, rad/s, Pa) as the plan
/// gives them; the simulator converts deg to rad.
struct FaultSpec {
  FaultKind kind = FaultKind::kSensorBias;
  FaultSignal signal = FaultSignal::kNone;
  int index = -1;               ///< depth meter 0..3 or winch/cable 0..7 (T1..T4, M1..M4); -1: none
  std::string target;           ///< as written ("depth2", "T3", "speed_T1", "platform", "lake")
  double start_s = 0.0;         ///< when it begins (simulated time)
  double end_s = kUntilTheEnd;  ///< when it ends
  double value = 0.0;           ///< bias, stuck value, valve voltage, percent, gust speed
  double rate = 0.0;            ///< drift per second; anchor_drag: m/min
  double factor = 1.0;          ///< gain, leakage, supply pressure factor
  double std_dev = 0.0;         ///< noise
  double amplitude = 0.0;       ///< spikes
  double rate_hz = 0.0;         ///< spikes per second
  double direction_deg = 0.0;   ///< gust: where it comes from, deg from the bow (X) towards starboard (Y)
  bool has_value = false;       ///< valve_stuck: `value` given (else the valve stays where it was)
  // CAN faults.
  FaultBusTarget bus = FaultBusTarget::kNone;
  double share = 1.0;           ///< loss, duplicate, reorder, corrupt: the share of frames hit, (0, 1]
  std::uint32_t every_nth = 0;  ///< loss: every n-th frame (0: by `share`)
  double delay_s = 0.0;         ///< delay
  double jitter_s = 0.0;        ///< delay: uniform extra, s
  double age_s = 0.0;           ///< dds_stale: how old the replayed samples are, s
  std::uint32_t can_id = 0;     ///< inject, babble: the frame's id (11 bits)
  std::uint8_t dlc = 0;         ///< inject: data length
  std::uint8_t data[8] = {0, 0, 0, 0, 0, 0, 0, 0};  ///< inject: data
  /// True while the fault acts at time t.
  bool ActiveAt(double t) const { return t >= start_s && t < end_s; }
};

/// What a reaction asks for.
enum class ReactionKind : std::uint8_t {
  kAlarm,             ///< an alarm with `alarm` code raised within `within_s` of the fault's start
  kNoAlarm,           ///< that alarm never raised during the run
  kMissionState,      ///< the mission in `state` within `within_s` of the fault's start
  kNoCriticalBefore,  ///< no critical alarm before the fault's start
  kWinchesHeld,       ///< every winch's true speed below `below_m_per_min` within `within_s`, to the end
};

/// One expected reaction of the controllers to a fault of the plan.
struct ReactionSpec {
  ReactionKind kind = ReactionKind::kAlarm;
  int fault = 0;            ///< index into the plan: its start is the reaction's time origin
  std::uint32_t alarm = 0;  ///< hil/alarm code (kAlarm, kNoAlarm)
  std::string alarm_name;   ///< as written ("depth_meter_disagree")
  std::uint8_t state = 0;   ///< hil MissionState value (kMissionState)
  std::string state_name;   ///< as written ("emergency_stop")
  double within_s = 0.0;
  double below_m_per_min = 0.05;  ///< kWinchesHeld: the speed a held (braked) winch stays under
  /// The name reported in the verdict: "reaction[i] alarm depth_meter_disagree within 2 s".
  std::string Name(std::size_t i) const;
};

/// True for the kinds hil-faultbox acts out on the CAN wire (kCanLoss..kCanErrorFrames).
inline constexpr bool IsBusFault(FaultKind k) { return k >= FaultKind::kCanLoss && k <= FaultKind::kCanErrorFrames; }
/// True for the kinds hil-faultbox acts out on the DDS samples it bridges (kDdsLoss..kDdsOutOfRange).
inline constexpr bool IsDdsFault(FaultKind k) { return k >= FaultKind::kDdsLoss && k <= FaultKind::kDdsOutOfRange; }
/// True for the kinds hil-rig acts out on a node's process (kNodeKill..kNodeRestart).
inline constexpr bool IsNodeFault(FaultKind k) { return k >= FaultKind::kNodeKill; }

/// The plan's kind names ("sensor_bias", ...), for errors and reports.
std::string_view FaultKindName(FaultKind k);
/// The fault kinds, in the order of docs/scenarios.md's table.
const std::vector<FaultKind>& AllFaultKinds();

}  // namespace hil::config
