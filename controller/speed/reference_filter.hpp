// Command prefilter of the speed loop: turns the stepwise speed instructions that arrive from
// layers 1-2 into a smooth x1d with the bounded derivatives Section III.D assumes.
#pragma once

#include "config/params.hpp"
#include "controller/speed/speed_types.hpp"

namespace hil::control {

/// Filter state: x1d and its derivative.
struct ReferenceFilterState {
  double speed_rad_s = 0.0;
  double accel_rad_s2 = 0.0;
};

/// Critically damped second-order filter x1d'' = w^2 (r - x1d) - 2 w x1d', with x1d' bounded
/// by max_accel_rad_s2 (what the winch's pressure margin can deliver; 0: unbounded).
class ReferenceFilter {
 public:
  explicit ReferenceFilter(const config::SpeedLoopParams& p);

  /// Advances the filter by dt towards the instruction r; returns x1d, x1d', x1d''.
  /// A non-finite r or dt holds the filter (its speed, zero derivatives; status
  /// kRejectedInput) and counts the event.
  SpeedReference Step(double instruction_rad_s, ReferenceFilterState& x, double dt, StepStatus* status = nullptr);

  /// Rejected inputs so far.
  const FaultCounters& Faults() const { return faults_; }

 private:
  double omega_;
  double max_accel_;  ///< bound on |x1d'|, rad/s^2; 0: none
  FaultCounters faults_;
};

}  // namespace hil::control
