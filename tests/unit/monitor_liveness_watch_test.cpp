// Unit tests of rig/monitor/liveness_watch: the nodes' health by simulated and wall-clock time,
// nodes reported stopped once, back again, and loop overruns.
#include "rig/monitor/liveness_watch.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

namespace hil::rig {
namespace {

using std::chrono::milliseconds;
using std::chrono::nanoseconds;
using std::chrono::seconds;

hil_NodeHealth Health(const char* name, std::int64_t t_ns, std::uint64_t overruns = 0) {
  hil_NodeHealth h{};
  std::strncpy(h.node_name, name, sizeof h.node_name - 1);
  h.sample_time_ns = t_ns;
  h.overruns = overruns;
  return h;
}

constexpr std::int64_t kS = 1'000'000'000;

TEST(LivenessWatch, AFirstHealthIsNewsAndRaisesNothing) {
  LivenessWatch w("hil-monitor", 3.0, false);
  const auto news = w.Take(Health("hil-master", 0, 5), seconds(1));
  EXPECT_TRUE(news.first);
  EXPECT_FALSE(news.back);
  EXPECT_FALSE(news.alarm);  // overruns before the first health are not the monitor's to report
  ASSERT_EQ(w.nodes().count("hil-master"), 1u);
  EXPECT_TRUE(w.nodes().at("hil-master").seen);
  EXPECT_FALSE(w.Take(Health("hil-master", kS, 5), seconds(2)).first);
}

TEST(LivenessWatch, RealTimeANodeSilentPastTheTimeoutOfWallClockIsReportedOnce) {
  LivenessWatch w("hil-monitor", 3.0, false);
  w.Take(Health("hil-simulator", 0), seconds(10));
  EXPECT_TRUE(w.Check(seconds(13), 0).empty());  // exactly the timeout: not yet
  const auto alarms = w.Check(seconds(13) + milliseconds(1), 0);
  ASSERT_EQ(alarms.size(), 1u);
  EXPECT_EQ(alarms[0].code, 50u);
  EXPECT_EQ(alarms[0].severity, hil_SEVERITY_CRITICAL);
  EXPECT_EQ(alarms[0].text, "node hil-simulator stopped: no health for 3.0 s of wall-clock time");
  EXPECT_TRUE(w.nodes().at("hil-simulator").lost);
  EXPECT_TRUE(w.Check(seconds(60), 0).empty());  // once
}

TEST(LivenessWatch, LockstepJudgesBySimulatedTimeAndAStandingRigLosesNoOne) {
  LivenessWatch w("hil-monitor", 3.0, true);
  w.Take(Health("hil-speed-controller", 2 * kS), seconds(1));
  // An hour of wall-clock time with the rig at 4 s of simulated time: nobody stopped.
  EXPECT_TRUE(w.Check(seconds(3600), 4 * kS).empty());
  const auto alarms = w.Check(seconds(3601), 5 * kS + 1);
  ASSERT_EQ(alarms.size(), 1u);
  EXPECT_EQ(alarms[0].text, "node hil-speed-controller stopped: no health for 3.0 s of simulated time");
}

TEST(LivenessWatch, ItsOwnHealthIsNeverJudged) {
  LivenessWatch w("hil-monitor", 0.5, false);
  w.Take(Health("hil-monitor", 0), seconds(0));
  EXPECT_TRUE(w.Check(seconds(100), 0).empty());
  EXPECT_FALSE(w.nodes().at("hil-monitor").lost);
}

TEST(LivenessWatch, ANodeThatComesBackIsNewsAndCanBeReportedAgain) {
  LivenessWatch w("hil-monitor", 1.0, false);
  w.Take(Health("hil-master", 0), seconds(0));
  ASSERT_EQ(w.Check(seconds(2), 0).size(), 1u);
  const auto news = w.Take(Health("hil-master", 2 * kS), seconds(3));
  EXPECT_TRUE(news.back);
  EXPECT_FALSE(news.first);
  EXPECT_FALSE(w.nodes().at("hil-master").lost);
  EXPECT_TRUE(w.Check(seconds(4), 0).empty());
  EXPECT_EQ(w.Check(seconds(5), 0).size(), 1u);
}

TEST(LivenessWatch, OverrunsThatGoUpRaiseAWarningWithTheIncreaseAndTotal) {
  LivenessWatch w("hil-monitor", 3.0, false);
  w.Take(Health("hil-speed-controller", 0, 2), seconds(0));
  EXPECT_FALSE(w.Take(Health("hil-speed-controller", kS, 2), seconds(1)).alarm);
  const auto news = w.Take(Health("hil-speed-controller", 2 * kS, 7), seconds(2));
  ASSERT_TRUE(news.alarm);
  EXPECT_EQ(news.alarm->code, 51u);
  EXPECT_EQ(news.alarm->severity, hil_SEVERITY_WARNING);
  EXPECT_EQ(news.alarm->text, "hil-speed-controller overran its loop 5 times (total 7)");
  EXPECT_EQ(w.nodes().at("hil-speed-controller").overruns, 7u);
}

TEST(LivenessWatch, TheTimeoutIsPrintedAsGiven) {
  LivenessWatch w("hil-monitor", 0.55, false);
  w.Take(Health("n", 0), nanoseconds(0));
  const auto alarms = w.Check(seconds(1), 0);
  ASSERT_EQ(alarms.size(), 1u);
  char expected[128];
  std::snprintf(expected, sizeof expected, "node n stopped: no health for %.1f s of wall-clock time", 0.55);
  EXPECT_EQ(alarms[0].text, expected);
}

}  // namespace
}  // namespace hil::rig
