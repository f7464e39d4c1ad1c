// Unit tests of rig/monitor/sequence_gaps: samples lost, counted from the gaps in seq per stream.
#include "rig/monitor/sequence_gaps.hpp"

#include <gtest/gtest.h>

namespace hil::rig {
namespace {

TEST(SequenceGaps, ConsecutiveSamplesLoseNothing) {
  SequenceGaps g(false);
  for (std::uint64_t s = 5; s < 10; ++s) g.Take(SequenceGaps::kGroundTruth, s);
  EXPECT_EQ(g.lost(), 0u);
}

TEST(SequenceGaps, AGapCountsTheSamplesMissingInIt) {
  SequenceGaps g(false);
  g.Take(SequenceGaps::kInstructions, 1);
  g.Take(SequenceGaps::kInstructions, 2);
  g.Take(SequenceGaps::kInstructions, 6);  // 3, 4, 5 lost
  EXPECT_EQ(g.lost(), 3u);
}

TEST(SequenceGaps, StreamsAreCountedApartAndSummed) {
  SequenceGaps g(false);
  g.Take(SequenceGaps::kGroundTruth, 1);
  g.Take(SequenceGaps::kWinchStates, 10);
  g.Take(SequenceGaps::kGroundTruth, 3);   // 2 lost
  g.Take(SequenceGaps::kWinchStates, 11);  // none
  g.Take(SequenceGaps::kSensorReadings, 4);
  g.Take(SequenceGaps::kSensorReadings, 6);  // 5 lost
  EXPECT_EQ(g.lost(), 2u);
}

TEST(SequenceGaps, ARestartedWriterStartsAgainWithoutACount) {
  SequenceGaps g(false);
  g.Take(SequenceGaps::kGroundTruth, 100);
  g.Take(SequenceGaps::kGroundTruth, 1);
  g.Take(SequenceGaps::kGroundTruth, 2);
  g.Take(SequenceGaps::kGroundTruth, 2);  // a copy
  EXPECT_EQ(g.lost(), 0u);
}

TEST(SequenceGaps, InRealTimeTheFirstSampleTakenMayBeAnyOne) {
  SequenceGaps g(false);
  g.Take(SequenceGaps::kGroundTruth, 40);
  EXPECT_EQ(g.lost(), 0u);
}

TEST(SequenceGaps, InLockstepAFirstSampleAfterSeqOneCountsTheOnesBefore) {
  SequenceGaps g(true);
  g.Take(SequenceGaps::kGroundTruth, 1);
  EXPECT_EQ(g.lost(), 0u);
  g.Take(SequenceGaps::kWinchStates, 4);  // 1, 2, 3 lost
  EXPECT_EQ(g.lost(), 3u);
}

}  // namespace
}  // namespace hil::rig
