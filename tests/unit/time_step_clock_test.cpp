// Lockstep time: step k is at k * period, and a step whose time does not fit is refused.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "interfaces/time/step_clock.hpp"

namespace hil::time {
namespace {

using namespace std::chrono_literals;

TEST(StepTime, IsTheStepTimesThePeriod) {
  EXPECT_EQ(StepTime(0, 10ms), 0ms);
  EXPECT_EQ(StepTime(1, 10ms), 10ms);
  EXPECT_EQ(StepTime(36000, 10ms), 360s);
}

TEST(StepTime, RefusesANegativeStepAPeriodNotPositiveAndAnOverflow) {
  EXPECT_THROW(StepTime(-1, 10ms), std::out_of_range);
  EXPECT_THROW(StepTime(1, 0ms), std::out_of_range);
  EXPECT_THROW(StepTime(1, -10ms), std::out_of_range);
  const std::int64_t last = std::numeric_limits<std::int64_t>::max() / 10'000'000;
  EXPECT_EQ(StepTime(last, 10ms).count(), last * 10'000'000);
  EXPECT_THROW(StepTime(last + 1, 10ms), std::out_of_range);
}

TEST(StepTime, TheRefusalNamesTheStepAndThePeriod) {
  try {
    StepTime(std::numeric_limits<std::int64_t>::max(), 10ms);
    FAIL() << "no throw";
  } catch (const std::out_of_range& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("k=9223372036854775807"), std::string::npos) << what;
    EXPECT_NE(what.find("10000000 ns"), std::string::npos) << what;
    EXPECT_NE(what.find("overflows"), std::string::npos) << what;
  }
}

TEST(StepClock, NowIsTheTimeOfTheStepItWasSetTo) {
  StepClock c(10ms);
  EXPECT_EQ(c.Step(), 0);
  EXPECT_EQ(c.Now(), 0ms);
  EXPECT_EQ(c.Period(), 10ms);
  c.SetStep(250);
  EXPECT_EQ(c.Step(), 250);
  EXPECT_EQ(c.Now(), 2500ms);
  c.SleepUntil(1h);  // returns at once, time unchanged
  EXPECT_EQ(c.Now(), 2500ms);
}

TEST(StepClock, ARefusedStepLeavesTheClockAsItWas) {
  StepClock c(10ms);
  c.SetStep(7);
  EXPECT_THROW(c.SetStep(-1), std::out_of_range);
  EXPECT_THROW(c.SetStep(std::numeric_limits<std::int64_t>::max()), std::out_of_range);
  EXPECT_EQ(c.Step(), 7);
  EXPECT_EQ(c.Now(), 70ms);
}

TEST(StepClock, RefusesAPeriodNotPositive) {
  EXPECT_THROW(StepClock(0ms), std::out_of_range);
  EXPECT_THROW(StepClock(-1ms), std::out_of_range);
}

}  // namespace
}  // namespace hil::time
