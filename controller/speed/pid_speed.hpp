// The paper's baseline: a PID speed controller for one winch (docs/controller.md: tuning).
#pragma once

#include "config/params.hpp"
#include "controller/speed/speed_types.hpp"

namespace hil::control {

/// Integrator and derivative-filter state.
struct PidState {
  double integral = 0.0;  ///< int e dt, rad
  double filtered_derivative = 0.0;
  double last_error = 0.0;
  bool primed = false;
};

/// u = Kp e + Ki int e + Kd de/dt (filtered), e = x1d - x1, with conditional-integration
/// anti-windup at the valve limit.
class PidSpeed {
 public:
  PidSpeed(const config::PidParams& p, double valve_limit_v);

  /// One step; a non-finite input returns 0 V and leaves the state unchanged.
  ValveCommand Step(const SpeedReference& ref, const WinchFeedback& fb, PidState& x, double dt);

  /// Rejected inputs so far.
  const FaultCounters& Faults() const { return faults_; }

 private:
  config::PidParams p_;
  double limit_;
  FaultCounters faults_;
};

}  // namespace hil::control
