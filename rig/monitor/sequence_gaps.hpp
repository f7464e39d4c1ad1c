// The samples lost on the way, counted from the gaps in each stream's seq (docs/icd.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace hil::rig {

/// Counts the samples missing between two taken of one writer, per stream. A restarted writer
/// (a seq lower than the last) starts again without a count.
class SequenceGaps {
 public:
  /// The streams hil-monitor counts.
  enum Stream : std::size_t { kGroundTruth, kSensorReadings, kInstructions, kWinchStates, kStreams };

  /// `from_first`: every writer's first sample (seq 1) belongs to the run (lockstep), so a first
  /// one taken with a higher seq counts the ones before it as lost.
  explicit SequenceGaps(bool from_first) : from_first_(from_first) {}

  /// A sample of stream `s` with sequence number `seq` was taken.
  void Take(Stream s, std::uint64_t seq);

  /// Samples lost over all streams.
  std::uint64_t lost() const { return lost_; }

 private:
  bool from_first_;
  std::array<std::uint64_t, kStreams> last_{};
  std::uint64_t lost_ = 0;
};

}  // namespace hil::rig
