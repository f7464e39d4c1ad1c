// One notion of time. Inside the rig, time is a std::chrono duration since an epoch; on the
// wire it is int64 nanoseconds. Nothing outside interfaces/time reads a clock (the unit test
// no_clock_reads checks the tree): a node is handed a Clock, which gives either the host's
// monotonic time (real-time mode) or a simulated time that only advances when told to (lockstep
// mode: StepClock in step_clock.hpp; tests). I/O waits with a timeout hold a Deadline, elapsed
// times come from a Stopwatch (deadline.hpp).
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>

namespace hil::time {

/// Time since the clock's epoch.
using Nanoseconds = std::chrono::nanoseconds;

/// Nanoseconds on the wire (IDL stamps, logs).
inline std::int64_t ToWire(Nanoseconds t) { return t.count(); }
/// A wire stamp back to a duration.
inline Nanoseconds FromWire(std::int64_t ns) { return Nanoseconds{ns}; }
/// Seconds as a double, for the control laws' dt and t arguments.
inline double ToSeconds(Nanoseconds t) { return std::chrono::duration<double>(t).count(); }
/// Seconds (a parameter or an option) as a duration, rounded to the nearest nanosecond.
inline Nanoseconds FromSeconds(double s) { return Nanoseconds{std::llround(s * 1e9)}; }

/// A source of time.
class Clock {
 public:
  virtual ~Clock() = default;
  /// The current time since this clock's epoch.
  virtual Nanoseconds Now() const = 0;
  /// Blocks until Now() >= deadline (absolute). A simulated clock returns at once: its time is
  /// moved by its owner, never by waiting.
  virtual void SleepUntil(Nanoseconds deadline) = 0;
};

/// CLOCK_MONOTONIC; SleepUntil uses clock_nanosleep(TIMER_ABSTIME), retried on EINTR.
class MonotonicClock final : public Clock {
 public:
  Nanoseconds Now() const override;
  void SleepUntil(Nanoseconds deadline) override;
};

/// CLOCK_REALTIME, for stamps a person reads (logs, reports); never for control timing.
class WallClock final : public Clock {
 public:
  Nanoseconds Now() const override;
  void SleepUntil(Nanoseconds deadline) override;
};

/// Simulated time: starts at a given time and moves only by Advance/Set.
class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(Nanoseconds start = Nanoseconds{0}) : now_(start) {}
  Nanoseconds Now() const override { return now_; }
  /// Returns at once (see Clock::SleepUntil).
  void SleepUntil(Nanoseconds) override {}
  /// Moves time forward by dt (a negative dt is a broken invariant: aborts).
  void Advance(Nanoseconds dt);
  /// Sets the time; it may not go backwards (aborts).
  void Set(Nanoseconds t);

 private:
  Nanoseconds now_;
};

/// A fixed-period loop on absolute deadlines: period k ends at start + k * period, so a late
/// wake-up does not shift later ones. Counts overruns (a wake-up after the next deadline).
class PeriodicSchedule {
 public:
  PeriodicSchedule(Clock& clock, Nanoseconds period);
  /// Sleeps until the next deadline and returns how late the wake-up was against it (>= 0). If
  /// later deadlines passed too, skips them (the next one is the first still ahead) and counts
  /// one overrun per deadline skipped.
  Nanoseconds WaitNext();
  /// The deadline WaitNext() will wait for.
  Nanoseconds NextDeadline() const { return next_; }
  /// Missed deadlines so far.
  std::uint64_t Overruns() const { return overruns_; }
  /// How long the last cycle's work took: from its wake-up to this WaitNext() call (0 before
  /// the first wake-up). Preemption and stalls during the work count in it.
  Nanoseconds LastWork() const { return last_work_; }
  /// Cycles whose work alone took longer than the period: the overruns the loop itself caused
  /// (the others are late wake-ups).
  std::uint64_t WorkOverruns() const { return work_overruns_; }
  /// The period.
  Nanoseconds Period() const { return period_; }

 private:
  Clock& clock_;
  Nanoseconds period_;
  Nanoseconds next_;
  std::uint64_t overruns_ = 0;
  Nanoseconds woke_{-1};  // the last wake-up; negative before the first
  Nanoseconds last_work_{0};
  std::uint64_t work_overruns_ = 0;
};

}  // namespace hil::time
