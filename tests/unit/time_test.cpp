// The clock interface: simulated time moves only when told; absolute-deadline schedules count
// overruns without drifting.
#include <gtest/gtest.h>

#include <algorithm>

#include "interfaces/time/clock.hpp"

namespace hil::time {
namespace {

using namespace std::chrono_literals;

TEST(SimulatedClock, MovesOnlyWhenAdvanced) {
  SimulatedClock c(5ms);
  EXPECT_EQ(c.Now(), 5ms);
  c.SleepUntil(1s);  // returns at once, time unchanged
  EXPECT_EQ(c.Now(), 5ms);
  c.Advance(1ms);
  EXPECT_EQ(c.Now(), 6ms);
  c.Set(10ms);
  EXPECT_EQ(c.Now(), 10ms);
}

TEST(SimulatedClockDeathTest, GoingBackwardsIsABrokenInvariant) {
  SimulatedClock c(10ms);
  EXPECT_DEATH(c.Set(9ms), "backwards");
  EXPECT_DEATH(c.Advance(-1ms), "negative");
}

TEST(PeriodicSchedule, DeadlinesAreAbsoluteAndOverrunsCounted) {
  SimulatedClock c;
  PeriodicSchedule s(c, 5ms);
  EXPECT_EQ(s.NextDeadline(), 5ms);
  c.Set(5ms);  // on time
  EXPECT_EQ(s.WaitNext(), 0ms);
  EXPECT_EQ(s.NextDeadline(), 10ms);
  c.Set(11ms);  // 1 ms late: the next deadline stays at 15 ms (no drift)
  EXPECT_EQ(s.WaitNext(), 1ms);
  EXPECT_EQ(s.NextDeadline(), 15ms);
  EXPECT_EQ(s.Overruns(), 0u);
  c.Set(27ms);                    // slept for 15, woke at 27: 15 and 20 skipped (overruns), 25 served late
  EXPECT_EQ(s.WaitNext(), 12ms);  // the lateness against the deadline slept for
  EXPECT_EQ(s.Overruns(), 2u);
  EXPECT_EQ(s.NextDeadline(), 30ms);
}

// A clock whose sleeps end `stall` after their deadline (a kernel that wakes the loop late).
class StallingClock final : public Clock {
 public:
  Nanoseconds Now() const override { return now; }
  void SleepUntil(Nanoseconds deadline) override { now = std::max(now, deadline) + stall; }
  Nanoseconds now{0};
  Nanoseconds stall{0};
};

TEST(PeriodicSchedule, TheLoopsOwnWorkIsMeasuredApartFromLateWakeUps) {
  StallingClock c;
  PeriodicSchedule s(c, 5ms);
  s.WaitNext();                  // wakes at 5
  EXPECT_EQ(s.LastWork(), 0ms);  // no cycle before the first wake-up
  c.now += 1ms;                  // 1 ms of work
  c.stall = 12ms;
  EXPECT_EQ(s.WaitNext(), 12ms);  // slept for 10, woke at 22: 10 and 15 missed by the kernel
  EXPECT_EQ(s.LastWork(), 1ms);
  EXPECT_EQ(s.Overruns(), 2u);
  EXPECT_EQ(s.WorkOverruns(), 0u);  // not the loop's doing
  c.now += 8ms;                     // 8 ms of work, longer than the period: at 30, the deadline 25 has passed
  c.stall = 0ms;
  EXPECT_EQ(s.WaitNext(), 5ms);
  EXPECT_EQ(s.LastWork(), 8ms);
  EXPECT_EQ(s.WorkOverruns(), 1u);
  EXPECT_EQ(s.Overruns(), 3u);  // 25 missed, 30 served
  EXPECT_EQ(s.NextDeadline(), 35ms);
}

TEST(MonotonicClock, SleepUntilReachesTheDeadline) {
  MonotonicClock c;
  const Nanoseconds deadline = c.Now() + 2ms;
  c.SleepUntil(deadline);
  EXPECT_GE(c.Now(), deadline);
}

TEST(Wire, RoundTripsNanoseconds) {
  EXPECT_EQ(FromWire(ToWire(123456789ns)), 123456789ns);
  EXPECT_DOUBLE_EQ(ToSeconds(1500ms), 1.5);
}

}  // namespace
}  // namespace hil::time

#include "interfaces/time/loop_stats.hpp"

namespace hil::time {
namespace {

using namespace std::chrono_literals;

TEST(LoopStats, MinMeanMaxAndQuantiles) {
  LoopStats s;
  EXPECT_EQ(s.Quantile(0.99), 0ns);
  for (int i = 0; i < 98; ++i) s.Record(10us);  // bucket [8, 16) us
  s.Record(300us);                              // bucket [256, 512) us
  s.Record(-5us);                               // early counts as on time
  EXPECT_EQ(s.Count(), 100u);
  EXPECT_EQ(s.Min(), 0ns);
  EXPECT_EQ(s.Max(), 300us);
  EXPECT_EQ(s.Mean(), 12800ns);      // (98 * 10 us + 300 us + 0) / 100
  EXPECT_EQ(s.Quantile(0.5), 16us);  // upper edge of the 10 us bucket
  EXPECT_EQ(s.Quantile(0.99), 16us);
  EXPECT_EQ(s.Quantile(1.0), 300us);  // never above the largest seen
  s.RecordOverrun();
  EXPECT_EQ(s.Overruns(), 1u);
}

TEST(LoopStats, HugeLatenciesLandInTheLastBucket) {
  LoopStats s;
  s.Record(100s);
  EXPECT_EQ(s.Buckets()[LoopStats::kBuckets - 1], 1u);
}

// EnableRealTime changes the process's scheduling and locks its memory (under ASan, its
// shadow too): it is exercised by the nodes' real-time runs, not by a unit test.

}  // namespace
}  // namespace hil::time
