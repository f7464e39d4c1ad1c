// config/reproduce.yaml against the struct defaults, and its strictness.
#include <gtest/gtest.h>

#include <string>

#include "config/reproduce_loader.hpp"

namespace hil::config {
namespace {

TEST(ReproduceLoader, BuiltInYamlEqualsStructDefaults) { EXPECT_TRUE(DefaultReproduceParams() == ReproduceParams{}); }

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

void ExpectError(const std::string& yaml, const std::string& key, const std::string& value) {
  try {
    ParseReproduceParams(yaml, "reproduce.yaml");
    FAIL() << "accepted a bad file";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("reproduce.yaml"), std::string::npos) << m;
    EXPECT_NE(m.find(key), std::string::npos) << m;
    EXPECT_NE(m.find(value), std::string::npos) << m;
    EXPECT_NE(m.find("expected"), std::string::npos) << m;
  }
}

TEST(ReproduceLoader, RejectsNegativeMissingUnknownAndNonNumeric) {
  const std::string y(DefaultReproduceYaml());
  ExpectError(Replace(y, "sine_period_s: 20.0", "sine_period_s: -20.0"), "curves.sine_period_s", "-20.0");
  ExpectError(Replace(y, "  sudden_start_s: 12.0", "  sudden_start: 12.0"), "speed.sudden_start", "12.0");
  ExpectError(Replace(y, "settle_s: 120.0", "settle_s: long"), "dives.settle_s", "long");
  ExpectError(Replace(y, "  dive_rise_time_s: 18.0                # ... over this time, s\n", ""),
              "curves.dive_rise_time_s", "<missing>");
}

// The two readings of Section IV's units have a section each; a value lands in its own.
TEST(ReproduceLoader, UnitSectionsAreReadIntoTheirOwnForms) {
  const std::string y(DefaultReproduceYaml());
  const std::string cable = "\ncable_units:\n  lambda1_regular: 0.02";
  const ReproduceParams r = ParseReproduceParams(Replace(y, cable, "\ncable_units:\n  lambda1_regular: 0.5"), "r.yaml");
  EXPECT_EQ(r.cable_units.lambda1_regular, 0.5);
  EXPECT_EQ(r.motor_units, ReproduceParams{}.motor_units);
  const std::string motor = "\nmotor_units:\n  lambda1_regular: 0.02";
  const ReproduceParams m = ParseReproduceParams(Replace(y, motor, "\nmotor_units:\n  lambda1_regular: 0.5"), "r.yaml");
  EXPECT_EQ(m.motor_units.lambda1_regular, 0.5);
  EXPECT_EQ(m.cable_units, ReproduceParams{}.cable_units);
  ExpectError(Replace(y, "  transient_duration_s: 0.1", "  transient_duration_s: -0.1"),
              "cable_units.transient_duration_s", "-0.1");
}

}  // namespace
}  // namespace hil::config
