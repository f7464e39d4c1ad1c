#include "interfaces/dds/json.hpp"

#include <cstddef>
#include <cstring>

using nlohmann::json;

namespace {
// A bounded IDL string (char[N+1]) up to its terminator, or N chars if it has none.
template <std::size_t N>
std::string Str(const char (&s)[N]) {
  return std::string(s, strnlen(s, N));
}
template <typename T, std::size_t N>
json Arr(const T (&a)[N]) {
  json j = json::array();
  for (const T& v : a) j.push_back(v);
  return j;
}
template <typename E, std::size_t N>
json Enums(const E (&a)[N]) {
  json j = json::array();
  for (E v : a) j.push_back(static_cast<int>(v));
  return j;
}
json Head(unsigned long long seq, long long sample_ns, long long publish_ns) {
  return {{"seq", seq}, {"sample_time_ns", sample_ns}, {"publish_time_ns", publish_ns}};
}
#define HIL_HEAD(s) Head((s).seq, (s).sample_time_ns, (s).publish_time_ns)
json Stats(const hil_AbsStats& s) {
  return {{"avg", s.avg}, {"max", s.max}, {"min", s.min}, {"count", s.count}};
}
}  // namespace

void to_json(json& j, const hil_SensorReadings& s) {
  j = HIL_HEAD(s);
  j["depth_m"] = Arr(s.depth_m);
  j["heel_rad"] = s.heel_rad;
  j["trim_rad"] = s.trim_rad;
  j["out_of_range_flags"] = s.out_of_range_flags;
}

void to_json(json& j, const hil_GroundTruth& s) {
  j = HIL_HEAD(s);
  j["depth_m"] = s.depth_m;
  j["heel_rad"] = s.heel_rad;
  j["trim_rad"] = s.trim_rad;
  j["depth_rate_m_per_s"] = s.depth_rate_m_per_s;
  j["heel_rate_rad_per_s"] = s.heel_rate_rad_per_s;
  j["trim_rate_rad_per_s"] = s.trim_rate_rad_per_s;
  j["cable_tension_n"] = Arr(s.cable_tension_n);
  j["cable_length_m"] = Arr(s.cable_length_m);
  j["winch_speed_m_per_min"] = Arr(s.winch_speed_m_per_min);
  j["load_pressure_pa"] = Arr(s.load_pressure_pa);
}

void to_json(json& j, const hil_WinchSpeedInstructions& s) {
  j = HIL_HEAD(s);
  j["speed_m_per_min"] = Arr(s.speed_m_per_min);
  j["ideal_speed_m_per_min"] = s.ideal_speed_m_per_min;
  j["mooring_ideal_speed_m_per_min"] = s.mooring_ideal_speed_m_per_min;
  j["planned_depth_m"] = s.planned_depth_m;
  j["phase"] = static_cast<int>(s.phase);
  j["adjusting_attitude"] = s.adjusting_attitude;
}

void to_json(json& j, const hil_WinchStates& s) {
  j = HIL_HEAD(s);
  j["speed_rad_per_s"] = Arr(s.speed_rad_per_s);
  j["speed_m_per_min"] = Arr(s.speed_m_per_min);
  j["load_pressure_pa"] = Arr(s.load_pressure_pa);
  j["valve_v"] = Arr(s.valve_v);
  j["drive_state"] = Enums(s.drive_state);
  j["fault_flags"] = Arr(s.fault_flags);
}

void to_json(json& j, const hil_MissionCommand& s) {
  j = HIL_HEAD(s);
  j["command_id"] = s.command_id;
  j["issuer"] = Str(s.issuer);
  j["kind"] = static_cast<int>(s.kind);
  j["target_depth_m"] = s.target_depth_m;
  j["speed_m_per_min"] = s.speed_m_per_min;
}

void to_json(json& j, const hil_MissionAck& s) {
  j = HIL_HEAD(s);
  j["command_id"] = s.command_id;
  j["issuer"] = Str(s.issuer);
  j["accepted"] = s.accepted;
  j["reason"] = Str(s.reason);
}

void to_json(json& j, const hil_MissionStatus& s) {
  j = HIL_HEAD(s);
  j["state"] = static_cast<int>(s.state);
  j["depth_m"] = s.depth_m;
  j["planned_depth_m"] = s.planned_depth_m;
  j["target_depth_m"] = s.target_depth_m;
  j["speed_m_per_min"] = s.speed_m_per_min;
  j["active_command_id"] = s.active_command_id;
  j["phase"] = static_cast<int>(s.phase);
}

void to_json(json& j, const hil_Alarm& s) {
  j = HIL_HEAD(s);
  j["severity"] = static_cast<int>(s.severity);
  j["source"] = Str(s.source);
  j["code"] = s.code;
  j["text"] = Str(s.text);
}

void to_json(json& j, const hil_NodeHealth& s) {
  j = HIL_HEAD(s);
  j["node_name"] = Str(s.node_name);
  j["role"] = static_cast<int>(s.role);
  j["state"] = static_cast<int>(s.state);
  j["loop_period_ns"] = s.loop_period_ns;
  j["jitter_min_ns"] = s.jitter_min_ns;
  j["jitter_mean_ns"] = s.jitter_mean_ns;
  j["jitter_p99_ns"] = s.jitter_p99_ns;
  j["jitter_max_ns"] = s.jitter_max_ns;
  j["jitter_histogram"] = Arr(s.jitter_histogram);
  j["overruns"] = s.overruns;
  j["messages_sent"] = s.messages_sent;
  j["messages_received"] = s.messages_received;
  j["rejected_samples"] = s.rejected_samples;
  j["deadline_misses"] = s.deadline_misses;
  j["errors"] = s.errors;
}

void to_json(json& j, const hil_Verdict& s) {
  j = HIL_HEAD(s);
  j["scenario"] = Str(s.scenario);
  j["passed"] = s.passed;
  j["samples"] = s.samples;
  j["start_depth_m"] = s.start_depth_m;
  j["target_depth_m"] = s.target_depth_m;
  j["speed_m_per_min"] = s.speed_m_per_min;
  j["depth_error_m"] = Stats(s.depth_error_m);
  j["speed_error_m_per_min"] = Stats(s.speed_error_m_per_min);
  j["speed_error_pct"] = Stats(s.speed_error_pct);
  j["heel_rad"] = Stats(s.heel_rad);
  j["trim_rad"] = Stats(s.trim_rad);
  j["final_depth_error_m"] = s.final_depth_error_m;
  j["critical_alarms"] = s.critical_alarms;
  json c = json::array();
  for (unsigned i = 0; i < s.criteria_count && i < std::size(s.criteria); ++i) {
    const hil_Criterion& k = s.criteria[i];
    c.push_back({{"name", Str(k.name)}, {"value", k.value}, {"limit", k.limit},
                 {"upper_bound", k.upper_bound}, {"evaluated", k.evaluated}, {"passed", k.passed}});
  }
  if (c.empty())  // a value-initialised verdict still shows the item type in its schema
    c.push_back({{"name", ""}, {"value", 0.0}, {"limit", 0.0}, {"upper_bound", false},
                 {"evaluated", false}, {"passed", false}});
  j["criteria"] = c;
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
    case json::value_t::boolean: s["type"] = "boolean"; break;
    case json::value_t::number_integer:
    case json::value_t::number_unsigned: s["type"] = "integer"; break;
    case json::value_t::number_float: s["type"] = "number"; break;
    case json::value_t::string: s["type"] = "string"; break;
    default: s["type"] = "null"; break;
  }
  if (!title.empty()) {
    s["$schema"] = "https://json-schema.org/draft/2020-12/schema";
    s["title"] = title;
  }
  return s;
}

}  // namespace hil::dds
