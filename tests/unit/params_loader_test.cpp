// Unit tests of config/params_loader: the built-in params.yaml against the struct defaults, and
// every kind of rejected input with its one-line message.
#include "config/params_loader.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <functional>
#include <set>
#include <string>

namespace hil::config {
namespace {

// ---- helpers that edit the default YAML text ------------------------------------------------

// Offset of the line "  <key>:" inside "<section>:"; fails the test if it is not there.
std::size_t FindKeyLine(const std::string& yaml, const std::string& section, const std::string& key) {
  const std::size_t sec = yaml.find("\n" + section + ":\n");
  EXPECT_NE(sec, std::string::npos) << "no section " << section;
  const std::size_t line = yaml.find("\n  " + key + ":", sec + 1);
  EXPECT_NE(line, std::string::npos) << "no key " << section << "." << key;
  return line + 1;
}

// The default YAML with <section>.<key> set to `value` (its comment kept).
std::string WithValue(const std::string& section, const std::string& key, const std::string& value) {
  std::string yaml(DefaultParamsYaml());
  const std::size_t line = FindKeyLine(yaml, section, key);
  const std::size_t start = yaml.find(':', line) + 1;
  const std::size_t eol = yaml.find('\n', start);
  const std::size_t comment = yaml.find(" #", start);
  const std::size_t end = comment < eol ? comment : eol;
  yaml.replace(start, end - start, " " + value);
  return yaml;
}

// The default YAML without the line of <section>.<key>.
std::string WithoutKey(const std::string& section, const std::string& key) {
  std::string yaml(DefaultParamsYaml());
  const std::size_t line = FindKeyLine(yaml, section, key);
  yaml.erase(line, yaml.find('\n', line) + 1 - line);
  return yaml;
}

// The default YAML with `line` inserted as the first line of <section>.
std::string WithLineInSection(const std::string& section, const std::string& line) {
  std::string yaml(DefaultParamsYaml());
  const std::size_t sec = yaml.find("\n" + section + ":\n");
  EXPECT_NE(sec, std::string::npos);
  yaml.insert(sec + section.size() + 3, line + "\n");
  return yaml;
}

// Runs `f`, requires a ConfigError, and checks that its message names the file, the key and the
// value and says what was expected; returns it for further checks.
ConfigError ExpectError(const std::function<void()>& f, const std::string& file, const std::string& key,
                        const std::string& value) {
  try {
    f();
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), file) << what;
    EXPECT_EQ(e.key(), key) << what;
    EXPECT_EQ(e.value(), value) << what;
    EXPECT_EQ(what.rfind(file + ": ", 0), 0u) << what;
    EXPECT_NE(what.find("key '" + key + "'"), std::string::npos) << what;
    EXPECT_NE(what.find("value '" + value + "'"), std::string::npos) << what;
    EXPECT_NE(what.find("; expected "), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "not one line: " << what;
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw something else than ConfigError: " << e.what();
    return ConfigError("", "", "", "", "");
  }
  ADD_FAILURE() << "did not throw";
  return ConfigError("", "", "", "", "");
}

ConfigError ExpectParseError(const std::string& yaml, const std::string& key, const std::string& value) {
  return ExpectError([&] { ParseParams(yaml, "params.yaml"); }, "params.yaml", key, value);
}

// ---- the built-in file against the struct defaults -----------------------------------------

TEST(ParamsLoader, DefaultYamlEqualsStructDefaultsForEveryMember) {
  const std::vector<ParamEntry> parsed = ListParams(DefaultParams());
  const std::vector<ParamEntry> defaults = ListParams(Params{});
  ASSERT_EQ(parsed.size(), defaults.size());
  for (std::size_t i = 0; i < defaults.size(); ++i) {
    EXPECT_EQ(parsed[i].key, defaults[i].key);
    EXPECT_EQ(parsed[i].value, defaults[i].value) << defaults[i].key << " drifted from params.hpp";
  }
}

TEST(ParamsLoader, BindingTableCoversEveryMemberOnceAndDefaultsAreInRange) {
  const std::vector<ParamEntry> entries = ListParams(Params{});
  // All members are doubles: the table must have exactly one entry per double of Params.
  EXPECT_EQ(entries.size() * sizeof(double), sizeof(Params));
  std::set<std::string> keys;
  for (const auto& e : entries) {
    EXPECT_TRUE(keys.insert(e.key).second) << "bound twice: " << e.key;
    EXPECT_TRUE(e.range.Contains(e.value)) << e.key << " = " << e.value << " is not " << e.range.Describe();
  }
}

TEST(ParamsLoader, EmbeddedYamlIsTheSourceFileAndLoadsFromDisk) {
  EXPECT_EQ(std::string(DefaultParamsYaml()), ReadTextFile(HIL_PARAMS_YAML_PATH))
      << "the built-in copy is stale: rebuild";
  const std::vector<ParamEntry> loaded = ListParams(LoadParams(HIL_PARAMS_YAML_PATH));
  const std::vector<ParamEntry> defaults = ListParams(Params{});
  ASSERT_EQ(loaded.size(), defaults.size());
  for (std::size_t i = 0; i < defaults.size(); ++i) EXPECT_EQ(loaded[i].value, defaults[i].value);
}

TEST(ParamsLoader, ParsedValueReachesTheRightMember) {
  const Params p = ParseParams(WithValue("winch", "inertia_kg_m2", "200.5"), "params.yaml");
  EXPECT_EQ(p.winch.inertia_kg_m2, 200.5);
  EXPECT_EQ(p.winch.damping_n_s_per_m, Params{}.winch.damping_n_s_per_m);
}

// ---- rejected input: every message names file, key, value and the expectation --------------

TEST(ParamsLoader, NegativeValueIsOutOfRange) {
  const ConfigError e = ExpectParseError(WithValue("winch", "inertia_kg_m2", "-3"), "winch.inertia_kg_m2", "-3");
  EXPECT_STREQ(e.what(),
               "params.yaml: key 'winch.inertia_kg_m2': value '-3' is out of range; "
               "expected a number > 0");
  EXPECT_EQ(e.expected(), "a number > 0");
}

TEST(ParamsLoader, MissingKey) {
  const ConfigError e = ExpectParseError(WithoutKey("cable", "damping_time_s"), "cable.damping_time_s", "<missing>");
  EXPECT_STREQ(e.what(),
               "params.yaml: key 'cable.damping_time_s': value '<missing>' is missing; "
               "expected a number >= 0");
}

TEST(ParamsLoader, NonNumericValue) {
  const ConfigError e = ExpectParseError(WithValue("platform", "mass_kg", "heavy"), "platform.mass_kg", "heavy");
  EXPECT_NE(std::string(e.what()).find("is not a number"), std::string::npos) << e.what();
}

TEST(ParamsLoader, QuotedNumberIsNotANumber) {
  const ConfigError e = ExpectParseError(WithValue("platform", "mass_kg", "\"5\""), "platform.mass_kg", "5");
  EXPECT_EQ(e.problem(), "is quoted text, not a number");
}

TEST(ParamsLoader, UnknownKeyListsTheSectionKeys) {
  const ConfigError e = ExpectParseError(WithLineInSection("sync", "  tension_gian: 1"), "sync.tension_gian", "1");
  EXPECT_STREQ(e.what(),
               "params.yaml: key 'sync.tension_gian': value '1' is not a known parameter; "
               "expected one of: load_sharing_gain_m_per_min_per_kn, load_sharing_time_s, tension_gain, mooring_gain, "
               "min_speed_m_per_min");
}

TEST(ParamsLoader, UnknownSection) {
  const std::string yaml = std::string(DefaultParamsYaml()) + "winches:\n  inertia_kg_m2: 1\n";
  const ConfigError e = ExpectParseError(yaml, "winches", "{inertia_kg_m2: 1}");
  EXPECT_EQ(e.expected(),
            "one of: platform, geometry, cable, winch, sensors, world, planner, sensor_voting, sync, arbfnn, pid, "
            "speed_loop, rates, can, panel");
}

TEST(ParamsLoader, MissingSection) {
  std::string yaml(DefaultParamsYaml());
  const std::size_t sec = yaml.find("\nspeed_loop:\n");
  yaml.erase(sec + 1, yaml.find("\n\n", sec + 1) - sec);
  const ConfigError e = ExpectParseError(yaml, "speed_loop", "<missing>");
  EXPECT_EQ(e.expected(),
            "a mapping with keys reference_filter_hz, max_accel_rad_s2, brake_delay_s, brake_speed_rad_s, "
            "supervise_error_rad_s, supervise_time_s, stall_speed_rad_s, feedback_timeout_s");
}

TEST(ParamsLoader, NanAndInfAreNotFinite) {
  for (const std::string text : {".nan", ".NaN", ".inf", "-.Inf", "+.INF", "nan", "inf", "1e999"}) {
    const ConfigError e = ExpectParseError(WithValue("arbfnn", "k1", text), "arbfnn.k1", text);
    EXPECT_EQ(e.problem(), "is not finite") << text;
  }
}

TEST(ParamsLoader, DuplicateKey) {
  const ConfigError e =
      ExpectParseError(WithLineInSection("rates", "  plant_step_s: 0.001"), "rates.plant_step_s", "0.001");
  EXPECT_EQ(e.problem(), "is a second value for this key");
}

TEST(ParamsLoader, EmptyValue) {
  const ConfigError e = ExpectParseError(WithValue("pid", "ki_v_per_rad", ""), "pid.ki_v_per_rad", "");
  EXPECT_EQ(e.problem(), "is empty");
}

TEST(ParamsLoader, MalformedYamlNamesLineAndColumn) {
  // An unclosed flow sequence: yaml-cpp notices at the next line.
  const ConfigError e = ExpectParseError(WithValue("winch", "inertia_kg_m2", "[1, 2"), "", "damping_n_s_per_m: 800.0");
  const std::string what = e.what();
  EXPECT_NE(what.find("is not valid YAML (yaml-cpp: error at line "), std::string::npos) << what;
  EXPECT_NE(what.find(", column "), std::string::npos) << what;
  EXPECT_EQ(e.expected(), "a YAML mapping of sections");
}

// Found by tests/fuzz (params): yaml-cpp's message quotes a bad escape's character raw ("unknown
// escape character: \x0C") and a DEL in a value was not escaped, so what() was not one clean line.
TEST(ParamsLoader, MessageHasNoRawControlCharacters) {
  for (const std::string& yaml :
       {WithValue("winch", "inertia_kg_m2", "\"\\\x0c\""), WithValue("winch", "inertia_kg_m2", "2.0 \x7f")}) {
    try {
      ParseParams(yaml, "params.yaml");
      ADD_FAILURE() << "accepted";
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      for (const char c : what)
        EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20 || c == 0x7F) << "raw control character in: " << what;
    }
  }
}

TEST(ParamsLoader, PlantStepAboveOneMillisecond) {
  const ConfigError e = ExpectParseError(WithValue("rates", "plant_step_s", "0.002"), "rates.plant_step_s", "0.002");
  EXPECT_EQ(e.expected(), "a number in (0, 0.001]");
}

TEST(ParamsLoader, ControllerPeriodNotAMultipleOfThePlantStep) {
  const ConfigError e =
      ExpectParseError(WithValue("rates", "sync_period_s", "0.0055"), "rates.sync_period_s", "0.0055");
  EXPECT_STREQ(e.what(),
               "params.yaml: key 'rates.sync_period_s': value '0.0055' is not an integer multiple "
               "of rates.plant_step_s = 0.001; expected a multiple of 0.001 such as 0.005 or 0.006");
  // A period shorter than the step is no multiple either.
  ExpectParseError(WithValue("rates", "planner_period_s", "0.0005"), "rates.planner_period_s", "0.0005");
}

TEST(ParamsLoader, ACommandFilterTooFastForTheSpeedPeriodIsRefused) {
  // 30 Hz at 5 ms is 2 pi f T = 0.94, past the semi-implicit Euler's stability bound 0.828.
  const ConfigError e =
      ExpectParseError(WithValue("arbfnn", "command_filter_hz", "30"), "arbfnn.command_filter_hz", "30");
  EXPECT_EQ(e.problem(),
            "is too fast for rates.speed_period_s = 0.005 (the filter is stable only for 2 pi f T < 2 (sqrt 2 - 1) "
            "= 0.828)");
  EXPECT_NE(e.expected().find("a frequency in [0, 26.3"), std::string::npos) << e.expected();
  ExpectParseError(WithValue("arbfnn", "command_filter_hz", "40"), "arbfnn.command_filter_hz", "40");
  // 26 Hz is 0.817: accepted.
  EXPECT_EQ(ParseParams(WithValue("arbfnn", "command_filter_hz", "26"), "params.yaml").arbfnn.command_filter_hz, 26.0);
}

TEST(ParamsLoader, PeriodsThatAreMultiplesAreAccepted) {
  std::string yaml = WithValue("rates", "plant_step_s", "0.0005");
  const Params p = ParseParams(yaml, "params.yaml");
  EXPECT_EQ(p.rates.plant_step_s, 0.0005);
  EXPECT_EQ(p.rates.speed_period_s, 0.005);
}

TEST(ParamsLoader, NominalLoadPressureMustBeBelowSupply) {
  ExpectParseError(WithValue("winch", "nominal_load_pressure_pa", "2e7"), "winch.nominal_load_pressure_pa", "20000000");
}

// A drive's feedback is lost after 2..50 layer-3 periods, and before its heartbeat's timeout.
TEST(ParamsLoader, FeedbackTimeoutIsTwoToFiftyPeriodsBelowTheHeartbeatTimeout) {
  EXPECT_EQ(DefaultParams().speed_loop.feedback_timeout_s, 0.1);
  EXPECT_EQ(ParseParams(WithValue("speed_loop", "feedback_timeout_s", "0.01"), "p.yaml").speed_loop.feedback_timeout_s,
            0.01);
  EXPECT_EQ(ParseParams(WithValue("speed_loop", "feedback_timeout_s", "0.25"), "p.yaml").speed_loop.feedback_timeout_s,
            0.25);
  const ConfigError e = ExpectParseError(WithValue("speed_loop", "feedback_timeout_s", "0.009"),
                                         "speed_loop.feedback_timeout_s", "0.009");
  EXPECT_EQ(e.expected(), "a time in [0.01, 0.25] s");
  ExpectParseError(WithValue("speed_loop", "feedback_timeout_s", "0.26"), "speed_loop.feedback_timeout_s", "0.26");
  ExpectParseError(WithValue("speed_loop", "feedback_timeout_s", "-1"), "speed_loop.feedback_timeout_s", "-1");
}

// The panel's limits are Section II.E's, inside what hil-master accepts, and ordered.
TEST(ParamsLoader, PanelLimitsAreSectionIIEAndOrdered) {
  const PanelParams& p = DefaultParams().panel;
  EXPECT_EQ(p.min_target_depth_m, 40.0);
  EXPECT_EQ(p.max_target_depth_m, 100.0);
  EXPECT_EQ(p.min_speed_m_per_min, 1.5);
  EXPECT_EQ(p.max_speed_m_per_min, 2.5);
  ExpectParseError(WithValue("panel", "max_target_depth_m", "101"), "panel.max_target_depth_m", "101");
  ExpectParseError(WithValue("panel", "min_speed_m_per_min", "0"), "panel.min_speed_m_per_min", "0");
  ExpectParseError(WithValue("panel", "min_target_depth_m", "100.5"), "panel.min_target_depth_m", "100.5");
  ExpectParseError(WithValue("panel", "min_speed_m_per_min", "3"), "panel.min_speed_m_per_min", "3");
  ExpectParseError(WithoutKey("panel", "max_speed_m_per_min"), "panel.max_speed_m_per_min", "<missing>");
}

// The voter's thresholds: a missing key, a negative or zero threshold, an inclinometer threshold
// past 30 deg, each named with its file, key and value.
TEST(ParamsLoader, SensorVotingKeysAreRequiredAndInRange) {
  const SensorVotingParams& v = DefaultParams().sensor_voting;
  EXPECT_EQ(v.disagree_threshold_m, 0.05);
  EXPECT_EQ(v.inclinometer_threshold_rad, 0.005);
  ConfigError e =
      ExpectParseError(WithoutKey("sensor_voting", "agree_time_s"), "sensor_voting.agree_time_s", "<missing>");
  EXPECT_STREQ(e.what(),
               "params.yaml: key 'sensor_voting.agree_time_s': value '<missing>' is missing; "
               "expected a number >= 0");
  e = ExpectParseError(WithValue("sensor_voting", "disagree_threshold_m", "-0.05"),
                       "sensor_voting.disagree_threshold_m", "-0.05");
  EXPECT_STREQ(e.what(),
               "params.yaml: key 'sensor_voting.disagree_threshold_m': value '-0.05' is out of range; "
               "expected a number > 0");
  ExpectParseError(WithValue("sensor_voting", "frozen_motion_m", "0"), "sensor_voting.frozen_motion_m", "0");
  ExpectParseError(WithValue("sensor_voting", "frozen_time_s", "-3"), "sensor_voting.frozen_time_s", "-3");
  ExpectParseError(WithValue("sensor_voting", "disagree_time_s", "-0.5"), "sensor_voting.disagree_time_s", "-0.5");
  e = ExpectParseError(WithValue("sensor_voting", "inclinometer_threshold_rad", "0.6"),
                       "sensor_voting.inclinometer_threshold_rad", "0.6");
  EXPECT_EQ(e.expected(), "a number in (0, 5.235987755982988e-1]");  // (0, 30 deg], as for planner.safe_heel_rad
  ExpectParseError(WithValue("sensor_voting", "inclinometer_time_s", ".nan"), "sensor_voting.inclinometer_time_s",
                   ".nan");
  const Params p = ParseParams(WithValue("sensor_voting", "agree_time_s", "0"), "params.yaml");
  EXPECT_EQ(p.sensor_voting.agree_time_s, 0.0);
}

TEST(ParamsLoader, CanBitRateIsAClassicCanRate) {
  EXPECT_EQ(DefaultParams().can.bitrate_bps, 1e6);
  EXPECT_EQ(ParseParams(WithValue("can", "bitrate_bps", "125000"), "params.yaml").can.bitrate_bps, 125000.0);
  const ConfigError e = ExpectParseError(WithValue("can", "bitrate_bps", "2000000"), "can.bitrate_bps", "2000000");
  EXPECT_STREQ(e.what(),
               "params.yaml: key 'can.bitrate_bps': value '2000000' is out of range; "
               "expected a number in [10000, 1000000]");
  ExpectParseError(WithValue("can", "bitrate_bps", "0"), "can.bitrate_bps", "0");
  ExpectParseError(WithoutKey("can", "bitrate_bps"), "can.bitrate_bps", "<missing>");
}

TEST(ParamsLoader, MissingFile) {
  const std::string path = "/nonexistent-dir/params.yaml";
  const ConfigError e = ExpectError([&] { LoadParams(path); }, path, "", "");
  EXPECT_NE(std::string(e.what()).find("cannot be opened"), std::string::npos) << e.what();
}

TEST(ParamsLoader, EmptyTextReportsTheFirstMissingSection) {
  ExpectParseError("", "platform", "<missing>");
  ExpectParseError("# nothing but a comment\n", "platform", "<missing>");
}

TEST(ParamsLoader, TopLevelMustBeAMapping) { ExpectParseError("- 1\n- 2\n", "", "[1, 2]"); }

TEST(ParamsLoader, SecondDocumentIsRejected) {
  const std::string yaml = std::string(DefaultParamsYaml()) + "---\nplatform: {}\n";
  ExpectParseError(yaml, "", "---");
}

// Found by tests/fuzz (scenario, rig_config): for "! ,\x02" yaml-cpp 0.7's LoadAll never returns
// (an endless series of empty documents, memory growing), so hil-rig hung on such a file.
TEST(ParamsLoader, EndlessDocumentSeriesIsRejected) {
  const ConfigError e = ExpectParseError(std::string("! ,\x02"), "", "---");
  EXPECT_NE(std::string(e.what()).find("starts a second YAML document"), std::string::npos) << e.what();
}

// ---- the generic strict reader --------------------------------------------------------------

TEST(StrictSection, ReadsBoundFieldsAndAcceptsYamlNumberForms) {
  double a = 0.0, b = 0.0, c = 0.0, d = 0.0;
  StrictSection s("");
  s.Bind("a", &a, Range::Positive())
      .Bind("b", &b, Range::Closed(-1.0, 1.0))
      .Bind("c", &c, Range::NonNegative())
      .Bind("d", &d, Range::Positive());
  s.Read(ParseYamlDocument("a: +1.5e3\nb: -1\nc: 0\nd: !!float .5\n", "x.yaml"), "x.yaml");
  EXPECT_EQ(a, 1500.0);
  EXPECT_EQ(b, -1.0);
  EXPECT_EQ(c, 0.0);
  EXPECT_EQ(d, 0.5);
}

TEST(StrictSection, RejectsNonNumbers) {
  double a = 0.0;
  StrictSection s("n");
  s.Bind("a", &a, Range::Closed(-10.0, 10.0));
  for (const std::string text : {"+-1", "1,5", "0x10", "1e", "--1", "1_000", "yes", "nan(1)"}) {
    const ConfigError e =
        ExpectError([&] { s.Read(ParseYamlDocument("a: " + text + "\n", "n.yaml"), "n.yaml"); }, "n.yaml", "n.a", text);
    EXPECT_EQ(e.problem(), "is not a number") << text;
  }
}

TEST(StrictSection, UnnamedSectionUsesBareKeys) {
  double a = 0.0;
  StrictSection s("");
  s.Bind("gain", &a, Range::Closed(0.0, 2.0));
  const ConfigError e = ExpectError([&] { s.Read(ParseYamlDocument("gain: 3\n", "scenario.yaml"), "scenario.yaml"); },
                                    "scenario.yaml", "gain", "3");
  EXPECT_STREQ(e.what(), "scenario.yaml: key 'gain': value '3' is out of range; expected a number in [0, 2]");
}

TEST(StrictSection, SequenceValueIsNotANumber) {
  double a = 0.0;
  StrictSection s("demo");
  s.Bind("a", &a, Range::Positive());
  ExpectError([&] { s.Read(ParseYamlDocument("a: [1, 2]\n", "d.yaml"), "d.yaml"); }, "d.yaml", "demo.a", "[1, 2]");
}

TEST(StrictDocument, ReusableForOtherFiles) {
  double speed = 0.0, depth = 0.0;
  StrictDocument doc;
  doc.AddSection("mission").Bind("speed_m_per_min", &speed, Range::Positive());
  doc.AddSection("target").Bind("depth_m", &depth, Range::OpenClosed(0.0, 100.0));
  doc.Read("mission: {speed_m_per_min: 1.5}\ntarget:\n  depth_m: 60\n", "mission.yaml");
  EXPECT_EQ(speed, 1.5);
  EXPECT_EQ(depth, 60.0);
  ExpectError([&] { doc.Read("mission: {speed_m_per_min: 1.5}\n", "mission.yaml"); }, "mission.yaml", "target",
              "<missing>");
}

TEST(Range, Describe) {
  EXPECT_EQ(Range::Positive().Describe(), "a number > 0");
  EXPECT_EQ(Range::NonNegative().Describe(), "a number >= 0");
  EXPECT_EQ(Range::Closed(0.0, 10.0).Describe(), "a number in [0, 10]");
  EXPECT_EQ(Range::OpenClosed(0.0, 0.001).Describe(), "a number in (0, 0.001]");
  EXPECT_FALSE(Range::OpenClosed(0.0, 0.001).Contains(0.0));
  EXPECT_TRUE(Range::OpenClosed(0.0, 0.001).Contains(0.001));
}

}  // namespace
}  // namespace hil::config
