#include "interfaces/dds/json.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <type_traits>

using nlohmann::json;

namespace {
// to_json refreshes `j` in place when it already holds the document of the same type (see
// json.hpp): a member is looked up by a string_view (nlohmann's transparent comparator: no key
// string is built) and only created when missing, numbers are assigned into their node, arrays
// of the same length element by element, strings into their capacity. A fresh (null) `j` gets
// every member created, in the same order, so the text is the same either way.
json& Member(json& j, std::string_view key) {
  if (!j.is_object()) j = json::object();
  const auto it = j.find(key);
  return it != j.end() ? *it : j[std::string(key)];
}
template <typename V>
void Set(json& j, std::string_view key, const V& v) {
  Member(j, key) = v;
}
// A bounded IDL string (char[N+1]) up to its terminator, or N chars if it has none.
template <std::size_t N>
void SetStr(json& j, std::string_view key, const char (&s)[N]) {
  json& m = Member(j, key);
  const std::size_t n = strnlen(s, N);
  if (m.is_string()) m.get_ref<std::string&>().assign(s, n);
  else m = std::string(s, n);
}
// An IDL array; enums as their integer values.
template <typename T, std::size_t N>
void SetArr(json& j, std::string_view key, const T (&a)[N]) {
  json& m = Member(j, key);
  const auto value = [](T v) {
    if constexpr (std::is_enum_v<T>) return static_cast<int>(v);
    else return v;
  };
  if (!m.is_array() || m.size() != N) {
    m = json::array();
    for (const T& v : a) m.push_back(value(v));
    return;
  }
  for (std::size_t i = 0; i < N; ++i) m[i] = value(a[i]);
}
template <typename S>
void SetHead(json& j, const S& s) {
  Set(j, "seq", s.seq);
  Set(j, "sample_time_ns", s.sample_time_ns);
  Set(j, "publish_time_ns", s.publish_time_ns);
}
void SetStats(json& j, std::string_view key, const hil_AbsStats& s) {
  json& m = Member(j, key);
  Set(m, "avg", s.avg);
  Set(m, "max", s.max);
  Set(m, "min", s.min);
  Set(m, "count", s.count);
}
void SetCriterion(json& j, const hil_Criterion& k) {
  SetStr(j, "name", k.name);
  Set(j, "value", k.value);
  Set(j, "limit", k.limit);
  Set(j, "upper_bound", k.upper_bound);
  Set(j, "evaluated", k.evaluated);
  Set(j, "passed", k.passed);
  Set(j, "at_s", k.at_s);
}
}  // namespace

void to_json(json& j, const hil_SensorReadings& s) {
  SetHead(j, s);
  SetArr(j, "depth_m", s.depth_m);
  Set(j, "heel_rad", s.heel_rad);
  Set(j, "trim_rad", s.trim_rad);
  Set(j, "out_of_range_flags", s.out_of_range_flags);
}

void to_json(json& j, const hil_GroundTruth& s) {
  SetHead(j, s);
  Set(j, "depth_m", s.depth_m);
  Set(j, "heel_rad", s.heel_rad);
  Set(j, "trim_rad", s.trim_rad);
  Set(j, "depth_rate_m_per_s", s.depth_rate_m_per_s);
  Set(j, "heel_rate_rad_per_s", s.heel_rate_rad_per_s);
  Set(j, "trim_rate_rad_per_s", s.trim_rate_rad_per_s);
  SetArr(j, "cable_tension_n", s.cable_tension_n);
  SetArr(j, "cable_length_m", s.cable_length_m);
  SetArr(j, "winch_speed_m_per_min", s.winch_speed_m_per_min);
  SetArr(j, "load_pressure_pa", s.load_pressure_pa);
}

void to_json(json& j, const hil_WinchSpeedInstructions& s) {
  SetHead(j, s);
  SetArr(j, "speed_m_per_min", s.speed_m_per_min);
  Set(j, "ideal_speed_m_per_min", s.ideal_speed_m_per_min);
  Set(j, "mooring_ideal_speed_m_per_min", s.mooring_ideal_speed_m_per_min);
  Set(j, "planned_depth_m", s.planned_depth_m);
  Set(j, "phase", static_cast<int>(s.phase));
  Set(j, "adjusting_attitude", s.adjusting_attitude);
}

void to_json(json& j, const hil_WinchStates& s) {
  SetHead(j, s);
  SetArr(j, "speed_rad_per_s", s.speed_rad_per_s);
  SetArr(j, "speed_m_per_min", s.speed_m_per_min);
  SetArr(j, "load_pressure_pa", s.load_pressure_pa);
  SetArr(j, "valve_v", s.valve_v);
  SetArr(j, "drive_state", s.drive_state);
  SetArr(j, "fault_flags", s.fault_flags);
}

void to_json(json& j, const hil_MissionCommand& s) {
  SetHead(j, s);
  Set(j, "command_id", s.command_id);
  SetStr(j, "issuer", s.issuer);
  Set(j, "kind", static_cast<int>(s.kind));
  Set(j, "target_depth_m", s.target_depth_m);
  Set(j, "speed_m_per_min", s.speed_m_per_min);
}

void to_json(json& j, const hil_MissionAck& s) {
  SetHead(j, s);
  Set(j, "command_id", s.command_id);
  SetStr(j, "issuer", s.issuer);
  Set(j, "accepted", s.accepted);
  SetStr(j, "reason", s.reason);
}

void to_json(json& j, const hil_MissionStatus& s) {
  SetHead(j, s);
  Set(j, "state", static_cast<int>(s.state));
  Set(j, "depth_m", s.depth_m);
  Set(j, "planned_depth_m", s.planned_depth_m);
  Set(j, "target_depth_m", s.target_depth_m);
  Set(j, "speed_m_per_min", s.speed_m_per_min);
  Set(j, "active_command_id", s.active_command_id);
  Set(j, "phase", static_cast<int>(s.phase));
}

void to_json(json& j, const hil_Alarm& s) {
  SetHead(j, s);
  Set(j, "severity", static_cast<int>(s.severity));
  SetStr(j, "source", s.source);
  Set(j, "code", s.code);
  SetStr(j, "text", s.text);
}

void to_json(json& j, const hil_FaultEvent& s) {
  SetHead(j, s);
  SetStr(j, "source", s.source);
  Set(j, "fault_index", s.fault_index);
  SetStr(j, "kind", s.kind);
  SetStr(j, "target", s.target);
  Set(j, "active", s.active);
}

void to_json(json& j, const hil_NodeHealth& s) {
  SetHead(j, s);
  SetStr(j, "node_name", s.node_name);
  Set(j, "role", static_cast<int>(s.role));
  Set(j, "state", static_cast<int>(s.state));
  Set(j, "loop_period_ns", s.loop_period_ns);
  Set(j, "jitter_min_ns", s.jitter_min_ns);
  Set(j, "jitter_mean_ns", s.jitter_mean_ns);
  Set(j, "jitter_p99_ns", s.jitter_p99_ns);
  Set(j, "jitter_max_ns", s.jitter_max_ns);
  SetArr(j, "jitter_histogram", s.jitter_histogram);
  Set(j, "overruns", s.overruns);
  Set(j, "messages_sent", s.messages_sent);
  Set(j, "messages_received", s.messages_received);
  Set(j, "rejected_samples", s.rejected_samples);
  Set(j, "deadline_misses", s.deadline_misses);
  Set(j, "errors", s.errors);
  // The valid ports; none still shows the item type in the schema, with one empty port.
  static const hil_PortInput kNoPort{};
  const std::size_t n = std::min<std::size_t>(s.input_port_count, std::size(s.input_ports));
  const std::size_t items = n == 0 ? 1 : n;
  json& ports = Member(j, "input_ports");
  if (!ports.is_array() || ports.size() != items) {
    ports = json::array();
    for (std::size_t i = 0; i < items; ++i) ports.push_back(json::object());
  }
  for (std::size_t i = 0; i < items; ++i) {
    const hil_PortInput& p = n == 0 ? kNoPort : s.input_ports[i];
    json& o = ports[i];
    SetStr(o, "port", p.port);
    Set(o, "foreign", p.foreign);
    Set(o, "malformed", p.malformed);
    Set(o, "extra", p.extra);
    Set(o, "lost", p.lost);
  }
}

void to_json(json& j, const hil_CanBusLoad& s) {
  SetHead(j, s);
  SetStr(j, "node_name", s.node_name);
  SetStr(j, "bus", s.bus);
  Set(j, "window_ns", s.window_ns);
  Set(j, "frames", s.frames);
  Set(j, "bits", s.bits);
  Set(j, "bitrate_bps", s.bitrate_bps);
  Set(j, "load_pct", s.load_pct);
  Set(j, "errors", s.errors);
}

void to_json(json& j, const hil_Verdict& s) {
  SetHead(j, s);
  SetStr(j, "scenario", s.scenario);
  Set(j, "passed", s.passed);
  Set(j, "samples", s.samples);
  Set(j, "start_depth_m", s.start_depth_m);
  Set(j, "target_depth_m", s.target_depth_m);
  Set(j, "speed_m_per_min", s.speed_m_per_min);
  SetStats(j, "depth_error_m", s.depth_error_m);
  SetStats(j, "speed_error_m_per_min", s.speed_error_m_per_min);
  SetStats(j, "speed_error_pct", s.speed_error_pct);
  SetStats(j, "heel_rad", s.heel_rad);
  SetStats(j, "trim_rad", s.trim_rad);
  Set(j, "final_depth_error_m", s.final_depth_error_m);
  Set(j, "critical_alarms", s.critical_alarms);
  // The valid criteria; a value-initialised verdict still shows the item type in its schema,
  // with one empty criterion.
  static const hil_Criterion kEmpty{};
  const std::size_t n = std::min<std::size_t>(s.criteria_count, std::size(s.criteria));
  const std::size_t items = n == 0 ? 1 : n;
  json& c = Member(j, "criteria");
  if (!c.is_array() || c.size() != items) {
    c = json::array();
    for (std::size_t i = 0; i < items; ++i) c.push_back(json::object());
  }
  for (std::size_t i = 0; i < items; ++i) SetCriterion(c[i], n == 0 ? kEmpty : s.criteria[i]);
}

// --- from_json ---------------------------------------------------------------------------------
namespace {

std::string TypeOf(const json& v) {
  switch (v.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::object:
      return "an object";
    case json::value_t::array:
      return "an array of " + std::to_string(v.size()) + " items";
    case json::value_t::string:
      return "a string";
    case json::value_t::boolean:
      return "a boolean";
    case json::value_t::number_float:
      return "a non-integer number";
    default:
      return "a number";
  }
}

std::string Shown(const json& v) {
  std::string s = v.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

[[noreturn]] void Bad(const std::string& field, const std::string& what) {
  throw std::invalid_argument(field + ": " + what);
}

double ToDouble(const json& v, const std::string& field) {
  if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();  // to_json's non-finite value
  if (!v.is_number()) Bad(field, "expected a number, got " + TypeOf(v) + " " + Shown(v));
  return v.get<double>();
}

template <typename T>
T ToInt(const json& v, const std::string& field) {
  static_assert(std::is_integral_v<T>);
  using L = std::numeric_limits<T>;
  const auto range = [&] {
    return "expected an integer " + std::to_string(+L::min()) + ".." + std::to_string(+L::max());
  };
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(L::max())) Bad(field, "value " + Shown(v) + " is out of range: " + range());
    return static_cast<T>(u);
  }
  if (v.is_number_integer()) {
    const auto i = v.get<std::int64_t>();
    if constexpr (std::is_unsigned_v<T>) {
      if (i < 0 || static_cast<std::uint64_t>(i) > static_cast<std::uint64_t>(L::max()))
        Bad(field, "value " + Shown(v) + " is out of range: " + range());
    } else {
      if (i < static_cast<std::int64_t>(L::min()) || i > static_cast<std::int64_t>(L::max()))
        Bad(field, "value " + Shown(v) + " is out of range: " + range());
    }
    return static_cast<T>(i);
  }
  Bad(field, range() + ", got " + TypeOf(v) + " " + Shown(v));
}

bool ToBool(const json& v, const std::string& field) {
  if (!v.is_boolean()) Bad(field, "expected a boolean, got " + TypeOf(v) + " " + Shown(v));
  return v.get<bool>();
}

// An IDL enum: an integer 0..count-1 (declaration order).
template <typename E>
E ToEnum(const json& v, const std::string& field, int count, const char* type) {
  if (!v.is_number_integer())
    Bad(field, std::string("expected a ") + type + " (an integer 0.." + std::to_string(count - 1) + "), got " +
                   TypeOf(v) + " " + Shown(v));
  const auto i = v.get<std::int64_t>();
  if (i < 0 || i >= count)
    Bad(field, "value " + Shown(v) + " is out of range: expected a " + type + " 0.." + std::to_string(count - 1));
  return static_cast<E>(i);
}

// The fields of one JSON object, named "<type>.<field>" in errors.
class In {
 public:
  In(const json& j, std::string where) : j_(j), where_(std::move(where)) {
    if (!j.is_object()) Bad(where_, "expected an object, got " + TypeOf(j) + " " + Shown(j));
  }
  const json& At(const char* key) const {
    const auto it = j_.find(key);
    if (it == j_.end()) Bad(Name(key), "missing");
    return *it;
  }
  std::string Name(const char* key) const { return where_ + "." + key; }

  void Double(const char* k, double& out) const { out = ToDouble(At(k), Name(k)); }
  template <typename T>
  void Int(const char* k, T& out) const {
    out = ToInt<T>(At(k), Name(k));
  }
  void Bool(const char* k, bool& out) const { out = ToBool(At(k), Name(k)); }
  template <typename E>
  void Enum(const char* k, E& out, E last, const char* type) const {
    out = ToEnum<E>(At(k), Name(k), static_cast<int>(last) + 1, type);
  }
  // A bounded string char[N]: at most N-1 bytes, terminated, the rest zeroed.
  template <std::size_t N>
  void Str(const char* k, char (&out)[N]) const {
    StrInto(At(k), Name(k), out);
  }
  template <std::size_t N>
  static void StrInto(const json& v, const std::string& field, char (&out)[N]) {
    if (!v.is_string()) Bad(field, "expected a string, got " + TypeOf(v) + " " + Shown(v));
    const auto& s = v.get_ref<const std::string&>();
    std::memset(out, 0, N);
    std::memcpy(out, s.data(), std::min(s.size(), N - 1));
  }
  // An IDL array T[N] of exactly N items, each converted by conv(item, "<field>[i]").
  template <typename T, std::size_t N, typename Conv>
  void Array(const char* k, T (&out)[N], const char* items, Conv conv) const {
    const json& v = At(k);
    if (!v.is_array() || v.size() != N)
      Bad(Name(k), "expected an array of " + std::to_string(N) + " " + items + ", got " +
                       (v.is_array() ? std::to_string(v.size()) + " items" : TypeOf(v) + " " + Shown(v)));
    for (std::size_t i = 0; i < N; ++i) out[i] = conv(v[i], Name(k) + "[" + std::to_string(i) + "]");
  }
  // A bounded sequence kept as T[N] and a count: 0..N objects, each filled by
  // fill(item_in, out[i]); the rest are zeroed. to_json writes one all-zero entry for an empty
  // sequence (for its schema), which reads back as empty. An absent key reads as empty when
  // optional (recordings made before the field existed).
  template <typename T, std::size_t N, typename Fill>
  std::uint32_t Sequence(const char* k, T (&out)[N], const char* items, bool optional, Fill fill) const {
    static const json kEmpty = json::array();
    const auto it = j_.find(k);
    const json& v = it != j_.end() ? *it : optional ? kEmpty : At(k);
    if (!v.is_array() || v.size() > N)
      Bad(Name(k), "expected an array of 0.." + std::to_string(N) + " " + items + ", got " +
                       (v.is_array() ? std::to_string(v.size()) + " items" : TypeOf(v)));
    std::size_t n = v.size();
    for (std::size_t i = 0; i < n; ++i) {
      std::memset(&out[i], 0, sizeof(T));  // padding too, for the comparison below
      fill(In(v[i], Name(k) + "[" + std::to_string(i) + "]"), out[i]);
    }
    static const T kZero{};
    if (n == 1 && std::memcmp(&out[0], &kZero, sizeof(T)) == 0) n = 0;
    for (std::size_t i = n; i < N; ++i) std::memset(&out[i], 0, sizeof(T));
    return static_cast<std::uint32_t>(n);
  }
  template <std::size_t N>
  void Doubles(const char* k, double (&out)[N]) const {
    Array(k, out, "numbers", ToDouble);
  }
  template <typename T, std::size_t N>
  void Ints(const char* k, T (&out)[N]) const {
    Array(k, out, "integers", ToInt<T>);
  }

 private:
  const json& j_;
  std::string where_;
};

void Head(const In& in, std::uint64_t& seq, std::int64_t& sample_ns, std::int64_t& publish_ns) {
  in.Int("seq", seq);
  in.Int("sample_time_ns", sample_ns);
  in.Int("publish_time_ns", publish_ns);
}
#define HIL_FROM_HEAD(in, s) Head(in, (s).seq, (s).sample_time_ns, (s).publish_time_ns)

void StatsFrom(const In& parent, const char* k, hil_AbsStats& o) {
  const In in(parent.At(k), parent.Name(k));
  in.Double("avg", o.avg);
  in.Double("max", o.max);
  in.Double("min", o.min);
  in.Int("count", o.count);
}

}  // namespace

void from_json(const json& j, hil_SensorReadings& s) {
  const In in(j, "hil::SensorReadings");
  HIL_FROM_HEAD(in, s);
  in.Doubles("depth_m", s.depth_m);
  in.Double("heel_rad", s.heel_rad);
  in.Double("trim_rad", s.trim_rad);
  in.Int("out_of_range_flags", s.out_of_range_flags);
}

void from_json(const json& j, hil_GroundTruth& s) {
  const In in(j, "hil::GroundTruth");
  HIL_FROM_HEAD(in, s);
  in.Double("depth_m", s.depth_m);
  in.Double("heel_rad", s.heel_rad);
  in.Double("trim_rad", s.trim_rad);
  in.Double("depth_rate_m_per_s", s.depth_rate_m_per_s);
  in.Double("heel_rate_rad_per_s", s.heel_rate_rad_per_s);
  in.Double("trim_rate_rad_per_s", s.trim_rate_rad_per_s);
  in.Doubles("cable_tension_n", s.cable_tension_n);
  in.Doubles("cable_length_m", s.cable_length_m);
  in.Doubles("winch_speed_m_per_min", s.winch_speed_m_per_min);
  in.Doubles("load_pressure_pa", s.load_pressure_pa);
}

void from_json(const json& j, hil_WinchSpeedInstructions& s) {
  const In in(j, "hil::WinchSpeedInstructions");
  HIL_FROM_HEAD(in, s);
  in.Doubles("speed_m_per_min", s.speed_m_per_min);
  in.Double("ideal_speed_m_per_min", s.ideal_speed_m_per_min);
  in.Double("mooring_ideal_speed_m_per_min", s.mooring_ideal_speed_m_per_min);
  in.Double("planned_depth_m", s.planned_depth_m);
  in.Enum("phase", s.phase, hil_DIVE_PHASE_ARRIVED, "DivePhase");
  in.Bool("adjusting_attitude", s.adjusting_attitude);
}

void from_json(const json& j, hil_WinchStates& s) {
  const In in(j, "hil::WinchStates");
  HIL_FROM_HEAD(in, s);
  in.Doubles("speed_rad_per_s", s.speed_rad_per_s);
  in.Doubles("speed_m_per_min", s.speed_m_per_min);
  in.Doubles("load_pressure_pa", s.load_pressure_pa);
  in.Doubles("valve_v", s.valve_v);
  in.Array("drive_state", s.drive_state, "DriveStates", [](const json& v, const std::string& f) {
    return ToEnum<hil_DriveState>(v, f, hil_DRIVE_STATE_FAULT + 1, "DriveState");
  });
  in.Ints("fault_flags", s.fault_flags);
}

void from_json(const json& j, hil_MissionCommand& s) {
  const In in(j, "hil::MissionCommand");
  HIL_FROM_HEAD(in, s);
  in.Int("command_id", s.command_id);
  in.Str("issuer", s.issuer);
  in.Enum("kind", s.kind, hil_COMMAND_EMERGENCY_STOP, "CommandKind");
  in.Double("target_depth_m", s.target_depth_m);
  in.Double("speed_m_per_min", s.speed_m_per_min);
}

void from_json(const json& j, hil_MissionAck& s) {
  const In in(j, "hil::MissionAck");
  HIL_FROM_HEAD(in, s);
  in.Int("command_id", s.command_id);
  in.Str("issuer", s.issuer);
  in.Bool("accepted", s.accepted);
  in.Str("reason", s.reason);
}

void from_json(const json& j, hil_MissionStatus& s) {
  const In in(j, "hil::MissionStatus");
  HIL_FROM_HEAD(in, s);
  in.Enum("state", s.state, hil_MISSION_EMERGENCY_STOP, "MissionState");
  in.Double("depth_m", s.depth_m);
  in.Double("planned_depth_m", s.planned_depth_m);
  in.Double("target_depth_m", s.target_depth_m);
  in.Double("speed_m_per_min", s.speed_m_per_min);
  in.Int("active_command_id", s.active_command_id);
  in.Enum("phase", s.phase, hil_DIVE_PHASE_ARRIVED, "DivePhase");
}

void from_json(const json& j, hil_Alarm& s) {
  const In in(j, "hil::Alarm");
  HIL_FROM_HEAD(in, s);
  in.Enum("severity", s.severity, hil_SEVERITY_CRITICAL, "Severity");
  in.Str("source", s.source);
  in.Int("code", s.code);
  in.Str("text", s.text);
}

void from_json(const json& j, hil_FaultEvent& s) {
  const In in(j, "hil::FaultEvent");
  HIL_FROM_HEAD(in, s);
  in.Str("source", s.source);
  in.Int("fault_index", s.fault_index);
  in.Str("kind", s.kind);
  in.Str("target", s.target);
  in.Bool("active", s.active);
}

void from_json(const json& j, hil_NodeHealth& s) {
  const In in(j, "hil::NodeHealth");
  HIL_FROM_HEAD(in, s);
  in.Str("node_name", s.node_name);
  in.Enum("role", s.role, hil_ROLE_OTHER, "NodeRole");
  in.Enum("state", s.state, hil_NODE_FAILED, "NodeState");
  in.Int("loop_period_ns", s.loop_period_ns);
  in.Int("jitter_min_ns", s.jitter_min_ns);
  in.Int("jitter_mean_ns", s.jitter_mean_ns);
  in.Int("jitter_p99_ns", s.jitter_p99_ns);
  in.Int("jitter_max_ns", s.jitter_max_ns);
  in.Ints("jitter_histogram", s.jitter_histogram);
  in.Int("overruns", s.overruns);
  in.Int("messages_sent", s.messages_sent);
  in.Int("messages_received", s.messages_received);
  in.Int("rejected_samples", s.rejected_samples);
  in.Int("deadline_misses", s.deadline_misses);
  in.Int("errors", s.errors);
  s.input_port_count = in.Sequence("input_ports", s.input_ports, "ports", true, [](const In& pi, hil_PortInput& p) {
    pi.Str("port", p.port);
    pi.Int("foreign", p.foreign);
    pi.Int("malformed", p.malformed);
    pi.Int("extra", p.extra);
    pi.Int("lost", p.lost);
  });
}

void from_json(const json& j, hil_CanBusLoad& s) {
  const In in(j, "hil::CanBusLoad");
  HIL_FROM_HEAD(in, s);
  in.Str("node_name", s.node_name);
  in.Str("bus", s.bus);
  in.Int("window_ns", s.window_ns);
  in.Int("frames", s.frames);
  in.Int("bits", s.bits);
  in.Double("bitrate_bps", s.bitrate_bps);
  in.Double("load_pct", s.load_pct);
  in.Int("errors", s.errors);
}

void from_json(const json& j, hil_Verdict& s) {
  const In in(j, "hil::Verdict");
  HIL_FROM_HEAD(in, s);
  in.Str("scenario", s.scenario);
  in.Bool("passed", s.passed);
  in.Int("samples", s.samples);
  in.Double("start_depth_m", s.start_depth_m);
  in.Double("target_depth_m", s.target_depth_m);
  in.Double("speed_m_per_min", s.speed_m_per_min);
  StatsFrom(in, "depth_error_m", s.depth_error_m);
  StatsFrom(in, "speed_error_m_per_min", s.speed_error_m_per_min);
  StatsFrom(in, "speed_error_pct", s.speed_error_pct);
  StatsFrom(in, "heel_rad", s.heel_rad);
  StatsFrom(in, "trim_rad", s.trim_rad);
  in.Double("final_depth_error_m", s.final_depth_error_m);
  in.Int("critical_alarms", s.critical_alarms);
  s.criteria_count = in.Sequence("criteria", s.criteria, "criteria", false, [](const In& ci, hil_Criterion& k) {
    ci.Str("name", k.name);
    ci.Double("value", k.value);
    ci.Double("limit", k.limit);
    ci.Bool("upper_bound", k.upper_bound);
    ci.Bool("evaluated", k.evaluated);
    ci.Bool("passed", k.passed);
    ci.Double("at_s", k.at_s);
  });
}

namespace hil::dds {

json SchemaOf(const json& v, const std::string& title) {
  json s;
  switch (v.type()) {
    case json::value_t::object: {
      s["type"] = "object";
      json props = json::object();
      for (const auto& [k, item] : v.items()) props[k] = SchemaOf(item, "");
      s["properties"] = props;
      break;
    }
    case json::value_t::array:
      s["type"] = "array";
      if (!v.empty()) s["items"] = SchemaOf(v.front(), "");
      break;
    case json::value_t::boolean:
      s["type"] = "boolean";
      break;
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
      s["type"] = "integer";
      break;
    case json::value_t::number_float:
      s["type"] = "number";
      break;
    case json::value_t::string:
      s["type"] = "string";
      break;
    default:
      s["type"] = "null";
      break;
  }
  if (!title.empty()) {
    s["$schema"] = "https://json-schema.org/draft/2020-12/schema";
    s["title"] = title;
  }
  return s;
}

}  // namespace hil::dds
