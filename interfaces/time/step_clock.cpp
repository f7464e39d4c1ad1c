#include "interfaces/time/step_clock.hpp"

#include <stdexcept>
#include <string>

namespace hil::time {

Nanoseconds StepTime(std::int64_t k, Nanoseconds period) {
  const auto what = [&](const char* why) {
    return std::string("lockstep step time: step k=") + std::to_string(k) + " with period " +
           std::to_string(period.count()) + " ns " + why;
  };
  if (period.count() <= 0) throw std::out_of_range(what("(the period must be > 0)"));
  if (k < 0) throw std::out_of_range(what("(the step must be >= 0)"));
  std::int64_t t = 0;
  if (__builtin_mul_overflow(k, period.count(), &t)) throw std::out_of_range(what("overflows int64 nanoseconds"));
  return Nanoseconds{t};
}

StepClock::StepClock(Nanoseconds period) : period_(period) {
  if (period.count() <= 0)
    throw std::out_of_range("lockstep step clock: period " + std::to_string(period.count()) + " ns (must be > 0)");
}

void StepClock::SetStep(std::int64_t k) {
  now_ = StepTime(k, period_);
  step_ = k;
}

}  // namespace hil::time
