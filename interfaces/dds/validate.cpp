#include "interfaces/dds/validate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>

#include "interfaces/can/bus_load.hpp"  // the bit rates of classic CAN (header only)

namespace hil::dds {
namespace {

// The raw 32-bit value of an enum field, read without loading the enum type (an out-of-range
// value loaded as the enum is undefined behaviour, and UBSan's -fsanitize=enum aborts on it).
template <typename E>
int Raw(const E& e) noexcept {
  static_assert(sizeof(E) == sizeof(std::int32_t), "idlc enums are 32-bit");
  std::int32_t v;
  std::memcpy(&v, &e, sizeof v);
  return v;
}

// A chain of checks that stops at the first failure.
class Checker {
 public:
  Checker& Stamp(long long sample_time_ns, long long publish_time_ns) {
    Int("sample_time_ns", static_cast<double>(sample_time_ns), sample_time_ns >= 0, ">= 0");
    Int("publish_time_ns", static_cast<double>(publish_time_ns), publish_time_ns >= 0, ">= 0");
    return *this;
  }
  Checker& Range(const char* field, double v, double lo, double hi, const char* expected, int index = -1) {
    if (!r_.ok()) return *this;
    if (!std::isfinite(v) || v < lo || v > hi) r_ = {field, index, v, expected};
    return *this;
  }
  template <std::size_t N>
  Checker& Ranges(const char* field, const double (&v)[N], double lo, double hi, const char* expected) {
    for (std::size_t i = 0; i < N; ++i) Range(field, v[i], lo, hi, expected, static_cast<int>(i));
    return *this;
  }
  Checker& Enum(const char* field, int v, int max, const char* expected, int index = -1) {
    if (!r_.ok()) return *this;
    if (v < 0 || v > max) r_ = {field, index, static_cast<double>(v), expected};
    return *this;
  }
  Checker& Int(const char* field, double v, bool good, const char* expected, int index = -1) {
    if (!r_.ok()) return *this;
    if (!good) r_ = {field, index, v, expected};
    return *this;
  }
  template <std::size_t N>
  Checker& Text(const char* field, const char (&s)[N], bool non_empty) {
    if (!r_.ok()) return *this;
    const std::size_t n = strnlen(s, N);
    if (n == N) r_ = {field, -1, static_cast<double>(n), "a terminated string"};
    else if (non_empty && n == 0) r_ = {field, -1, 0.0, "a non-empty string"};
    return *this;
  }
  Validation result() const { return r_; }

 private:
  Validation r_;
};

constexpr const char* kDepth = "finite, 0..100 m";
constexpr const char* kPlatformDepth = "finite, -200..200 m";
constexpr const char* kIncl = "finite, -0.1745..0.1745 rad (+-10 deg)";
constexpr const char* kAtt = "finite, -pi/2..pi/2 rad";
constexpr const char* kRate = "finite, -100..100";
constexpr const char* kWinch = "finite, -10..10 m/min";
constexpr const char* kMotor = "finite, -200..200 rad/s";
constexpr const char* kPressure = "finite, -5e7..5e7 Pa";
constexpr const char* kTension = "finite, 0..1e8 N";
constexpr const char* kLength = "finite, 0..1000 m";
constexpr const char* kValve = "finite, -10.5..10.5 V";
constexpr const char* kMissionSpeed = "finite, 0..3.6 m/min";
constexpr const char* kCount = ">= 0";
constexpr const char* kBitRate = "finite, 10000..1000000 bit/s (classic CAN)";
constexpr const char* kLoad = "finite, >= 0 %";

static_assert(range::kCanBitRateMin_bps == can::kMinBitRate_bps && range::kCanBitRateMax_bps == can::kMaxBitRate_bps,
              "CanBusLoad.bitrate_bps is accepted in the bit rates the parameter loader accepts");
// t == step * period, false when the product does not fit in int64 (a forged tick).
bool IsStepTime(long long step, long long period, long long t) noexcept {
  long long product = 0;
  return !__builtin_mul_overflow(step, period, &product) && product == t;
}

constexpr double kNsPerSecond = 1e9;
constexpr double kPercent = 100.0;

}  // namespace

std::string Validation::ToString() const {
  if (ok()) return "ok";
  char value_text[64];
  std::snprintf(value_text, sizeof value_text, "%.17g", value);
  std::string s = field;
  if (index >= 0) s += "[" + std::to_string(index) + "]";
  s += " = ";
  s += value_text;
  s += ": expected ";
  s += expected;
  return s;
}

using namespace range;

Validation Validate(const hil_SensorReadings& s) noexcept {
  Checker c;
  c.Stamp(s.sample_time_ns, s.publish_time_ns)
      .Ranges("depth_m", s.depth_m, 0.0, kDepthMax_m, kDepth)
      .Range("heel_rad", s.heel_rad, -kInclinometer_rad, kInclinometer_rad, kIncl)
      .Range("trim_rad", s.trim_rad, -kInclinometer_rad, kInclinometer_rad, kIncl)
      .Int("out_of_range_flags", s.out_of_range_flags, s.out_of_range_flags < 32u, "bits 0..4 only");
  return c.result();
}

Validation Validate(const hil_GroundTruth& s) noexcept {
  Checker c;
  c.Stamp(s.sample_time_ns, s.publish_time_ns)
      .Range("depth_m", s.depth_m, -kPlatformDepthMax_m, kPlatformDepthMax_m, kPlatformDepth)
      .Range("heel_rad", s.heel_rad, -kAttitudeMax_rad, kAttitudeMax_rad, kAtt)
      .Range("trim_rad", s.trim_rad, -kAttitudeMax_rad, kAttitudeMax_rad, kAtt)
      .Range("depth_rate_m_per_s", s.depth_rate_m_per_s, -kRateMax_per_s, kRateMax_per_s, kRate)
      .Range("heel_rate_rad_per_s", s.heel_rate_rad_per_s, -kRateMax_per_s, kRateMax_per_s, kRate)
      .Range("trim_rate_rad_per_s", s.trim_rate_rad_per_s, -kRateMax_per_s, kRateMax_per_s, kRate)
      .Ranges("cable_tension_n", s.cable_tension_n, 0.0, kTensionMax_n, kTension)
      .Ranges("cable_length_m", s.cable_length_m, 0.0, kCableLengthMax_m, kLength)
      .Ranges("winch_speed_m_per_min", s.winch_speed_m_per_min, -kWinchSpeedMax_m_per_min, kWinchSpeedMax_m_per_min,
              kWinch)
      .Ranges("load_pressure_pa", s.load_pressure_pa, -kPressureMax_pa, kPressureMax_pa, kPressure);
  return c.result();
}

Validation Validate(const hil_WinchSpeedInstructions& s) noexcept {
  Checker c;
  c.Stamp(s.sample_time_ns, s.publish_time_ns)
      .Ranges("speed_m_per_min", s.speed_m_per_min, -kWinchSpeedMax_m_per_min, kWinchSpeedMax_m_per_min, kWinch)
      .Range("ideal_speed_m_per_min", s.ideal_speed_m_per_min, -kWinchSpeedMax_m_per_min, kWinchSpeedMax_m_per_min,
             kWinch)
      .Range("mooring_ideal_speed_m_per_min", s.mooring_ideal_speed_m_per_min, -kWinchSpeedMax_m_per_min,
             kWinchSpeedMax_m_per_min, kWinch)
      .Range("planned_depth_m", s.planned_depth_m, -kPlatformDepthMax_m, kPlatformDepthMax_m, kPlatformDepth)
      .Enum("phase", Raw(s.phase), hil_DIVE_PHASE_ARRIVED, "a DivePhase (0..4)");
  return c.result();
}

Validation Validate(const hil_WinchStates& s) noexcept {
  Checker c;
  c.Stamp(s.sample_time_ns, s.publish_time_ns)
      .Ranges("speed_rad_per_s", s.speed_rad_per_s, -kMotorSpeedMax_rad_per_s, kMotorSpeedMax_rad_per_s, kMotor)
      .Ranges("speed_m_per_min", s.speed_m_per_min, -kWinchSpeedMax_m_per_min, kWinchSpeedMax_m_per_min, kWinch)
      .Ranges("load_pressure_pa", s.load_pressure_pa, -kPressureMax_pa, kPressureMax_pa, kPressure)
      .Ranges("valve_v", s.valve_v, -kValveMax_v, kValveMax_v, kValve);
  for (int i = 0; i < 8; ++i)
    c.Enum("drive_state", Raw(s.drive_state[i]), hil_DRIVE_STATE_FAULT, "a DriveState (0..3)", i);
  for (int i = 0; i < 8; ++i) c.Int("fault_flags", s.fault_flags[i], s.fault_flags[i] < 512u, "bits 0..8 only", i);
  return c.result();
}

Validation Validate(const hil_MissionCommand& s) noexcept {
  Checker c;
  c.Stamp(s.sample_time_ns, s.publish_time_ns)
      .Text("issuer", s.issuer, true)
      .Enum("kind", Raw(s.kind), hil_COMMAND_EMERGENCY_STOP, "a CommandKind (0..4)");
  if (Raw(s.kind) == hil_COMMAND_START)
    c.Range("target_depth_m", s.target_depth_m, 0.0, kDepthMax_m, kDepth)
        .Range("speed_m_per_min", s.speed_m_per_min, 0.0, kMissionSpeedMax_m_per_min, kMissionSpeed);
  else
    c.Range("target_depth_m", s.target_depth_m, -kPlatformDepthMax_m, kPlatformDepthMax_m, kPlatformDepth)
        .Range("speed_m_per_min", s.speed_m_per_min, -kWinchSpeedMax_m_per_min, kWinchSpeedMax_m_per_min, kWinch);
  return c.result();
}

Validation Validate(const hil_MissionAck& s) noexcept {
  Checker c;
  c.Stamp(s.sample_time_ns, s.publish_time_ns).Text("issuer", s.issuer, false).Text("reason", s.reason, false);
  return c.result();
}

Validation Validate(const hil_MissionStatus& s) noexcept {
  Checker c;
  c.Stamp(s.sample_time_ns, s.publish_time_ns)
      .Enum("state", Raw(s.state), hil_MISSION_EMERGENCY_STOP, "a MissionState (0..6)")
      .Range("depth_m", s.depth_m, -kPlatformDepthMax_m, kPlatformDepthMax_m, kPlatformDepth)
      .Range("planned_depth_m", s.planned_depth_m, -kPlatformDepthMax_m, kPlatformDepthMax_m, kPlatformDepth)
      .Range("target_depth_m", s.target_depth_m, -kPlatformDepthMax_m, kPlatformDepthMax_m, kPlatformDepth)
      .Range("speed_m_per_min", s.speed_m_per_min, 0.0, kMissionSpeedMax_m_per_min, kMissionSpeed)
      .Enum("phase", Raw(s.phase), hil_DIVE_PHASE_ARRIVED, "a DivePhase (0..4)");
  return c.result();
}

Validation Validate(const hil_Alarm& s) noexcept {
  Checker c;
  c.Stamp(s.sample_time_ns, s.publish_time_ns)
      .Enum("severity", Raw(s.severity), hil_SEVERITY_CRITICAL, "a Severity (0..3)")
      .Text("source", s.source, true)
      .Text("text", s.text, false);
  return c.result();
}

Validation Validate(const hil_FaultEvent& s) noexcept {
  Checker c;
  c.Stamp(s.sample_time_ns, s.publish_time_ns)
      .Text("source", s.source, true)
      .Text("kind", s.kind, true)
      .Text("target", s.target, true);
  return c.result();
}

Validation Validate(const hil_NodeHealth& s) noexcept {
  Checker c;
  c.Stamp(s.sample_time_ns, s.publish_time_ns)
      .Text("node_name", s.node_name, true)
      .Enum("role", Raw(s.role), hil_ROLE_OTHER, "a NodeRole (0..5)")
      .Enum("state", Raw(s.state), hil_NODE_FAILED, "a NodeState (0..4)")
      .Int("loop_period_ns", static_cast<double>(s.loop_period_ns), s.loop_period_ns >= 0, kCount)
      .Int("jitter_max_ns", static_cast<double>(s.jitter_max_ns), s.jitter_min_ns <= s.jitter_max_ns,
           ">= jitter_min_ns")
      .Int("input_port_count", static_cast<double>(s.input_port_count),
           s.input_port_count <= sizeof s.input_ports / sizeof s.input_ports[0], "0..6");
  for (std::uint32_t i = 0; c.result().ok() && i < s.input_port_count && i < 6; ++i)
    c.Text("input_ports.port", s.input_ports[i].port, true);
  return c.result();
}

Validation Validate(const hil_CanBusLoad& s) noexcept {
  Checker c;
  c.Stamp(s.sample_time_ns, s.publish_time_ns)
      .Text("node_name", s.node_name, true)
      .Text("bus", s.bus, true)
      .Int("window_ns", static_cast<double>(s.window_ns), s.window_ns > 0, "> 0")
      .Range("bitrate_bps", s.bitrate_bps, kCanBitRateMin_bps, kCanBitRateMax_bps, kBitRate)
      .Range("load_pct", s.load_pct, 0.0, std::numeric_limits<double>::max(), kLoad);
  if (c.result().ok()) {
    // load_pct = bits / (bitrate_bps * window) * 100 (docs/icd.md, "Bus load"): a writer that
    // sends a fraction, or another window, is caught here.
    const double window_s = static_cast<double>(s.window_ns) / kNsPerSecond;
    const double expected = kPercent * static_cast<double>(s.bits) / (s.bitrate_bps * window_s);
    c.Int("load_pct", s.load_pct, std::abs(s.load_pct - expected) <= kLoadConsistency * std::max(1.0, expected),
          "bits / (bitrate_bps * window_ns * 1e-9) * 100");
  }
  return c.result();
}

Validation Validate(const hil_LockstepTick& s) noexcept {
  Checker c;
  c.Stamp(s.sample_time_ns, s.publish_time_ns)
      .Int("step", static_cast<double>(s.step), s.step >= 0, kCount)
      .Int("step_period_ns", static_cast<double>(s.step_period_ns), s.step_period_ns > 0, "> 0")
      .Int("sample_time_ns", static_cast<double>(s.sample_time_ns),
           s.step_period_ns > 0 && IsStepTime(s.step, s.step_period_ns, s.sample_time_ns), "step * step_period_ns");
  return c.result();
}

Validation Validate(const hil_LockstepDone& s) noexcept {
  Checker c;
  c.Stamp(s.sample_time_ns, s.publish_time_ns)
      .Text("node_name", s.node_name, true)
      .Int("step", static_cast<double>(s.step), s.step >= -1, ">= -1")
      .Int("next_step", static_cast<double>(s.next_step), s.next_step > s.step || (s.step == -1 && s.next_step == -2),
           "> step, or -2 in a join (paced by SYNC)");
  return c.result();
}

Validation Validate(const hil_Verdict& s) noexcept {
  Checker c;
  c.Stamp(s.sample_time_ns, s.publish_time_ns)
      .Text("scenario", s.scenario, false)
      .Int("criteria_count", static_cast<double>(s.criteria_count), s.criteria_count <= std::size(s.criteria), "0..48");
  for (unsigned i = 0; i < s.criteria_count && i < std::size(s.criteria); ++i) {
    c.Text("criteria.name", s.criteria[i].name, true);
    if (s.criteria[i].evaluated)
      c.Range("criteria.value", s.criteria[i].value, -1e12, 1e12, "finite", static_cast<int>(i));
    c.Range("criteria.limit", s.criteria[i].limit, -1e12, 1e12, "finite", static_cast<int>(i));
    c.Range("criteria.at_s", s.criteria[i].at_s, -1.0, 1e12, "-1 (none) or a time >= 0", static_cast<int>(i));
  }
  return c.result();
}

}  // namespace hil::dds
