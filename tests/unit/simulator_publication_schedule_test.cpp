// simulator/node/publication_schedule: periods in whole steps of the loop.
#include "simulator/node/publication_schedule.hpp"

#include <gtest/gtest.h>

namespace hil::sim {
namespace {

using std::chrono::milliseconds;

TEST(PublicationSchedule, APeriodIsARoundedWholeNumberOfStepsAtLeastOne) {
  EXPECT_EQ(StepsPerPeriod(0.1, milliseconds(5)), 20);
  EXPECT_EQ(StepsPerPeriod(0.1, milliseconds(1)), 100);
  EXPECT_EQ(StepsPerPeriod(0.0124, milliseconds(5)), 2) << "2.48 steps round to 2";
  EXPECT_EQ(StepsPerPeriod(0.0126, milliseconds(5)), 3) << "2.52 steps round to 3";
  EXPECT_EQ(StepsPerPeriod(0.001, milliseconds(5)), 1) << "shorter than a step: every step";
}

TEST(PublicationSchedule, EachPublicationIsDueAtStepZeroAndEveryPeriodAfter) {
  const PublicationSchedule s(0.1, 0.05, milliseconds(5));
  for (std::int64_t k = 0; k < 1000; ++k) {
    EXPECT_EQ(s.SensorsDue(k), k % 20 == 0) << k;
    EXPECT_EQ(s.TruthDue(k), k % 10 == 0) << k;
  }
}

}  // namespace
}  // namespace hil::sim
