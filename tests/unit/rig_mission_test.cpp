// Unit tests of controller/mission: the MissionManager state machine over a real DivePlanner
// (params.yaml's planner and geometry). Every refusal must leave the state as it was.
#include "controller/mission/mission_manager.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "config/params_loader.hpp"

namespace hil::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

class Mission : public ::testing::Test {
 protected:
  Mission() : params_(config::DefaultParams()), planner_(params_.planner, params_.geometry), m_(planner_, {}) {}

  static MissionRequest Start(double target = 40.0, double speed = 1.5) {
    return {MissionCommandKind::kStart, target, speed};
  }
  static MissionRequest Cmd(MissionCommandKind k) { return {k, 0.0, 0.0}; }
  static PlannerOutput Phase(DivePhase p) {
    PlannerOutput o;
    o.phase = p;
    return o;
  }
  // READY, then a dive from 10 m to `target` started at t = 0.
  void StartDive(double target = 40.0, double speed = 1.5) {
    m_.SetPlantSeen(true);
    ASSERT_EQ(m_.state(), MissionState::kReady);
    const MissionDecision d = m_.Apply(Start(target, speed), 10.0, 0.0);
    ASSERT_TRUE(d.accepted) << d.reason;
    ASSERT_EQ(m_.state(), MissionState::kDiving);
  }
  void ExpectRefused(const MissionRequest& r, const std::string& reason, double d0 = 10.0) {
    const MissionState before = m_.state();
    const double target = m_.target_depth_m(), speed = m_.speed_m_per_min();
    const PlannerState ps = m_.planner_state();
    const MissionDecision d = m_.Apply(r, d0, 5.0);
    EXPECT_FALSE(d.accepted);
    EXPECT_EQ(std::string(d.reason), reason);
    EXPECT_EQ(m_.state(), before) << MissionStateName(m_.state());
    EXPECT_EQ(m_.target_depth_m(), target);
    EXPECT_EQ(m_.speed_m_per_min(), speed);
    EXPECT_EQ(m_.planner_state().active, ps.active);
    EXPECT_EQ(m_.planner_state().start_time_s, ps.start_time_s);
    EXPECT_EQ(m_.planner_state().start_depth_m, ps.start_depth_m);
    EXPECT_EQ(m_.planner_state().mission.target_depth_m, ps.mission.target_depth_m);
  }

  config::Params params_;
  DivePlanner planner_;
  MissionManager m_;
};

TEST_F(Mission, StartsIdleWithZeroOutputs) {
  EXPECT_EQ(m_.state(), MissionState::kIdle);
  EXPECT_TRUE(m_.outputs_zero());
  EXPECT_STREQ(MissionStateName(m_.state()), "idle");
}

TEST_F(Mission, IdleRefusesStartUntilThePlantIsSeen) {
  ExpectRefused(Start(), "not ready: plant not seen yet");
  m_.SetPlantSeen(false);
  EXPECT_EQ(m_.state(), MissionState::kIdle);
  ExpectRefused(Start(), "not ready: plant not seen yet");
  m_.SetPlantSeen(true);
  EXPECT_EQ(m_.state(), MissionState::kReady);
  EXPECT_TRUE(m_.outputs_zero());
  // Losing sight of the plant later does not go back to IDLE.
  m_.SetPlantSeen(false);
  EXPECT_EQ(m_.state(), MissionState::kReady);
}

TEST_F(Mission, IdleRefusesEveryOtherCommand) {
  ExpectRefused(Cmd(MissionCommandKind::kHold), "nothing to hold");
  ExpectRefused(Cmd(MissionCommandKind::kResume), "not holding");
  ExpectRefused(Cmd(MissionCommandKind::kAbort), "no mission to abort");
}

TEST_F(Mission, ReadyStartDives) {
  m_.SetPlantSeen(true);
  const MissionDecision d = m_.Apply(Start(40.0, 1.5), 10.0, 3.0);
  EXPECT_TRUE(d.accepted);
  EXPECT_STREQ(d.reason, "ok");
  EXPECT_EQ(m_.state(), MissionState::kDiving);
  EXPECT_FALSE(m_.outputs_zero());
  EXPECT_EQ(m_.target_depth_m(), 40.0);
  EXPECT_EQ(m_.speed_m_per_min(), 1.5);
  EXPECT_TRUE(m_.planner_state().active);
  EXPECT_EQ(m_.planner_state().mission.target_depth_m, 40.0);
  EXPECT_EQ(m_.planner_state().mission.speed_m_per_min, 1.5);
  EXPECT_EQ(m_.planner_state().start_depth_m, 10.0);
  EXPECT_EQ(m_.planner_state().start_time_s, 3.0);
  EXPECT_STREQ(MissionStateName(m_.state()), "diving");
}

TEST_F(Mission, StartIsRefusedWhileDiving) {
  StartDive();
  ExpectRefused(Start(20.0, 1.0), "a mission is in progress");
}

TEST_F(Mission, StartIsRefusedWhileSurfacing) {
  StartDive();
  ASSERT_TRUE(m_.Apply(Cmd(MissionCommandKind::kAbort), 20.0, 10.0).accepted);
  ASSERT_EQ(m_.state(), MissionState::kSurfacing);
  ExpectRefused(Start(20.0, 1.0), "a mission is in progress");
}

TEST_F(Mission, OutOfRangeStartsAreRefusedWithTheirReason) {
  m_.SetPlantSeen(true);
  for (const double target : {0.0, 0.999, 100.001, 101.0, -40.0, kNaN, kInf, -kInf}) {
    SCOPED_TRACE(target);
    ExpectRefused(Start(target, 1.5), "target depth out of range");
  }
  for (const double speed : {0.0, 0.099, 3.51, 3.6, -1.5, kNaN, kInf}) {
    SCOPED_TRACE(speed);
    ExpectRefused(Start(40.0, speed), kSpeedOutOfRange);
  }
  EXPECT_EQ(m_.state(), MissionState::kReady);
  // The bounds themselves are allowed.
  EXPECT_TRUE(m_.Apply(Start(100.0, 3.5), 10.0, 0.0).accepted);
  MissionManager other(planner_, {});
  other.SetPlantSeen(true);
  EXPECT_TRUE(other.Apply(Start(1.0, 0.1), 10.0, 0.0).accepted);
}

TEST_F(Mission, OutOfRangeStartWhileDivingKeepsTheDive) {
  StartDive(40.0, 1.5);
  ExpectRefused(Start(kNaN, 1.5), "target depth out of range");
  ExpectRefused(Start(40.0, 9.0), kSpeedOutOfRange);
  EXPECT_EQ(m_.target_depth_m(), 40.0);
}

TEST_F(Mission, CustomLimitsAreEnforced) {
  MissionManager m(planner_, MissionLimits{5.0, 50.0, 0.5, 2.0});
  m.SetPlantSeen(true);
  EXPECT_STREQ(m.Apply(Start(60.0, 1.0), 10.0, 0.0).reason, "target depth out of range");
  EXPECT_STREQ(m.Apply(Start(4.0, 1.0), 10.0, 0.0).reason, "target depth out of range");
  EXPECT_STREQ(m.Apply(Start(40.0, 2.5), 10.0, 0.0).reason, kSpeedOutOfRange);
  EXPECT_STREQ(m.Apply(Start(40.0, 0.4), 10.0, 0.0).reason, kSpeedOutOfRange);
  EXPECT_EQ(m.state(), MissionState::kReady);
  EXPECT_TRUE(m.Apply(Start(50.0, 2.0), 10.0, 0.0).accepted);
}

TEST_F(Mission, StartWithoutAValidDepthReadingIsRefused) {
  m_.SetPlantSeen(true);
  ExpectRefused(Start(), "no valid depth reading", kNaN);
  ExpectRefused(Start(), "no valid depth reading", kInf);
  EXPECT_EQ(m_.state(), MissionState::kReady);
}

TEST_F(Mission, HoldAndResume) {
  StartDive(40.0, 1.5);
  const MissionDecision h = m_.Apply(Cmd(MissionCommandKind::kHold), 22.0, 480.0);
  ASSERT_TRUE(h.accepted) << h.reason;
  EXPECT_EQ(m_.state(), MissionState::kHolding);
  EXPECT_FALSE(m_.outputs_zero());
  // Layer 1 now decelerates on its ramp from the time of the hold and holds where it comes to
  // rest; the mission's target is kept for the resume.
  EXPECT_EQ(m_.planner_state().stop_time_s, 480.0);
  EXPECT_EQ(m_.planner_state().mission.target_depth_m, 40.0);
  EXPECT_EQ(m_.target_depth_m(), 40.0);
  ExpectRefused(Cmd(MissionCommandKind::kHold), "nothing to hold", 22.0);
  const MissionDecision r = m_.Apply(Cmd(MissionCommandKind::kResume), 22.0, 600.0);
  ASSERT_TRUE(r.accepted) << r.reason;
  EXPECT_EQ(m_.state(), MissionState::kDiving);
  EXPECT_EQ(m_.planner_state().mission.target_depth_m, 40.0);
  EXPECT_EQ(m_.planner_state().start_depth_m, 22.0);
  EXPECT_EQ(m_.planner_state().start_time_s, 600.0);
  ExpectRefused(Cmd(MissionCommandKind::kResume), "not holding", 22.0);
}

TEST_F(Mission, ArrivalGoesFromDivingToHolding) {
  StartDive();
  for (const DivePhase p :
       {DivePhase::kIdle, DivePhase::kAccelerating, DivePhase::kCruising, DivePhase::kDecelerating}) {
    m_.Update(Phase(p));
    EXPECT_EQ(m_.state(), MissionState::kDiving);
  }
  m_.Update(Phase(DivePhase::kArrived));
  EXPECT_EQ(m_.state(), MissionState::kHolding);
  // At the target, resuming has nothing to do.
  ExpectRefused(Cmd(MissionCommandKind::kResume), "already at the target", 40.0);
  // A new mission may start from HOLDING.
  const MissionDecision d = m_.Apply(Start(20.0, 1.0), 40.0, 1300.0);
  EXPECT_TRUE(d.accepted) << d.reason;
  EXPECT_EQ(m_.state(), MissionState::kDiving);
  EXPECT_EQ(m_.target_depth_m(), 20.0);
}

TEST_F(Mission, AbortSurfacesToTheStartDepthThenAborted) {
  StartDive(40.0, 1.5);
  const MissionDecision a = m_.Apply(Cmd(MissionCommandKind::kAbort), 25.0, 600.0);
  ASSERT_TRUE(a.accepted) << a.reason;
  EXPECT_EQ(m_.state(), MissionState::kSurfacing);
  EXPECT_FALSE(m_.outputs_zero());
  EXPECT_EQ(m_.target_depth_m(), 10.0);  // back to where the dive started
  EXPECT_EQ(m_.planner_state().mission.target_depth_m, 10.0);
  EXPECT_EQ(m_.planner_state().start_depth_m, 25.0);
  ExpectRefused(Cmd(MissionCommandKind::kAbort), "no mission to abort", 25.0);
  m_.Update(Phase(DivePhase::kCruising));
  EXPECT_EQ(m_.state(), MissionState::kSurfacing);
  m_.Update(Phase(DivePhase::kArrived));
  EXPECT_EQ(m_.state(), MissionState::kAborted);
  EXPECT_STREQ(MissionStateName(m_.state()), "aborted");
  // ABORTED is final for the arrival logic and accepts a new start.
  m_.Update(Phase(DivePhase::kArrived));
  EXPECT_EQ(m_.state(), MissionState::kAborted);
  ExpectRefused(Cmd(MissionCommandKind::kAbort), "no mission to abort");
  ExpectRefused(Cmd(MissionCommandKind::kHold), "nothing to hold");
  ExpectRefused(Cmd(MissionCommandKind::kResume), "not holding");
  EXPECT_TRUE(m_.Apply(Start(30.0, 1.0), 10.0, 900.0).accepted);
  EXPECT_EQ(m_.state(), MissionState::kDiving);
}

TEST_F(Mission, AbortFromHolding) {
  StartDive(40.0, 1.5);
  ASSERT_TRUE(m_.Apply(Cmd(MissionCommandKind::kHold), 30.0, 700.0).accepted);
  ASSERT_TRUE(m_.Apply(Cmd(MissionCommandKind::kAbort), 30.0, 720.0).accepted);
  EXPECT_EQ(m_.state(), MissionState::kSurfacing);
  EXPECT_EQ(m_.target_depth_m(), 10.0);
}

TEST_F(Mission, ArrivalOutsideAMissionChangesNothing) {
  m_.Update(Phase(DivePhase::kArrived));
  EXPECT_EQ(m_.state(), MissionState::kIdle);
  m_.SetPlantSeen(true);
  m_.Update(Phase(DivePhase::kArrived));
  EXPECT_EQ(m_.state(), MissionState::kReady);
}

class EmergencyStopFrom : public Mission, public ::testing::WithParamInterface<MissionState> {
 protected:
  void Reach(MissionState s) {
    if (s == MissionState::kIdle) return;
    m_.SetPlantSeen(true);
    if (s == MissionState::kReady) return;
    ASSERT_TRUE(m_.Apply(Start(40.0, 1.5), 10.0, 0.0).accepted);
    if (s == MissionState::kDiving) return;
    if (s == MissionState::kHolding) {
      ASSERT_TRUE(m_.Apply(Cmd(MissionCommandKind::kHold), 20.0, 400.0).accepted);
      return;
    }
    ASSERT_TRUE(m_.Apply(Cmd(MissionCommandKind::kAbort), 20.0, 400.0).accepted);
    if (s == MissionState::kSurfacing) return;
    m_.Update(Phase(DivePhase::kArrived));
    ASSERT_EQ(m_.state(), MissionState::kAborted);
  }
};

TEST_P(EmergencyStopFrom, LatchesAndRefusesEverythingAfter) {
  Reach(GetParam());
  ASSERT_EQ(m_.state(), GetParam());
  const MissionDecision d = m_.Apply(Cmd(MissionCommandKind::kEmergencyStop), 20.0, 500.0);
  EXPECT_TRUE(d.accepted) << d.reason;
  EXPECT_EQ(m_.state(), MissionState::kEmergencyStop);
  EXPECT_TRUE(m_.outputs_zero());
  EXPECT_FALSE(m_.planner_state().active);
  EXPECT_STREQ(MissionStateName(m_.state()), "emergency stop");
  for (const MissionCommandKind k : {MissionCommandKind::kHold, MissionCommandKind::kResume, MissionCommandKind::kAbort,
                                     MissionCommandKind::kEmergencyStop}) {
    ExpectRefused(Cmd(k), "emergency stop is latched", 20.0);
  }
  ExpectRefused(Start(30.0, 1.0), "emergency stop is latched", 20.0);
  // Nothing else gets it out: not the plant, not an arrival.
  m_.SetPlantSeen(true);
  m_.Update(Phase(DivePhase::kArrived));
  EXPECT_EQ(m_.state(), MissionState::kEmergencyStop);
  EXPECT_TRUE(m_.outputs_zero());
}

INSTANTIATE_TEST_SUITE_P(AnyState, EmergencyStopFrom,
                         ::testing::Values(MissionState::kIdle, MissionState::kReady, MissionState::kDiving,
                                           MissionState::kHolding, MissionState::kSurfacing, MissionState::kAborted),
                         [](const ::testing::TestParamInfo<MissionState>& i) {
                           std::string n = MissionStateName(i.param);
                           for (char& c : n)
                             if (c == ' ') c = '_';
                           return n;
                         });

TEST(MissionStateNames, EveryState) {
  EXPECT_STREQ(MissionStateName(MissionState::kIdle), "idle");
  EXPECT_STREQ(MissionStateName(MissionState::kReady), "ready");
  EXPECT_STREQ(MissionStateName(MissionState::kDiving), "diving");
  EXPECT_STREQ(MissionStateName(MissionState::kHolding), "holding");
  EXPECT_STREQ(MissionStateName(MissionState::kSurfacing), "surfacing");
  EXPECT_STREQ(MissionStateName(MissionState::kAborted), "aborted");
  EXPECT_STREQ(MissionStateName(MissionState::kEmergencyStop), "emergency stop");
}

}  // namespace
}  // namespace hil::control
