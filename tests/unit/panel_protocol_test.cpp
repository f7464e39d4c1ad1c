// The panel protocol (rig/web/panel_protocol.hpp): what a browser may send, and what it is sent.
#include "rig/web/panel_protocol.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

namespace hil::web {
namespace {

using nlohmann::json;

ParseResult Parse(const std::string& text) { return ParseClientMessage(text, PanelLimits{}); }

/// True when `s` is valid UTF-8 (a strict dump() throws on anything else) with no control
/// character (no byte below 0x20, nor 0x7f).
bool CleanUtf8(const std::string& s) {
  for (const unsigned char c : s)
    if (c < 0x20 || c == 0x7f) return false;
  try {
    (void)json(s).dump();
    return true;
  } catch (const json::type_error&) {
    return false;
  }
}

/// What hil-monitor's panel bridge does with a message (rig/monitor/panel_bridge.cpp, Handle):
/// parse it and build every reply that can follow from its fields. Each reply must parse back
/// as strict JSON (valid UTF-8); returns the replies.
std::vector<json> MonitorReplies(const std::string& text) {
  const ParseResult r = Parse(text);
  std::vector<std::string> out;
  CommandLog log;
  if (!r.message) {
    EXPECT_FALSE(r.error.empty()) << text;
    out.push_back(CommandResultJson(r.request_id, 0, false, "panel", r.error));
    out.push_back(ErrorJson(r.error));
    log.AddRefused("monitor/panel/c1", r.kind, r.error);
  } else if (const auto* k = std::get_if<AlarmAcknowledgement>(&*r.message)) {
    out.push_back(AckResultJson(k->request_id, k->alarm_id, false, "not authorised: enter the operator token"));
  } else if (const auto* c = std::get_if<PanelCommand>(&*r.message)) {
    out.push_back(CommandResultJson(c->request_id, 0, false, "panel", "not authorised: enter the operator token"));
    log.AddSent(1, "monitor/panel/c1", *c);
    log.Resolve(1, false, r.kind);
  }
  out.push_back(log.Json());
  std::vector<json> parsed;
  for (const std::string& o : out) {
    json j = json::parse(o, nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << text << " -> " << o;
    parsed.push_back(std::move(j));
  }
  EXPECT_TRUE(CleanUtf8(r.error)) << text << " -> " << r.error;
  EXPECT_TRUE(CleanUtf8(r.kind)) << text << " -> " << r.kind;
  EXPECT_LE(r.kind.size(), kMaxEchoBytes);
  EXPECT_LE(r.request_id.size(), kMaxRequestId);
  return parsed;
}

/// Characters of 2, 3 and 4 bytes (the euro sign is one of 3).
const char* const kWideCharacters[] = {"\u00e9", "\u20ac", "\u4e2d\u6587", "\U0001d11e", "\U0001f600"};

TEST(PanelProtocol, ParsesAValidStart) {
  const ParseResult r =
      Parse(R"({"type":"command","request_id":"r1","kind":"start","target_depth_m":60,"speed_m_per_min":2.0})");
  ASSERT_TRUE(r.message) << r.error;
  const auto& c = std::get<PanelCommand>(*r.message);
  EXPECT_EQ(c.kind, PanelCommandKind::kStart);
  EXPECT_DOUBLE_EQ(c.target_depth_m, 60.0);
  EXPECT_DOUBLE_EQ(c.speed_m_per_min, 2.0);
  EXPECT_EQ(c.request_id, "r1");
  EXPECT_EQ(ToIdl(c.kind), hil_COMMAND_START);
}

TEST(PanelProtocol, ParsesEveryOtherKindWithoutNumbers) {
  const std::pair<const char*, hil_CommandKind> kinds[] = {{"hold", hil_COMMAND_HOLD},
                                                           {"resume", hil_COMMAND_RESUME},
                                                           {"abort", hil_COMMAND_ABORT},
                                                           {"emergency_stop", hil_COMMAND_EMERGENCY_STOP}};
  for (const auto& [name, idl] : kinds) {
    const ParseResult r = Parse(std::string(R"({"type":"command","kind":")") + name + "\"}");
    ASSERT_TRUE(r.message) << name << ": " << r.error;
    EXPECT_EQ(ToIdl(std::get<PanelCommand>(*r.message).kind), idl) << name;
    EXPECT_STREQ(PanelCommandKindName(std::get<PanelCommand>(*r.message).kind), name);
  }
}

TEST(PanelProtocol, RefusesASpeedOutsideThePanelLimitsNamingIt) {
  const ParseResult r =
      Parse(R"({"type":"command","request_id":"r2","kind":"start","target_depth_m":60,"speed_m_per_min":3.0})");
  EXPECT_FALSE(r.message);
  EXPECT_EQ(r.error, "speed 3.00 m/min outside 1.50..2.50 m/min");
  EXPECT_EQ(r.request_id, "r2");  // the refusal reaches the right line of the panel
  EXPECT_EQ(r.type, "command");
  EXPECT_EQ(r.kind, "start");
}

TEST(PanelProtocol, RefusesADepthOutsideThePanelLimits) {
  for (double d : {39.99, 100.01, -5.0, 0.0}) {
    const ParseResult r =
        Parse(json{{"type", "command"}, {"kind", "start"}, {"target_depth_m", d}, {"speed_m_per_min", 2.0}}.dump());
    EXPECT_FALSE(r.message) << d;
    EXPECT_NE(r.error.find("target depth"), std::string::npos) << r.error;
  }
  // The limits themselves are allowed.
  EXPECT_TRUE(Parse(R"({"type":"command","kind":"start","target_depth_m":40,"speed_m_per_min":1.5})").message);
  EXPECT_TRUE(Parse(R"({"type":"command","kind":"start","target_depth_m":100,"speed_m_per_min":2.5})").message);
}

TEST(PanelProtocol, RefusesMalformedMessages) {
  const std::pair<const char*, const char*> bad[] = {
      {"", "not JSON"},
      {"{", "not JSON"},
      {"[1,2]", "expected a JSON object"},
      {"42", "expected a JSON object"},
      {R"({"kind":"hold"})", "missing field 'type'"},
      {R"({"type":7})", "missing field 'type'"},
      {R"({"type":"reboot"})", "unknown type 'reboot'"},
      {R"({"type":"command"})", "'kind' must be"},
      {R"({"type":"command","kind":"dive"})", "'kind' must be"},
      {R"({"type":"command","kind":5})", "'kind' must be"},
      {R"({"type":"command","kind":"start","speed_m_per_min":2})", "missing field 'target_depth_m'"},
      {R"({"type":"command","kind":"start","target_depth_m":"60","speed_m_per_min":2})", "must be a number"},
      {R"({"type":"command","kind":"start","target_depth_m":60,"speed_m_per_min":null})", "must be a number"},
      {R"({"type":"command","kind":"start","target_depth_m":60,"speed_m_per_min":true})", "must be a number"},
      {R"({"type":"command","kind":"start","target_depth_m":1e400,"speed_m_per_min":2})", "not JSON"},
      {R"({"type":"command","request_id":7,"kind":"hold"})", "'request_id' must be a string"},
      {R"({"type":"command","request_id":"0123456789012345678901234567890123","kind":"hold"})", "at most 32"},
      {R"({"type":"auth"})", "'token' must be a string"},
      {R"({"type":"auth","token":12})", "'token' must be a string"},
      {R"({"type":"ack_alarm"})", "'id' must be an alarm id"},
      {R"({"type":"ack_alarm","id":-1})", "'id' must be an alarm id"},
      {R"({"type":"ack_alarm","id":0})", "'id' must be an alarm id"},
      {R"({"type":"ack_alarm","id":1.5})", "'id' must be an alarm id"},
  };
  for (const auto& [text, why] : bad) {
    const ParseResult r = Parse(text);
    EXPECT_FALSE(r.message) << text;
    EXPECT_NE(r.error.find(why), std::string::npos) << text << " -> " << r.error;
  }
}

TEST(PanelProtocol, RefusesAnOversizedMessage) {
  const std::string big = R"({"type":"auth","token":")" + std::string(kMaxMessageBytes, 'x') + "\"}";
  const ParseResult r = Parse(big);
  EXPECT_FALSE(r.message);
  EXPECT_NE(r.error.find("bytes, at most"), std::string::npos);
}

TEST(PanelProtocol, ParsesAuthAndAlarmAcknowledgement) {
  const ParseResult a = Parse(R"({"type":"auth","token":"abc"})");
  ASSERT_TRUE(a.message);
  EXPECT_EQ(std::get<AuthRequest>(*a.message).token, "abc");
  const ParseResult k = Parse(R"({"type":"ack_alarm","request_id":"k1","id":4})");
  ASSERT_TRUE(k.message) << k.error;
  EXPECT_EQ(std::get<AlarmAcknowledgement>(*k.message).alarm_id, 4u);
  EXPECT_EQ(std::get<AlarmAcknowledgement>(*k.message).request_id, "k1");
}

TEST(PanelProtocol, ResultMessagesAreJson) {
  const json c = json::parse(CommandResultJson("r1", 7, false, "master", "not diving"));
  EXPECT_EQ(c["type"], "command_result");
  EXPECT_EQ(c["command_id"], 7);
  EXPECT_EQ(c["accepted"], false);
  EXPECT_EQ(c["stage"], "master");
  EXPECT_EQ(c["reason"], "not diving");
  EXPECT_EQ(json::parse(AckResultJson("k", 3, true, "acknowledged"))["id"], 3);
  EXPECT_EQ(json::parse(ErrorJson("x\"y"))["reason"], "x\"y");  // quoted, not broken
  EXPECT_EQ(json::parse(AuthResultJson(true, "authorised"))["ok"], true);
}

TEST(PanelProtocol, SnapshotShowsWhatWasReceivedAndNullForTheRest) {
  hil_MissionStatus st{};
  st.state = hil_MISSION_DIVING;
  st.phase = hil_DIVE_PHASE_CRUISING;
  st.depth_m = 20.5;
  st.planned_depth_m = 20.6;
  st.target_depth_m = 60;
  st.speed_m_per_min = 2;
  hil_WinchStates ws{};
  for (int i = 0; i < 8; ++i) ws.speed_m_per_min[i] = 1.0 + 0.1 * i, ws.valve_v[i] = 0.5;
  hil_WinchSpeedInstructions in{};
  in.speed_m_per_min[3] = NAN;  // never passed on as a number
  hil_NodeHealth h{};
  std::strcpy(h.node_name, "master");
  h.role = hil_ROLE_MASTER;
  h.state = hil_NODE_RUNNING;
  h.loop_period_ns = 10000000;
  SnapshotInput si;
  si.t_s = 12.5;
  si.status = &st;
  si.states = &ws;
  si.instructions = &in;
  si.samples_dropped = 3;
  si.clients = 2;
  SnapshotBuilder b(si);
  b.AddNode({&h, true});
  const json j = json::parse(b.Dump());
  EXPECT_EQ(j["type"], "snapshot");
  EXPECT_EQ(j["mission"]["state"], "diving");
  EXPECT_EQ(j["mission"]["phase"], "cruising");
  EXPECT_DOUBLE_EQ(j["mission"]["planned_depth_m"].get<double>(), 20.6);
  EXPECT_TRUE(j["depth_meters_m"].is_null());
  EXPECT_TRUE(j["alpha_deg"].is_null());
  EXPECT_TRUE(j["can_bus_load_pct"].is_null());
  EXPECT_TRUE(j["instructed_m_per_min"][3].is_null());
  EXPECT_NEAR(j["sync_error_m_per_min"]["tension"].get<double>(), 0.3, 1e-12);
  EXPECT_NEAR(j["sync_error_m_per_min"]["mooring"].get<double>(), 0.3, 1e-12);
  EXPECT_EQ(j["valve_v"].size(), 8u);
  ASSERT_EQ(j["nodes"].size(), 1u);
  EXPECT_EQ(j["nodes"][0]["name"], "master");
  EXPECT_EQ(j["nodes"][0]["alive"], true);
  EXPECT_DOUBLE_EQ(j["nodes"][0]["loop_period_ms"].get<double>(), 10.0);
  EXPECT_EQ(j["monitor"]["samples_dropped"], 3);
  EXPECT_EQ(j["monitor"]["clients"], 2);
}

TEST(PanelProtocol, NoPlannedDepthBeforeADive) {
  hil_MissionStatus st{};
  st.state = hil_MISSION_READY;
  SnapshotInput si;
  si.status = &st;
  const json j = json::parse(SnapshotBuilder(si).Dump());
  EXPECT_EQ(j["mission"]["state"], "ready");
  EXPECT_TRUE(j["mission"]["planned_depth_m"].is_null());
  EXPECT_TRUE(j["mission"]["target_depth_m"].is_null());
}

TEST(PanelProtocol, AlarmListKeepsIdsAndAcknowledgementsAndIsBounded) {
  AlarmList l;
  hil_Alarm a{};
  a.severity = hil_SEVERITY_CRITICAL;
  std::strcpy(a.source, "master");
  std::strcpy(a.text, "emergency stop");
  EXPECT_EQ(l.Add(a), 1u);
  EXPECT_EQ(l.Add(a), 2u);
  EXPECT_EQ(l.unacknowledged(), 2u);
  EXPECT_TRUE(l.Acknowledge(2, "monitor/panel/c1"));
  EXPECT_FALSE(l.Acknowledge(2, "monitor/panel/c1"));  // already
  EXPECT_FALSE(l.Acknowledge(99, "x"));                // no such alarm
  EXPECT_EQ(l.unacknowledged(), 1u);
  json j = json::parse(l.Json());
  EXPECT_EQ(j["alarms"][1]["acknowledged_by"], "monitor/panel/c1");
  EXPECT_EQ(j["alarms"][0]["severity"], "critical");
  for (std::size_t i = 0; i < AlarmList::kMaxAlarms + 10; ++i) l.Add(a);
  EXPECT_EQ(l.size(), AlarmList::kMaxAlarms);
  j = json::parse(l.Json());
  EXPECT_EQ(j["alarms"][0]["id"], 13);  // the oldest went
}

// The fault list: one entry per fault of the plan, in plan order, its begin and end (null until
// seen), times from the panel's origin; bounded; bad bytes of a name do not break the JSON.
TEST(PanelProtocol, FaultListKeepsEachFaultsBeginAndEnd) {
  FaultList l;
  hil_FaultEvent e{};
  e.fault_index = 1;
  std::strcpy(e.kind, "can_hold");
  std::strcpy(e.target, "T3");
  e.active = true;
  e.sample_time_ns = 70'000'000'000;
  l.Add(e);
  e.fault_index = 0;
  std::strcpy(e.kind, "sensor_bias");
  e.target[0] = static_cast<char>(0xFF);  // not UTF-8
  e.target[1] = '\0';
  e.sample_time_ns = 60'000'000'000;
  l.Add(e);
  e.fault_index = 1;
  e.active = false;
  e.sample_time_ns = 71'000'000'000;
  l.Add(e);
  l.Add(e);  // a repeat changes nothing
  json j = json::parse(l.Json(10'000'000'000));
  EXPECT_EQ(j["type"], "faults");
  ASSERT_EQ(j["faults"].size(), 2u);
  EXPECT_EQ(j["faults"][0]["index"], 0);
  EXPECT_TRUE(j["faults"][0]["ended_s"].is_null());
  EXPECT_DOUBLE_EQ(j["faults"][0]["began_s"].get<double>(), 50.0);
  EXPECT_EQ(j["faults"][1]["kind"], "can_hold");
  EXPECT_DOUBLE_EQ(j["faults"][1]["ended_s"].get<double>(), 61.0);
  for (std::uint32_t i = 2; i < FaultList::kMaxFaults + 10; ++i) {
    e.fault_index = i;
    l.Add(e);
  }
  EXPECT_EQ(l.size(), FaultList::kMaxFaults);
}

TEST(PanelProtocol, CommandLogRecordsOutcomes) {
  CommandLog log;
  PanelCommand c;
  c.kind = PanelCommandKind::kStart;
  c.target_depth_m = 60;
  c.speed_m_per_min = 2;
  log.AddSent(5, "monitor/panel/c1", c);
  log.AddRefused("monitor/panel/c2", "start", "speed 3.00 m/min outside 1.50..2.50 m/min");
  EXPECT_TRUE(log.Resolve(5, false, "not ready"));
  EXPECT_FALSE(log.Resolve(6, true, "ok"));
  const json j = json::parse(log.Json());
  ASSERT_EQ(j["commands"].size(), 2u);
  EXPECT_EQ(j["commands"][0]["outcome"], "refused");
  EXPECT_EQ(j["commands"][0]["stage"], "master");
  EXPECT_EQ(j["commands"][0]["reason"], "not ready");
  EXPECT_EQ(j["commands"][0]["target_depth_m"], 60.0);
  EXPECT_EQ(j["commands"][1]["kind"], "start");
  EXPECT_EQ(j["commands"][1]["stage"], "panel");
}

// A quoted `type` is cut at a character boundary: a `type` of 31 ASCII characters and a euro
// sign cut at 32 bytes would split the euro sign, and dumping the error quoting it would throw
// (nlohmann's type_error 316).
TEST(PanelProtocol, AQuotedTypeIsCutAtACharacterBoundary) {
  for (std::size_t n = 24; n <= 40; ++n) {
    for (const char* wide : kWideCharacters) {
      const std::string type = std::string(n, 'a') + wide + wide;
      const std::string text = json{{"type", type}}.dump();
      const ParseResult r = Parse(text);
      ASSERT_FALSE(r.message);
      EXPECT_EQ(r.error.rfind("unknown type '", 0), 0u) << r.error;
      std::vector<json> replies;
      ASSERT_NO_THROW(replies = MonitorReplies(text)) << n << " " << wide;
      ASSERT_GE(replies.size(), 2u);
      const std::string reason = replies[1].value("reason", "");
      EXPECT_EQ(reason, r.error);
      // The quote is the type's first characters, whole ones only.
      const std::string quoted = reason.substr(14, reason.find("' (auth") - 14);
      EXPECT_LE(quoted.size(), kMaxEchoBytes);
      EXPECT_EQ(type.rfind(quoted, 0), 0u) << quoted;
      EXPECT_GE(quoted.size(), std::min<std::size_t>(n, kMaxEchoBytes - 3));
    }
  }
}

// A command's `kind` is cut the same way before it reaches the command log (whose JSON would throw
// on a split character).
TEST(PanelProtocol, AQuotedKindIsCutAtACharacterBoundary) {
  for (std::size_t n = 24; n <= 40; ++n) {
    for (const char* wide : kWideCharacters) {
      const std::string kind = std::string(n, 'k') + wide;
      const std::string text = json{{"type", "command"}, {"request_id", "r1"}, {"kind", kind}}.dump();
      const ParseResult r = Parse(text);
      ASSERT_FALSE(r.message);
      EXPECT_EQ(r.type, "command");
      EXPECT_EQ(r.request_id, "r1");
      EXPECT_EQ(kind.rfind(r.kind, 0), 0u) << r.kind;
      CommandLog log;
      log.AddRefused("monitor/panel/c1", r.kind, r.error);
      std::string list;
      ASSERT_NO_THROW(list = log.Json()) << n << " " << wide;
      EXPECT_EQ(json::parse(list)["commands"][0]["kind"], r.kind);
      ASSERT_NO_THROW(MonitorReplies(text));
    }
  }
}

// hil-monitor's loop builds replies from ParseResult's fields and hil-master's reasons: any
// bytes at all must give valid JSON, with U+FFFD for what is not UTF-8.
TEST(PanelProtocol, RepliesAreValidJsonWhateverTheBytes) {
  const std::string bad[] = {"\xff",
                             "\xe2\x82",
                             "a\xc3",
                             "\xed\xa0\x80",
                             "\xf4\x90\x80\x80",
                             "\xc0\xaf",
                             std::string("nul\0inside", 11),
                             "\x80\x80\x80",
                             "ok"};
  for (const std::string& b : bad) {
    std::string c, e, a, k;
    ASSERT_NO_THROW(c = CommandResultJson(b, 3, false, b, b)) << b;
    ASSERT_NO_THROW(e = ErrorJson(b)) << b;
    ASSERT_NO_THROW(a = AuthResultJson(false, b)) << b;
    ASSERT_NO_THROW(k = AckResultJson(b, 4, false, b)) << b;
    for (const std::string* reply : {&c, &e, &a, &k}) {
      const json j = json::parse(*reply, nullptr, false);
      ASSERT_FALSE(j.is_discarded()) << *reply;
      EXPECT_TRUE(j["reason"].is_string());
    }
    CommandLog log;
    PanelCommand cmd;
    log.AddSent(9, b, cmd);
    EXPECT_TRUE(log.Resolve(9, false, b));
    log.AddRefused(b, b, b);
    std::string list;
    ASSERT_NO_THROW(list = log.Json()) << b;
    EXPECT_FALSE(json::parse(list, nullptr, false).is_discarded());
  }
  EXPECT_EQ(json::parse(ErrorJson("\xff"))["reason"], "\ufffd");
  EXPECT_EQ(json::parse(ErrorJson("caf\xc3\xa9"))["reason"], "caf\u00e9");  // valid text is kept as it is
}

// Text from DDS (an alarm's source and text, a node's name) is not trusted either.
TEST(PanelProtocol, AlarmsAndSnapshotsAreValidJsonWhateverTheBytes) {
  AlarmList l;
  hil_Alarm a{};
  std::memcpy(a.source, "m\xe2\x82", 4);
  std::memset(a.text, '\xff', sizeof a.text - 1);
  l.Add(a);
  std::string alarms;
  ASSERT_NO_THROW(alarms = l.Json());
  EXPECT_FALSE(json::parse(alarms, nullptr, false).is_discarded());
  hil_NodeHealth h{};
  std::memset(h.node_name, '\xc3', sizeof h.node_name - 1);
  SnapshotBuilder b(SnapshotInput{});
  b.AddNode({&h, true});
  std::string snapshot;
  ASSERT_NO_THROW(snapshot = b.Dump());
  EXPECT_FALSE(json::parse(snapshot, nullptr, false).is_discarded());
}

TEST(PanelProtocol, EchoTextKeepsWholeCharactersAndReplacesTheRest) {
  EXPECT_EQ(EchoText("abc"), "abc");
  EXPECT_EQ(EchoText(std::string(40, 'x')), std::string(kMaxEchoBytes, 'x'));
  EXPECT_EQ(EchoText(std::string(31, 'a') + "\u20ac"), std::string(31, 'a'));  // no half euro sign
  EXPECT_EQ(EchoText(std::string(29, 'a') + "\u20ac"), std::string(29, 'a') + "\u20ac");
  EXPECT_EQ(EchoText("\xff"), "\ufffd");
  EXPECT_EQ(EchoText("a\nb\x7f"), "a\ufffdb\ufffd");          // no line break into the log
  EXPECT_EQ(EchoText("\xe2\x82"), "\ufffd");                  // a truncated character: one replacement
  EXPECT_EQ(EchoText("\xed\xa0\x80"), "\ufffd\ufffd\ufffd");  // a surrogate is not UTF-8
  EXPECT_EQ(EchoText("\xc0\xaf"), "\ufffd\ufffd");            // nor an overlong form
  EXPECT_EQ(EchoText("\U0001f600", 3), "");                   // a 4-byte character does not fit in 3
  EXPECT_EQ(EchoText("\u00e9\u4e2d\U0001f600"), "\u00e9\u4e2d\U0001f600");
  EXPECT_EQ(EchoText(""), "");
  EXPECT_TRUE(CleanUtf8(EchoText(std::string("\0\x01\xc2\x80\xc2\x9f", 6))));  // C0 and C1 controls
}

// Every field of every message with every kind of JSON value: refused (or taken) without an
// exception, and every reply hil-monitor builds is valid JSON.
TEST(PanelProtocol, EveryFieldWithEveryKindOfValueIsCheckedWithoutThrowing) {
  std::string deep = "1";
  for (int i = 0; i < 1000; ++i) deep = "[" + deep + "]";
  const std::string values[] = {"null",
                                "true",
                                "false",
                                "0",
                                "-1",
                                "1.5",
                                "-0.0",
                                "1e308",
                                "-1e308",
                                "18446744073709551615",
                                "-9223372036854775808",
                                "\"\"",
                                "\"x\"",
                                "\"" + std::string(3000, 'y') + "\"",
                                "[]",
                                "{}",
                                "[1,\"a\"]",
                                "{\"a\":{\"b\":[]}}",
                                "\"\\u0000\"",
                                "\"\\ud83d\\ude00\"",
                                "\"\\u20ac\\u20ac\"",
                                deep};
  const std::vector<std::pair<std::string, std::vector<std::string>>> messages = {
      {"auth", {"type", "token", "request_id"}},
      {"ack_alarm", {"type", "id", "request_id"}},
      {"command", {"type", "kind", "request_id"}},
      {"start", {"type", "kind", "request_id", "target_depth_m", "speed_m_per_min"}},
  };
  for (const auto& [what, fields] : messages) {
    for (const std::string& field : fields) {
      for (const std::string& v : values) {
        json base;
        if (what == "auth") base = {{"type", "auth"}, {"token", "t"}};
        if (what == "ack_alarm") base = {{"type", "ack_alarm"}, {"id", 1}};
        if (what == "command") base = {{"type", "command"}, {"kind", "hold"}};
        if (what == "start")
          base = {{"type", "command"}, {"kind", "start"}, {"target_depth_m", 60}, {"speed_m_per_min", 2}};
        base["request_id"] = "r1";
        base.erase(field);
        std::string text = base.dump();
        text.insert(1, "\"" + field + "\":" + v + ",");
        ASSERT_NO_THROW(MonitorReplies(text)) << text.substr(0, 200);
      }
    }
  }
}

// Every prefix of valid messages (a message cut anywhere), deep nesting, and random bytes.
TEST(PanelProtocol, TruncatedNestedAndRandomTextIsRefusedWithoutThrowing) {
  const std::string whole[] = {
      R"({"type":"command","request_id":"r\u20ac1","kind":"start","target_depth_m":60,"speed_m_per_min":2.0})",
      R"({"type":"auth","token":"s3cret-\u20ac"})", R"({"type":"ack_alarm","request_id":"k1","id":4})",
      "{\"type\":\"" + std::string(31, 'a') + "\u20ac\"}"};
  for (const std::string& w : whole) {
    for (std::size_t n = 0; n < w.size(); ++n) ASSERT_NO_THROW(MonitorReplies(w.substr(0, n))) << w.substr(0, n);
  }
  for (const char* open : {"[", "{\"a\":"}) {
    std::string nested;
    while (nested.size() + std::strlen(open) < kMaxMessageBytes) nested += open;
    ASSERT_NO_THROW(MonitorReplies(nested));
    ASSERT_NO_THROW(MonitorReplies("{\"type\":\"command\",\"kind\":\"start\",\"target_depth_m\":" +
                                   nested.substr(0, kMaxMessageBytes - 100)));
  }
  std::mt19937 rng(16);  // fixed: the same inputs on every run
  const std::string pieces[] = {
      "{",     "}",    "[",     "]",          ":",  ",", "\"", "\\u", "type",         "command", "kind",
      "start", "auth", "token", "request_id", "id", "1", "-",  "e9",  "\xe2\x82\xac", "\xff",    "\xc3"};
  for (int i = 0; i < 20000; ++i) {
    std::string text;
    const int n = static_cast<int>(rng() % 40);
    for (int k = 0; k < n; ++k) {
      if (rng() % 4 == 0) text += static_cast<char>(rng() % 256);
      else text += pieces[rng() % std::size(pieces)];
    }
    ASSERT_NO_THROW(MonitorReplies(text)) << i;
  }
}

TEST(PanelProtocol, TextsOfEveryEnum) {
  EXPECT_STREQ(MissionStateText(hil_MISSION_EMERGENCY_STOP), "emergency_stop");
  EXPECT_STREQ(MissionStateText(static_cast<hil_MissionState>(99)), "unknown");
  EXPECT_STREQ(DivePhaseText(hil_DIVE_PHASE_ARRIVED), "arrived");
  EXPECT_STREQ(SeverityText(hil_SEVERITY_WARNING), "warning");
  EXPECT_STREQ(RoleText(hil_ROLE_SPEED_CONTROLLER), "speed_controller");
  EXPECT_STREQ(NodeStateText(hil_NODE_FAILED), "failed");
}

}  // namespace
}  // namespace hil::web
