// Supervision of one winch by layer 3: a winch that does not follow its reference x1d (a valve
// stuck or wired the wrong way, a brake that does not release, a motor that cannot hold its
// load) is faulted: stalled if it stands while asked to turn, running away if it turns the other
// way or faster than asked. A winch that turns the right way but lags is not faulted: layer 2
// holds the others back for it. The fault is latched
// (the speed-controller node disables and brakes that drive and reports it in hil/winch_states;
// hil-master stops the mission). Pure: time is an argument; no clock, no I/O, no allocation
// (docs/controller.md, "Winch supervision").
#pragma once

#include <cstdint>

#include "config/params.hpp"

namespace hil::control {

/// What the supervisor found.
enum class WinchFault : std::uint8_t { kNone, kStalled, kRunaway };

/// One winch's supervision state.
struct WinchSupervisorState {
  double off_since_s = -1.0;      ///< since when the winch is beyond the error bound without progress (< 0: not beyond)
  double best_error_rad_s = 0.0;  ///< |x1 - x1d| then: progress is the error kProgressRadS below it
  WinchFault fault = WinchFault::kNone;  ///< latched
  double slipping_since_s = -1.0;        ///< since when the winch turns while braked (< 0: not)
  bool brake_failed = false;             ///< latched: its brake does not hold
};

/// The supervisor of speed_loop's bounds. A winch beyond `supervise_error_rad_s` of its
/// reference is faulted after `supervise_time_s` without progress: an error that keeps
/// shrinking (kProgressRadS below where it was when the time last started) restarts the time, so a winch the loop is
/// bringing back (one that crept while unbraked, say, and decelerates at what its torque margin
/// gives) is not faulted, while one whose error grows or stays is.
class WinchSupervisor {
 public:
  /// What counts as progress: the error this much below its best of the excursion, rad/s.
  static constexpr double kProgressRadS = 0.05;
  explicit WinchSupervisor(const config::SpeedLoopParams& p) : p_(p) {}

  /// One cycle at time t (s): the reference x1d and the measured motor speed (rad/s); only an
  /// enabled drive (one the loop commands) is judged. Returns the latched fault; a new one is
  /// the return value differing from the state's before the call.
  WinchFault Step(double reference_rad_s, double speed_rad_s, bool enabled, WinchSupervisorState& x, double t) const;
  /// One cycle at time t (s) of the brake check: a winch that turns faster than
  /// `stall_speed_rad_s` for `supervise_time_s` while its drive reports its brake on (TPDO1
  /// status bit 5) has a brake that does not hold. Returns the latched finding.
  bool BrakeFailed(bool brake_on, double speed_rad_s, WinchSupervisorState& x, double t) const;

 private:
  config::SpeedLoopParams p_;
};

/// "stalled", "running away", "none".
const char* WinchFaultName(WinchFault f);

}  // namespace hil::control
