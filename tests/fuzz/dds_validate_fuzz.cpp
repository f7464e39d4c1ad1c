// Fuzz target dds_validate: interfaces/dds/validate.hpp's Validate, the check every node makes of
// every sample it takes from DDS, for each of the 13 topic types. The first input byte picks
// the type; the sample is then built field by field from the rest: doubles that are often NaN,
// infinities or extremes (fuzz_input.hpp), integers as they come, enums as any 32-bit value
// (as a foreign writer may send), strings of any bytes and length up to and including their
// whole array (so unterminated).
//
// Invariants: Validate never reads a string past its array and never loads a bad enum as the
// enum type (ASan/UBSan); a failure names a field and what was expected, and its ToString()
// is non-empty; a sample that passes has every double finite and every string terminated
// within its array ("the first bad field (NaN, infinity, ...)", validate.hpp), except a
// verdict's statistics, which Validate does not check (only its criteria).
#include <cmath>
#include <cstring>
#include <type_traits>

#include "interfaces/dds/validate.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

using hil::fuzz::Input;

// Fills each field from the input.
struct Fill {
  Input& in;
  void operator()(double& v) { v = in.Double(); }
  void operator()(bool& v) { v = in.Bool(); }
  template <typename T>
  requires(std::is_integral_v<T> && !std::is_same_v<T, bool>) void operator()(T& v) { v = in.Int<T>(); }
  template <typename E>
  requires std::is_enum_v<E>
  void operator()(E& v) {  // any 32-bit pattern, stored without loading it as the enum
    const auto raw = in.Int<std::int32_t>();
    static_assert(sizeof(E) == sizeof raw);
    std::memcpy(&v, &raw, sizeof raw);
  }
  template <std::size_t N>
  void operator()(char (&s)[N]) {
    in.Chars(s);
  }
};

// Checks what a passing sample must be.
struct CheckPassed {
  void operator()(const double& v) const { FUZZ_CHECK(std::isfinite(v)); }
  template <typename T>
  requires(std::is_integral_v<T> || std::is_enum_v<T>) void operator()(const T&) const {}
  template <std::size_t N>
  void operator()(const char (&s)[N]) const {
    FUZZ_CHECK(std::memchr(s, '\0', N) != nullptr);
  }
};

template <typename V, typename T, std::size_t N>
void Each(V& v, T (&a)[N]) {  // T may be const
  for (auto& x : a) v(x);
}

// The fields of each type, once, for both visitors (S is the type or its const).
template <typename V, typename S>
void Stamp(V& v, S& s) {
  v(s.seq);
  v(s.sample_time_ns);
  v(s.publish_time_ns);
}
template <typename V, typename S>
void AbsStats(V& v, S& s) {
  v(s.avg), v(s.max), v(s.min), v(s.count);
}

template <typename V, typename S>
void Fields(V& v, S& s) {
  using T = std::remove_const_t<S>;
  Stamp(v, s);
  if constexpr (std::is_same_v<T, hil_SensorReadings>) {
    Each(v, s.depth_m), v(s.heel_rad), v(s.trim_rad), v(s.out_of_range_flags);
  } else if constexpr (std::is_same_v<T, hil_GroundTruth>) {
    v(s.depth_m), v(s.heel_rad), v(s.trim_rad), v(s.depth_rate_m_per_s), v(s.heel_rate_rad_per_s);
    v(s.trim_rate_rad_per_s);
    Each(v, s.cable_tension_n), Each(v, s.cable_length_m), Each(v, s.winch_speed_m_per_min);
    Each(v, s.load_pressure_pa);
  } else if constexpr (std::is_same_v<T, hil_WinchSpeedInstructions>) {
    Each(v, s.speed_m_per_min), v(s.ideal_speed_m_per_min), v(s.mooring_ideal_speed_m_per_min);
    v(s.planned_depth_m), v(s.phase), v(s.adjusting_attitude);
  } else if constexpr (std::is_same_v<T, hil_WinchStates>) {
    Each(v, s.speed_rad_per_s), Each(v, s.speed_m_per_min), Each(v, s.load_pressure_pa);
    Each(v, s.valve_v), Each(v, s.drive_state), Each(v, s.fault_flags);
  } else if constexpr (std::is_same_v<T, hil_MissionCommand>) {
    v(s.command_id), v(s.issuer), v(s.kind), v(s.target_depth_m), v(s.speed_m_per_min);
  } else if constexpr (std::is_same_v<T, hil_MissionAck>) {
    v(s.command_id), v(s.issuer), v(s.accepted), v(s.reason);
  } else if constexpr (std::is_same_v<T, hil_MissionStatus>) {
    v(s.state), v(s.depth_m), v(s.planned_depth_m), v(s.target_depth_m), v(s.speed_m_per_min);
    v(s.active_command_id), v(s.phase);
  } else if constexpr (std::is_same_v<T, hil_Alarm>) {
    v(s.severity), v(s.source), v(s.code), v(s.text);
  } else if constexpr (std::is_same_v<T, hil_NodeHealth>) {
    v(s.node_name), v(s.role), v(s.state), v(s.loop_period_ns), v(s.jitter_min_ns), v(s.jitter_mean_ns);
    v(s.jitter_p99_ns), v(s.jitter_max_ns), Each(v, s.jitter_histogram), v(s.overruns), v(s.messages_sent);
    v(s.messages_received), v(s.rejected_samples), v(s.deadline_misses), v(s.errors);
  } else if constexpr (std::is_same_v<T, hil_CanBusLoad>) {
    v(s.node_name), v(s.bus), v(s.window_ns), v(s.frames), v(s.bits), v(s.bitrate_bps), v(s.load_pct);
    v(s.errors);
  } else if constexpr (std::is_same_v<T, hil_LockstepTick>) {
    v(s.step), v(s.step_period_ns);
  } else if constexpr (std::is_same_v<T, hil_LockstepDone>) {
    v(s.node_name), v(s.step), v(s.next_step), v(s.can_frames_sent);
  } else if constexpr (std::is_same_v<T, hil_Verdict>) {
    v(s.scenario), v(s.passed), v(s.samples), v(s.start_depth_m), v(s.target_depth_m), v(s.speed_m_per_min);
    AbsStats(v, s.depth_error_m), AbsStats(v, s.speed_error_m_per_min), AbsStats(v, s.speed_error_pct);
    AbsStats(v, s.heel_rad), AbsStats(v, s.trim_rad);
    v(s.final_depth_error_m), v(s.critical_alarms), v(s.criteria_count);
    for (auto& c : s.criteria) v(c.name), v(c.value), v(c.limit), v(c.upper_bound), v(c.evaluated), v(c.passed);
  } else {
    static_assert(!sizeof(T), "a topic type without its field list");
  }
}

template <typename T>
void Run(Input& in) {
  T s;
  std::memset(&s, 0, sizeof s);
  Fill fill{in};
  Fields(fill, s);
  const hil::dds::Validation r = hil::dds::Validate(s);
  if (r.ok()) {
    CheckPassed check;
    if constexpr (std::is_same_v<T, hil_Verdict>) {
      // A verdict's statistics are the monitor's own report, not checked; its criteria are.
      check(s.scenario);
      FUZZ_CHECK(s.criteria_count <= std::size(s.criteria));  // the IDL's bound (24)
      for (std::uint32_t i = 0; i < s.criteria_count; ++i) {
        check(s.criteria[i].name), check(s.criteria[i].limit);
        if (s.criteria[i].evaluated) check(s.criteria[i].value);
      }
    } else {
      Fields(check, static_cast<const T&>(s));
    }
    FUZZ_CHECK(r.ToString() == "ok");
  } else {
    FUZZ_CHECK(r.field != nullptr && r.field[0] != '\0' && r.expected != nullptr && r.expected[0] != '\0');
    FUZZ_CHECK(!r.ToString().empty());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Input in(data, size);
  switch (in.U8() % 13) {
    case 0:
      Run<hil_SensorReadings>(in);
      break;
    case 1:
      Run<hil_GroundTruth>(in);
      break;
    case 2:
      Run<hil_WinchSpeedInstructions>(in);
      break;
    case 3:
      Run<hil_WinchStates>(in);
      break;
    case 4:
      Run<hil_MissionCommand>(in);
      break;
    case 5:
      Run<hil_MissionAck>(in);
      break;
    case 6:
      Run<hil_MissionStatus>(in);
      break;
    case 7:
      Run<hil_Alarm>(in);
      break;
    case 8:
      Run<hil_NodeHealth>(in);
      break;
    case 9:
      Run<hil_CanBusLoad>(in);
      break;
    case 10:
      Run<hil_LockstepTick>(in);
      break;
    case 11:
      Run<hil_LockstepDone>(in);
      break;
    case 12:
      Run<hil_Verdict>(in);
      break;
  }
  return 0;
}
