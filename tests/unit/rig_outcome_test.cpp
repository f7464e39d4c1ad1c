// Unit tests of rig/launch/outcome: a run's outcome, its JUnit suite from its summary.json, the
// selection of a folder's scenarios (filters, tags, shards) and the fault coverage.
#include "rig/launch/outcome.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

namespace hil::rig {
namespace {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::path(HIL_RIG_UNIT_TMP) / "outcome" / name;
  fs::remove_all(dir);
  fs::create_directories(dir / "logs");
  return dir;
}

void Write(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

Json Criterion(const std::string& name, double value, double limit, bool passed, bool evaluated = true) {
  return {{"name", name}, {"value", value}, {"limit", limit}, {"evaluated", evaluated}, {"passed", passed}};
}

Json Summary(const std::string& outcome, bool heel_passed, bool expected_fail = false) {
  return {{"scenario", "lake-dive"},
          {"scenario_file", "rig/scenarios/lake_dive_1.yaml"},
          {"mode", "lockstep"},
          {"outcome", outcome},
          {"errors", Json::array()},
          {"tags", {"lake", "dive"}},
          {"expected", {{"fail", expected_fail}, {"reason", expected_fail ? "heel overshoot, see docs" : ""}}},
          {"seed", 7},
          {"version", "0.1.0"},
          {"commit", "0123456789ab"},
          {"params_sha256", std::string(64, 'a')},
          {"wall", {{"started_at", "1970-01-02T03:04:05"}}},
          {"hostname", "bench-1"},
          {"sim_time_s", 360.0},
          {"wall_time_s", 12.5},
          {"criteria",
           {Criterion("final_depth_error_m", 0.0125, 0.5, true), Criterion("heel_max_deg", 3.5, 3.0, heel_passed)}}};
}

const JUnitCase& CaseNamed(const JUnitSuite& s, const std::string& name) {
  for (const JUnitCase& c : s.cases)
    if (c.name == name) return c;
  ADD_FAILURE() << "no case " << name;
  return s.cases.front();
}

std::string Property(const JUnitSuite& s, const std::string& name) {
  for (const auto& [k, v] : s.properties)
    if (k == name) return v;
  return "<none>";
}

TEST(Outcome, ErrorsComeFirstThenTheCriteriaAgainstTheExpectation) {
  EXPECT_EQ(DecideOutcome(true, false, false), Outcome::kPassed);
  EXPECT_EQ(DecideOutcome(false, false, false), Outcome::kFailed);
  EXPECT_EQ(DecideOutcome(false, false, true), Outcome::kExpectedFailure);
  EXPECT_EQ(DecideOutcome(true, false, true), Outcome::kUnexpectedPass);
  // An expectation of failure does not cover a run that could not be judged.
  EXPECT_EQ(DecideOutcome(false, true, true), Outcome::kError);
  EXPECT_EQ(DecideOutcome(true, true, false), Outcome::kError);
}

TEST(Outcome, NamesRoundTripAndOnlyPassesExpectedFailuresAndSkipsAreGreen) {
  for (Outcome o : {Outcome::kPassed, Outcome::kFailed, Outcome::kError, Outcome::kExpectedFailure,
                    Outcome::kUnexpectedPass, Outcome::kSkipped})
    EXPECT_EQ(ParseOutcome(OutcomeName(o)), o) << OutcomeName(o);
  EXPECT_FALSE(ParseOutcome("Passed"));
  EXPECT_FALSE(ParseOutcome(""));
  EXPECT_TRUE(OutcomeIsGreen(Outcome::kPassed));
  EXPECT_TRUE(OutcomeIsGreen(Outcome::kExpectedFailure));
  EXPECT_TRUE(OutcomeIsGreen(Outcome::kSkipped));
  EXPECT_FALSE(OutcomeIsGreen(Outcome::kFailed));
  EXPECT_FALSE(OutcomeIsGreen(Outcome::kError));
  EXPECT_FALSE(OutcomeIsGreen(Outcome::kUnexpectedPass));
}

TEST(ScenarioSuite, AFailedCriterionIsAFailureWithItsMeasuredValue) {
  const fs::path dir = TempDir("failed");
  Write(dir / "report.html", "<html/>");
  Write(dir / "logs" / "hil-master.log", "line 1\nlast master line\n");
  const JUnitSuite s = ScenarioSuite("lake_dive_1", Summary("failed", false), dir, dir.parent_path());
  EXPECT_EQ(s.name, "lake_dive_1");
  EXPECT_EQ(s.timestamp, "1970-01-02T03:04:05");
  EXPECT_EQ(s.hostname, "bench-1");
  EXPECT_DOUBLE_EQ(s.time_s, 12.5);
  EXPECT_EQ(Property(s, "seed"), "7");
  EXPECT_EQ(Property(s, "mode"), "lockstep");
  EXPECT_EQ(Property(s, "version"), "0.1.0");
  EXPECT_EQ(Property(s, "commit"), "0123456789ab");
  EXPECT_EQ(Property(s, "params_sha256"), std::string(64, 'a'));
  EXPECT_EQ(Property(s, "tags"), "lake,dive");
  EXPECT_EQ(Property(s, "report"), "failed/report.html");  // relative to the JUnit file's folder
  EXPECT_EQ(Property(s, "recording"), "<none>");           // there is none
  ASSERT_EQ(s.cases.size(), 3u);
  const JUnitCase& heel = CaseNamed(s, "heel_max_deg");
  EXPECT_EQ(heel.result, JUnitResult::kFailure);
  EXPECT_EQ(heel.type, "criterion");
  EXPECT_EQ(heel.message, "value 3.5 against limit 3");
  EXPECT_EQ(heel.system_out, "value 3.5, limit 3\n");
  EXPECT_EQ(CaseNamed(s, "final_depth_error_m").result, JUnitResult::kPassed);
  EXPECT_EQ(CaseNamed(s, "final_depth_error_m").system_out, "value 0.0125, limit 0.5\n");
  EXPECT_EQ(CaseNamed(s, "run").result, JUnitResult::kPassed);
  // A failed suite's output has the logs' tails.
  EXPECT_NE(s.system_out.find("--- logs/hil-master.log (last 20 lines)\nline 1\nlast master line\n"), std::string::npos)
      << s.system_out;
  EXPECT_NE(s.system_out.find("report: failed/report.html"), std::string::npos);
}

TEST(ScenarioSuite, APassedRunHasNoLogTails) {
  const fs::path dir = TempDir("passed");
  Write(dir / "logs" / "hil-master.log", "quiet\n");
  const JUnitSuite s = ScenarioSuite("lake_dive_1", Summary("passed", true), dir, dir);
  for (const JUnitCase& c : s.cases) EXPECT_EQ(c.result, JUnitResult::kPassed) << c.name;
  EXPECT_EQ(s.system_out.find("quiet"), std::string::npos) << s.system_out;
}

TEST(ScenarioSuite, AnExpectedFailureIsSkippedWithItsReason) {
  const fs::path dir = TempDir("xfail");
  const JUnitSuite s = ScenarioSuite("x", Summary("expected_failure", false, true), dir, dir);
  EXPECT_EQ(Property(s, "expected"), "fail: heel overshoot, see docs");
  const JUnitCase& heel = CaseNamed(s, "heel_max_deg");
  EXPECT_EQ(heel.result, JUnitResult::kSkipped);
  EXPECT_EQ(heel.message, "expected failure (heel overshoot, see docs): value 3.5 against limit 3");
  EXPECT_EQ(CaseNamed(s, "run").result, JUnitResult::kSkipped);
  EXPECT_EQ(CaseNamed(s, "run").message, "expected failure: heel overshoot, see docs");
}

TEST(ScenarioSuite, AnUnexpectedPassIsAFailureOfTheRun) {
  const fs::path dir = TempDir("xpass");
  const JUnitSuite s = ScenarioSuite("x", Summary("unexpected_pass", true, true), dir, dir);
  const JUnitCase& run = CaseNamed(s, "run");
  EXPECT_EQ(run.result, JUnitResult::kFailure);
  EXPECT_EQ(run.type, "unexpected_pass");
  EXPECT_EQ(run.message, "expected to fail (heel overshoot, see docs), but every criterion passed");
}

TEST(ScenarioSuite, RunErrorsAreAnErrorWithTheLogsTails) {
  const fs::path dir = TempDir("error");
  Write(dir / "hil-rig.log", "hil-rig: a node died\n");
  Json sum = Summary("error", true);
  sum["errors"] = {"hil-master refused 'start': not ready", "a node died"};
  const JUnitSuite s = ScenarioSuite("x", sum, dir, dir);
  const JUnitCase& run = CaseNamed(s, "run");
  EXPECT_EQ(run.result, JUnitResult::kError);
  EXPECT_EQ(run.message, "hil-master refused 'start': not ready; a node died");
  EXPECT_NE(run.detail.find("--- hil-rig.log (last 20 lines)\nhil-rig: a node died\n"), std::string::npos)
      << run.detail;
}

TEST(ScenarioSuite, AMalformedSummaryIsAnErrorNotACrash) {
  const fs::path dir = TempDir("malformed");
  for (const Json& bad : {Json(nullptr), Json::array(), Json{{"outcome", 3}, {"criteria", "none"}},
                          Json{{"criteria", {{{"name", 1}}}}}}) {
    const JUnitSuite s = ScenarioSuite("x", bad, dir, dir);
    EXPECT_EQ(CaseNamed(s, "run").result, JUnitResult::kError) << bad.dump();
  }
}

TEST(NotRunSuite, SkippedOrAnError) {
  const fs::path dir = TempDir("notrun");
  Write(dir / "hil-rig.log", "hil-rig: no DDS domain\n");
  const JUnitSuite skipped = NotRunSuite("b", Outcome::kSkipped, "not run: --fail-fast", dir);
  ASSERT_EQ(skipped.cases.size(), 1u);
  EXPECT_EQ(skipped.cases[0].result, JUnitResult::kSkipped);
  EXPECT_EQ(skipped.cases[0].message, "not run: --fail-fast");
  const JUnitSuite error = NotRunSuite("b", Outcome::kError, "timed out after 10 s", dir);
  EXPECT_EQ(error.cases[0].result, JUnitResult::kError);
  EXPECT_NE(error.system_out.find("no DDS domain"), std::string::npos);
}

TEST(LogTails, TheLastLinesOfEachLogInOrder) {
  const fs::path dir = TempDir("tails");
  std::string many;
  for (int i = 1; i <= 30; ++i) many += "line " + std::to_string(i) + "\n";
  Write(dir / "logs" / "b.log", many);
  Write(dir / "logs" / "a.log", "");
  Write(dir / "logs" / "ignored.txt", "not a log");
  const std::string t = LogTails(dir, 3);
  EXPECT_EQ(t, "--- logs/a.log (last 3 lines)\n(empty)\n--- logs/b.log (last 3 lines)\nline 28\nline 29\nline 30\n");
  EXPECT_EQ(LogTails(dir / "missing", 3), "");
}

TEST(Selection, FiltersAreGlobsTagsSelectAndExcludeTagsLeaveOut) {
  Selection s;
  EXPECT_TRUE(Matches(s, "anything", {}));
  s.filters = {"attitude_*", "default"};
  EXPECT_TRUE(Matches(s, "attitude_pn", {}));
  EXPECT_TRUE(Matches(s, "default", {}));
  EXPECT_FALSE(Matches(s, "lake_dive_1", {}));
  EXPECT_FALSE(Matches(s, "my_attitude_pn", {}));
  s.filters.clear();
  s.tags = {"fault", "slow"};
  EXPECT_TRUE(Matches(s, "x", {"dive", "slow"}));
  EXPECT_FALSE(Matches(s, "x", {"dive"}));
  EXPECT_FALSE(Matches(s, "x", {}));
  s.exclude_tags = {"realtime"};
  EXPECT_FALSE(Matches(s, "x", {"fault", "realtime"}));
  EXPECT_TRUE(Matches(s, "x", {"fault"}));
}

TEST(Selection, EveryScenarioIsInExactlyOneShard) {
  for (int n = 1; n <= 7; ++n)
    for (std::size_t count = 0; count <= 23; ++count) {
      std::vector<int> times(count, 0);
      std::vector<std::size_t> sizes;
      for (int i = 1; i <= n; ++i) {
        Selection s;
        s.shard_index = i;
        s.shard_count = n;
        std::size_t size = 0;
        for (std::size_t k = 0; k < count; ++k)
          if (InShard(s, k)) ++times[k], ++size;
        sizes.push_back(size);
      }
      for (std::size_t k = 0; k < count; ++k) EXPECT_EQ(times[k], 1) << k << " of " << count << " in " << n;
      // And the shards are balanced: sizes differ by at most one.
      EXPECT_LE(*std::max_element(sizes.begin(), sizes.end()) - *std::min_element(sizes.begin(), sizes.end()), 1u);
    }
}

TEST(Selection, ShardsParseAsIOverN) {
  EXPECT_EQ(ParseShard("1/1"), std::make_pair(1, 1));
  EXPECT_EQ(ParseShard("3/4"), std::make_pair(3, 4));
  EXPECT_EQ(ParseShard("1000/1000"), std::make_pair(1000, 1000));
  for (const char* bad : {"", "1", "/", "0/4", "5/4", "1/0", "-1/4", "1/4/2", " 1/4", "1/4 ", "a/b", "1/1001", "2/+4"})
    EXPECT_FALSE(ParseShard(bad)) << bad;
}

TEST(FaultCoverage, EachKindWithTheRunsThatHaveIt) {
  EXPECT_FALSE(ComputeFaultCoverage({}).any);
  EXPECT_FALSE(ComputeFaultCoverage({{"a", true, {}}}).any);
  const FaultCoverage c = ComputeFaultCoverage({{"a", true, {"sensor_bias"}}, {"b", false, {"sensor_bias"}}});
  EXPECT_TRUE(c.any);
  EXPECT_EQ(c.exercised, 1u);
  EXPECT_GT(c.kinds, 10u);
  EXPECT_EQ(c.table["sensor_bias"].dump(), R"([{"scenario":"a","passed":true},{"scenario":"b","passed":false}])");
  EXPECT_EQ(c.lines.front(), "fault coverage: 1 of " + std::to_string(c.kinds) + " kinds exercised");
  bool line = false;
  for (const std::string& l : c.lines)
    line |= l.find("sensor_bias") != std::string::npos && l.find("b (FAILED)") != std::string::npos;
  EXPECT_TRUE(line);
  EXPECT_EQ(FaultKinds(Json{{"faults", {{{"kind", "x"}}, {{"kind", "a"}}, {{"kind", "x"}}}}}),
            (std::vector<std::string>{"a", "x"}));
  EXPECT_TRUE(FaultKinds(Json{{"faults", "none"}}).empty());
}

}  // namespace
}  // namespace hil::rig
