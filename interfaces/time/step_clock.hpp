// Lockstep time. In lockstep the rig's time is the step count times the step period: step k
// happens at t_k = k * period, whatever the wall clock says. StepTime computes t_k with the
// checks that product needs; StepClock is a Clock whose Now() is t_k of the step it was set to,
// for code that is handed a Clock and runs in lockstep.
#pragma once

#include <cstdint>

#include "interfaces/time/clock.hpp"

namespace hil::time {

/// t_k = k * period. Throws std::out_of_range naming k and the period if k is negative, the
/// period is not positive, or the product does not fit in int64 nanoseconds.
Nanoseconds StepTime(std::int64_t k, Nanoseconds period);

/// A Clock at lockstep step k: Now() is StepTime(k, period) after SetStep(k); step 0 at first.
class StepClock final : public Clock {
 public:
  /// Throws std::out_of_range if `period` is not positive.
  explicit StepClock(Nanoseconds period);
  /// t_k of the current step.
  Nanoseconds Now() const override { return now_; }
  /// Returns at once: lockstep time moves by SetStep, never by waiting.
  void SleepUntil(Nanoseconds) override {}
  /// Moves to step k (any step, forwards or back: the coordinator decides). Throws
  /// std::out_of_range as StepTime does; the clock is unchanged then.
  void SetStep(std::int64_t k);
  /// The current step.
  std::int64_t Step() const { return step_; }
  /// The step period.
  Nanoseconds Period() const { return period_; }

 private:
  Nanoseconds period_;
  std::int64_t step_ = 0;
  Nanoseconds now_{0};
};

}  // namespace hil::time
