// Unit tests of the loop objects every caller steps: control::WinchSpeedLoop (layer 3 of one
// winch: filter, law, guards, reset) and control::DivingController (layers 1 and 2 with the
// attitude watch and the NaN guard).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "config/params.hpp"
#include "controller/dive/diving_controller.hpp"
#include "controller/speed/winch_speed_loop.hpp"
#include "interfaces/platform/winch_units.hpp"

namespace hil::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kH = 0.005;
constexpr double kRadPerDegTest = std::numbers::pi / 180.0;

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

TEST(DivingController, TheAttitudeWatchReportsEachExcursionOnceWhenItPersists) {
  const config::Params p;
  DivingController c(p.planner, p.geometry, p.sync, p.winch);
  PlannerState s = c.planner().Start({40.0, 1.5}, 10.0, 0.0);
  const double unsafe = 1.2 * p.planner.safe_heel_rad, beyond = 1.2 * p.planner.limit_heel_rad;
  const double hold = p.planner.alarm_persistence_s;
  ASSERT_GT(hold, 0.1);
  EXPECT_FALSE(c.StepPlanner(Level(10.0), s, 0.0).entered_unsafe);
  EXPECT_FALSE(c.StepPlanner(Level(10.0, unsafe), s, 0.1).entered_unsafe) << "not yet: it must persist";
  // A reading that flickers out and back (noise at the edge) never persists.
  EXPECT_FALSE(c.StepPlanner(Level(10.0), s, 0.2).entered_unsafe);
  EXPECT_FALSE(c.StepPlanner(Level(10.0, unsafe), s, 0.3).entered_unsafe);
  AttitudeEvents e = c.StepPlanner(Level(10.0, unsafe), s, 0.3 + hold);
  EXPECT_TRUE(e.entered_unsafe);
  EXPECT_FALSE(e.entered_beyond);
  EXPECT_FALSE(c.StepPlanner(Level(10.0, unsafe), s, 0.4 + hold).entered_unsafe) << "once per excursion";
  const double t = 0.5 + hold;
  EXPECT_FALSE(c.StepPlanner(Level(10.0, 0.0, beyond), s, t).entered_beyond);
  e = c.StepPlanner(Level(10.0, 0.0, beyond), s, t + hold);
  EXPECT_TRUE(e.entered_beyond);
  EXPECT_FALSE(e.entered_unsafe) << "still in the same unsafe excursion";
  EXPECT_FALSE(c.StepPlanner(Level(10.0), s, t + hold + 0.1).entered_unsafe);
  c.StepPlanner(Level(10.0, -unsafe), s, t + hold + 0.2);
  EXPECT_TRUE(c.StepPlanner(Level(10.0, -unsafe), s, t + 2 * hold + 0.2).entered_unsafe) << "a new excursion";
}

TEST(DivingController, SyncCorrectsTheSlowWinchAndPlanInstructionsAreThePlans) {
  const config::Params p;
  DivingController c(p.planner, p.geometry, p.sync, p.winch);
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
  DivingController c(p.planner, p.geometry, p.sync, p.winch);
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

// Not commanded: an instruction of 0 with the reference at rest for brake_delay_s disables the
// drive (its brake holds the winch); the next non-zero instruction enables it at once.
TEST(WinchSpeedLoop, ANotCommandedDriveIsDisabledAfterTheBrakeDelayAndReleasedByAnInstruction) {
  const config::Params p;
  WinchSpeedLoop loop(p, SpeedLaw::kArbfnnBsmc);
  WinchSpeedState x = loop.InitialState();
  const int delay_cycles = static_cast<int>(std::ceil(p.speed_loop.brake_delay_s / kH));
  int enabled_cycles = 0;
  for (int k = 0; k < delay_cycles + 10; ++k) {
    const WinchSpeedOutput out = loop.Step({0.0, {0.0, 1.1e7}, true}, x, k * kH, kH);
    EXPECT_EQ(out.status, StepStatus::kOk);
    if (out.enabled) ++enabled_cycles;
    if (!out.enabled) EXPECT_EQ(out.valve_v, 0.0);
  }
  EXPECT_GE(enabled_cycles, delay_cycles - 1) << "enabled while the delay runs";
  EXPECT_LE(enabled_cycles, delay_cycles + 1);
  EXPECT_TRUE(x.braked);
  const WinchSpeedOutput out = loop.Step({1.5, {0.0, 1.1e7}, true}, x, 10.0, kH);
  EXPECT_TRUE(out.enabled) << "an instruction releases the brake";
  EXPECT_FALSE(x.braked);
}

// A brake that does not hold: the loop never disables the drive to brake, it holds the winch at
// rest on its valve (a creeping winch is driven back towards 0).
TEST(WinchSpeedLoop, WithoutAUsableBrakeTheWinchIsHeldOnItsValve) {
  const config::Params p;
  WinchSpeedLoop loop(p, SpeedLaw::kArbfnnBsmc);
  WinchSpeedState x = loop.InitialState();
  const int delay_cycles = static_cast<int>(std::ceil(p.speed_loop.brake_delay_s / kH));
  WinchSpeedInput in{0.0, {-5.0, 1.1e7}, true};
  in.brake_usable = false;
  WinchSpeedOutput out;
  for (int k = 0; k < delay_cycles + 100; ++k) {
    out = loop.Step(in, x, k * kH, kH);
    ASSERT_TRUE(out.enabled) << "cycle " << k;
  }
  EXPECT_FALSE(x.braked);
  EXPECT_GT(out.valve_v, 0.0) << "a winch creeping out (-5 rad/s) is driven back";
}

TEST(WinchSpeedLoop, AZeroInstructionWhileTheReferenceStillMovesKeepsTheDriveEnabled) {
  const config::Params p;
  WinchSpeedLoop loop(p, SpeedLaw::kPid);
  WinchSpeedState x = loop.InitialState();
  RunFor(loop, x, 2000);  // the reference is at 1.5 m/min
  // Stopping: the reference decelerates over seconds; the brake waits for it to come to rest.
  const WinchSpeedOutput out = loop.Step({0.0, {x.filter.speed_rad_s, 1.1e7}, true}, x, 10.0, kH);
  EXPECT_TRUE(out.enabled);
  EXPECT_EQ(x.idle_s, 0.0);
}

// Layer 1 at rest: the depth hold corrects an error past hold_deadband_m at hold_speed_m_per_min
// until it is inside hold_settle_m, and gives 0 in between.
TEST(DivePlanner, AtRestTheDepthHoldCorrectsOnlyPastItsDeadBand) {
  const config::Params p;
  DivePlanner planner(p.planner, p.geometry);
  PlannerState x = planner.Start({40.0, 2.0}, 39.99, 0.0);
  const auto at = [&](double d0, double t) { return planner.Step({{d0, d0, d0, d0}, 0.0, 0.0}, x, t); };
  // A start 1 cm from the target: the short profile is over within a minute; then arrived.
  PlannerOutput out = at(40.0, 200.0);
  ASSERT_EQ(out.phase, DivePhase::kArrived);
  EXPECT_EQ(out.ideal_speed_m_per_min, 0.0);
  for (double v : out.tension_m_per_min) EXPECT_EQ(v, 0.0) << "inside the dead band: 0, the brakes hold";
  out = at(40.0 - 0.04, 201.0);
  EXPECT_EQ(out.ideal_speed_m_per_min, 0.0) << "4 cm: still inside the 5 cm dead band";
  out = at(40.0 - 0.06, 202.0);
  EXPECT_EQ(out.ideal_speed_m_per_min, p.planner.hold_speed_m_per_min) << "6 cm shallow: dive back";
  out = at(40.0 - 0.03, 203.0);
  EXPECT_EQ(out.ideal_speed_m_per_min, p.planner.hold_speed_m_per_min) << "until inside 2 cm";
  out = at(40.0 - 0.01, 204.0);
  EXPECT_EQ(out.ideal_speed_m_per_min, 0.0);
  out = at(40.0 + 0.07, 205.0);
  EXPECT_EQ(out.ideal_speed_m_per_min, -p.planner.hold_speed_m_per_min) << "too deep: haul up";
}

// Layer 1 keeps correcting the attitude at rest, and goes on until the attitude is inside
// attitude_release_fraction of the safety range (hysteresis).
TEST(DivePlanner, AtRestAnAttitudeOutsideTheSafetyRangeIsCorrectedUntilWellInside) {
  const config::Params p;
  DivePlanner planner(p.planner, p.geometry);
  PlannerState x = planner.Start({40.0, 2.0}, 40.0, 0.0);
  const double heel = 2.0 * kRadPerDegTest;  // outside the 1.5 deg safety range
  const auto at = [&](double heel_rad, double t) {
    const double dy = 7.5 * std::sin(heel_rad);  // corner depth offsets of a heel
    return planner.Step({{40.0 + dy, 40.0 + dy, 40.0 - dy, 40.0 - dy}, heel_rad, 0.0}, x, t);
  };
  PlannerOutput out = at(heel, 100.0);
  ASSERT_EQ(out.phase, DivePhase::kArrived);
  EXPECT_TRUE(out.adjusting_attitude);
  EXPECT_NE(out.tension_m_per_min[0], 0.0) << "corrects at rest";
  EXPECT_LT(out.tension_m_per_min[0] * out.tension_m_per_min[2], 0.0) << "the two sides move apart";
  out = at(1.0 * kRadPerDegTest, 101.0);
  EXPECT_TRUE(out.adjusting_attitude) << "1 deg: inside the safety range, but not yet well inside";
  out = at(0.5 * kRadPerDegTest, 102.0);
  EXPECT_FALSE(out.adjusting_attitude) << "0.5 deg: inside half the range";
  for (double v : out.tension_m_per_min) EXPECT_EQ(v, 0.0);
}

// The load watch: a tension past planner.tension_alarm_fraction of what the winch holds is
// reported once per excursion; the load sharing hauls a mooring winch in faster while its
// tension winch carries more than its share, and only while the corner moves.
TEST(DivingController, TheLoadWatchAlarmsOnceAndTheLoadSharingTakesLoadOffTheTensionCable) {
  const config::Params p;
  DivingController c(p.planner, p.geometry, p.sync, p.winch);
  const double dm = p.winch.displacement_m3_per_rev / (2.0 * std::numbers::pi);
  const double pa_per_n = p.winch.drum_radius_m / (dm * p.winch.reduction_ratio);
  std::array<double, 8> pressure{};
  pressure.fill(180e3 * pa_per_n);
  EXPECT_EQ(c.StepLoads(pressure, 1.0, 1e3).entered_high, 0u);
  pressure[1] = 240e3 * pa_per_n;  // T2 at 240 kN: past 90 % of 250 kN
  TensionEvents ev = c.StepLoads(pressure, 1.0, 1e3);
  EXPECT_EQ(ev.entered_high, 1u << 1);
  EXPECT_NEAR(ev.tension_n[1], 240e3, 1.0);
  EXPECT_EQ(c.StepLoads(pressure, 1.0, 1e3).entered_high, 0u) << "once per excursion";
  // No plan yet (instructions 0): no load sharing.
  EXPECT_EQ(c.LoadSharing()[1], 0.0);
  PlannerState ps = c.planner().Start({60.0, 2.0}, 20.0, 0.0);
  c.StepPlanner({{20.0, 20.0, 20.0, 20.0}, 0.0, 0.0}, ps, 30.0);
  ASSERT_GT(c.plan().tension_m_per_min[1], 0.0);
  c.StepLoads(pressure, 1.0, 1e3);
  EXPECT_NEAR(c.LoadSharing()[1], p.sync.load_sharing_gain_m_per_min_per_kn * 60.0, 1e-9)
      << "T2 carries 60 kN more than M2: M2 hauls in faster";
  EXPECT_EQ(c.LoadSharing()[0], 0.0);
  EXPECT_NEAR(c.PlanInstructions()[5], c.plan().mooring_m_per_min[1] + c.LoadSharing()[1], 1e-12);
}

// A slack or broken cable: its tension low-passed over planner.slack_time_s below
// planner.slack_tension_n, while its drive reports; once per excursion; not while the pressure
// chatters about a loaded mean, nor for a drive that does not report.
TEST(DivingController, ASlackCableIsFoundOnItsLowPassedTensionOnce) {
  const config::Params p;
  DivingController c(p.planner, p.geometry, p.sync, p.winch);
  const double pa_per_n = 1.0 / c.NewtonPerPascal();
  std::array<double, 8> pressure{};
  double t = 0.0;
  const auto run = [&](double seconds, double m2_n, std::uint8_t reporting) {
    std::uint8_t found = 0;
    for (int k = 0; k < static_cast<int>(seconds / 0.005); ++k, t += 0.005) {
      // A loaded cable's pressure chatters by +-6 MPa about its mean, as in the lake.
      for (std::size_t i = 0; i < 8; ++i) pressure[i] = 180e3 * pa_per_n + ((k % 2) ? 6e6 : -6e6);
      pressure[5] = m2_n * pa_per_n + ((k % 2) ? 6e6 : -6e6);
      found |= c.WatchSlack(pressure, reporting, t);
    }
    return found;
  };
  EXPECT_EQ(run(5.0, 180e3, 0xFF), 0u) << "loaded, chattering: nothing";
  // M2 snaps: its drum's inertia leaves about 10 kN; from 180 kN the low-pass passes 50 kN after
  // ln(170 / 40) = 1.45 time constants.
  const double tau = p.planner.slack_time_s;
  EXPECT_EQ(run(1.3 * tau, 10e3, 0xFF), 0u) << "the low-pass still above 50 kN";
  EXPECT_EQ(run(0.4 * tau, 10e3, 0xFF), 1u << 5) << "found, once";
  EXPECT_EQ(run(3.0, 10e3, 0xFF), 0u) << "not again while it stays slack";
  EXPECT_EQ(run(3.0, 10e3, static_cast<std::uint8_t>(~(1u << 5))), 0u) << "a drive that does not report is not judged";
  // One chattering first sample of a drive that begins to report is not a slack cable.
  DivingController fresh(p.planner, p.geometry, p.sync, p.winch);
  pressure.fill(180e3 * pa_per_n - 6e6);
  EXPECT_EQ(fresh.WatchSlack(pressure, 0xFF, 0.0), 0u);
}
}  // namespace
}  // namespace hil::control
