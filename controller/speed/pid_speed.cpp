#include "controller/speed/pid_speed.hpp"

#include <algorithm>

namespace hil::control {

PidSpeed::PidSpeed(const config::PidParams& p, double valve_limit_v) : p_(p), limit_(valve_limit_v) {}

ValveCommand PidSpeed::Step(const SpeedReference& ref, const WinchFeedback& fb, PidState& x, double dt) {
  if (!AllFinite(ref.speed_rad_s, ref.accel_rad_s2, ref.jerk_rad_s3, fb.speed_rad_s, fb.load_pressure_pa, dt) ||
      !(dt > 0.0)) {
    ++faults_.rejected_inputs;
    return {0.0, StepStatus::kRejectedInput};
  }
  const double e = ref.speed_rad_s - fb.speed_rad_s;
  const double raw_d = x.primed ? (e - x.last_error) / dt : 0.0;
  const double alpha = dt / (p_.derivative_filter_s + dt);
  const double d = x.filtered_derivative + alpha * (raw_d - x.filtered_derivative);
  const double integral = x.integral + e * dt;
  const double u_raw = p_.kp_v_per_rad_s * e + p_.ki_v_per_rad * integral + p_.kd_v_s_per_rad * d;
  const double u = std::clamp(u_raw, -limit_, limit_);
  // Conditional integration: hold the integrator while the output is saturated.
  if (u == u_raw) x.integral = integral;
  x.filtered_derivative = d;
  x.last_error = e;
  x.primed = true;
  return {u, StepStatus::kOk};
}

}  // namespace hil::control
