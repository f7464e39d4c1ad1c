// The panel protocol (rig/web/panel_protocol.hpp): what a browser may send, and what it is sent.
#include "rig/web/panel_protocol.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace hil::web {
namespace {

using nlohmann::json;

ParseResult Parse(const std::string& text) { return ParseClientMessage(text, PanelLimits{}); }

TEST(PanelProtocol, ParsesAValidStart) {
  const ParseResult r = Parse(R"({"type":"command","request_id":"r1","kind":"start","target_depth_m":60,"speed_m_per_min":2.0})");
  ASSERT_TRUE(r.message) << r.error;
  const auto& c = std::get<PanelCommand>(*r.message);
  EXPECT_EQ(c.kind, PanelCommandKind::kStart);
  EXPECT_DOUBLE_EQ(c.target_depth_m, 60.0);
  EXPECT_DOUBLE_EQ(c.speed_m_per_min, 2.0);
  EXPECT_EQ(c.request_id, "r1");
  EXPECT_EQ(ToIdl(c.kind), hil_COMMAND_START);
}

TEST(PanelProtocol, ParsesEveryOtherKindWithoutNumbers) {
  const std::pair<const char*, hil_CommandKind> kinds[] = {
      {"hold", hil_COMMAND_HOLD}, {"resume", hil_COMMAND_RESUME}, {"abort", hil_COMMAND_ABORT},
      {"emergency_stop", hil_COMMAND_EMERGENCY_STOP}};
  for (const auto& [name, idl] : kinds) {
    const ParseResult r = Parse(std::string(R"({"type":"command","kind":")") + name + "\"}");
    ASSERT_TRUE(r.message) << name << ": " << r.error;
    EXPECT_EQ(ToIdl(std::get<PanelCommand>(*r.message).kind), idl) << name;
    EXPECT_STREQ(PanelCommandKindName(std::get<PanelCommand>(*r.message).kind), name);
  }
}

TEST(PanelProtocol, RefusesASpeedOutsideThePanelLimitsNamingIt) {
  const ParseResult r = Parse(R"({"type":"command","request_id":"r2","kind":"start","target_depth_m":60,"speed_m_per_min":3.0})");
  EXPECT_FALSE(r.message);
  EXPECT_EQ(r.error, "speed 3.00 m/min outside 1.50..2.50 m/min");
  EXPECT_EQ(r.request_id, "r2");  // the refusal reaches the right line of the panel
  EXPECT_EQ(r.type, "command");
  EXPECT_EQ(r.kind, "start");
}

TEST(PanelProtocol, RefusesADepthOutsideThePanelLimits) {
  for (double d : {39.99, 100.01, -5.0, 0.0}) {
    const ParseResult r = Parse(json{{"type", "command"}, {"kind", "start"}, {"target_depth_m", d}, {"speed_m_per_min", 2.0}}.dump());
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
  EXPECT_FALSE(l.Acknowledge(99, "x"));               // no such alarm
  EXPECT_EQ(l.unacknowledged(), 1u);
  json j = json::parse(l.Json());
  EXPECT_EQ(j["alarms"][1]["acknowledged_by"], "monitor/panel/c1");
  EXPECT_EQ(j["alarms"][0]["severity"], "critical");
  for (std::size_t i = 0; i < AlarmList::kMaxAlarms + 10; ++i) l.Add(a);
  EXPECT_EQ(l.size(), AlarmList::kMaxAlarms);
  j = json::parse(l.Json());
  EXPECT_EQ(j["alarms"][0]["id"], 13);  // the oldest went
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
