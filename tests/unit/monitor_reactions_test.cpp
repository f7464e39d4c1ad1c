// Unit tests of rig::ReactionMonitor: each kind of reaction passes, fails and stays open as
// docs/scenarios.md ("Reactions") says, whatever order the fault event and the alarms come in.
#include "rig/monitor/reactions.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "hil.h"

namespace hil::rig {
namespace {

using config::ReactionKind;
using config::ReactionSpec;

ReactionSpec Alarm(std::uint32_t code, double within, int fault = 0) {
  ReactionSpec r;
  r.kind = ReactionKind::kAlarm;
  r.alarm = code;
  r.alarm_name = "a";
  r.within_s = within;
  r.fault = fault;
  return r;
}

TEST(ReactionMonitor, TheSeverityCodeIsTheContractsCritical) { EXPECT_EQ(hil_SEVERITY_CRITICAL, 3); }

TEST(ReactionMonitor, AnAlarmInTimePassesWithItsDelay) {
  ReactionMonitor m({Alarm(24, 2.0)}, 1);
  m.Advance(50.0);
  EXPECT_FALSE(m.Results()[0].evaluated);  // the fault has not begun
  m.TakeAlarm(24, 2, 55.0);                // before the fault: not a reaction to it
  m.TakeFault(0, true, 60.0);
  m.Advance(61.0);
  EXPECT_FALSE(m.Results()[0].evaluated);  // open: within its 2 s
  m.TakeAlarm(24, 2, 61.5);
  m.Advance(70.0);
  EXPECT_TRUE(m.Results()[0].evaluated);
  EXPECT_TRUE(m.Results()[0].passed);
  EXPECT_DOUBLE_EQ(m.Results()[0].value, 1.5);
  EXPECT_TRUE(m.Passed());
}

TEST(ReactionMonitor, AnAlarmTooLateOrNeverFails) {
  ReactionMonitor late({Alarm(24, 2.0)}, 1);
  late.TakeFault(0, true, 60.0);
  late.TakeAlarm(24, 2, 63.0);
  late.Advance(70.0);
  EXPECT_TRUE(late.Results()[0].evaluated);
  EXPECT_FALSE(late.Results()[0].passed);
  EXPECT_DOUBLE_EQ(late.Results()[0].value, 3.0);
  ReactionMonitor never({Alarm(24, 2.0)}, 1);
  never.TakeFault(0, true, 60.0);
  never.Advance(62.5);
  EXPECT_TRUE(never.Results()[0].evaluated);
  EXPECT_FALSE(never.Results()[0].passed);
  EXPECT_FALSE(never.Passed());
}

// Two writers' samples are not ordered: the alarm may come in before the fault event.
TEST(ReactionMonitor, AnAlarmThatArrivesBeforeItsFaultEventCounts) {
  ReactionMonitor m({Alarm(24, 2.0)}, 1);
  m.TakeAlarm(24, 2, 60.5);
  m.TakeFault(0, true, 60.0);
  m.Advance(61.0);
  EXPECT_TRUE(m.Results()[0].passed);
  EXPECT_DOUBLE_EQ(m.Results()[0].value, 0.5);
}

TEST(ReactionMonitor, NoAlarmCountsEveryRaise) {
  ReactionSpec r;
  r.kind = ReactionKind::kNoAlarm;
  r.alarm = 29;
  ReactionMonitor m({r}, 0);
  EXPECT_TRUE(m.Passed());
  m.TakeAlarm(24, 2, 1.0);
  EXPECT_TRUE(m.Passed());
  m.TakeAlarm(29, 3, 2.0);
  EXPECT_FALSE(m.Passed());
  EXPECT_EQ(m.Results()[0].value, 1.0);
}

TEST(ReactionMonitor, TheMissionStateWithinItsTime) {
  ReactionSpec r;
  r.kind = ReactionKind::kMissionState;
  r.state = hil_MISSION_EMERGENCY_STOP;
  r.within_s = 1.0;
  ReactionMonitor m({r}, 1);
  m.TakeState(hil_MISSION_DIVING, 99.9);
  m.TakeFault(0, true, 100.0);
  m.TakeState(hil_MISSION_DIVING, 100.5);
  m.TakeState(hil_MISSION_EMERGENCY_STOP, 100.8);
  m.Advance(101.0);
  EXPECT_TRUE(m.Passed());
  EXPECT_NEAR(m.Results()[0].value, 0.8, 1e-9);
  // Already in the state when the fault begins: met at once.
  ReactionMonitor already({r}, 1);
  already.TakeState(hil_MISSION_EMERGENCY_STOP, 99.0);
  already.TakeFault(0, true, 100.0);
  EXPECT_TRUE(already.Passed());
  EXPECT_EQ(already.Results()[0].value, 0.0);
}

TEST(ReactionMonitor, NoCriticalAlarmBeforeTheFault) {
  ReactionSpec r;
  r.kind = ReactionKind::kNoCriticalBefore;
  ReactionMonitor m({r}, 1);
  m.TakeAlarm(99, 2, 5.0);  // an error, not critical
  m.TakeFault(0, true, 10.0);
  m.TakeAlarm(29, 3, 12.0);  // critical, but after the fault
  EXPECT_TRUE(m.Passed());
  ReactionMonitor bad({r}, 1);
  bad.TakeAlarm(29, 3, 5.0);
  bad.TakeFault(0, true, 10.0);
  EXPECT_FALSE(bad.Passed());
  EXPECT_EQ(bad.Results()[0].value, 1.0);
  // Not evaluated until the fault begins.
  ReactionMonitor open({r}, 1);
  EXPECT_FALSE(open.Results()[0].evaluated);
}

// winches_held: every winch under its limit within the time, and still at the end.
TEST(ReactionMonitor, TheWinchesHeldWithinTheirTimeAndToTheEnd) {
  ReactionSpec r;
  r.kind = ReactionKind::kWinchesHeld;
  r.within_s = 2.0;
  r.below_m_per_min = 0.05;
  const double moving[8] = {1.5, 1.5, 1.5, 1.5, 1.4, 1.4, 1.4, 1.4};
  const double held[8] = {0.0, 0.01, -0.02, 0.0, 0.0, 0.0, 0.049, 0.0};
  const double one_creeps[8] = {0.0, 0.0, 0.0, 0.3, 0.0, 0.0, 0.0, 0.0};
  const double nan_speed[8] = {0.0, 0.0, 0.0, std::nan(""), 0.0, 0.0, 0.0, 0.0};
  ReactionMonitor m({r}, 1);
  m.TakeWinchSpeeds(held, 10.0);
  EXPECT_FALSE(m.Results()[0].evaluated) << "no fault yet";
  m.TakeFault(0, true, 60.0);
  m.TakeWinchSpeeds(moving, 60.0);
  m.TakeWinchSpeeds(moving, 61.0);
  EXPECT_FALSE(m.Results()[0].evaluated) << "open within its 2 s";
  m.TakeWinchSpeeds(held, 61.5);
  m.TakeWinchSpeeds(held, 70.0);
  EXPECT_TRUE(m.Results()[0].passed);
  EXPECT_DOUBLE_EQ(m.Results()[0].value, 1.5);
  m.TakeWinchSpeeds(one_creeps, 80.0);
  EXPECT_TRUE(m.Results()[0].evaluated);
  EXPECT_FALSE(m.Results()[0].passed) << "a winch that moves again fails it";
  m.TakeWinchSpeeds(held, 81.0);
  EXPECT_FALSE(m.Results()[0].passed) << "held again 21 s after the fault: too late";
  EXPECT_DOUBLE_EQ(m.Results()[0].value, 21.0);

  ReactionMonitor n({r}, 1);
  n.TakeFault(0, true, 60.0);
  n.TakeWinchSpeeds(nan_speed, 60.5);
  n.TakeWinchSpeeds(nan_speed, 63.0);
  EXPECT_TRUE(n.Results()[0].evaluated);
  EXPECT_FALSE(n.Results()[0].passed) << "a NaN speed is not held";
}

}  // namespace
}  // namespace hil::rig
