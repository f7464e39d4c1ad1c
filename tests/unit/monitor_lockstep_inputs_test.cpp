// Unit tests of rig/monitor/lockstep_inputs: a lockstep step is due once its ground truth and the
// mission status of its instant are in; a ground truth out of range stands for its step; samples
// of other times neither stand in nor push the step's own out.
#include "rig/monitor/lockstep_inputs.hpp"

#include <gtest/gtest.h>

namespace hil::rig {
namespace {

constexpr std::int64_t kStep = 5'000'000;  // 200 Hz
constexpr std::int64_t kTruthEvery = 20;   // 10 Hz
constexpr std::int64_t kStatusEvery = 20;  // 10 Hz

hil_GroundTruth Truth(std::int64_t k, double depth = 10.0) {
  hil_GroundTruth g{};
  g.sample_time_ns = k * kStep;
  g.depth_m = depth;
  return g;
}

hil_MissionStatus Status(std::int64_t k, double depth = 10.0) {
  hil_MissionStatus s{};
  s.sample_time_ns = k * kStep;
  s.depth_m = depth;
  return s;
}

TEST(LockstepInputs, AStepIsDueOnceItsGroundTruthAndMissionStatusAreIn) {
  LockstepInputs in(kStep, kTruthEvery, kStatusEvery);
  EXPECT_FALSE(in.Due(0));
  ASSERT_EQ(in.PutTruth(Truth(0, 10.5)), node::StepAdmission::kAccepted);
  EXPECT_FALSE(in.Due(0));  // the mission status of t = 0 is missing
  ASSERT_EQ(in.PutStatus(Status(0, 10.25)), node::StepAdmission::kAccepted);
  const auto step = in.Due(0);
  ASSERT_TRUE(step);
  EXPECT_EQ(step->t_ns, 0);
  ASSERT_TRUE(step->truth && step->status);
  EXPECT_DOUBLE_EQ(step->truth->depth_m, 10.5);
  EXPECT_DOUBLE_EQ(step->status->depth_m, 10.25);
}

TEST(LockstepInputs, AStepUsesTheLastMissionStatusAtOrBeforeItsInstant) {
  LockstepInputs in(kStep, 10, kStatusEvery);  // ground truth every 10 steps, status every 20
  EXPECT_EQ(in.StatusStepOf(10), 0);
  EXPECT_EQ(in.StatusStepOf(20), 20);
  in.PutTruth(Truth(10));
  in.PutStatus(Status(0, 11.0));
  const auto step = in.Due(10);
  ASSERT_TRUE(step);
  EXPECT_DOUBLE_EQ(step->status->depth_m, 11.0);
}

TEST(LockstepInputs, SamplesOfOtherTimesNeitherStandInNorPushTheStepsOwnOut) {
  LockstepInputs in(kStep, kTruthEvery, kStatusEvery);
  ASSERT_EQ(in.PutTruth(Truth(20)), node::StepAdmission::kAccepted);
  in.PutStatus(Status(20));
  EXPECT_FALSE(in.Due(0));  // a later step's inputs are not step 0's
  EXPECT_EQ(in.PutTruth(Truth(20)), node::StepAdmission::kDuplicate);
  hil_GroundTruth off = Truth(20);
  off.sample_time_ns += 1;
  EXPECT_EQ(in.PutTruth(off), node::StepAdmission::kOffGrid);
  EXPECT_EQ(in.PutTruth(Truth(10 * kTruthEvery)), node::StepAdmission::kOutOfWindow);
  EXPECT_EQ(in.truth_refused(), 3u);
  EXPECT_EQ(in.status_refused(), 0u);
  ASSERT_TRUE(in.Due(20));
}

TEST(LockstepInputs, AGroundTruthOutOfRangeStandsForItsStepWithoutAStatus) {
  LockstepInputs in(kStep, kTruthEvery, kStatusEvery);
  in.MarkTruthOutOfRange(40 * kStep);
  EXPECT_FALSE(in.Due(20));
  const auto step = in.Due(40);
  ASSERT_TRUE(step);
  EXPECT_EQ(step->t_ns, 40 * kStep);
  EXPECT_EQ(step->truth, nullptr);
  EXPECT_EQ(step->status, nullptr);
}

TEST(LockstepInputs, AReleasedStepsSamplesAreRefusedAfterwards) {
  LockstepInputs in(kStep, kTruthEvery, kStatusEvery);
  in.PutTruth(Truth(0));
  in.PutStatus(Status(0));
  ASSERT_TRUE(in.Due(0));
  in.Release(0);
  EXPECT_FALSE(in.Due(0));
  EXPECT_EQ(in.PutTruth(Truth(0)), node::StepAdmission::kOutOfWindow);
}

}  // namespace
}  // namespace hil::rig
