#include "controller/speed/winch_supervisor.hpp"

#include <algorithm>
#include <cmath>

namespace hil::control {

WinchFault WinchSupervisor::Step(double reference_rad_s, double speed_rad_s, bool enabled, WinchSupervisorState& x,
                                 double t) const {
  if (x.fault != WinchFault::kNone) return x.fault;  // latched
  const bool finite = std::isfinite(reference_rad_s) && std::isfinite(speed_rad_s);
  const double e = finite ? std::abs(speed_rad_s - reference_rad_s) : 0.0;
  // What the winch does against its reference: stands while asked to turn, turns the other way,
  // or turns faster than asked. A winch that turns the right way but lags (a worn motor, a
  // heavy corner) is layer 2's to wait for, not a fault.
  const bool stands = std::abs(speed_rad_s) < p_.stall_speed_rad_s;
  const bool opposite = !stands && speed_rad_s * reference_rad_s < 0.0;
  const bool faster = !stands && !opposite && std::abs(speed_rad_s) > std::abs(reference_rad_s);
  const bool off = enabled && finite && e > p_.supervise_error_rad_s && (stands || opposite || faster);
  if (!off) {
    x.off_since_s = -1.0;
    return WinchFault::kNone;
  }
  if (x.off_since_s < 0.0 || e < x.best_error_rad_s - kProgressRadS) {
    x.off_since_s = t;
    x.best_error_rad_s = e;
  }
  if (t - x.off_since_s < p_.supervise_time_s) return WinchFault::kNone;
  x.fault = stands ? WinchFault::kStalled : WinchFault::kRunaway;
  return x.fault;
}

bool WinchSupervisor::BrakeFailed(bool brake_on, double speed_rad_s, WinchSupervisorState& x, double t) const {
  if (x.brake_failed) return true;
  const bool slips = brake_on && std::isfinite(speed_rad_s) && std::abs(speed_rad_s) > p_.stall_speed_rad_s;
  if (!slips) {
    x.slipping_since_s = -1.0;
    return false;
  }
  if (x.slipping_since_s < 0.0) x.slipping_since_s = t;
  x.brake_failed = t - x.slipping_since_s >= p_.supervise_time_s;
  return x.brake_failed;
}

const char* WinchFaultName(WinchFault f) {
  switch (f) {
    case WinchFault::kStalled:
      return "stalled";
    case WinchFault::kRunaway:
      return "running away";
    case WinchFault::kNone:
      break;
  }
  return "none";
}

}  // namespace hil::control
