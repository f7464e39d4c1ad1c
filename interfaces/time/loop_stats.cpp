#include "interfaces/time/loop_stats.hpp"

#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <bit>
#include <cerrno>

namespace hil::time {

Nanoseconds LoopStats::BucketUpperEdge(int k) {
  return k <= 0 ? Nanoseconds{1000} : Nanoseconds{std::int64_t{1000} << k};
}

void LoopStats::Record(Nanoseconds late) {
  if (late.count() < 0) late = Nanoseconds{0};
  const auto us = static_cast<std::uint64_t>(late.count() / 1000);
  const int bucket = std::min(kBuckets - 1, static_cast<int>(std::bit_width(us)));
  ++buckets_[static_cast<std::size_t>(bucket)];
  min_ = count_ == 0 ? late : std::min(min_, late);
  max_ = std::max(max_, late);
  sum_ns_ += static_cast<long double>(late.count());
  ++count_;
}

Nanoseconds LoopStats::Mean() const {
  return count_ ? Nanoseconds{static_cast<std::int64_t>(sum_ns_ / static_cast<long double>(count_))} : Nanoseconds{0};
}

Nanoseconds LoopStats::Quantile(double q) const {
  if (count_ == 0) return Nanoseconds{0};
  const auto target = static_cast<std::uint64_t>(q * static_cast<double>(count_) + 0.999999);
  std::uint64_t seen = 0;
  for (int k = 0; k < kBuckets; ++k) {
    seen += buckets_[static_cast<std::size_t>(k)];
    if (seen >= std::max<std::uint64_t>(1, target)) return std::min(BucketUpperEdge(k), max_);
  }
  return max_;
}

RealTimeResult EnableRealTime(int priority) {
  RealTimeResult r;
  sched_param sp{};
  sp.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) r.fifo = true;
  else r.fifo_errno = errno;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) r.locked = true;
  else r.lock_errno = errno;
  return r;
}

}  // namespace hil::time
