// Layer 1: dive planning and general monitoring (Section III.B, eqs. (28)-(31)).
//
// Step 1 plans the dive as a trapezoidal speed profile from the mission and turns it, through
// the inverse kinematics, into ideal tension-winch speeds V_ii (with a small feedback of the
// measured depth error, docs/controller.md). Step 2 watches depth and attitude and, while the
// attitude is outside the safety range, adjusts each corner by (31). Step 3 sets the mooring
// winches in follow-up mode from (8).
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "config/params.hpp"
#include "controller/status.hpp"
#include "interfaces/platform/kinematics.hpp"

namespace hil::control {

/// A dive (or ascent) from the depth at start to a target depth at a speed.
struct DiveMission {
  double target_depth_m = 40.0;
  double speed_m_per_min = 1.5;  ///< magnitude; the sign follows target - start
};

/// What layer 1 reads: the four depth meters and the inclinometer (SI units).
struct PlannerInput {
  std::array<double, 4> depth_m{};
  double heel_rad = 0.0;
  double trim_rad = 0.0;
};

/// Phase of the planned profile.
enum class DivePhase : std::uint8_t { kIdle, kAccelerating, kCruising, kDecelerating, kArrived };

/// Planner state: the mission and where its profile started.
struct PlannerState {
  DiveMission mission;
  double start_depth_m = 0.0;
  double start_time_s = 0.0;
  bool active = false;
  DivePhase phase = DivePhase::kIdle;
  /// A hold: from this time on the profile decelerates to rest at its own rate (infinity: none).
  double stop_time_s = std::numeric_limits<double>::infinity();
  bool hold_correcting = false;     ///< at rest, correcting a depth error past hold_deadband_m
  bool adjusting_attitude = false;  ///< (31) active: left the safety range, not yet back well inside
  /// The heave damping's recent mean of the depth error d_0 - z_d, m (NaN: none yet, starts
  /// from the next error), and the time of its last update, s.
  double heave_error_mean_m = std::numeric_limits<double>::quiet_NaN();
  double heave_error_filtered_m = 0.0;  ///< d_0 - z_d low-passed over planner.heave_damping_filter_s, m
  double heave_last_t_s = 0.0;
};

/// Layer 1's outputs, speeds in m/min, positive hauling in (diving).
struct PlannerOutput {
  std::array<double, 4> tension_m_per_min{};  ///< V_si of (31)
  std::array<double, 4> mooring_m_per_min{};  ///< follow-up instructions from (8)
  double ideal_speed_m_per_min = 0.0;         ///< V_s, the criterion of layer 2 (32)
  double mooring_ideal_m_per_min = 0.0;       ///< V_s for the mooring synchronizer
  double planned_depth_m = 0.0;               ///< z_d(t)
  double planned_speed_m_per_min = 0.0;       ///< dz_d/dt
  double measured_depth_m = 0.0;              ///< d_0
  bool adjusting_attitude = false;            ///< outside the safety range: (31) active
  bool beyond_requirement = false;            ///< |alpha| > 3 deg or |beta| > 2 deg (II.E)
  DivePhase phase = DivePhase::kIdle;
  StepStatus status = StepStatus::kOk;
};

/// The dive planner and general monitor.
class DivePlanner {
 public:
  DivePlanner(const config::DivePlannerParams& p, const config::GeometryParams& geometry);

  /// Starts a mission at time t from the measured depth d_0.
  PlannerState Start(const DiveMission& mission, double measured_depth_m, double t) const;

  /// Stops the profile at time t: it decelerates from its speed at t to rest at the profile's
  /// acceleration (accel_time_s to full speed) and holds there; the depth feedback holds it.
  void Stop(PlannerState& x, double t) const;

  /// One planning step at time t. A non-finite sensor value stops every winch (all
  /// instructions 0, the safe output) and counts the event. Does not allocate.
  PlannerOutput Step(const PlannerInput& in, PlannerState& x, double t);

  /// The planned depth and speed (m, m/min) of a mission at time t (pure profile).
  std::array<double, 2> Profile(const PlannerState& x, double t) const;

  /// Rejected inputs so far.
  const FaultCounters& Faults() const { return faults_; }

 private:
  /// The heave damping's term of the ideal speed (m/min) for the depth error d_0 - z_d (m) at
  /// time t (s): planner.heave_damping_gain_per_s times the swing of the error, low-passed over
  /// planner.heave_damping_filter_s, about its mean over planner.heave_damping_washout_s; both
  /// filters kept in x.
  double HeaveDamping(double error_m, PlannerState& x, double t) const;

  config::DivePlannerParams p_;
  config::GeometryParams g_;
  model::CableGeometry geo_;
  FaultCounters faults_;
};

}  // namespace hil::control
