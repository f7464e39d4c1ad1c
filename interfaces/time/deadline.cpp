#include "interfaces/time/deadline.hpp"

#include <limits>

namespace hil::time {
namespace {

// now + timeout, held at the representable range instead of wrapping.
Nanoseconds SaturatingAdd(Nanoseconds now, Nanoseconds timeout) {
  std::int64_t at = 0;
  if (__builtin_add_overflow(now.count(), timeout.count(), &at))
    return timeout.count() > 0 ? Nanoseconds::max() : Nanoseconds::min();
  return Nanoseconds{at};
}

}  // namespace

const Clock& Monotonic() {
  static const MonotonicClock clock;
  return clock;
}

Deadline::Deadline(const Clock& clock, Nanoseconds timeout)
    : clock_(&clock), at_(SaturatingAdd(clock.Now(), timeout)) {}

Nanoseconds Deadline::Left() const {
  const Nanoseconds now = clock_->Now();
  return now >= at_ ? Nanoseconds{0} : at_ - now;
}

void Deadline::Restart(Nanoseconds timeout) { at_ = SaturatingAdd(clock_->Now(), timeout); }

}  // namespace hil::time
