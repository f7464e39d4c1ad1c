#include "rig/web/panel_protocol.hpp"

#include <algorithm>
#include "config/units.hpp"

#include <cmath>
#include <cstdio>

namespace hil::web {

namespace {

using nlohmann::json;
constexpr std::string_view kReplacementCharacter = "\xEF\xBF\xBD";  ///< U+FFFD in UTF-8

/// The text of a reply: any string in `j` that is not UTF-8 has its bad bytes replaced by U+FFFD
/// (a strict dump() would throw type_error 316 out of whoever asked for the reply).
std::string Dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

/// A fixed-size character array of a DDS sample as text, up to its first NUL or its end.
template <std::size_t N>
std::string_view FixedText(const char (&s)[N]) {
  std::size_t n = 0;
  while (n < N && s[n] != '\0') ++n;
  return {s, n};
}

/// The length of the valid UTF-8 character at the start of `s`, or 0 if none begins there;
/// `bad_prefix` is then the length of the ill-formed sequence to replace by one U+FFFD (the
/// Unicode standard's "maximal subpart": at least 1).
std::size_t Utf8CharLength(std::string_view s, std::size_t& bad_prefix) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
  const unsigned char b0 = byte(0);
  std::size_t len = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // the range of the second byte
  if (b0 < 0x80) return 1;
  if (b0 >= 0xC2 && b0 <= 0xDF) len = 2;
  else if (b0 >= 0xE0 && b0 <= 0xEF) {
    len = 3;
    if (b0 == 0xE0) lo = 0xA0;  // no overlong form
    if (b0 == 0xED) hi = 0x9F;  // no surrogate
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    len = 4;
    if (b0 == 0xF0) lo = 0x90;  // no overlong form
    if (b0 == 0xF4) hi = 0x8F;  // nothing above U+10FFFF
  } else {
    bad_prefix = 1;
    return 0;
  }
  std::size_t i = 1;
  for (; i < len && i < s.size(); ++i) {
    const unsigned char b = byte(i);
    if (i == 1 ? (b < lo || b > hi) : (b < 0x80 || b > 0xBF)) break;
  }
  if (i == len) return len;
  bad_prefix = i;
  return 0;
}

/// True for a C0 or C1 control character or DEL (what a log line or a panel must not show raw).
bool IsControl(std::string_view c) {
  const auto b0 = static_cast<unsigned char>(c[0]);
  if (c.size() == 1) return b0 < 0x20 || b0 == 0x7F;
  return c.size() == 2 && b0 == 0xC2 && static_cast<unsigned char>(c[1]) < 0xA0;
}

std::string Fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

/// A finite number field of `j`, or an error naming the field.
std::optional<double> Number(const json& j, const char* key, std::string& error) {
  const auto it = j.find(key);
  if (it == j.end()) {
    error = std::string("missing field '") + key + "'";
    return std::nullopt;
  }
  if (!it->is_number()) {
    error = std::string("'") + key + "' must be a number, got " + EchoText(Dump(*it));
    return std::nullopt;
  }
  const double v = it->get<double>();
  if (!std::isfinite(v)) {
    error = std::string("'") + key + "' must be finite";
    return std::nullopt;
  }
  return v;
}

std::optional<PanelCommandKind> KindOf(const std::string& s) {
  if (s == "start") return PanelCommandKind::kStart;
  if (s == "hold") return PanelCommandKind::kHold;
  if (s == "resume") return PanelCommandKind::kResume;
  if (s == "abort") return PanelCommandKind::kAbort;
  if (s == "emergency_stop") return PanelCommandKind::kEmergencyStop;
  return std::nullopt;
}

json Array8(const double (&a)[8]) {
  json out = json::array();
  for (double v : a) out.push_back(std::isfinite(v) ? json(v) : json(nullptr));
  return out;
}

}  // namespace

double SyncErrorMPerMin(const hil_WinchStates& s, int first) {
  double lo = s.speed_m_per_min[first], hi = lo;
  for (int i = first; i < first + 4; ++i)
    lo = std::min(lo, s.speed_m_per_min[i]), hi = std::max(hi, s.speed_m_per_min[i]);
  return hi - lo;
}

const char* PanelCommandKindName(PanelCommandKind k) {
  switch (k) {
    case PanelCommandKind::kStart:
      return "start";
    case PanelCommandKind::kHold:
      return "hold";
    case PanelCommandKind::kResume:
      return "resume";
    case PanelCommandKind::kAbort:
      return "abort";
    case PanelCommandKind::kEmergencyStop:
      return "emergency_stop";
  }
  return "unknown";
}

hil_CommandKind ToIdl(PanelCommandKind k) {
  switch (k) {
    case PanelCommandKind::kStart:
      return hil_COMMAND_START;
    case PanelCommandKind::kHold:
      return hil_COMMAND_HOLD;
    case PanelCommandKind::kResume:
      return hil_COMMAND_RESUME;
    case PanelCommandKind::kAbort:
      return hil_COMMAND_ABORT;
    case PanelCommandKind::kEmergencyStop:
      return hil_COMMAND_EMERGENCY_STOP;
  }
  return hil_COMMAND_EMERGENCY_STOP;  // unreachable: every kind is listed
}

std::string EchoText(std::string_view text, std::size_t max_bytes) {
  std::string out;
  while (!text.empty()) {
    std::size_t bad = 0;
    const std::size_t len = Utf8CharLength(text, bad);
    const std::string_view c = len == 0 || IsControl(text.substr(0, len)) ? kReplacementCharacter : text.substr(0, len);
    if (out.size() + c.size() > max_bytes) break;
    out += c;
    text.remove_prefix(len == 0 ? bad : len);
  }
  return out;
}

namespace {

/// ParseClientMessage without its guard.
ParseResult Parse(std::string_view text, const PanelLimits& limits) {
  ParseResult r;
  if (text.size() > kMaxMessageBytes) {
    r.error = "message of " + std::to_string(text.size()) + " bytes, at most " + std::to_string(kMaxMessageBytes);
    return r;
  }
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) {
    r.error = "not JSON";
    return r;
  }
  if (!j.is_object()) {
    r.error = "expected a JSON object";
    return r;
  }
  const auto type = j.find("type");
  if (type == j.end() || !type->is_string()) {
    r.error = "missing field 'type' (auth, command or ack_alarm)";
    return r;
  }
  const std::string& t = type->get_ref<const std::string&>();
  if (t == "auth" || t == "command" || t == "ack_alarm") r.type = t;  // a refusal is then answered in kind
  if (const auto id = j.find("request_id"); id != j.end()) {
    if (!id->is_string() || id->get_ref<const std::string&>().size() > kMaxRequestId) {
      r.error = "'request_id' must be a string of at most " + std::to_string(kMaxRequestId) + " bytes";
      return r;
    }
    r.request_id = id->get<std::string>();
  }
  if (t == "auth") {
    const auto tok = j.find("token");
    if (tok == j.end() || !tok->is_string() || tok->get_ref<const std::string&>().size() > kMaxTokenLength) {
      r.error = "'token' must be a string of at most " + std::to_string(kMaxTokenLength) + " bytes";
      return r;
    }
    r.message = AuthRequest{tok->get<std::string>()};
    return r;
  }
  if (t == "ack_alarm") {
    const auto id = j.find("id");
    if (id == j.end() || !id->is_number_unsigned() || id->get<std::uint64_t>() == 0) {
      r.error = "'id' must be an alarm id (a positive integer)";
      return r;
    }
    r.message = AlarmAcknowledgement{r.request_id, id->get<std::uint64_t>()};
    return r;
  }
  if (t != "command") {
    r.error = "unknown type '" + EchoText(t) + "' (auth, command or ack_alarm)";
    return r;
  }
  const auto kind = j.find("kind");
  const bool kind_is_text = kind != j.end() && kind->is_string();
  if (kind_is_text) r.kind = EchoText(kind->get_ref<const std::string&>());
  const std::optional<PanelCommandKind> k = kind_is_text ? KindOf(kind->get_ref<const std::string&>()) : std::nullopt;
  if (!k) {
    r.error = "'kind' must be start, hold, resume, abort or emergency_stop";
    return r;
  }
  PanelCommand c;
  c.request_id = r.request_id;
  c.kind = *k;
  if (c.kind == PanelCommandKind::kStart) {
    const std::optional<double> depth = Number(j, "target_depth_m", r.error);
    if (!depth) return r;
    const std::optional<double> speed = Number(j, "speed_m_per_min", r.error);
    if (!speed) return r;
    if (*depth < limits.min_depth_m || *depth > limits.max_depth_m) {
      r.error = "target depth " + Fmt(*depth) + " m outside " + Fmt(limits.min_depth_m) + ".." +
                Fmt(limits.max_depth_m) + " m";
      return r;
    }
    if (*speed < limits.min_speed_m_per_min || *speed > limits.max_speed_m_per_min) {
      r.error = "speed " + Fmt(*speed) + " m/min outside " + Fmt(limits.min_speed_m_per_min) + ".." +
                Fmt(limits.max_speed_m_per_min) + " m/min";
      return r;
    }
    c.target_depth_m = *depth;
    c.speed_m_per_min = *speed;
  }
  r.message = c;
  return r;
}

}  // namespace

ParseResult ParseClientMessage(std::string_view text, const PanelLimits& limits) {
  // Parse checks every value before it reads it; this guard keeps anything it missed (or a
  // bad_alloc) from leaving hil-monitor's loop as an exception.
  try {
    return Parse(text, limits);
  } catch (const std::exception& e) {
    ParseResult r;
    r.error = "message not understood (" + EchoText(e.what(), kMaxErrorDetailBytes) + ")";
    return r;
  }
}

std::string CommandResultJson(std::string_view request_id, std::uint64_t command_id, bool accepted,
                              std::string_view stage, std::string_view reason) {
  return Dump(json{{"type", "command_result"},
                   {"request_id", request_id},
                   {"command_id", command_id},
                   {"accepted", accepted},
                   {"stage", stage},
                   {"reason", reason}});
}

std::string ErrorJson(std::string_view reason) { return Dump(json{{"type", "error"}, {"reason", reason}}); }

std::string AuthResultJson(bool ok, std::string_view reason) {
  return Dump(json{{"type", "auth_result"}, {"ok", ok}, {"reason", reason}});
}

std::string AckResultJson(std::string_view request_id, std::uint64_t alarm_id, bool ok, std::string_view reason) {
  return Dump(
      json{{"type", "ack_result"}, {"request_id", request_id}, {"id", alarm_id}, {"ok", ok}, {"reason", reason}});
}

const char* MissionStateText(hil_MissionState s) {
  switch (s) {
    case hil_MISSION_IDLE:
      return "idle";
    case hil_MISSION_READY:
      return "ready";
    case hil_MISSION_DIVING:
      return "diving";
    case hil_MISSION_HOLDING:
      return "holding";
    case hil_MISSION_SURFACING:
      return "surfacing";
    case hil_MISSION_ABORTED:
      return "aborted";
    case hil_MISSION_EMERGENCY_STOP:
      return "emergency_stop";
  }
  return "unknown";
}

const char* DivePhaseText(hil_DivePhase p) {
  switch (p) {
    case hil_DIVE_PHASE_IDLE:
      return "idle";
    case hil_DIVE_PHASE_ACCELERATING:
      return "accelerating";
    case hil_DIVE_PHASE_CRUISING:
      return "cruising";
    case hil_DIVE_PHASE_DECELERATING:
      return "decelerating";
    case hil_DIVE_PHASE_ARRIVED:
      return "arrived";
  }
  return "unknown";
}

const char* SeverityText(hil_Severity s) {
  switch (s) {
    case hil_SEVERITY_INFO:
      return "info";
    case hil_SEVERITY_WARNING:
      return "warning";
    case hil_SEVERITY_ERROR:
      return "error";
    case hil_SEVERITY_CRITICAL:
      return "critical";
  }
  return "unknown";
}

const char* RoleText(hil_NodeRole r) {
  switch (r) {
    case hil_ROLE_SIMULATOR:
      return "simulator";
    case hil_ROLE_MASTER:
      return "master";
    case hil_ROLE_SPEED_CONTROLLER:
      return "speed_controller";
    case hil_ROLE_MONITOR:
      return "monitor";
    case hil_ROLE_RIG:
      return "rig";
    case hil_ROLE_OTHER:
      return "other";
  }
  return "unknown";
}

const char* NodeStateText(hil_NodeState s) {
  switch (s) {
    case hil_NODE_STARTING:
      return "starting";
    case hil_NODE_RUNNING:
      return "running";
    case hil_NODE_DEGRADED:
      return "degraded";
    case hil_NODE_STOPPING:
      return "stopping";
    case hil_NODE_FAILED:
      return "failed";
  }
  return "unknown";
}

SnapshotBuilder::SnapshotBuilder(const SnapshotInput& in) {
  j_ = {{"type", "snapshot"}, {"t_s", in.t_s}};
  if (const hil_MissionStatus* s = in.status) {
    // Before a dive has been planned there is no planned depth, target or speed to show.
    const bool planned = s->state != hil_MISSION_IDLE && s->state != hil_MISSION_READY;
    const auto if_planned = [planned](double v) { return planned && std::isfinite(v) ? json(v) : json(nullptr); };
    j_["mission"] = {{"state", MissionStateText(s->state)},
                     {"phase", DivePhaseText(s->phase)},
                     {"depth_m", std::isfinite(s->depth_m) ? json(s->depth_m) : json(nullptr)},
                     {"planned_depth_m", if_planned(s->planned_depth_m)},
                     {"target_depth_m", if_planned(s->target_depth_m)},
                     {"speed_m_per_min", if_planned(s->speed_m_per_min)},
                     {"active_command_id", s->active_command_id}};
  } else {
    j_["mission"] = {{"state", "no status"}, {"phase", "idle"}};
  }
  if (const hil_SensorReadings* s = in.sensors) {
    j_["depth_meters_m"] = {s->depth_m[0], s->depth_m[1], s->depth_m[2], s->depth_m[3]};
    j_["alpha_deg"] = s->heel_rad * kDegPerRad;
    j_["beta_deg"] = s->trim_rad * kDegPerRad;
  } else {
    j_["depth_meters_m"] = nullptr;
    j_["alpha_deg"] = nullptr;
    j_["beta_deg"] = nullptr;
  }
  j_["instructed_m_per_min"] = in.instructions ? Array8(in.instructions->speed_m_per_min) : json(nullptr);
  if (const hil_WinchStates* s = in.states) {
    j_["measured_m_per_min"] = Array8(s->speed_m_per_min);
    j_["sync_error_m_per_min"] = {{"tension", SyncErrorMPerMin(*s, 0)}, {"mooring", SyncErrorMPerMin(*s, 4)}};
    j_["valve_v"] = Array8(s->valve_v);
  } else {
    j_["measured_m_per_min"] = nullptr;
    j_["sync_error_m_per_min"] = nullptr;
    j_["valve_v"] = nullptr;
  }
  j_["can_bus_load_pct"] = in.can_bus_load_pct ? json(*in.can_bus_load_pct) : json(nullptr);
  j_["nodes"] = json::array();
  j_["monitor"] = {{"samples_received", in.samples_received},
                   {"samples_dropped", in.samples_dropped},
                   {"updates_dropped", in.updates_dropped},
                   {"clients", in.clients}};
}

std::string SnapshotBuilder::Dump() const { return web::Dump(j_); }

void SnapshotBuilder::AddNode(const NodeView& n) {
  if (!n.health) return;
  const hil_NodeHealth& h = *n.health;
  j_["nodes"].push_back({{"name", FixedText(h.node_name)},
                         {"role", RoleText(h.role)},
                         {"state", NodeStateText(h.state)},
                         {"alive", n.alive},
                         {"loop_period_ms", h.loop_period_ns * 1e-6},
                         {"jitter_mean_us", h.jitter_mean_ns * 1e-3},
                         {"jitter_p99_us", h.jitter_p99_ns * 1e-3},
                         {"jitter_max_us", h.jitter_max_ns * 1e-3},
                         {"overruns", h.overruns},
                         {"rejected_samples", h.rejected_samples}});
}

std::uint64_t AlarmList::Add(const hil_Alarm& a) {
  if (alarms_.size() == kMaxAlarms) alarms_.pop_front();
  alarms_.push_back({next_id_, a, false, {}});
  return next_id_++;
}

bool AlarmList::Acknowledge(std::uint64_t id, std::string_view who) {
  for (Entry& e : alarms_) {
    if (e.id != id) continue;
    if (e.acknowledged) return false;
    e.acknowledged = true;
    e.by = who;
    return true;
  }
  return false;
}

std::size_t AlarmList::unacknowledged() const {
  std::size_t n = 0;
  for (const Entry& e : alarms_) n += e.acknowledged ? 0 : 1;
  return n;
}

std::string AlarmList::Json(std::int64_t t0_ns) const {
  json list = json::array();
  for (const Entry& e : alarms_) {
    list.push_back({{"id", e.id},
                    {"t_s", std::max<std::int64_t>(0, e.alarm.sample_time_ns - t0_ns) * 1e-9},
                    {"severity", SeverityText(e.alarm.severity)},
                    {"source", FixedText(e.alarm.source)},
                    {"code", e.alarm.code},
                    {"text", FixedText(e.alarm.text)},
                    {"acknowledged", e.acknowledged},
                    {"acknowledged_by", e.by}});
  }
  return Dump(json{{"type", "alarms"}, {"alarms", std::move(list)}});
}

void FaultList::Add(const hil_FaultEvent& e) {
  Entry* f = nullptr;
  for (Entry& x : faults_)
    if (x.index == e.fault_index) f = &x;
  if (f == nullptr) {
    if (faults_.size() >= kMaxFaults) return;
    faults_.push_back({e.fault_index, std::string(FixedText(e.kind)), std::string(FixedText(e.target))});
    std::sort(faults_.begin(), faults_.end(), [](const Entry& a, const Entry& b) { return a.index < b.index; });
    for (Entry& x : faults_)
      if (x.index == e.fault_index) f = &x;
  }
  if (e.active && f->began_ns < 0) f->began_ns = e.sample_time_ns;
  if (!e.active && f->ended_ns < 0) f->ended_ns = e.sample_time_ns;
}

std::string FaultList::Json(std::int64_t t0_ns) const {
  const auto when = [t0_ns](std::int64_t t) {
    return t < 0 ? json(nullptr) : json(std::max<std::int64_t>(0, t - t0_ns) * 1e-9);
  };
  json list = json::array();
  for (const Entry& f : faults_)
    list.push_back({{"index", f.index},
                    {"kind", f.kind},
                    {"target", f.target},
                    {"began_s", when(f.began_ns)},
                    {"ended_s", when(f.ended_ns)}});
  return Dump(json{{"type", "faults"}, {"faults", std::move(list)}});
}

void CommandLog::AddSent(std::uint64_t command_id, std::string_view issuer, const PanelCommand& c) {
  if (entries_.size() == kMaxCommands) entries_.pop_front();
  json e = {{"command_id", command_id}, {"issuer", issuer},  {"kind", PanelCommandKindName(c.kind)},
            {"outcome", "pending"},     {"stage", "master"}, {"reason", "sent to hil-master"}};
  if (c.kind == PanelCommandKind::kStart) {
    e["target_depth_m"] = c.target_depth_m;
    e["speed_m_per_min"] = c.speed_m_per_min;
  }
  entries_.push_back(std::move(e));
}

void CommandLog::AddRefused(std::string_view issuer, std::string_view kind, std::string_view reason) {
  if (entries_.size() == kMaxCommands) entries_.pop_front();
  entries_.push_back({{"command_id", 0},
                      {"issuer", issuer},
                      {"kind", kind},
                      {"outcome", "refused"},
                      {"stage", "panel"},
                      {"reason", reason}});
}

bool CommandLog::Resolve(std::uint64_t command_id, bool accepted, std::string_view reason) {
  for (json& e : entries_) {
    if (command_id != 0 && e["command_id"] == command_id) {
      e["outcome"] = accepted ? "accepted" : "refused";
      e["stage"] = "master";
      e["reason"] = reason;
      return true;
    }
  }
  return false;
}

std::string CommandLog::Json() const {
  json list = json::array();
  for (const json& e : entries_) list.push_back(e);
  return Dump(json{{"type", "commands"}, {"commands", std::move(list)}});
}

}  // namespace hil::web
