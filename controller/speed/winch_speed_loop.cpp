#include "controller/speed/winch_speed_loop.hpp"

#include <cmath>

#include "interfaces/platform/winch_units.hpp"

namespace hil::control {

WinchSpeedLoop::WinchSpeedLoop(const config::Params& p, SpeedLaw law)
    : winch_(p.winch),
      law_(law),
      arbfnn_(p.arbfnn, p.winch),
      pid_(p.pid, p.winch.valve_limit_v),
      filter_(p.speed_loop),
      brake_delay_s_(p.speed_loop.brake_delay_s),
      brake_speed_rad_s_(p.speed_loop.brake_speed_rad_s) {}

WinchSpeedState WinchSpeedLoop::InitialState() const {
  WinchSpeedState x;
  x.arbfnn = arbfnn_.InitialState();
  return x;
}

WinchSpeedOutput WinchSpeedLoop::Step(const WinchSpeedInput& in, WinchSpeedState& x, double t, double h) {
  WinchSpeedOutput out;
  if (!in.inputs_ok) {
    Reset(x);
    out.status = StepStatus::kInputsLost;
    return out;
  }
  // Not commanded: the instruction is 0 and the reference has come to rest for brake_delay_s.
  // The drive is disabled (its brake holds the drum) and the law starts clean on release; with
  // a brake that does not hold, the law holds the winch at rest on the valve.
  const bool idle = in.instruction_m_per_min == 0.0 && std::abs(x.filter.speed_rad_s) < brake_speed_rad_s_;
  x.idle_s = idle ? x.idle_s + h : 0.0;
  if (x.idle_s >= brake_delay_s_ && in.brake_usable) {
    if (!x.braked) {
      const double idle_s = x.idle_s;
      Reset(x);
      x.idle_s = idle_s;
      x.braked = true;
    }
    out.status = StepStatus::kOk;
    return out;
  }
  x.braked = false;
  const double r = model::MPerMinToRadPerSec(in.instruction_m_per_min, winch_);
  const SpeedReference ref = filter_.Step(r, x.filter, h);
  const ValveCommand cmd =
      law_ == SpeedLaw::kPid ? pid_.Step(ref, in.feedback, x.pid, h) : arbfnn_.Step(ref, in.feedback, x.arbfnn, t, h);
  if (!std::isfinite(cmd.valve_v)) {
    out.status = StepStatus::kNonFiniteOutput;
    return out;
  }
  out.valve_v = cmd.valve_v;
  out.enabled = true;
  out.saturated = std::abs(cmd.valve_v) >= winch_.valve_limit_v;
  out.status = cmd.status;
  return out;
}

}  // namespace hil::control
