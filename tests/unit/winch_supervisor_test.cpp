// Unit tests of control::WinchSupervisor: a winch that does not follow its reference is
// faulted, stalled or running away, after supervise_time_s; one the loop is bringing back is
// not; noise and a disabled drive are not faults; the fault is latched.
#include "controller/speed/winch_supervisor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace hil::control {
namespace {

constexpr double kH = 0.005;  // layer 3's period

class WinchSupervisorTest : public ::testing::Test {
 protected:
  config::SpeedLoopParams p_{};
  WinchSupervisor sup_{p_};
  WinchSupervisorState x_{};
  // Steps from t0 for `seconds` with reference(t) and speed(t); the time of the first fault (< 0: none).
  template <typename R, typename S>
  double Run(double t0, double seconds, R ref, S speed, bool enabled = true) {
    for (double t = t0; t < t0 + seconds; t += kH)
      if (sup_.Step(ref(t), speed(t), enabled, x_, t) != WinchFault::kNone) return t;
    return -1.0;
  }
};

TEST_F(WinchSupervisorTest, AFollowingWinchWithTheLakesNoiseIsNeverFaulted) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0.0, 0.02);
  EXPECT_LT(Run(
                0.0, 600.0, [](double t) { return std::min(17.4, 0.3 * t); },
                [&](double t) { return std::min(17.4, 0.3 * t) - 0.2 + n(rng); }),
            0.0);
  EXPECT_EQ(x_.fault, WinchFault::kNone);
}

TEST_F(WinchSupervisorTest, AHeldDrumIsStalledOnceItsReferenceIsFarEnough) {
  // The reference ramps at 0.3 rad/s^2: 3 rad/s at 10 s, then 1 s without progress.
  const double t = Run(
      0.0, 30.0, [](double t) { return 0.3 * t; }, [](double) { return 0.0; });
  EXPECT_NEAR(t, 11.0, 2 * kH);
  EXPECT_EQ(x_.fault, WinchFault::kStalled);
}

TEST_F(WinchSupervisorTest, AnInvertedValveRunsAway) {
  const double t = Run(
      0.0, 10.0, [](double) { return 17.0; }, [](double t) { return 17.0 - 4.0 * t; });
  // Off from 4.13 s, standing (below the stall speed) and then turning the other way; faulted
  // 1 s later, as running away.
  EXPECT_NEAR(t, 5.13, 2 * kH);
  EXPECT_EQ(x_.fault, WinchFault::kRunaway);
  EXPECT_EQ(sup_.Step(17.0, 17.0, true, x_, 20.0), WinchFault::kRunaway);  // latched
}

TEST_F(WinchSupervisorTest, AWinchTheLoopIsBringingBackIsNotFaulted) {
  // Re-enabled while it creeps at -4.5 rad/s, it comes back at 0.6 rad/s^2 (its torque margin):
  // 7.5 s beyond the bound, always making progress.
  EXPECT_LT(Run(
                0.0, 10.0, [](double) { return 0.0; }, [](double t) { return std::min(0.0, -4.5 + 0.6 * t); }),
            0.0);
  EXPECT_EQ(x_.fault, WinchFault::kNone);
}

TEST_F(WinchSupervisorTest, AStuckValveThatKeepsTheWinchGoingRunsAway) {
  // The reference decelerates at 0.3 rad/s^2 from 17 rad/s; the winch keeps its speed.
  const double t = Run(
      0.0, 30.0, [](double t) { return std::max(0.0, 17.0 - 0.3 * t); }, [](double) { return 17.0; });
  EXPECT_NEAR(t, 11.0, 2 * kH);  // 3 rad/s faster than asked at 10 s
  EXPECT_EQ(x_.fault, WinchFault::kRunaway);
}

TEST_F(WinchSupervisorTest, AWinchThatLagsTheRightWayIsNotFaulted) {
  EXPECT_LT(Run(
                0.0, 60.0, [](double) { return 17.8; }, [](double) { return 13.2; }),
            0.0);
  EXPECT_EQ(x_.fault, WinchFault::kNone);
}

TEST_F(WinchSupervisorTest, ADisabledDriveOrANonFiniteSampleIsNotJudged) {
  EXPECT_LT(Run(
                0.0, 10.0, [](double) { return 17.0; }, [](double) { return 0.0; }, false),
            0.0);
  EXPECT_EQ(sup_.Step(17.0, std::nan(""), true, x_, 11.0), WinchFault::kNone);
  EXPECT_EQ(x_.off_since_s, -1.0);
  EXPECT_STREQ(WinchFaultName(WinchFault::kRunaway), "running away");
  EXPECT_STREQ(WinchFaultName(WinchFault::kStalled), "stalled");
}

// The brake check: a winch that turns while its brake is on has a brake that does not hold;
// a braked winch at rest, noise under the stall speed, or a turning winch without its brake on
// does not.
TEST_F(WinchSupervisorTest, AWinchTurningWhileBrakedHasAFailedBrake) {
  double t = 0.0;
  for (; t < 5.0; t += kH) EXPECT_FALSE(sup_.BrakeFailed(true, 0.01 * std::sin(t), x_, t));
  for (; t < 10.0; t += kH) EXPECT_FALSE(sup_.BrakeFailed(false, 15.0, x_, t)) << "turning unbraked";
  for (; t < 10.0 + p_.supervise_time_s - 0.01; t += kH) EXPECT_FALSE(sup_.BrakeFailed(true, -8.7, x_, t));
  double found = -1.0;
  for (; t < 12.0 && found < 0.0; t += kH)
    if (sup_.BrakeFailed(true, -8.7, x_, t)) found = t;
  EXPECT_NEAR(found, 10.0 + p_.supervise_time_s, 2 * kH);
  EXPECT_TRUE(sup_.BrakeFailed(true, 0.0, x_, 13.0)) << "latched";
  WinchSupervisorState y{};
  EXPECT_FALSE(sup_.BrakeFailed(true, std::nan(""), y, 0.0));
  EXPECT_FALSE(sup_.BrakeFailed(true, std::nan(""), y, 5.0)) << "a NaN speed is not a slip";
}

}  // namespace
}  // namespace hil::control
