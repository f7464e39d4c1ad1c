#include "controller/speed/reference_filter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hil::control {

ReferenceFilter::ReferenceFilter(const config::SpeedLoopParams& p)
    : omega_(2.0 * std::numbers::pi * p.reference_filter_hz), max_accel_(p.max_accel_rad_s2) {}

SpeedReference ReferenceFilter::Step(double r, ReferenceFilterState& x, double dt, StepStatus* status) {
  const bool ok = AllFinite(r, dt) && dt > 0.0;
  if (status) *status = ok ? StepStatus::kOk : StepStatus::kRejectedInput;
  if (!ok) {
    ++faults_.rejected_inputs;
    return {x.speed_rad_s, 0.0, 0.0};
  }
  // Exact discretisation would need exponentials; semi-implicit Euler is stable for w dt < 1.
  const double jerk = omega_ * omega_ * (r - x.speed_rad_s) - 2.0 * omega_ * x.accel_rad_s2;
  x.accel_rad_s2 += dt * jerk;
  // The bound on x1d': a step asks no more acceleration of the motor than its pressure margin
  // gives, so layer 3 does not drive the load pressure into its rails (docs/controller.md).
  const bool bounded = max_accel_ > 0.0;
  if (bounded) x.accel_rad_s2 = std::clamp(x.accel_rad_s2, -max_accel_, max_accel_);
  x.speed_rad_s += dt * x.accel_rad_s2;
  double jerk_after = omega_ * omega_ * (r - x.speed_rad_s) - 2.0 * omega_ * x.accel_rad_s2;
  // At the bound x1d' stays put while the law pushes beyond it: x1d'' is then 0.
  if (bounded && std::abs(x.accel_rad_s2) >= max_accel_ && jerk_after * x.accel_rad_s2 > 0.0) jerk_after = 0.0;
  return {x.speed_rad_s, x.accel_rad_s2, jerk_after};
}

}  // namespace hil::control
