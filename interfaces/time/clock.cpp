#include "interfaces/time/clock.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <ctime>

namespace hil::time {
namespace {

Nanoseconds Read(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return Nanoseconds{static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec};
}

void SleepUntilOn(clockid_t id, Nanoseconds deadline) {
  if (deadline.count() <= 0) return;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline.count() / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(deadline.count() % 1'000'000'000);
  while (clock_nanosleep(id, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

[[noreturn]] void Broken(const char* what) {
  std::fprintf(stderr, "hil::time: broken invariant: %s\n", what);
  std::abort();
}

}  // namespace

Nanoseconds MonotonicClock::Now() const { return Read(CLOCK_MONOTONIC); }
void MonotonicClock::SleepUntil(Nanoseconds deadline) { SleepUntilOn(CLOCK_MONOTONIC, deadline); }

Nanoseconds WallClock::Now() const { return Read(CLOCK_REALTIME); }
void WallClock::SleepUntil(Nanoseconds deadline) { SleepUntilOn(CLOCK_REALTIME, deadline); }

void SimulatedClock::Advance(Nanoseconds dt) {
  if (dt.count() < 0) Broken("simulated time advanced by a negative step");
  now_ += dt;
}

void SimulatedClock::Set(Nanoseconds t) {
  if (t < now_) Broken("simulated time set backwards");
  now_ = t;
}

PeriodicSchedule::PeriodicSchedule(Clock& clock, Nanoseconds period)
    : clock_(clock), period_(period), next_(clock.Now() + period) {
  if (period.count() <= 0) Broken("a periodic schedule needs a positive period");
}

Nanoseconds PeriodicSchedule::WaitNext() {
  if (woke_.count() >= 0) {
    last_work_ = clock_.Now() - woke_;
    if (last_work_ > period_) ++work_overruns_;
  }
  clock_.SleepUntil(next_);
  const Nanoseconds now = clock_.Now();
  woke_ = now;
  // The wake-up latency is against the deadline slept for, however late: a stall of 3 periods
  // shows as 3 periods (as cyclictest measures it), not as the remainder past the last one.
  const Nanoseconds late = now - next_;
  // Deadlines that passed while we were late are missed, not caught up.
  while (now - next_ >= period_) {
    next_ += period_;
    ++overruns_;
  }
  next_ += period_;
  return late.count() > 0 ? late : Nanoseconds{0};
}

}  // namespace hil::time
