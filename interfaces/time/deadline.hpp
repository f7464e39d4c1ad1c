// Waiting with a deadline and measuring elapsed time, on a Clock. Code that waits for I/O (a
// socket, a DDS wait set, a child process) up to a timeout holds a Deadline; code that reports
// how long something took holds a Stopwatch. Neither reads a clock of its own: both ask the Clock
// they were given, so a test can drive them with a SimulatedClock.
#pragma once

#include "interfaces/time/clock.hpp"

namespace hil::time {

/// The process's monotonic clock (CLOCK_MONOTONIC), for I/O deadlines given only a timeout.
const Clock& Monotonic();

/// A point on a clock by which a wait ends: made at Now() + timeout (saturating, so
/// Nanoseconds::max() waits for ever). A zero or negative timeout is expired at once.
class Deadline {
 public:
  /// `timeout` from now on `clock` (which must outlive the Deadline).
  Deadline(const Clock& clock, Nanoseconds timeout);
  /// `timeout` from now on the process's monotonic clock: the deadline of a blocking I/O call.
  explicit Deadline(Nanoseconds timeout) : Deadline(Monotonic(), timeout) {}

  /// Time left until the deadline, 0 once it passed (never negative).
  Nanoseconds Left() const;
  /// True once the clock reached the deadline.
  bool Expired() const { return Left().count() == 0; }
  /// The deadline, on the clock's time.
  Nanoseconds At() const { return at_; }
  /// Moves the deadline to `timeout` from now (a wait that restarts on progress).
  void Restart(Nanoseconds timeout);

 private:
  const Clock* clock_;
  Nanoseconds at_;
};

/// Elapsed time on a clock since it was made or last restarted.
class Stopwatch {
 public:
  /// Starts now on `clock` (which must outlive the Stopwatch).
  explicit Stopwatch(const Clock& clock) : clock_(&clock), start_(clock.Now()) {}
  /// Time since the start.
  Nanoseconds Elapsed() const { return clock_->Now() - start_; }
  /// Elapsed() in seconds.
  double ElapsedSeconds() const { return ToSeconds(Elapsed()); }
  /// Starts again from now.
  void Restart() { start_ = clock_->Now(); }

 private:
  const Clock* clock_;
  Nanoseconds start_;
};

}  // namespace hil::time
