// Unit tests of the loop objects every caller steps: control::WinchSpeedLoop (layer 3 of one
// winch: filter, law, guards, reset) and control::DivingController (layers 1 and 2 with the
// attitude watch and the NaN guard).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "config/params.hpp"
#include "controller/dive/diving_controller.hpp"
#include "controller/speed/winch_speed_loop.hpp"
#include "interfaces/platform/winch_units.hpp"

namespace hil::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kH = 0.005;

// Steps a loop towards 1.5 m/min from rest against a winch that follows its reference at half
// the speed.
double RunFor(WinchSpeedLoop& loop, WinchSpeedState& x, int cycles, double instruction = 1.5) {
  double u = 0.0;
  for (int k = 0; k < cycles; ++k) {
    const double follow = 0.5 * x.filter.speed_rad_s;
    const WinchSpeedOutput out = loop.Step({instruction, {follow, 1.1e7}, true}, x, k * kH, kH);
    EXPECT_EQ(out.status, StepStatus::kOk);
    EXPECT_TRUE(out.enabled);
    u = out.valve_v;
  }
  return u;
}

TEST(WinchSpeedLoop, BothLawsDriveTheValveTowardsTheInstruction) {
  const config::Params p;
  for (SpeedLaw law : {SpeedLaw::kArbfnnBsmc, SpeedLaw::kPid}) {
    WinchSpeedLoop loop(p, law);
    EXPECT_EQ(loop.law(), law);
    WinchSpeedState x = loop.InitialState();
    const double u = RunFor(loop, x, 400);
    EXPECT_TRUE(std::isfinite(u));
    EXPECT_GT(u, 0.0) << "a winch slower than its instruction is opened further (law " << static_cast<int>(law) << ")";
  }
}

TEST(WinchSpeedLoop, LostInputsGiveTheSafeOutputAndAResetState) {
  const config::Params p;
  WinchSpeedLoop loop(p, SpeedLaw::kArbfnnBsmc);
  WinchSpeedState x = loop.InitialState();
  RunFor(loop, x, 300);
  EXPECT_NE(x.filter.speed_rad_s, 0.0) << "the filter moved";
  const WinchSpeedOutput out = loop.Step({1.5, {0.1, 1.1e7}, false}, x, 2.0, kH);
  EXPECT_EQ(out.status, StepStatus::kInputsLost);
  EXPECT_FALSE(out.enabled);
  EXPECT_EQ(out.valve_v, 0.0);
  // Back to where it started: the same cycle from a fresh state gives the same command.
  WinchSpeedState fresh = loop.InitialState();
  const WinchSpeedOutput a = loop.Step({1.5, {0.0, 1.1e7}, true}, x, 0.0, kH);
  const WinchSpeedOutput b = loop.Step({1.5, {0.0, 1.1e7}, true}, fresh, 0.0, kH);
  EXPECT_EQ(a.valve_v, b.valve_v);
}

TEST(WinchSpeedLoop, ANonFiniteCommandIsNeverPassedOn) {
  const config::Params p;
  for (SpeedLaw law : {SpeedLaw::kArbfnnBsmc, SpeedLaw::kPid}) {
    WinchSpeedLoop loop(p, law);
    WinchSpeedState x = loop.InitialState();
    for (const WinchSpeedInput in :
         {WinchSpeedInput{kNaN, {0.0, 1.1e7}, true}, WinchSpeedInput{1.5, {kNaN, 1.1e7}, true},
          WinchSpeedInput{1.5, {0.0, std::numeric_limits<double>::infinity()}, true}}) {
      const WinchSpeedOutput out = loop.Step(in, x, 0.0, kH);
      EXPECT_TRUE(std::isfinite(out.valve_v));
      if (!out.enabled) {
        EXPECT_EQ(out.valve_v, 0.0);
      }
    }
  }
}

TEST(WinchSpeedLoop, ACommandAtTheValveLimitIsSaturated) {
  config::Params p;
  WinchSpeedLoop loop(p, SpeedLaw::kPid);
  WinchSpeedState x = loop.InitialState();
  // 3.5 m/min against a winch at rest, for a while: the PID's integral reaches the limit.
  WinchSpeedOutput out;
  for (int k = 0; k < 4000; ++k) out = loop.Step({3.5, {0.0, 1.1e7}, true}, x, k * kH, kH);
  EXPECT_TRUE(out.saturated);
  EXPECT_LE(std::abs(out.valve_v), p.winch.valve_limit_v);
}

PlannerInput Level(double depth, double heel = 0.0, double trim = 0.0) {
  return {{depth, depth, depth, depth}, heel, trim};
}

TEST(DivingController, TheAttitudeWatchReportsEachExcursionOnce) {
  const config::Params p;
  DivingController c(p.planner, p.geometry, p.sync);
  PlannerState s = c.planner().Start({40.0, 1.5}, 10.0, 0.0);
  const double unsafe = 1.2 * p.planner.safe_heel_rad, beyond = 1.2 * p.planner.limit_heel_rad;
  EXPECT_FALSE(c.StepPlanner(Level(10.0), s, 0.0).entered_unsafe);
  AttitudeEvents e = c.StepPlanner(Level(10.0, unsafe), s, 0.1);
  EXPECT_TRUE(e.entered_unsafe);
  EXPECT_FALSE(e.entered_beyond);
  EXPECT_FALSE(c.StepPlanner(Level(10.0, unsafe), s, 0.2).entered_unsafe) << "once per excursion";
  e = c.StepPlanner(Level(10.0, 0.0, beyond), s, 0.3);
  EXPECT_TRUE(e.entered_beyond);
  EXPECT_FALSE(e.entered_unsafe) << "still in the unsafe range";
  EXPECT_FALSE(c.StepPlanner(Level(10.0), s, 0.4).entered_unsafe);
  EXPECT_TRUE(c.StepPlanner(Level(10.0, -unsafe), s, 0.5).entered_unsafe) << "a new excursion";
}

TEST(DivingController, SyncCorrectsTheSlowWinchAndPlanInstructionsAreThePlans) {
  const config::Params p;
  DivingController c(p.planner, p.geometry, p.sync);
  PlannerState s = c.planner().Start({40.0, 1.5}, 10.0, 0.0);
  for (int k = 0; k <= 700; ++k) c.StepPlanner(Level(10.0 + 1.5 * k * 0.1 / 60.0), s, k * 0.1);
  const WinchInstructions plan = c.PlanInstructions();
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(plan[i], c.plan().tension_m_per_min[i]);
  ASSERT_GT(c.plan().ideal_speed_m_per_min, 1.0) << "cruising";
  WinchInstructions measured{};
  for (std::size_t i = 0; i < 8; ++i) measured[i] = plan[i];
  measured[0] = 0.5 * plan[0];  // T1 lags
  const WinchInstructions v = c.StepSync(measured);
  EXPECT_GT(v[0], plan[0]) << "the lagging winch is asked for more (35)";
}

TEST(DivingController, ANaNPlanGivesZeroInstructions) {
  const config::Params p;
  DivingController c(p.planner, p.geometry, p.sync);
  PlannerOutput bad;
  bad.tension_m_per_min = {kNaN, 1.0, 1.0, 1.0};
  bad.mooring_m_per_min = {1.0, kNaN, 1.0, 1.0};
  bad.ideal_speed_m_per_min = 1.0;
  bad.mooring_ideal_m_per_min = 1.0;
  c.SetPlan(bad);
  for (const WinchInstructions& v :
       {c.PlanInstructions(), c.StepSync({1, 1, 1, 1, 1, 1, 1, 1}), c.StepSync({kNaN, 1, 1, 1, 1, 1, 1, 1})})
    for (double x : v) EXPECT_TRUE(std::isfinite(x));
  EXPECT_EQ(c.PlanInstructions()[0], 0.0);
  EXPECT_EQ(c.PlanInstructions()[5], 0.0);
}

}  // namespace
}  // namespace hil::control
