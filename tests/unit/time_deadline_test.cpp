// Deadlines and stopwatches ask the clock they were given: on a simulated clock they move only
// when the clock does.
#include <gtest/gtest.h>

#include "interfaces/time/deadline.hpp"

namespace hil::time {
namespace {

using namespace std::chrono_literals;

TEST(Deadline, LeftCountsDownToZeroAndThenExpires) {
  SimulatedClock c(1s);
  Deadline d(c, 100ms);
  EXPECT_EQ(d.At(), 1100ms);
  EXPECT_EQ(d.Left(), 100ms);
  EXPECT_FALSE(d.Expired());
  c.Advance(60ms);
  EXPECT_EQ(d.Left(), 40ms);
  c.Advance(40ms);
  EXPECT_EQ(d.Left(), 0ms);
  EXPECT_TRUE(d.Expired());
  c.Advance(1s);
  EXPECT_EQ(d.Left(), 0ms) << "never negative";
}

TEST(Deadline, AZeroOrNegativeTimeoutIsExpiredAtOnce) {
  SimulatedClock c(1s);
  EXPECT_TRUE(Deadline(c, 0ms).Expired());
  EXPECT_TRUE(Deadline(c, -5s).Expired());
}

TEST(Deadline, TheLargestTimeoutSaturatesInsteadOfWrapping) {
  SimulatedClock c(1s);
  Deadline d(c, Nanoseconds::max());
  EXPECT_EQ(d.At(), Nanoseconds::max());
  EXPECT_FALSE(d.Expired());
}

TEST(Deadline, RestartMovesTheDeadlineFromNow) {
  SimulatedClock c;
  Deadline d(c, 10ms);
  c.Advance(10ms);
  ASSERT_TRUE(d.Expired());
  d.Restart(10ms);
  EXPECT_EQ(d.Left(), 10ms);
  EXPECT_EQ(d.At(), 20ms);
}

TEST(Deadline, ATimeoutAloneIsOnTheMonotonicClock) {
  Deadline d(1h);
  EXPECT_FALSE(d.Expired());
  EXPECT_LE(d.Left(), 1h);
  EXPECT_GT(d.Left(), 59min);
  EXPECT_TRUE(Deadline(0ms).Expired());
}

TEST(Stopwatch, MeasuresTheClocksTimeSinceItsStart) {
  SimulatedClock c(3s);
  Stopwatch w(c);
  EXPECT_EQ(w.Elapsed(), 0ms);
  c.Advance(1500ms);
  EXPECT_EQ(w.Elapsed(), 1500ms);
  EXPECT_DOUBLE_EQ(w.ElapsedSeconds(), 1.5);
  w.Restart();
  EXPECT_EQ(w.Elapsed(), 0ms);
  c.Advance(2ms);
  EXPECT_EQ(w.Elapsed(), 2ms);
}

}  // namespace
}  // namespace hil::time
