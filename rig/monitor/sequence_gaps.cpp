#include "rig/monitor/sequence_gaps.hpp"

namespace hil::rig {

void SequenceGaps::Take(Stream s, std::uint64_t seq) {
  std::uint64_t& last = last_[s];
  if (last != 0 && seq > last + 1) lost_ += seq - last - 1;
  if (last == 0 && from_first_ && seq > 1) lost_ += seq - 1;
  last = seq;
}

}  // namespace hil::rig
