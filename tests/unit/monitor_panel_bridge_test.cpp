// Unit tests of rig/monitor/panel_bridge: the browsers' messages through the inbox, commands to
// hil-master and their answers back to the browser that asked, commands left unanswered refused
// after the timeout (simulated time), alarms acknowledged, the live view's pace and the hello.
#include "rig/monitor/panel_bridge.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace hil::rig {
namespace {

using nlohmann::json;
using std::chrono::milliseconds;
using std::chrono::nanoseconds;
using std::chrono::seconds;

/// What the bridge sent: replies per client, the latest retained view per key.
class RecordedOutput : public PanelOutput {
 public:
  void SendTo(const std::string& client, std::string j) override { sent.emplace_back(client, json::parse(j)); }
  void Retain(const std::string& key, std::string j) override { retained[key] = json::parse(j); }
  std::vector<std::pair<std::string, json>> sent;
  std::map<std::string, json> retained;
};

class PanelBridgeTest : public ::testing::Test {
 protected:
  PanelBridge bridge_{out_, web::PanelLimits{}, "hil-monitor/panel/", 20.0,
                      [this](hil_MissionCommand& mc) { commands_.push_back(mc); }};
  RecordedOutput out_;
  std::vector<hil_MissionCommand> commands_;

  void Serve(std::vector<PanelInbound> in, nanoseconds now, std::int64_t t = 7) {
    bridge_.Serve(std::move(in), now, t);
  }

  static hil_MissionAck Ack(std::uint64_t id, bool accepted, const char* issuer = "hil-monitor/panel/alice") {
    hil_MissionAck a{};
    a.command_id = id;
    a.accepted = accepted;
    std::strncpy(a.issuer, issuer, sizeof a.issuer - 1);
    std::strncpy(a.reason, accepted ? "ok" : "not now", sizeof a.reason - 1);
    return a;
  }
};

constexpr const char* kStart =
    R"({"type":"command","request_id":"r1","kind":"start","target_depth_m":60,"speed_m_per_min":2.0})";

TEST_F(PanelBridgeTest, StartShowsTheEmptyAlarmListAndCommandLog) {
  bridge_.Start();
  ASSERT_EQ(out_.retained.count("alarms"), 1u);
  ASSERT_EQ(out_.retained.count("commands"), 1u);
  EXPECT_TRUE(out_.retained["alarms"]["alarms"].empty());
}

TEST_F(PanelBridgeTest, AnAuthorisedCommandGoesToTheMasterStampedAndNumbered) {
  Serve({{"c1", "alice", kStart}}, seconds(1), 12345);
  ASSERT_EQ(commands_.size(), 1u);
  EXPECT_EQ(commands_[0].command_id, 1u);
  EXPECT_EQ(commands_[0].sample_time_ns, 12345);
  EXPECT_STREQ(commands_[0].issuer, "hil-monitor/panel/alice");
  EXPECT_EQ(commands_[0].kind, hil_COMMAND_START);
  EXPECT_DOUBLE_EQ(commands_[0].target_depth_m, 60.0);
  EXPECT_DOUBLE_EQ(commands_[0].speed_m_per_min, 2.0);
  EXPECT_EQ(bridge_.pending_commands(), 1u);
  EXPECT_TRUE(out_.sent.empty());  // the answer is hil-master's
  Serve({{"c1", "alice", R"({"type":"command","kind":"hold"})"}}, seconds(1));
  ASSERT_EQ(commands_.size(), 2u);
  EXPECT_EQ(commands_[1].command_id, 2u);
}

TEST_F(PanelBridgeTest, TheMastersAnswerGoesBackToTheBrowserThatAsked) {
  Serve({{"c1", "alice", kStart}}, seconds(1));
  bridge_.TakeAck(Ack(1, true, "hil-master/other"));  // not the panel's
  EXPECT_TRUE(out_.sent.empty());
  bridge_.TakeAck(Ack(1, true));
  ASSERT_EQ(out_.sent.size(), 1u);
  EXPECT_EQ(out_.sent[0].first, "c1");
  EXPECT_EQ(out_.sent[0].second["type"], "command_result");
  EXPECT_EQ(out_.sent[0].second["request_id"], "r1");
  EXPECT_EQ(out_.sent[0].second["accepted"], true);
  EXPECT_EQ(out_.sent[0].second["stage"], "master");
  EXPECT_EQ(bridge_.pending_commands(), 0u);
  bridge_.TakeAck(Ack(1, true));  // a copy: answered already
  EXPECT_EQ(out_.sent.size(), 1u);
}

TEST_F(PanelBridgeTest, ACommandUnansweredForTheTimeoutIsRefused) {
  Serve({{"c2", "alice", kStart}}, seconds(10));
  Serve({}, seconds(10) + PanelBridge::kAckTimeout - milliseconds(1));
  EXPECT_TRUE(out_.sent.empty());
  Serve({}, seconds(10) + PanelBridge::kAckTimeout);
  ASSERT_EQ(out_.sent.size(), 1u);
  EXPECT_EQ(out_.sent[0].first, "c2");
  EXPECT_EQ(out_.sent[0].second["accepted"], false);
  EXPECT_EQ(out_.sent[0].second["reason"], "no answer from hil-master within 5 s");
  EXPECT_EQ(bridge_.pending_commands(), 0u);
  bridge_.TakeAck(Ack(1, true, "hil-monitor/panel/alice"));  // too late: nothing more
  EXPECT_EQ(out_.sent.size(), 1u);
}

TEST_F(PanelBridgeTest, AnUnauthorisedCommandIsRefusedAndNothingIsSent) {
  Serve({{"c1", "", kStart}}, seconds(1));
  EXPECT_TRUE(commands_.empty());
  ASSERT_EQ(out_.sent.size(), 1u);
  EXPECT_EQ(out_.sent[0].second["stage"], "panel");
  EXPECT_EQ(out_.sent[0].second["reason"], "not authorised: enter an operator's token (viewers watch only)");
}

// Each operator's commands carry their name: in the issuer hil-master and the run's summary
// see, in the command log the panel shows, and the answer goes back to their own browser.
TEST_F(PanelBridgeTest, EachCommandNamesItsOperator) {
  Serve({{"c1", "alice", kStart}, {"c2", "bob", R"({"type":"command","request_id":"r2","kind":"emergency_stop"})"}},
        seconds(1));
  ASSERT_EQ(commands_.size(), 2u);
  EXPECT_STREQ(commands_[0].issuer, "hil-monitor/panel/alice");
  EXPECT_STREQ(commands_[1].issuer, "hil-monitor/panel/bob");
  EXPECT_EQ(commands_[1].kind, hil_COMMAND_EMERGENCY_STOP);
  const json log = out_.retained["commands"]["commands"];
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log[0]["issuer"], "hil-monitor/panel/alice");
  EXPECT_EQ(log[1]["issuer"], "hil-monitor/panel/bob");
  bridge_.TakeAck(Ack(2, true, "hil-monitor/panel/bob"));
  ASSERT_EQ(out_.sent.size(), 1u);
  EXPECT_EQ(out_.sent[0].first, "c2");
  EXPECT_EQ(out_.sent[0].second["request_id"], "r2");
  // A viewer's command, well formed, is refused and reaches nobody.
  Serve({{"c3", "", R"({"type":"command","request_id":"r3","kind":"emergency_stop"})"}}, seconds(1));
  EXPECT_EQ(commands_.size(), 2u);
  ASSERT_EQ(out_.sent.size(), 2u);
  EXPECT_EQ(out_.sent[1].first, "c3");
  EXPECT_EQ(out_.sent[1].second["accepted"], false);
}

TEST_F(PanelBridgeTest, ACommandOutOfTheLimitsIsRefusedByThePanelAndLogged) {
  Serve({{"c1", "alice",
          R"({"type":"command","request_id":"r9","kind":"start","target_depth_m":60,"speed_m_per_min":3.0})"}},
        seconds(1));
  EXPECT_TRUE(commands_.empty());
  ASSERT_EQ(out_.sent.size(), 1u);
  EXPECT_EQ(out_.sent[0].second["request_id"], "r9");
  EXPECT_EQ(out_.sent[0].second["accepted"], false);
  EXPECT_EQ(out_.sent[0].second["stage"], "panel");
  ASSERT_EQ(out_.retained.count("commands"), 1u);
}

TEST_F(PanelBridgeTest, AMessageThatIsNotACommandIsAnsweredWithAnError) {
  Serve({{"c1", "alice", "not json"}}, seconds(1));
  ASSERT_EQ(out_.sent.size(), 1u);
  EXPECT_EQ(out_.sent[0].second["type"], "error");
  Serve({{"c1", "alice", R"({"type":"auth","token":"x"})"}}, seconds(1));  // the server's to answer
  EXPECT_EQ(out_.sent.size(), 1u);
}

TEST_F(PanelBridgeTest, AlarmsAreShownAndAcknowledgedOnceByAnOperator) {
  hil_Alarm a{};
  a.sample_time_ns = 3'000'000'000;
  a.code = 50;
  a.severity = hil_SEVERITY_CRITICAL;
  std::strncpy(a.source, "hil-monitor", sizeof a.source - 1);
  std::strncpy(a.text, "node x stopped", sizeof a.text - 1);
  bridge_.SetTimeOrigin(1'000'000'000);
  bridge_.TakeAlarm(a);
  ASSERT_EQ(out_.retained["alarms"]["alarms"].size(), 1u);
  Serve({{"c1", "", R"({"type":"ack_alarm","request_id":"a","id":1})"}}, seconds(1));
  ASSERT_EQ(out_.sent.size(), 1u);
  EXPECT_EQ(out_.sent[0].second["ok"], false);
  Serve({{"c1", "alice", R"({"type":"ack_alarm","request_id":"a","id":1})"}}, seconds(1));
  ASSERT_EQ(out_.sent.size(), 2u);
  EXPECT_EQ(out_.sent[1].second["ok"], true);
  EXPECT_EQ(out_.retained["alarms"]["alarms"][0]["acknowledged_by"], "hil-monitor/panel/alice");
  Serve({{"c1", "alice", R"({"type":"ack_alarm","request_id":"a","id":1})"}}, seconds(1));
  EXPECT_EQ(out_.sent[2].second["ok"], false);
}

TEST_F(PanelBridgeTest, TheLiveViewIsDueOncePerUpdatePeriodOrAtOnceWhenAsked) {
  EXPECT_TRUE(bridge_.SnapshotDue(seconds(1)));
  EXPECT_EQ(bridge_.next_snapshot(), seconds(1) + milliseconds(50));
  EXPECT_FALSE(bridge_.SnapshotDue(seconds(1) + milliseconds(49)));
  EXPECT_TRUE(bridge_.SnapshotDue(seconds(1) + milliseconds(50)));
  bridge_.ShowSoon();
  EXPECT_TRUE(bridge_.SnapshotDue(seconds(1) + milliseconds(51)));
}

TEST(PanelInbox, HoldsAtMostItsCapacityAcrossThreadsAndEmptiesOnTake) {
  PanelInbox inbox;
  std::thread t([&] {
    for (std::size_t i = 0; i < PanelInbox::kMax; ++i) EXPECT_TRUE(inbox.Post("c", "alice", std::to_string(i)));
  });
  t.join();
  EXPECT_FALSE(inbox.Post("c", "alice", "one too many"));
  const auto all = inbox.TakeAll();
  ASSERT_EQ(all.size(), PanelInbox::kMax);
  EXPECT_EQ(all.front().text, "0");
  EXPECT_TRUE(inbox.TakeAll().empty());
  EXPECT_TRUE(inbox.Post("c", "", "again"));
}

// Viewers' messages cannot fill the inbox: the last places are an operator's.
TEST(PanelInbox, KeepsRoomForOperatorsWhenViewersFillIt) {
  PanelInbox inbox;
  std::size_t viewers = 0;
  while (inbox.Post("v", "", "hold")) ++viewers;
  EXPECT_EQ(viewers, PanelInbox::kMaxViewerMessages);
  EXPECT_TRUE(inbox.Post("c", "alice", "emergency_stop"));
  const auto all = inbox.TakeAll();
  ASSERT_EQ(all.size(), PanelInbox::kMaxViewerMessages + 1);
  EXPECT_EQ(all.back().operator_name, "alice");
  EXPECT_EQ(all.back().text, "emergency_stop");
}

TEST(PanelHello, CarriesTheLimitsAndTheAttitudeLimitsInDegrees) {
  config::DivePlannerParams planner;
  planner.safe_heel_rad = 1.5 * 3.14159265358979323846 / 180.0;
  const json j = json::parse(PanelHelloJson("default", "lockstep", 20.0, web::PanelLimits{}, planner));
  EXPECT_EQ(j["scenario"], "default");
  EXPECT_EQ(j["mode"], "lockstep");
  EXPECT_EQ(j["update_hz"], 20.0);
  EXPECT_EQ(j["panel_limits"]["max_depth_m"], 100.0);
  EXPECT_EQ(j["attitude_limits_deg"]["safe_heel"], 1.5);
}

}  // namespace
}  // namespace hil::rig
