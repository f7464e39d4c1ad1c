// Layer 3 for one winch, as every caller steps it: the reference filter that turns layer 2's
// stepwise instruction into x1d and its derivatives, the speed law (ARBFNN-BSMC of Section III.D
// or the PID baseline), and the guards around them. The speed-controller node steps one per
// drive at every SYNC; the in-process closed loop (rig/scenario/closed_loop.hpp) steps the same.
#pragma once

#include <cstdint>

#include "config/params.hpp"
#include "controller/speed/arbfnn_bsmc.hpp"
#include "controller/speed/pid_speed.hpp"
#include "controller/speed/reference_filter.hpp"

namespace hil::control {

/// Which law drives the valve.
enum class SpeedLaw : std::uint8_t { kArbfnnBsmc, kPid };

/// The state of one winch's loop: the reference filter's and both laws' (only the chosen law's
/// moves).
struct WinchSpeedState {
  ReferenceFilterState filter{};
  ArbfnnState arbfnn{};
  PidState pid{};
  double idle_s = 0.0;  ///< how long the instruction has been 0 with x1d at rest
  bool braked = false;  ///< not commanded: the drive is disabled and brakes
};

/// One cycle's inputs.
struct WinchSpeedInput {
  double instruction_m_per_min = 0.0;  ///< layer 2's instruction for this winch
  WinchFeedback feedback{};            ///< the drive's measured speed and load pressure
  /// False when the instruction or the drive's feedback is lost (or the drive faulted): the
  /// safe output is given and the state reset.
  bool inputs_ok = true;
  /// False when the drive's brake does not hold (found slipping): the loop never disables the
  /// drive to brake, it holds the winch on its valve instead.
  bool brake_usable = true;
};

/// What the loop gives the valve.
struct WinchSpeedOutput {
  double valve_v = 0.0;    ///< the command, 0 V when not enabled
  bool enabled = false;    ///< the drive may act on it (false: valve closed, brake on)
  bool saturated = false;  ///< |valve_v| reached winch.valve_limit_v
  /// The law's status; kInputsLost when the inputs were lost; kNonFiniteOutput when the law gave
  /// a NaN or an infinity (the output is then the safe one, and the state is kept).
  StepStatus status = StepStatus::kOk;
};

/// Reference filter, law and guards of one winch; holds the parameters, not the state.
class WinchSpeedLoop {
 public:
  WinchSpeedLoop(const config::Params& p, SpeedLaw law);

  /// The state to start from (and to come back to after lost inputs).
  WinchSpeedState InitialState() const;
  /// Resets `x` to InitialState().
  void Reset(WinchSpeedState& x) const { x = InitialState(); }

  /// One cycle at time t (s) with period h (s). Lost inputs: the safe output (0 V, not
  /// enabled) and `x` reset, so that the loop starts clean when they come back. A non-finite
  /// command is never passed on: the safe output instead. Not commanded (an instruction of 0
  /// for speed_loop.brake_delay_s with the reference at rest): not enabled, so that the drive's
  /// brake holds the winch, and the law reset; the next non-zero instruction enables it again.
  WinchSpeedOutput Step(const WinchSpeedInput& in, WinchSpeedState& x, double t, double h);

  /// The law this loop runs.
  SpeedLaw law() const { return law_; }

 private:
  config::WinchParams winch_;
  SpeedLaw law_;
  ArbfnnBsmc arbfnn_;
  PidSpeed pid_;
  ReferenceFilter filter_;
  double brake_delay_s_, brake_speed_rad_s_;
};

}  // namespace hil::control
