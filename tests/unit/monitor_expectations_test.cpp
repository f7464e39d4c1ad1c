// Unit tests of rig/monitor/expectations (a scenario's `expect`, judged row by row) and of the
// signal catalogue of config/expectation: bounds always, never and eventually, windows of time,
// phase and state, rows without a value, and the reported worst value and its time.
#include "rig/monitor/expectations.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "config/params_loader.hpp"
#include "config/scenario.hpp"

namespace hil::rig {
namespace {

using config::ExpectSpec;
using config::Signal;
using config::SignalSlot;

constexpr int kCruising = 2, kDiving = 2, kHolding = 3;  // DivePhase, MissionState values

ExpectSpec Spec(Signal s, ExpectSpec::Condition c, double lo, double hi, int winch = 0) {
  ExpectSpec e;
  e.slot = SignalSlot(s, winch);
  e.condition = c;
  e.lo = lo;
  e.hi = hi;
  return e;
}

SignalRow Row(double t, double heel, int phase = kCruising, int state = kDiving) {
  SignalRow r;
  r.t_s = t;
  r.phase = phase;
  r.state = state;
  r.values.fill(std::numeric_limits<double>::quiet_NaN());
  r.values[static_cast<std::size_t>(SignalSlot(Signal::kHeel))] = heel;
  return r;
}

TEST(SignalCatalogue, NamesRoundTripAndUnknownOnesAreRefused) {
  EXPECT_EQ(config::SignalNames().size(), static_cast<std::size_t>(config::kSignalValues));
  for (int k = 0; k < config::kSignalValues; ++k) EXPECT_EQ(config::ParseSignal(config::SignalName(k)), k);
  EXPECT_EQ(config::ParseSignal("heel_deg"), SignalSlot(Signal::kHeel));
  EXPECT_EQ(config::ParseSignal("winch_speed_error_pct.T3"), SignalSlot(Signal::kWinchSpeedErrorPct, 2));
  EXPECT_EQ(config::ParseSignal("cable_tension_n.M4"), SignalSlot(Signal::kCableTension, 7));
  for (const char* bad : {"", "heel", "heel_deg.T1", "valve_v", "valve_v.T5", "valve_v.", "valve_v.t1", "x.T1"})
    EXPECT_FALSE(config::ParseSignal(bad)) << bad;
}

TEST(Expectations, BelowIsOnTheMagnitudeAndReportsTheWorstAndWhen) {
  ExpectationMonitor m({Spec(Signal::kHeel, ExpectSpec::Condition::kBelow, 0, 1.0)});
  EXPECT_FALSE(m.Results()[0].evaluated);
  m.Take(Row(0.1, 0.2));
  m.Take(Row(0.2, -0.7));
  m.Take(Row(0.3, 0.5));
  const ExpectationResult& r = m.Results()[0];
  EXPECT_TRUE(r.evaluated);
  EXPECT_TRUE(r.passed);
  EXPECT_DOUBLE_EQ(r.value, 0.7);
  EXPECT_DOUBLE_EQ(r.at_s, 0.2);
  EXPECT_DOUBLE_EQ(r.limit, 1.0);
  EXPECT_TRUE(r.upper_bound);
  EXPECT_EQ(r.name, "expect[0] heel_deg below 1");
  m.Take(Row(0.4, -1.0));  // on the bound is not below it
  EXPECT_FALSE(m.Results()[0].passed);
  EXPECT_DOUBLE_EQ(m.Results()[0].value, 1.0);
  EXPECT_DOUBLE_EQ(m.Results()[0].at_s, 0.4);
  m.Take(Row(0.5, 0.0));  // a violation is for good
  EXPECT_FALSE(m.Passed());
}

TEST(Expectations, WithinAndAboveReportTheSignedValueAndTheNearerBound) {
  ExpectationMonitor m({Spec(Signal::kHeel, ExpectSpec::Condition::kWithin, -1.0, 2.0),
                        Spec(Signal::kHeel, ExpectSpec::Condition::kAbove, -0.5, 0)});
  m.Take(Row(1.0, 0.0));
  m.Take(Row(2.0, -0.9));
  m.Take(Row(3.0, 1.5));
  const ExpectationResult& w = m.Results()[0];
  EXPECT_TRUE(w.passed);
  EXPECT_DOUBLE_EQ(w.value, -0.9);  // 0.1 from its bound, nearer than 1.5's 0.5
  EXPECT_DOUBLE_EQ(w.limit, -1.0);
  EXPECT_FALSE(w.upper_bound);
  EXPECT_DOUBLE_EQ(w.at_s, 2.0);
  const ExpectationResult& a = m.Results()[1];
  EXPECT_FALSE(a.passed);
  EXPECT_DOUBLE_EQ(a.value, -0.9);
  EXPECT_DOUBLE_EQ(a.limit, -0.5);
  EXPECT_FALSE(a.upper_bound);
  EXPECT_EQ(a.name, "expect[1] heel_deg above -0.5");
  m.Take(Row(4.0, 2.5));
  EXPECT_FALSE(m.Results()[0].passed);
  EXPECT_DOUBLE_EQ(m.Results()[0].value, 2.5);
  EXPECT_DOUBLE_EQ(m.Results()[0].limit, 2.0);
  EXPECT_TRUE(m.Results()[0].upper_bound);
}

TEST(Expectations, WindowsOfTimePhaseAndStateLeaveOtherRowsOut) {
  ExpectSpec late = Spec(Signal::kHeel, ExpectSpec::Condition::kBelow, 0, 1.0);
  late.window.from_s = 600.0;
  late.window_text = "from 600 s";
  ExpectSpec cruise = Spec(Signal::kHeel, ExpectSpec::Condition::kBelow, 0, 1.0);
  cruise.window.phase = kCruising;
  ExpectSpec holding = Spec(Signal::kHeel, ExpectSpec::Condition::kBelow, 0, 1.0);
  holding.window.state = kHolding;
  ExpectationMonitor m({late, cruise, holding});
  EXPECT_EQ(m.Results()[0].name, "expect[0] heel_deg below 1 from 600 s");
  m.Take(Row(10.0, 5.0, /*phase=*/1));  // before 600 s, accelerating: only a window without bounds would see it
  m.Take(Row(700.0, 0.5));
  EXPECT_TRUE(m.Results()[0].passed);
  EXPECT_DOUBLE_EQ(m.Results()[0].value, 0.5);
  EXPECT_TRUE(m.Results()[1].passed);
  EXPECT_FALSE(m.Results()[2].evaluated);  // never holding
  m.Finish();
  EXPECT_FALSE(m.Results()[2].evaluated);
  EXPECT_FALSE(m.Passed());
}

TEST(Expectations, RowsWithoutAValueAreLeftOut) {
  ExpectationMonitor m({Spec(Signal::kWinchSpeedErrorPct, ExpectSpec::Condition::kBelow, 0, 5.0, 2)});
  m.Take(Row(1.0, 0.0));  // T3's error in percent is NaN: no instruction to measure it against
  EXPECT_FALSE(m.Results()[0].evaluated);
  SignalRow r = Row(2.0, 0.0);
  r.values[static_cast<std::size_t>(SignalSlot(Signal::kWinchSpeedErrorPct, 2))] = -3.0;
  m.Take(r);
  EXPECT_TRUE(m.Results()[0].passed);
  EXPECT_DOUBLE_EQ(m.Results()[0].value, 3.0);
}

TEST(Expectations, NeverCountsTheRowsWhereTheConditionHeldAndTheFirst) {
  ExpectSpec e = Spec(Signal::kHeel, ExpectSpec::Condition::kAbove, 2.0, 0);
  e.temporal = ExpectSpec::Temporal::kNever;
  ExpectationMonitor m({e});
  EXPECT_EQ(m.Results()[0].name, "expect[0] never heel_deg above 2");
  m.Take(Row(1.0, 1.0));
  EXPECT_TRUE(m.Results()[0].passed);
  m.Take(Row(2.0, 2.5));
  m.Take(Row(3.0, 1.0));
  m.Take(Row(4.0, 3.0));
  const ExpectationResult& r = m.Results()[0];
  EXPECT_FALSE(r.passed);
  EXPECT_DOUBLE_EQ(r.value, 2.0);
  EXPECT_DOUBLE_EQ(r.at_s, 2.0);
}

TEST(Expectations, EventuallySettlesWithinItsTimeAndIsJudgedWhenTheWindowCloses) {
  ExpectSpec e = Spec(Signal::kHeel, ExpectSpec::Condition::kBelow, 0, 0.1);
  e.temporal = ExpectSpec::Temporal::kEventually;
  e.within_s = 4.0;
  e.window.from_s = 10.0;
  e.window.to_s = 20.0;
  ExpectSpec quick = e;
  quick.within_s = 1.0;
  ExpectationMonitor m({e, quick});
  EXPECT_EQ(m.Results()[0].name, "expect[0] heel_deg below 0.1 within 4 s");
  for (double t : {10.0, 11.0, 12.0}) m.Take(Row(t, 0.5));
  m.Take(Row(12.5, 0.05));
  m.Take(Row(13.0, 0.2));  // not yet: it has to stay
  for (double t : {13.5, 14.0, 19.0}) m.Take(Row(t, 0.05));
  EXPECT_FALSE(m.Results()[0].evaluated);  // the window is open
  m.Take(Row(21.0, 1.0));                  // past it: judged, and this row is not in it
  for (const ExpectationResult& r : m.Results()) {
    EXPECT_TRUE(r.evaluated);
    EXPECT_DOUBLE_EQ(r.value, 3.5);  // settled at 13.5 s, 3.5 s after the window opened
    EXPECT_DOUBLE_EQ(r.at_s, 13.5);
  }
  EXPECT_TRUE(m.Results()[0].passed);
  EXPECT_FALSE(m.Results()[1].passed);  // within 1 s it did not
  EXPECT_DOUBLE_EQ(m.Results()[1].limit, 1.0);
}

TEST(Expectations, EventuallyFailsWhenItSettlesTooLateOrNever) {
  ExpectSpec e = Spec(Signal::kHeel, ExpectSpec::Condition::kBelow, 0, 0.1);
  e.temporal = ExpectSpec::Temporal::kEventually;
  e.within_s = 3.0;
  ExpectationMonitor late({e}), never({e}), soon({e});
  for (double t = 0.0; t < 5.0; t += 1.0) late.Take(Row(t, t < 4.0 ? 0.5 : 0.0));
  late.Finish();
  EXPECT_TRUE(late.Results()[0].evaluated);
  EXPECT_FALSE(late.Results()[0].passed);
  EXPECT_DOUBLE_EQ(late.Results()[0].value, 4.0);
  for (double t = 0.0; t < 5.0; t += 1.0) never.Take(Row(t, 0.5));
  never.Finish();
  EXPECT_FALSE(never.Results()[0].passed);
  EXPECT_DOUBLE_EQ(never.Results()[0].at_s, -1.0);
  for (double t = 0.0; t < 5.0; t += 1.0) soon.Take(Row(t, t < 2.0 ? 0.5 : 0.0));
  soon.Finish();
  EXPECT_TRUE(soon.Results()[0].passed);
  EXPECT_DOUBLE_EQ(soon.Results()[0].value, 2.0);
  EXPECT_TRUE(soon.Passed());
}

TEST(Expectations, NoneIsAPass) {
  ExpectationMonitor m({});
  EXPECT_TRUE(m.Passed());
  m.Finish();
  EXPECT_TRUE(m.Passed());
}

// ---- the scenario's `expect` -----------------------------------------------------------------

config::Scenario Parse(const std::string& expect) {
  const std::string text =
      "name: e\nduration_s: 1380\ninitial: {depth_m: 10}\n"
      "mission:\n  - {at_s: 0, command: start, target_depth_m: 40, speed_m_per_min: 1.5}\n"
      "faults:\n  - {kind: sensor_bias, target: depth1, at_s: 60, value: 0.2}\n"
      "expect:\n" +
      expect;
  return config::ParseScenario(text, "e.yaml", config::DefaultCriteria(config::DefaultParams()));
}

TEST(ExpectParse, SignalBoundsWindowsAndReactionsInOneList) {
  const config::Scenario s = Parse(
      "  - {signal: depth_error_m, below: 0.2, during: cruising}\n"
      "  - {signal: heel_deg, within: [-1, 1], from_s: 600}\n"
      "  - {signal: winch_speed_error_pct.T3, below: 5, while: diving}\n"
      "  - {signal: can_bus_load_pct, below: 50}\n"
      "  - {signal: heel_deg, above: 2, never: true}\n"
      "  - {signal: depth_m, within: [39.5, 40.5], eventually_within_s: 1300}\n"
      "  - {alarm: depth_meter_disagree, within_s: 2}\n");
  ASSERT_EQ(s.expectations.size(), 6u);
  ASSERT_EQ(s.reactions.size(), 1u);
  EXPECT_EQ(s.reactions[0].alarm_name, "depth_meter_disagree");
  EXPECT_EQ(s.expectations[0].Name(0), "expect[0] depth_error_m below 0.2 during cruising");
  EXPECT_EQ(s.expectations[0].window.phase, kCruising);
  EXPECT_EQ(s.expectations[1].Name(1), "expect[1] heel_deg within [-1, 1] from 600 s");
  EXPECT_EQ(s.expectations[2].window.state, kDiving);
  EXPECT_EQ(s.expectations[2].slot, SignalSlot(Signal::kWinchSpeedErrorPct, 2));
  EXPECT_EQ(s.expectations[4].temporal, ExpectSpec::Temporal::kNever);
  EXPECT_EQ(s.expectations[5].temporal, ExpectSpec::Temporal::kEventually);
  EXPECT_EQ(s.expectations[5].within_s, 1300.0);
}

struct BadExpect {
  const char* label;
  std::string item, key, value, problem;
};

class ExpectBadInput : public ::testing::TestWithParam<BadExpect> {};

TEST_P(ExpectBadInput, IsRefusedNamingKeyAndValue) {
  const BadExpect& c = GetParam();
  try {
    Parse(c.item);
    ADD_FAILURE() << "accepted: " << c.item;
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_EQ(e.value(), c.value) << e.what();
    EXPECT_EQ(e.problem(), c.problem) << e.what();
    EXPECT_FALSE(e.expected().empty());
  }
}

INSTANTIATE_TEST_SUITE_P(
    All, ExpectBadInput,
    ::testing::Values(
        BadExpect{"not_a_list", "  signal: heel_deg\n", "expect", "{signal: heel_deg}", "is not a list"},
        BadExpect{"unknown_signal", "  - {signal: roll_deg, below: 1}\n", "expect[0].signal", "roll_deg",
                  "is not a signal"},
        BadExpect{"unknown_winch", "  - {signal: valve_v.T9, below: 1}\n", "expect[0].signal", "valve_v.T9",
                  "is not a signal"},
        BadExpect{"no_bound", "  - {signal: heel_deg}\n", "expect[0]", "{signal: heel_deg}", "has no bound"},
        BadExpect{"two_bounds", "  - {signal: heel_deg, below: 1, above: 0}\n", "expect[0]",
                  "{signal: heel_deg, below: 1, above: 0}", "has more than one bound"},
        BadExpect{"negative_below", "  - {signal: heel_deg, below: -1}\n", "expect[0].below", "-1", "is out of range"},
        BadExpect{"nan_below", "  - {signal: heel_deg, below: .nan}\n", "expect[0].below", ".nan", "is out of range"},
        BadExpect{"within_one", "  - {signal: heel_deg, within: [1]}\n", "expect[0].within", "[1]", "is not a pair"},
        BadExpect{"within_text", "  - {signal: heel_deg, within: [a, 1]}\n", "expect[0].within", "[a, 1]",
                  "is not a pair of numbers"},
        BadExpect{"within_reversed", "  - {signal: heel_deg, within: [1, -1]}\n", "expect[0].within", "[1, -1]",
                  "has low above high"},
        BadExpect{"never_and_eventually", "  - {signal: heel_deg, below: 1, never: true, eventually_within_s: 3}\n",
                  "expect[0]", "{signal: heel_deg, below: 1, never: true, eventually_within_s: 3}",
                  "is both never and eventually"},
        BadExpect{"eventually_past_the_end", "  - {signal: heel_deg, below: 1, eventually_within_s: 2000}\n",
                  "expect[0].eventually_within_s", "2000", "is out of range"},
        BadExpect{"unknown_phase", "  - {signal: heel_deg, below: 1, during: cruise}\n", "expect[0].during", "cruise",
                  "is not a phase of the dive profile"},
        BadExpect{"unknown_state", "  - {signal: heel_deg, below: 1, while: sinking}\n", "expect[0].while", "sinking",
                  "is not a mission state"},
        BadExpect{"window_backwards", "  - {signal: heel_deg, below: 1, from_s: 600, to_s: 500}\n", "expect[0].to_s",
                  "500", "is not after from_s"},
        BadExpect{"unknown_key", "  - {signal: heel_deg, below: 1, after_s: 600}\n", "expect[0].after_s", "600",
                  "is an unknown key"},
        BadExpect{"reaction_unknown_alarm", "  - {alarm: depth_gone, within_s: 2}\n", "expect[0].alarm", "depth_gone",
                  "is not an alarm"}),
    [](const ::testing::TestParamInfo<BadExpect>& i) { return std::string(i.param.label); });

TEST(ExpectParse, TooManyChecksAreRefused) {
  std::string items;
  for (std::size_t i = 0; i <= config::kMaxChecks; ++i) items += "  - {signal: heel_deg, below: 1}\n";
  try {
    Parse(items);
    ADD_FAILURE() << "accepted " << config::kMaxChecks + 1 << " expectations";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), "expect");
    EXPECT_EQ(e.problem(), "are too many");
  }
}

}  // namespace
}  // namespace hil::rig
