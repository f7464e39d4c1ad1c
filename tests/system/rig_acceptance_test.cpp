// Issue 4's acceptance lines over two lockstep runs of the default scenario on the full rig
// (fixture rig_default in tests/system/rig.cmake): the run passes with every node a process,
// the summary carries the `hil-rig dive` keys, and two runs give identical outputs apart from
// the wall-clock fields.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace {

using Json = nlohmann::json;

Json Load(const std::string& run) {
  const char* dir = std::getenv("HIL_RIG_RUNS");
  EXPECT_NE(dir, nullptr) << "HIL_RIG_RUNS is not set";
  std::ifstream f(std::string(dir ? dir : ".") + "/" + run + "/summary.json");
  EXPECT_TRUE(f.good()) << "no summary.json of run " << run;
  Json j;
  if (f) f >> j;
  return j;
}

TEST(RigDefaultScenario, PassesInLockstepWithEveryNodeAProcess) {
  const Json j = Load("default-1");
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["scenario"], "default");
  EXPECT_EQ(j["mode"], "lockstep");
  EXPECT_TRUE(j["passed"].get<bool>()) << j["failing"].dump();
  EXPECT_TRUE(j["failing"].empty()) << j["failing"].dump();
  for (const auto& c : j["criteria"]) {
    EXPECT_TRUE(c["evaluated"].get<bool>()) << c.dump();
    EXPECT_TRUE(c["passed"].get<bool>()) << c.dump();
  }
  EXPECT_DOUBLE_EQ(j["sim_time_s"].get<double>(), 1380.0);
  const Json& nodes = j["wall"]["nodes"];
  for (const char* n : {"hil-simulator", "hil-master", "hil-speed-controller", "hil-monitor"}) {
    ASSERT_TRUE(nodes.contains(n)) << n;
    EXPECT_EQ(nodes[n]["exit"], "exit code 0") << n << " did not stop cleanly";
    EXPECT_GT(nodes[n]["peak_rss_bytes"].get<double>(), 0.0) << n;
  }
}

TEST(RigDefaultScenario, SummaryHasTheDiveKeysAndSectionIIEVerdict) {
  const Json j = Load("default-1");
  for (const char* k : {"from_m", "to_m", "speed_m_per_min", "depth_error_m", "velocity_error_m_per_min",
                        "velocity_error_pct", "alpha_deg", "beta_deg", "final_depth_error_m", "requirements",
                        "sim_time_s", "wall_time_s", "scenario", "mode", "passed", "failing"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_DOUBLE_EQ(j["from_m"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(j["to_m"].get<double>(), 40.0);
  EXPECT_LT(j["final_depth_error_m"].get<double>(), 0.5);
  EXPECT_LT(j["velocity_error_pct"]["avg"].get<double>(), 5.0);
  EXPECT_LE(j["alpha_deg"]["max"].get<double>(), 3.0);
  EXPECT_LE(j["beta_deg"]["max"].get<double>(), 2.0);
  EXPECT_TRUE(j["requirements"]["depth"].get<bool>());
  EXPECT_TRUE(j["requirements"]["speed"].get<bool>());
  EXPECT_TRUE(j["requirements"]["attitude"].get<bool>());
  EXPECT_GT(j["velocity_error_pct"]["max"].get<double>(), 0.0) << "no cruise-phase samples";
}

TEST(RigDefaultScenario, TwoRunsAreIdenticalApartFromWallClockFields) {
  Json a = Load("default-1"), b = Load("default-2");
  ASSERT_TRUE(a.is_object() && b.is_object());
  for (Json* j : {&a, &b}) {
    j->erase("wall_time_s");
    j->erase("wall");
  }
  EXPECT_EQ(a.dump(2), b.dump(2));
}

}  // namespace
