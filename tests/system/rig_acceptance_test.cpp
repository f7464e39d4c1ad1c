// The distributed rig's acceptance checks over two lockstep runs of the default scenario on the full rig
// (fixture rig_default in tests/system/rig.cmake): the run passes with every node a process,
// the summary carries the `hil-rig dive` keys, and two runs give identical outputs apart from
// the wall-clock fields.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>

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
  for (const char* k : {"from_m",
                        "to_m",
                        "speed_m_per_min",
                        "depth_error_m",
                        "velocity_error_m_per_min",
                        "velocity_error_pct",
                        "alpha_deg",
                        "beta_deg",
                        "final_depth_error_m",
                        "requirements",
                        "sim_time_s",
                        "wall_time_s",
                        "scenario",
                        "mode",
                        "passed",
                        "failing",
                        "outcome",
                        "errors",
                        "tags",
                        "expected",
                        "seed",
                        "version",
                        "commit",
                        "params_sha256",
                        "scenario_sha256",
                        "hostname"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["outcome"], "passed");
  EXPECT_TRUE(j["errors"].empty()) << j["errors"].dump();
  EXPECT_EQ(j["seed"], 1);
  EXPECT_EQ(j["params_sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(j["wall"]["started_at"].get<std::string>().size(), 19u) << j["wall"].dump();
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

// One wiring of the control loop: the nodes (every layer its own process, on DDS and CAN) and
// the in-process loop of `hil-rig dive` step the same loop objects (control::DivingController,
// control::WinchSpeedLoop), so the default dive comes out the same both ways, up to what only
// the rig has: the CAN frames' resolution and layer 3's one-period lag behind layer 2. In the
// ideal world that is all; in the lake both draw the same noise (same seed, same sampling), but
// the CAN frame quantises the noisy speed and the lag shifts what the noise meets, so the cruise
// speed error, which the heave oscillation dominates, agrees only to half a percentage point.
void ExpectAgree(const std::string& rig_run, const std::string& dive_run, double speed_pp) {
  const Json rig = Load(rig_run);
  const char* dir = std::getenv("HIL_RIG_RUNS");
  std::ifstream f(std::string(dir ? dir : ".") + "/" + dive_run + "/dive.json");
  ASSERT_TRUE(f.good()) << "no dive.json of " << dive_run;
  Json dive;
  f >> dive;
  const auto d = [](const Json& j) { return j["final_depth_error_m"].get<double>(); };
  EXPECT_NEAR(d(rig), d(dive), 0.01) << "final depth error, m";
  const auto v = [](const Json& j) { return j["velocity_error_pct"]["avg"].get<double>(); };
  EXPECT_NEAR(v(rig), v(dive), speed_pp) << "cruise-average speed error, percentage points";
  for (const char* a : {"alpha_deg", "beta_deg"})
    EXPECT_NEAR(rig[a]["max"].get<double>(), dive[a]["max"].get<double>(), 0.01) << "largest " << a;
  std::printf(
      "%s: final depth error %.4f / %.4f m, speed error %.4f / %.4f %%, heel %.4f / %.4f deg, trim %.4f / %.4f deg "
      "(rig / in-process)\n",
      rig_run.c_str(), d(rig), d(dive), v(rig), v(dive), rig["alpha_deg"]["max"].get<double>(),
      dive["alpha_deg"]["max"].get<double>(), rig["beta_deg"]["max"].get<double>(),
      dive["beta_deg"]["max"].get<double>());
}

TEST(RigDefaultScenario, TheFullRigAndTheInProcessLoopAgree) {
  ExpectAgree("default-ideal", "dive-ideal", 0.1);
  ExpectAgree("default-1", "dive-default", 0.5);
}

// The controllers' model is params.yaml's platform; the plant's anchor 1 lies 0.5 m off and its
// net buoyancy is 5 % higher (tests/system/scenarios/model_mismatch.yaml), in the ideal world.
// The dive passes, and the mismatch shows: an ideal, matched plant never heels (the symmetric
// plant of the unit tests), this one does.
TEST(RigModelMismatch, PassesOnAPlantThatIsNotTheControllersModel) {
  const Json j = Load("model-mismatch");
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["scenario"], "model-mismatch");
  EXPECT_TRUE(j["passed"].get<bool>()) << j["failing"].dump();
  EXPECT_LT(j["final_depth_error_m"].get<double>(), 0.5);
  EXPECT_GT(j["alpha_deg"]["max"].get<double>(), 1e-3) << "the plant heels: the anchor is off";
}

std::string Slurp(const std::string& run, const std::string& file) {
  const char* dir = std::getenv("HIL_RIG_RUNS");
  std::ifstream f(std::string(dir ? dir : ".") + "/" + run + "/" + file, std::ios::binary);
  EXPECT_TRUE(f.good()) << "no " << file << " in run " << run;
  std::ostringstream o;
  o << f.rdbuf();
  return o.str();
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// A can.log line's stamp in microseconds since 1970, and the rest of the line.
std::pair<std::int64_t, std::string> CanLine(const std::string& line) {
  const std::size_t dot = line.find('.'), close = line.find(')');
  if (line.empty() || line[0] != '(' || dot == std::string::npos || close == std::string::npos || close < dot)
    return {-1, line};
  return {std::stoll(line.substr(1, dot - 1)) * 1'000'000 + std::stoll(line.substr(dot + 1, close - dot - 1)),
          line.substr(close + 1)};
}

// The run's wall-clock start (summary.json), in microseconds since 1970: the CAN log's time 0.
std::int64_t StartUs(const std::string& run) { return Load(run)["wall"]["start_unix_ns"].get<std::int64_t>() / 1000; }

// Every run leaves a self-contained HTML report with its five figures (also as PNG
// files), the time series behind them, a candump log of the CAN bus and an MCAP recording.
TEST(RigDefaultScenario, LeavesReportSeriesCanLogAndRecording) {
  const std::string html = Slurp("default-1", "report.html");
  EXPECT_EQ(Count(html, "data:image/png;base64,"), 5u);
  EXPECT_NE(html.find("final_depth_error_m"), std::string::npos);
  EXPECT_EQ(Count(html, "src=\"http"), 0u) << "the report must not load anything";
  for (const char* png : {"depth.png", "speed_error.png", "attitude.png", "winch_speeds.png", "sync_errors.png"})
    EXPECT_EQ(Slurp("default-1", png).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << png;
  const std::string series = Slurp("default-1", "series.csv");
  EXPECT_EQ(series.rfind("t_s,depth_m,planned_depth_m,true_depth_m,heel_deg,trim_deg,instr1_m_per_min", 0), 0u);
  EXPECT_EQ(Count(series, "\n"), 13801u + 1u) << "a header and one row per 0.1 s of the 1380 s";
  const std::string can = Slurp("default-1", "can.log");
  // Stamped with the run's wall-clock start plus simulated time: the first frames at time 0.
  EXPECT_EQ(CanLine(can.substr(0, can.find('\n'))).first, StartUs("default-1")) << can.substr(0, 80);
  EXPECT_GT(Count(can, " vcan0 "), 1380u * 200u * 16u) << "8 TPDO1s and 8 RPDO1s every 5 ms at least";
  EXPECT_GT(Slurp("default-1", "recording.mcap").size(), 1000000u);
}

// The series is made of samples at their own simulated times, so it is the same in every run.
TEST(RigDefaultScenario, TwoRunsGiveTheSameSeries) {
  const std::string a = Slurp("default-1", "series.csv"), b = Slurp("default-2", "series.csv");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "series.csv differs between two runs of the same scenario";
}

// The CAN log is stamped with the run's wall-clock start plus simulated time, so less the start
// it too is the same in every run, frame for frame. (It once was not: the drives' boot-up
// messages reached the speed controller or not depending on which process had started first.)
TEST(RigDefaultScenario, TwoRunsGiveTheSameCanLog) {
  const char* dir = std::getenv("HIL_RIG_RUNS");
  ASSERT_NE(dir, nullptr);
  std::ifstream a(std::string(dir) + "/default-1/can.log"), b(std::string(dir) + "/default-2/can.log");
  ASSERT_TRUE(a.good() && b.good());
  const std::int64_t start_a = StartUs("default-1"), start_b = StartUs("default-2");
  std::string la, lb;
  std::size_t line = 0;
  for (;;) {
    const bool ga = static_cast<bool>(std::getline(a, la)), gb = static_cast<bool>(std::getline(b, lb));
    if (!ga || !gb) {
      EXPECT_EQ(ga, gb) << "one can.log ends at line " << line;
      break;
    }
    ++line;
    const auto [ta, ra] = CanLine(la);
    const auto [tb, rb] = CanLine(lb);
    ASSERT_TRUE(ta >= 0 && tb >= 0) << "not a candump -l line: " << la << " / " << lb;
    ASSERT_EQ(ta - start_a, tb - start_b) << "can.log's times differ at line " << line << ": " << la << " / " << lb;
    ASSERT_EQ(ra, rb) << "can.log differs at line " << line;
  }
  EXPECT_GT(line, 1380u * 200u * 16u);
}

TEST(RigDefaultScenario, TwoRunsAreIdenticalApartFromWallClockFields) {
  Json a = Load("default-1"), b = Load("default-2");
  ASSERT_TRUE(a.is_object() && b.is_object());
  for (Json* j : {&a, &b}) {
    j->erase("wall_time_s");
    j->erase("wall");
    // A CAN port is named by its bus URI, whose UDP ports hil-rig picks free for each run.
    for (auto& [node, ports] : (*j)["inputs"].items())
      for (Json& port : ports) {
        const std::string name = port.value("port", "");
        if (name.rfind("can udp://", 0) == 0) port["port"] = "can udp";
      }
  }
  EXPECT_EQ(a.dump(2), b.dump(2));
}

}  // namespace
