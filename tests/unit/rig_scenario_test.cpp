// Unit tests of config/scenario: a scenario file with every key, the defaults, the built-in
// default scenario, and every kind of rejected input (unknown keys, missing keys, values out of
// range, wrong types, malformed YAML) with the ConfigError's key, value and one-line message.
#include "config/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "config/params_loader.hpp"

namespace hil::config {
namespace {

constexpr const char* kFile = "t.yaml";

// A scenario that sets every key the parser knows.
constexpr const char* kFull = R"(name: full
description: every key set
mode: realtime
seed: 42
duration_s: 2000
initial:
  depth_m: 12.5
  heel_deg: -1.5
  trim_deg: 0.75
mission:
  - {at_s: 0, command: start, target_depth_m: 40, speed_m_per_min: 1.5}
  - {at_s: 100, command: hold}
  - {at_s: 100, command: resume}
  - {at_s: 500, command: abort}
  - {at_s: 1999, command: emergency_stop}
uncertainties:
  - winch: T1
    lambda1: {regular: 1.5, sudden: -2.5, offset: 3}
    lambda2: {regular: 100, sudden: 2000, offset: -300000}
    sudden_start_s: 100
    sudden_duration_s: 20
    offset_start_s: 600
  - winch: M4
criteria:
  final_depth_error_m: 0.25
  speed_error_avg_pct: 7.5
  heel_max_deg: 4
  trim_max_deg: 2.5
  require_cruise: false
  no_critical_alarms: false
faults: []
)";

// The smallest valid scenario; tests append or replace lines of it.
std::string Minimal(const std::string& extra = "") {
  return "name: m\nduration_s: 100\ninitial: {depth_m: 10}\n"
         "mission:\n  - {at_s: 0, command: start, target_depth_m: 40, speed_m_per_min: 1.5}\n" +
         extra;
}

Criteria Defaults() { return DefaultCriteria(DefaultParams()); }

Scenario Parse(const std::string& text) { return ParseScenario(text, kFile, Defaults()); }

// The ConfigError that parsing `text` throws (fails the test if none is thrown).
ConfigError ErrorOf(const std::string& text) {
  try {
    Parse(text);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return ConfigError("", "", "", "no error", "");
}

// ---- good input ---------------------------------------------------------------------------

TEST(ScenarioParse, EveryKeyIsRead) {
  const Scenario s = Parse(kFull);
  EXPECT_EQ(s.name, "full");
  EXPECT_EQ(s.description, "every key set");
  EXPECT_EQ(s.mode, ScenarioMode::kRealTime);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_DOUBLE_EQ(s.duration_s, 2000.0);
  EXPECT_DOUBLE_EQ(s.initial_depth_m, 12.5);
  EXPECT_DOUBLE_EQ(s.initial_heel_deg, -1.5);
  EXPECT_DOUBLE_EQ(s.initial_trim_deg, 0.75);
  EXPECT_EQ(s.source, kFile);

  ASSERT_EQ(s.mission.size(), 5u);
  EXPECT_EQ(s.mission[0].kind, MissionStep::Kind::kStart);
  EXPECT_DOUBLE_EQ(s.mission[0].at_s, 0.0);
  EXPECT_DOUBLE_EQ(s.mission[0].target_depth_m, 40.0);
  EXPECT_DOUBLE_EQ(s.mission[0].speed_m_per_min, 1.5);
  EXPECT_EQ(s.mission[1].kind, MissionStep::Kind::kHold);
  EXPECT_DOUBLE_EQ(s.mission[1].at_s, 100.0);
  EXPECT_EQ(s.mission[2].kind, MissionStep::Kind::kResume);
  EXPECT_DOUBLE_EQ(s.mission[2].at_s, 100.0);  // equal times are in order
  EXPECT_EQ(s.mission[3].kind, MissionStep::Kind::kAbort);
  EXPECT_EQ(s.mission[4].kind, MissionStep::Kind::kEmergencyStop);
  EXPECT_DOUBLE_EQ(s.mission[4].at_s, 1999.0);

  ASSERT_EQ(s.uncertainties.size(), 2u);
  const WinchUncertainty& t1 = s.uncertainties[0];
  EXPECT_EQ(t1.winch, 0);
  EXPECT_DOUBLE_EQ(t1.lambda1.regular, 1.5);
  EXPECT_DOUBLE_EQ(t1.lambda1.sudden, -2.5);
  EXPECT_DOUBLE_EQ(t1.lambda1.offset, 3.0);
  EXPECT_DOUBLE_EQ(t1.lambda2.regular, 100.0);
  EXPECT_DOUBLE_EQ(t1.lambda2.sudden, 2000.0);
  EXPECT_DOUBLE_EQ(t1.lambda2.offset, -300000.0);
  EXPECT_DOUBLE_EQ(t1.sudden_start_s, 100.0);
  EXPECT_DOUBLE_EQ(t1.sudden_duration_s, 20.0);
  EXPECT_DOUBLE_EQ(t1.offset_start_s, 600.0);
  // A winch with nothing else given: no uncertainty, windows never start.
  const WinchUncertainty& m4 = s.uncertainties[1];
  EXPECT_EQ(m4.winch, 7);
  EXPECT_EQ(m4.lambda1.regular, 0.0);
  EXPECT_EQ(m4.lambda2.offset, 0.0);
  EXPECT_GE(m4.sudden_start_s, 1e29);
  EXPECT_EQ(m4.sudden_duration_s, 0.0);
  EXPECT_GE(m4.offset_start_s, 1e29);

  EXPECT_DOUBLE_EQ(s.criteria.final_depth_error_m, 0.25);
  EXPECT_DOUBLE_EQ(s.criteria.speed_error_avg_pct, 7.5);
  EXPECT_DOUBLE_EQ(s.criteria.heel_max_deg, 4.0);
  EXPECT_DOUBLE_EQ(s.criteria.trim_max_deg, 2.5);
  EXPECT_FALSE(s.criteria.require_cruise);
  EXPECT_FALSE(s.criteria.no_critical_alarms);
}

TEST(ScenarioParse, EveryWinchNameMapsToItsIndex) {
  const char* names[] = {"T1", "T2", "T3", "T4", "M1", "M2", "M3", "M4"};
  std::string un = "uncertainties:\n";
  for (const char* n : names) un += std::string("  - {winch: ") + n + "}\n";
  const Scenario s = Parse(Minimal(un));
  ASSERT_EQ(s.uncertainties.size(), 8u);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(s.uncertainties[i].winch, i) << names[i];
}

TEST(ScenarioParse, DefaultCriteriaAreSectionIIE) {
  const Criteria c = Defaults();
  EXPECT_NEAR(c.final_depth_error_m, 0.5, 1e-12);
  EXPECT_NEAR(c.speed_error_avg_pct, 5.0, 1e-12);
  EXPECT_NEAR(c.heel_max_deg, 3.0, 1e-4);  // params.yaml gives the limits in rad (6 digits)
  EXPECT_NEAR(c.trim_max_deg, 2.0, 1e-4);
  EXPECT_TRUE(c.require_cruise);
  EXPECT_TRUE(c.no_critical_alarms);
}

TEST(ScenarioParse, OmittedKeysTakeTheirDefaults) {
  const Scenario s = Parse(Minimal());
  EXPECT_EQ(s.description, "");
  EXPECT_EQ(s.mode, ScenarioMode::kLockstep);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.initial_heel_deg, 0.0);
  EXPECT_EQ(s.initial_trim_deg, 0.0);
  EXPECT_TRUE(s.uncertainties.empty());
  const Criteria d = Defaults();
  EXPECT_EQ(s.criteria.final_depth_error_m, d.final_depth_error_m);
  EXPECT_EQ(s.criteria.speed_error_avg_pct, d.speed_error_avg_pct);
  EXPECT_EQ(s.criteria.heel_max_deg, d.heel_max_deg);
  EXPECT_EQ(s.criteria.trim_max_deg, d.trim_max_deg);
  EXPECT_TRUE(s.criteria.require_cruise);
  EXPECT_TRUE(s.criteria.no_critical_alarms);
}

TEST(ScenarioParse, CriteriaNotGivenComeFromTheDefaultsArgument) {
  Criteria custom;
  custom.final_depth_error_m = 1.25;
  custom.speed_error_avg_pct = 9.0;
  custom.heel_max_deg = 6.0;
  custom.trim_max_deg = 7.0;
  custom.require_cruise = false;
  custom.no_critical_alarms = false;
  const Scenario s = ParseScenario(Minimal("criteria: {heel_max_deg: 1.5}\n"), kFile, custom);
  EXPECT_EQ(s.criteria.final_depth_error_m, 1.25);
  EXPECT_EQ(s.criteria.speed_error_avg_pct, 9.0);
  EXPECT_EQ(s.criteria.heel_max_deg, 1.5);  // given in the file
  EXPECT_EQ(s.criteria.trim_max_deg, 7.0);
  EXPECT_FALSE(s.criteria.require_cruise);
  EXPECT_FALSE(s.criteria.no_critical_alarms);
}

TEST(ScenarioParse, RangeBoundsAreInclusive) {
  const Scenario s = Parse(
      "name: b\nduration_s: 1\ninitial: {depth_m: 100, heel_deg: 5, trim_deg: -5}\n"
      "mission:\n  - {at_s: 1, command: start, target_depth_m: 1, speed_m_per_min: 3.5}\n");
  EXPECT_EQ(s.initial_depth_m, 100.0);
  EXPECT_EQ(s.initial_heel_deg, 5.0);
  EXPECT_EQ(s.initial_trim_deg, -5.0);
  EXPECT_EQ(s.mission[0].at_s, 1.0);
  EXPECT_EQ(s.mission[0].target_depth_m, 1.0);
  EXPECT_EQ(s.mission[0].speed_m_per_min, 3.5);
  EXPECT_NO_THROW(
      Parse("name: b\nduration_s: 86400\ninitial: {depth_m: 1}\n"
            "mission:\n  - {at_s: 86400, command: start, target_depth_m: 100, speed_m_per_min: 0.1}\n"));
}

TEST(ScenarioParse, NullFaultsAndUncertaintiesAreAccepted) {
  const Scenario s = Parse(Minimal("faults:\nuncertainties:\n"));
  EXPECT_TRUE(s.uncertainties.empty());
}

TEST(ScenarioParse, BuiltInDefaultScenarioParses) {
  const std::string text(DefaultScenarioYaml());
  ASSERT_FALSE(text.empty());
  const Scenario s = ParseScenario(text, "built-in default.yaml", Defaults());
  EXPECT_EQ(s.name, "default");
  EXPECT_EQ(s.mode, ScenarioMode::kLockstep);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.duration_s, 1380.0);
  EXPECT_EQ(s.initial_depth_m, 10.0);
  ASSERT_EQ(s.mission.size(), 1u);
  EXPECT_EQ(s.mission[0].kind, MissionStep::Kind::kStart);
  EXPECT_EQ(s.mission[0].target_depth_m, 40.0);
  EXPECT_EQ(s.mission[0].speed_m_per_min, 1.5);
  EXPECT_NEAR(s.criteria.heel_max_deg, 3.0, 1e-4);
  EXPECT_EQ(s.source, "built-in default.yaml");
}

TEST(ScenarioParse, DefaultYamlFileParsesAndMatchesTheBuiltIn) {
  const Scenario file = LoadScenario(HIL_DEFAULT_SCENARIO_PATH, Defaults());
  const Scenario built = ParseScenario(std::string(DefaultScenarioYaml()), "b", Defaults());
  EXPECT_EQ(file.source, HIL_DEFAULT_SCENARIO_PATH);
  EXPECT_EQ(file.name, built.name);
  EXPECT_EQ(file.duration_s, built.duration_s);
  ASSERT_EQ(file.mission.size(), built.mission.size());
}

// An empty mission is an operator-panel dry run: the operators command from the panel.
TEST(ScenarioParse, DryRunHasNoMissionAndRunsInRealTime) {
  const Scenario s = LoadScenario(HIL_DRY_RUN_SCENARIO_PATH, Defaults());
  EXPECT_EQ(s.name, "dry_run");
  EXPECT_EQ(s.mode, ScenarioMode::kRealTime);
  EXPECT_TRUE(s.mission.empty());
  EXPECT_TRUE(Parse("name: m\nduration_s: 100\ninitial: {depth_m: 10}\nmission: []\n").mission.empty());
}

TEST(ScenarioParse, LoadOfAMissingFileIsAConfigErrorNamingIt) {
  try {
    LoadScenario("/nonexistent/dir/s.yaml", Defaults());
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/dir/s.yaml");
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/s.yaml"), std::string::npos) << e.what();
  }
}

TEST(ScenarioParse, StepNames) {
  EXPECT_STREQ(MissionStepName(MissionStep::Kind::kStart), "start");
  EXPECT_STREQ(MissionStepName(MissionStep::Kind::kHold), "hold");
  EXPECT_STREQ(MissionStepName(MissionStep::Kind::kResume), "resume");
  EXPECT_STREQ(MissionStepName(MissionStep::Kind::kAbort), "abort");
  EXPECT_STREQ(MissionStepName(MissionStep::Kind::kEmergencyStop), "emergency_stop");
}

// ---- bad input: the exact one-line messages ---------------------------------------------------

TEST(ScenarioErrors, UnknownTopLevelKeyMessage) {
  const ConfigError e = ErrorOf(Minimal("colour: red\n"));
  EXPECT_STREQ(e.what(),
               "t.yaml: key 'colour': value 'red' is an unknown key; expected one of the keys in "
               "docs/scenarios.md");
}

TEST(ScenarioErrors, DepthZeroMessage) {
  const ConfigError e = ErrorOf(
      "name: m\nduration_s: 100\ninitial: {depth_m: 0}\n"
      "mission:\n  - {at_s: 0, command: start, target_depth_m: 40, speed_m_per_min: 1.5}\n");
  EXPECT_STREQ(e.what(), "t.yaml: key 'initial.depth_m': value '0' is out of range; expected a depth in [1, 100] m");
}

TEST(ScenarioErrors, SpeedAboveTheMaximumMessage) {
  const ConfigError e = ErrorOf(
      "name: m\nduration_s: 100\ninitial: {depth_m: 10}\n"
      "mission:\n  - {at_s: 0, command: start, target_depth_m: 40, speed_m_per_min: 3.6}\n");
  EXPECT_STREQ(e.what(),
               "t.yaml: key 'mission[0].speed_m_per_min': value '3.6' is out of range; expected a "
               "speed in [0.1, 3.5] m/min");
}

TEST(ScenarioErrors, StepGoingBackInTimeMessage) {
  const ConfigError e = ErrorOf(
      "name: m\nduration_s: 100\ninitial: {depth_m: 10}\n"
      "mission:\n  - {at_s: 10, command: start, target_depth_m: 40, speed_m_per_min: 1.5}\n"
      "  - {at_s: 5, command: hold}\n");
  EXPECT_STREQ(e.what(), "t.yaml: key 'mission[1].at_s': value '5' goes back in time; expected steps in time order");
}

TEST(ScenarioErrors, UnknownWinchMessage) {
  const ConfigError e = ErrorOf(Minimal("uncertainties:\n  - {winch: T5}\n"));
  EXPECT_STREQ(e.what(),
               "t.yaml: key 'uncertainties[0].winch': value 'T5' is not a winch; expected one of T1, T2, "
               "T3, T4, M1, M2, M3, M4");
}

TEST(ScenarioErrors, AFaultThatIsNotAMappingIsRefused) {
  const ConfigError e = ErrorOf(Minimal("faults: [drive_loss]\n"));
  EXPECT_STREQ(e.what(),
               "t.yaml: key 'faults[0]': value 'drive_loss' is not a mapping; expected a mapping of keys to values");
}

TEST(ScenarioParse, TagsExpectationAndTimeout) {
  const Scenario plain = Parse(Minimal());
  EXPECT_TRUE(plain.tags.empty());
  EXPECT_FALSE(plain.expected_fail);
  EXPECT_EQ(plain.timeout_s, 0.0);
  const Scenario s =
      Parse(Minimal("tags: [lake, fault-2, slow_run]\nexpected: fail\n"
                    "expected_reason: T4 goes slack (docs/scenarios.md)\ntimeout_s: 600\n"));
  EXPECT_EQ(s.tags, (std::vector<std::string>{"lake", "fault-2", "slow_run"}));
  EXPECT_TRUE(s.expected_fail);
  EXPECT_EQ(s.expected_reason, "T4 goes slack (docs/scenarios.md)");
  EXPECT_EQ(s.timeout_s, 600.0);
  EXPECT_FALSE(Parse(Minimal("expected: pass\n")).expected_fail);
  EXPECT_TRUE(Parse(Minimal("tags: []\n")).tags.empty());
}

// ---- bad input: key, value and problem ------------------------------------------------------

struct BadCase {
  const char* label;
  std::string text;
  std::string key, value, problem;
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.label; }

class ScenarioBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(ScenarioBadInput, IsRejectedNamingKeyAndValue) {
  const BadCase& c = GetParam();
  const ConfigError e = ErrorOf(c.text);
  EXPECT_EQ(e.file(), kFile);
  EXPECT_EQ(e.key(), c.key) << e.what();
  EXPECT_EQ(e.value(), c.value) << e.what();
  EXPECT_EQ(e.problem(), c.problem) << e.what();
  EXPECT_FALSE(e.expected().empty()) << e.what();
  const std::string what = e.what();
  EXPECT_EQ(what.find('\n'), std::string::npos) << "not one line: " << what;
  EXPECT_EQ(what.rfind(std::string(kFile) + ": key '" + c.key + "'", 0), 0u) << what;
}

const std::string kStep = "mission:\n  - {at_s: 0, command: start, target_depth_m: 40, speed_m_per_min: 1.5}\n";
const std::string kHead = "name: m\nduration_s: 100\ninitial: {depth_m: 10}\n";

INSTANTIATE_TEST_SUITE_P(
    All, ScenarioBadInput,
    ::testing::Values(
        BadCase{"tags_not_a_list", Minimal("tags: dive\n"), "tags", "dive", "is not a list"},
        BadCase{"tag_upper_case", Minimal("tags: [Dive]\n"), "tags[0]", "Dive", "is not a tag"},
        BadCase{"tag_with_space", Minimal("tags: [a, 'b c']\n"), "tags[1]", "b c", "is not a tag"},
        BadCase{"tag_empty", Minimal("tags: ['']\n"), "tags[0]", "", "is not a tag"},
        BadCase{"tag_too_long", Minimal("tags: [" + std::string(33, 'a') + "]\n"), "tags[0]", std::string(33, 'a'),
                "is not a tag"},
        BadCase{"tag_a_mapping", Minimal("tags: [{a: 1}]\n"), "tags[0]", "{a: 1}", "is not a tag"},
        BadCase{"tag_twice", Minimal("tags: [a, b, a]\n"), "tags[2]", "a", "is given twice"},
        BadCase{"tags_too_many", Minimal("tags: [a,b,c,d,e,f,g,h,i,j,k,l,m,n,o,p,q]\n"), "tags",
                "[a, b, c, d, e, f, g, h, i, j, k, l, m, n, o, p, q]", "has too many tags"},
        BadCase{"expected_other", Minimal("expected: flaky\n"), "expected", "flaky", "is not an expectation"},
        BadCase{"expected_fail_without_reason", Minimal("expected: fail\n"), "expected_reason", "<missing>",
                "is missing"},
        BadCase{"reason_without_fail", Minimal("expected_reason: why\n"), "expected_reason", "why",
                "is given without expected: fail"},
        BadCase{"reason_too_long", Minimal("expected: fail\nexpected_reason: " + std::string(201, 'x') + "\n"),
                "expected_reason", std::string(201, 'x'), "is too long"},
        BadCase{"timeout_zero", Minimal("timeout_s: 0\n"), "timeout_s", "0", "is out of range"},
        BadCase{"timeout_text", Minimal("timeout_s: soon\n"), "timeout_s", "soon", "is not a number"},
        BadCase{"unknown_nested_initial", "name: m\nduration_s: 100\ninitial: {depth_m: 10, roll_deg: 1}\n" + kStep,
                "initial.roll_deg", "1", "is an unknown key"},
        BadCase{"unknown_nested_criteria", Minimal("criteria: {heel_max: 3}\n"), "criteria.heel_max", "3",
                "is an unknown key"},
        BadCase{"unknown_nested_lambda", Minimal("uncertainties:\n  - {winch: T2, lambda1: {regula: 1}}\n"),
                "uncertainties[0].lambda1.regula", "1", "is an unknown key"},
        BadCase{"unknown_nested_uncertainty", Minimal("uncertainties:\n  - {winch: T2, sudden_s: 1}\n"),
                "uncertainties[0].sudden_s", "1", "is an unknown key"},
        BadCase{"unknown_nested_step", kHead + "mission:\n  - {at_s: 0, command: hold, target_depth_m: 30}\n",
                "mission[0].target_depth_m", "30", "is an unknown key"},
        BadCase{"missing_name", "duration_s: 100\ninitial: {depth_m: 10}\n" + kStep, "name", "<missing>", "is missing"},
        BadCase{"empty_name", "name: ''\nduration_s: 100\ninitial: {depth_m: 10}\n" + kStep, "name", "",
                "has the wrong length"},
        BadCase{"long_name", "name: " + std::string(64, 'n') + "\nduration_s: 100\ninitial: {depth_m: 10}\n" + kStep,
                "name", std::string(64, 'n'), "has the wrong length"},
        BadCase{"name_is_a_list", "name: [a, b]\nduration_s: 100\ninitial: {depth_m: 10}\n" + kStep, "name", "[a, b]",
                "is not a string"},
        BadCase{"missing_duration", "name: m\ninitial: {depth_m: 10}\n" + kStep, "duration_s", "<missing>",
                "is missing"},
        BadCase{"duration_zero", "name: m\nduration_s: 0\ninitial: {depth_m: 10}\n" + kStep, "duration_s", "0",
                "is out of range"},
        BadCase{"duration_nan", "name: m\nduration_s: .nan\ninitial: {depth_m: 10}\n" + kStep, "duration_s", ".nan",
                "is out of range"},
        BadCase{"duration_inf", "name: m\nduration_s: .inf\ninitial: {depth_m: 10}\n" + kStep, "duration_s", ".inf",
                "is out of range"},
        BadCase{"duration_not_numeric", "name: m\nduration_s: long\ninitial: {depth_m: 10}\n" + kStep, "duration_s",
                "long", "is not a number"},
        BadCase{"duration_quoted", "name: m\nduration_s: \"100\"\ninitial: {depth_m: 10}\n" + kStep, "duration_s",
                "100", "is not a number"},
        BadCase{"duration_list", "name: m\nduration_s: [100]\ninitial: {depth_m: 10}\n" + kStep, "duration_s", "[100]",
                "is not a number"},
        BadCase{"missing_initial", "name: m\nduration_s: 100\n" + kStep, "initial.depth_m", "<missing>", "is missing"},
        BadCase{"initial_not_a_map", "name: m\nduration_s: 100\ninitial: 10\n" + kStep, "initial", "10",
                "is not a mapping"},
        BadCase{"depth_101", "name: m\nduration_s: 100\ninitial: {depth_m: 101}\n" + kStep, "initial.depth_m", "101",
                "is out of range"},
        BadCase{"heel_6", "name: m\nduration_s: 100\ninitial: {depth_m: 10, heel_deg: 6}\n" + kStep, "initial.heel_deg",
                "6", "is out of range"},
        BadCase{"trim_minus_6", "name: m\nduration_s: 100\ninitial: {depth_m: 10, trim_deg: -6}\n" + kStep,
                "initial.trim_deg", "-6", "is out of range"},
        BadCase{"missing_mission", kHead, "mission", "<missing>", "is not a list of steps"},
        BadCase{"mission_not_a_list", kHead + "mission: {at_s: 0}\n", "mission", "{at_s: 0}", "is not a list of steps"},
        BadCase{"step_not_a_map", kHead + "mission: [5]\n", "mission[0]", "5", "is not a mapping"},
        BadCase{"target_depth_0",
                kHead + "mission:\n  - {at_s: 0, command: start, target_depth_m: 0, speed_m_per_min: 1}\n",
                "mission[0].target_depth_m", "0", "is out of range"},
        BadCase{"target_depth_101",
                kHead + "mission:\n  - {at_s: 0, command: start, target_depth_m: 101, speed_m_per_min: 1}\n",
                "mission[0].target_depth_m", "101", "is out of range"},
        BadCase{"speed_zero",
                kHead + "mission:\n  - {at_s: 0, command: start, target_depth_m: 40, speed_m_per_min: 0}\n",
                "mission[0].speed_m_per_min", "0", "is out of range"},
        BadCase{"speed_negative",
                kHead + "mission:\n  - {at_s: 0, command: start, target_depth_m: 40, speed_m_per_min: -1.5}\n",
                "mission[0].speed_m_per_min", "-1.5", "is out of range"},
        BadCase{"start_without_target", kHead + "mission:\n  - {at_s: 0, command: start, speed_m_per_min: 1}\n",
                "mission[0].target_depth_m", "<missing>", "is missing"},
        BadCase{"start_without_speed", kHead + "mission:\n  - {at_s: 0, command: start, target_depth_m: 40}\n",
                "mission[0].speed_m_per_min", "<missing>", "is missing"},
        BadCase{"step_without_at", kHead + "mission:\n  - {command: hold}\n", "mission[0].at_s", "<missing>",
                "is missing"},
        BadCase{"step_without_command", kHead + "mission:\n  - {at_s: 0}\n", "mission[0].command", "<missing>",
                "is missing"},
        BadCase{"at_beyond_duration",
                kHead + "mission:\n  - {at_s: 0, command: start, target_depth_m: 40, speed_m_per_min: 1}\n"
                        "  - {at_s: 101, command: hold}\n",
                "mission[1].at_s", "101", "is out of range"},
        BadCase{"at_negative", kHead + "mission:\n  - {at_s: -1, command: hold}\n", "mission[0].at_s", "-1",
                "is out of range"},
        BadCase{"at_not_numeric", kHead + "mission:\n  - {at_s: soon, command: hold}\n", "mission[0].at_s", "soon",
                "is not a number"},
        BadCase{"back_in_time",
                kHead + "mission:\n  - {at_s: 50, command: start, target_depth_m: 40, speed_m_per_min: 1}\n"
                        "  - {at_s: 60, command: hold}\n  - {at_s: 59.5, command: resume}\n",
                "mission[2].at_s", "59.5", "goes back in time"},
        BadCase{"unknown_command", kHead + "mission:\n  - {at_s: 0, command: dive}\n", "mission[0].command", "dive",
                "is not a command"},
        BadCase{"command_case", kHead + "mission:\n  - {at_s: 0, command: HOLD}\n", "mission[0].command", "HOLD",
                "is not a command"},
        BadCase{"unknown_mode", "mode: fast\n" + Minimal(), "mode", "fast", "is not a mode"},
        BadCase{"seed_negative", "seed: -1\n" + Minimal(), "seed", "-1", "is out of range"},
        BadCase{"seed_too_big", "seed: 4294967296\n" + Minimal(), "seed", "4294967296", "is out of range"},
        BadCase{"winch_lowercase", Minimal("uncertainties:\n  - {winch: t1}\n"), "uncertainties[0].winch", "t1",
                "is not a winch"},
        BadCase{"winch_index", Minimal("uncertainties:\n  - {winch: 0}\n"), "uncertainties[0].winch", "0",
                "is not a winch"},
        BadCase{"uncertainties_not_a_list", Minimal("uncertainties: {winch: T1}\n"), "uncertainties", "{winch: T1}",
                "is not a list"},
        BadCase{"lambda1_too_big", Minimal("uncertainties:\n  - {winch: T1, lambda1: {regular: 1001}}\n"),
                "uncertainties[0].lambda1.regular", "1001", "is out of range"},
        BadCase{"lambda2_too_small", Minimal("uncertainties:\n  - {winch: T1, lambda2: {offset: -1000001}}\n"),
                "uncertainties[0].lambda2.offset", "-1000001", "is out of range"},
        BadCase{"lambda_not_numeric", Minimal("uncertainties:\n  - {winch: T1, lambda1: {sudden: big}}\n"),
                "uncertainties[0].lambda1.sudden", "big", "is not a number"},
        BadCase{"sudden_start_negative", Minimal("uncertainties:\n  - {winch: T1, sudden_start_s: -1}\n"),
                "uncertainties[0].sudden_start_s", "-1", "is out of range"},
        BadCase{"criteria_negative", Minimal("criteria: {final_depth_error_m: -0.1}\n"), "criteria.final_depth_error_m",
                "-0.1", "is out of range"},
        BadCase{"criteria_pct_over_100", Minimal("criteria: {speed_error_avg_pct: 101}\n"),
                "criteria.speed_error_avg_pct", "101", "is out of range"},
        BadCase{"criteria_heel_over_90", Minimal("criteria: {heel_max_deg: 91}\n"), "criteria.heel_max_deg", "91",
                "is out of range"},
        BadCase{"criteria_not_numeric", Minimal("criteria: {trim_max_deg: two}\n"), "criteria.trim_max_deg", "two",
                "is not a number"},
        BadCase{"criteria_not_bool", Minimal("criteria: {require_cruise: maybe}\n"), "criteria.require_cruise", "maybe",
                "is not a boolean"},
        BadCase{"criteria_not_a_map", Minimal("criteria: strict\n"), "criteria", "strict", "is not a mapping"},
        BadCase{"faults_mapping", Minimal("faults: {drive: 1}\n"), "faults", "{drive: 1}", "is not a list"},
        BadCase{"faults_scalar", Minimal("faults: none\n"), "faults", "none", "is not a list"},
        BadCase{"root_is_a_list", "[{name: m}]\n", "", "[{name: m}]", "is not a mapping"},
        BadCase{"plant_buoyancy_out_of_range", Minimal("plant: {net_buoyancy_error_pct: 60}\n"),
                "plant.net_buoyancy_error_pct", "60", "is out of range"},
        BadCase{"plant_unknown_key", Minimal("plant: {buoyancy_pct: 5}\n"), "plant.buoyancy_pct", "5",
                "is an unknown key"},
        BadCase{"plant_anchors_not_a_list", Minimal("plant: {anchor_offsets: 1}\n"), "plant.anchor_offsets", "1",
                "is not a list"},
        BadCase{"plant_anchor_missing", Minimal("plant: {anchor_offsets: [{x_m: 0.5}]}\n"),
                "plant.anchor_offsets[0].anchor", "<missing>", "is missing"},
        BadCase{"plant_anchor_five", Minimal("plant: {anchor_offsets: [{anchor: 5}]}\n"),
                "plant.anchor_offsets[0].anchor", "5", "is out of range"},
        BadCase{"plant_anchor_fraction", Minimal("plant: {anchor_offsets: [{anchor: 1.5}]}\n"),
                "plant.anchor_offsets[0].anchor", "1.5", "is not an integer"},
        BadCase{"plant_anchor_twice", Minimal("plant: {anchor_offsets: [{anchor: 2}, {anchor: 2, y_m: 1}]}\n"),
                "plant.anchor_offsets[1].anchor", "2", "is given twice"},
        BadCase{"plant_anchor_far", Minimal("plant: {anchor_offsets: [{anchor: 1, z_m: -11}]}\n"),
                "plant.anchor_offsets[0].z_m", "-11", "is out of range"},
        BadCase{"plant_anchor_nan", Minimal("plant: {anchor_offsets: [{anchor: 1, x_m: .nan}]}\n"),
                "plant.anchor_offsets[0].x_m", ".nan", "is out of range"}));

TEST(ScenarioParse, APlantSectionGivesThePlantsDeviationFromTheModel) {
  const Scenario s =
      ParseScenario(Minimal("plant:\n  net_buoyancy_error_pct: 5\n  anchor_offsets:\n    - {anchor: 1, x_m: 0.5}\n"
                            "    - {anchor: 4, y_m: -0.25, z_m: 1}\n"),
                    kFile, Criteria{});
  EXPECT_DOUBLE_EQ(s.plant.net_buoyancy_error_pct, 5.0);
  EXPECT_DOUBLE_EQ(s.plant.anchor_offset_m[0][0], 0.5);
  EXPECT_DOUBLE_EQ(s.plant.anchor_offset_m[0][1], 0.0);
  EXPECT_DOUBLE_EQ(s.plant.anchor_offset_m[3][1], -0.25);
  EXPECT_DOUBLE_EQ(s.plant.anchor_offset_m[3][2], 1.0);
  EXPECT_FALSE(s.plant.None());
  EXPECT_TRUE(ParseScenario(Minimal(""), kFile, Criteria{}).plant.None()) << "no plant section: the model";
}

TEST(ScenarioErrors, EmptyDocumentIsRejected) {
  for (const char* text : {"", "# only a comment\n", "~\n"}) {
    const ConfigError e = ErrorOf(text);
    EXPECT_EQ(e.key(), "") << text;
    EXPECT_EQ(e.problem(), "is not a mapping") << text;
  }
}

// Was a bug (fixed): a missing `mission` is reported with value '' instead of '<missing>' (kMissingValue,
// which ConfigError::value() documents for an absent key and which the other missing keys
// use): Map::Child returns a null node for an absent key and Map::Text renders it as "".
TEST(ScenarioErrors, MissingMissionIsReportedAsMissing) {
  const ConfigError e = ErrorOf(kHead);
  EXPECT_EQ(e.key(), "mission");
  EXPECT_EQ(e.problem(), "is not a list of steps");
  EXPECT_EQ(e.value(), "<missing>") << e.what();
}

// Was a bug (fixed): the same for a missing `winch` of an uncertainty: value '' instead of '<missing>'.
TEST(ScenarioErrors, MissingWinchIsReportedAsMissing) {
  const ConfigError e = ErrorOf(Minimal("uncertainties:\n  - {lambda1: {regular: 1}}\n"));
  EXPECT_EQ(e.key(), "uncertainties[0].winch");
  EXPECT_EQ(e.problem(), "is not a winch");
  EXPECT_EQ(e.value(), "<missing>") << e.what();
}

// Was a bug (fixed): values that are collections are meant to be shown in flow style (Map::Text streams
// YAML::Flow), but a parsed node keeps its block style, so a block list is shown as
// "- x\n- y" (two lines, escaped in what()) rather than "[x, y]". params_loader's Describe
// clones the node and sets the flow style for exactly this reason.
TEST(ScenarioErrors, BlockCollectionsAreShownInFlowStyle) {
  const ConfigError e = ErrorOf("name: m\nduration_s: 100\ninitial:\n  - x\n  - y\nmission: []\n");
  EXPECT_EQ(e.key(), "initial");
  EXPECT_EQ(e.problem(), "is not a mapping");
  EXPECT_EQ(e.value(), "[x, y]") << e.what();
}

TEST(ScenarioErrors, MalformedYamlIsAConfigErrorWithAnEmptyKey) {
  const ConfigError e = ErrorOf("name: m\nduration_s: [100\ninitial: {depth_m: 10}\n");
  EXPECT_EQ(e.key(), "");
  EXPECT_EQ(e.problem().rfind("is not valid YAML (", 0), 0u) << e.what();
  EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  const ConfigError tab = ErrorOf("name: m\n\tduration_s: 100\n");
  EXPECT_EQ(tab.key(), "");
  EXPECT_EQ(tab.problem().rfind("is not valid YAML (", 0), 0u) << tab.what();
}

TEST(ScenarioErrors, SecondYamlDocumentIsRejected) {
  const ConfigError e = ErrorOf(Minimal() + "---\n" + Minimal());
  EXPECT_EQ(e.key(), "");
  EXPECT_EQ(e.value(), "---");
}

TEST(ScenarioErrors, MissingInitialDepthMessage) {
  const ConfigError e = ErrorOf("name: m\nduration_s: 100\ninitial: {heel_deg: 1}\n" + kStep);
  EXPECT_STREQ(e.what(), "t.yaml: key 'initial.depth_m': value '<missing>' is missing; expected a depth in [1, 100] m");
}

// Was a bug (fixed): `seed` is documented (by its own error text) as "an integer 0..4294967295", but a
// fractional seed is accepted and silently truncated (1.5 becomes 1): it should be rejected
// like any other value outside what is expected.
TEST(ScenarioErrors, FractionalSeedIsRejected) {
  try {
    const Scenario s = Parse("seed: 1.5\n" + Minimal());
    ADD_FAILURE() << "seed 1.5 accepted as " << s.seed;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "seed");
    EXPECT_EQ(e.value(), "1.5");
  }
}

// Was a bug (fixed): the scenario reader is documented as strict, yet a key given twice is silently accepted
// (yaml-cpp keeps both; the reader takes one and never checks the other), so `duration_s: 100`
// followed by `duration_s: 2000` runs with whichever the reader happens to find. The params
// loader rejects the same thing ("is a second copy of this key").
TEST(ScenarioErrors, DuplicateKeyIsRejected) {
  try {
    const Scenario s = Parse(Minimal("duration_s: 2000\n"));
    ADD_FAILURE() << "duplicate duration_s accepted, duration_s = " << s.duration_s;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "duration_s");
  }
}

// The name is printed on the terminal and written into summary.json, junit.xml and the report
// as it is: control characters, NUL and bytes that are not UTF-8 are refused, naming the key.
TEST(ScenarioErrors, ANameThatIsNotPrintableTextIsRejected) {
  const std::string minimal = Minimal();
  for (const std::string& name :
       {std::string("\"bell\\a\""), std::string("\"nul\\0here\""), std::string("\"esc\\e[31mred\""),
        std::string("\"del\\x7f\""), std::string("\"c1 \\x85\""), std::string("\"tab\\tname\"")}) {
    std::string text = minimal;
    text.replace(text.find("name: m"), 7, "name: " + name);
    const ConfigError e = ErrorOf(text);
    EXPECT_EQ(e.key(), "name") << name;
    EXPECT_EQ(e.problem(), "is not printable text") << name;
    for (const char ch : std::string(e.what()))
      EXPECT_FALSE(static_cast<unsigned char>(ch) < 0x20) << "raw control character in: " << e.what();
  }
  // Printable UTF-8 is a name.
  std::string text = minimal;
  text.replace(text.find("name: m"), 7, "name: Tauchgang Süd 40 m");
  EXPECT_EQ(Parse(text).name, "Tauchgang Süd 40 m");
}

TEST(ScenarioErrors, ADescriptionMayBreakLinesButHoldsNoOtherControlCharacter) {
  EXPECT_EQ(Parse(Minimal("description: \"two\\nlines\\tand a tab\"\n")).description, "two\nlines\tand a tab");
  const ConfigError e = ErrorOf(Minimal("description: \"ring \\a the bell\"\n"));
  EXPECT_EQ(e.key(), "description");
}

TEST(ScenarioErrors, ADirectoryGivenAsTheFileIsNamedAsOne) {
  try {
    LoadScenario(HIL_SCENARIO_TEST_DIR, Defaults());
    FAIL() << "a directory was read as a scenario";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), HIL_SCENARIO_TEST_DIR);
    EXPECT_EQ(e.problem(), "is a directory") << e.what();
  }
}

TEST(PrintableText, IsValidUtf8WithoutControlCharacters) {
  EXPECT_TRUE(IsPrintableText("plain"));
  EXPECT_TRUE(IsPrintableText("\xe2\x82\xac 40 m"));  // the euro sign
  EXPECT_TRUE(IsPrintableText("\xf0\x9f\x8c\x8a"));   // U+1F30A
  EXPECT_FALSE(IsPrintableText(std::string("a\0b", 3)));
  EXPECT_FALSE(IsPrintableText("a\x1b[0m"));
  EXPECT_FALSE(IsPrintableText("\x7f"));
  EXPECT_FALSE(IsPrintableText("\xc2\x85"));          // U+0085, a C1 control
  EXPECT_FALSE(IsPrintableText("\xe2\x82"));          // cut in the middle of a character
  EXPECT_FALSE(IsPrintableText("\xc0\xaf"));          // an overlong '/'
  EXPECT_FALSE(IsPrintableText("\xed\xa0\x80"));      // a surrogate
  EXPECT_FALSE(IsPrintableText("\xf4\x90\x80\x80"));  // above U+10FFFF
  EXPECT_FALSE(IsPrintableText("\x80"));
}

}  // namespace
}  // namespace hil::config
