#include "controller/dive/dive_planner.hpp"

#include <algorithm>
#include <cmath>

namespace hil::control {

DivePlanner::DivePlanner(const config::DivePlannerParams& p, const config::GeometryParams& g)
    : p_(p), g_(g), geo_(model::MakeCableGeometry(g)) {}

PlannerState DivePlanner::Start(const DiveMission& mission, double depth, double t) const {
  PlannerState x;
  x.mission = mission;
  x.start_depth_m = depth;
  x.start_time_s = t;
  x.active = true;
  x.phase = DivePhase::kAccelerating;
  return x;
}

std::array<double, 2> DivePlanner::Profile(const PlannerState& x, double t) const {
  if (!x.active) return {x.start_depth_m, 0.0};
  const double dist = x.mission.target_depth_m - x.start_depth_m;
  const double dir = dist >= 0.0 ? 1.0 : -1.0;
  const double d = std::abs(dist);
  double v = std::abs(x.mission.speed_m_per_min) / 60.0;
  // The ramp takes accel_time_s, or longer where that would accelerate faster than the bound.
  double ta = std::max(p_.accel_time_s, v * 60.0 / p_.max_accel_m_per_min_per_s);
  // Nothing to travel (a hold at the depth reached): already there. The triangular profile
  // below would divide 0 by 0.
  if (!(d > 0.0) || !(v > 0.0)) return {x.mission.target_depth_m, 0.0};
  if (v * ta > d) {  // too short to reach the speed: triangular profile
    v = std::sqrt(d * v / ta);
    ta = d / v;
  }
  const double a = ta > 0.0 ? v / ta : 0.0;
  const double tc = v > 0.0 ? (d - v * ta) / v : 0.0;  // cruise time
  const auto trapezoid = [&](double tau, double& s, double& sd) {
    if (tau < ta) {
      s = 0.5 * a * tau * tau;
      sd = a * tau;
    } else if (tau < ta + tc) {
      s = 0.5 * v * ta + v * (tau - ta);
      sd = v;
    } else if (tau < 2 * ta + tc) {
      const double r = 2 * ta + tc - tau;
      s = d - 0.5 * a * r * r;
      sd = a * r;
    } else {
      s = d;
      sd = 0.0;
    }
  };
  double s, sd;
  if (t > x.stop_time_s && x.stop_time_s >= x.start_time_s) {
    // Stopped (a hold): from the stop on, decelerate at the profile's own rate to rest.
    double s0, v0;
    trapezoid(x.stop_time_s - x.start_time_s, s0, v0);
    const double r = t - x.stop_time_s, t_stop = a > 0.0 ? v0 / a : 0.0;
    if (r < t_stop) {
      s = s0 + v0 * r - 0.5 * a * r * r;
      sd = v0 - a * r;
    } else {
      s = s0 + (a > 0.0 ? 0.5 * v0 * v0 / a : 0.0);
      sd = 0.0;
    }
    s = std::min(s, d);
  } else {
    trapezoid(std::max(0.0, t - x.start_time_s), s, sd);
  }
  return {x.start_depth_m + dir * s, dir * sd * 60.0};
}

double DivePlanner::HeaveDamping(double error_m, PlannerState& x, double t) const {
  // The winches are speed sources: the platform rides on its elastic cables as a mass on a
  // spring whose end moves at the winches' speed, a heave mode of about 14 s (docs/model.md)
  // that only the cables' material damping (1.25 % of critical) damps. The depth feedback above
  // (haul in slower when deeper, gain K) takes K / 2 of damping off the mode: at 0.01 1/s all of
  // it. Hauling in faster while the depth error is above its recent mean (gain G, the mean
  // over a washout of T_w) adds G / 2 less the washout's share (docs/controller.md, "Heave
  // damping"); below 1 / T_w it fades and the depth feedback alone acts.
  // The error is first low-passed over planner.heave_damping_filter_s (13 deg at the mode): the
  // meters' noise and their 10 Hz steps, through the gain, would otherwise step the instructions
  // at every sample, and a speed loop without a command filter turns such steps into pressure
  // spikes of the drum's inertia.
  if (!std::isfinite(x.heave_error_mean_m)) {
    x.heave_error_mean_m = x.heave_error_filtered_m = error_m;
    x.heave_last_t_s = t;
  }
  const double dt = t - x.heave_last_t_s;
  x.heave_last_t_s = t;
  const double f = p_.heave_damping_filter_s > 0.0 ? std::clamp(dt / p_.heave_damping_filter_s, 0.0, 1.0) : 1.0;
  x.heave_error_filtered_m += f * (error_m - x.heave_error_filtered_m);
  const double a = std::clamp(dt / p_.heave_damping_washout_s, 0.0, 1.0);
  x.heave_error_mean_m += a * (x.heave_error_filtered_m - x.heave_error_mean_m);
  return p_.heave_damping_gain_per_s * 60.0 * (x.heave_error_filtered_m - x.heave_error_mean_m);
}

void DivePlanner::Stop(PlannerState& x, double t) const {
  if (x.active && t < x.stop_time_s) x.stop_time_s = t;
}

PlannerOutput DivePlanner::Step(const PlannerInput& in, PlannerState& x, double t) {
  PlannerOutput out;
  bool finite = AllFinite(in.heel_rad, in.trim_rad, t);
  for (double d : in.depth_m) finite = finite && std::isfinite(d);
  if (!finite) {
    ++faults_.rejected_inputs;
    out.status = StepStatus::kRejectedInput;
    out.phase = x.phase;
    return out;  // every instruction 0: the winches stop and hold
  }
  const double d0 = 0.25 * (in.depth_m[0] + in.depth_m[1] + in.depth_m[2] + in.depth_m[3]);
  out.measured_depth_m = d0;
  out.beyond_requirement = std::abs(in.heel_rad) > p_.limit_heel_rad || std::abs(in.trim_rad) > p_.limit_trim_rad;
  const auto [zd, vd] = Profile(x, t);
  out.planned_depth_m = zd;
  out.planned_speed_m_per_min = vd;
  if (!x.active) {
    out.phase = x.phase;
    return out;
  }
  // Phase bookkeeping: arrived once the profile is done and d_0 is within tolerance (sticky);
  // otherwise the profile's own phase.
  const bool profile_done = std::abs(zd - x.mission.target_depth_m) < 1e-9 && vd == 0.0;
  if (x.phase != DivePhase::kArrived) {
    if (profile_done) {
      x.phase = std::abs(x.mission.target_depth_m - d0) <= p_.arrival_tolerance_m ? DivePhase::kArrived
                                                                                  : DivePhase::kDecelerating;
    } else if (std::abs(vd) >= std::abs(x.mission.speed_m_per_min) - 1e-9) {
      x.phase = DivePhase::kCruising;
    } else {
      const double half = 0.5 * std::abs(x.mission.target_depth_m - x.start_depth_m);
      x.phase = std::abs(zd - x.start_depth_m) < half ? DivePhase::kAccelerating : DivePhase::kDecelerating;
    }
  }
  out.phase = x.phase;
  const double vmax = p_.max_speed_m_per_min;
  // Step 1: ideal speed = planned heave rate plus feedback of the depth error, mapped to each
  // tension cable by the inverse kinematics (the tension cables are vertical: dL_i/dz = -1,
  // evaluated from (1)-(5) at the measured attitude).
  // At rest (arrived, or held and the stop's deceleration over), the depth hold: a depth error
  // past hold_deadband_m is corrected at hold_speed_m_per_min until it is inside hold_settle_m;
  // in between every instruction is 0 and the drives' brakes hold the platform.
  const bool at_rest = vd == 0.0 && (x.phase == DivePhase::kArrived || t > x.stop_time_s);
  double ideal = 0.0;
  if (at_rest) {
    const double err = zd - d0;
    if (std::abs(err) > p_.hold_deadband_m) x.hold_correcting = true;
    else if (std::abs(err) < p_.hold_settle_m) x.hold_correcting = false;
    ideal = x.hold_correcting ? std::copysign(p_.hold_speed_m_per_min, err) : 0.0;
    x.heave_error_mean_m = std::numeric_limits<double>::quiet_NaN();  // the brakes hold: no heave damping
  } else {
    x.hold_correcting = false;
    ideal = std::clamp(vd + p_.depth_gain_per_s * 60.0 * (zd - d0) + HeaveDamping(d0 - zd, x, t), -vmax, vmax);
  }
  out.ideal_speed_m_per_min = ideal;
  const model::Pose pose{d0, in.heel_rad, in.trim_rad};
  const double h = 0.01;  // m, finite-difference step of the inverse kinematics
  const model::Pose deeper{d0 + h, in.heel_rad, in.trim_rad};
  // Step 2: attitude monitoring and adjustment (28)-(31).
  // Adjusting starts when the attitude leaves the safety range and goes on until both angles are
  // inside attitude_release_fraction of it (hysteresis: it levels the platform rather than
  // leaving it at the range's edge), at rest as well as while diving.
  const double ah = std::abs(in.heel_rad), ab = std::abs(in.trim_rad);
  const double rf = p_.attitude_release_fraction;
  if (ah >= p_.safe_heel_rad || ab >= p_.safe_trim_rad) x.adjusting_attitude = true;
  else if (ah < rf * p_.safe_heel_rad && ab < rf * p_.safe_trim_rad) x.adjusting_attitude = false;
  out.adjusting_attitude = x.adjusting_attitude;
  // (30) with |V_ii| / epsilon plus attitude_gain_per_s: the paper's term alone corrects with
  // the time constant epsilon / V (40 min at 2 m/min) and not at all at rest.
  const double att_gain_per_min = p_.attitude_gain_per_s * 60.0;
  double mooring_sum = 0.0;
  for (int i = 0; i < 4; ++i) {
    const double dl_dz = -(model::Cable(geo_, i, deeper, {}).length_m - model::Cable(geo_, i, pose, {}).length_m) / h;
    const double vii = ideal * dl_dz;           // V_ii
    const double delta_d = in.depth_m[i] - d0;  // Delta d_li
    // (30) with |V_ii|: as printed, V_ii / eps * Delta d breaks (29) on an ascent (V_ii < 0),
    // where it would slow the deeper corner's rise instead of speeding it.
    const double f = out.adjusting_attitude ? (std::abs(vii) / p_.epsilon_m + att_gain_per_min) * delta_d : 0.0;
    out.tension_m_per_min[i] = std::clamp(vii - f, -vmax, vmax);  // (31)
    // Step 3: mooring j follows the tension winch of its own corner, scaled by dL'/dL of (8):
    // the vertical run of (8) is measured at this corner, the horizontal offsets a_Delta and
    // b_Delta are fixed by the geometry.
    const auto off = model::MooringOffsets(geo_, i);
    const double run = g_.anchor_depth_m - (in.depth_m[i] + g_.fairlead_depth_m);
    const double cs = model::MooringCosSigma(run, off[0], off[1]);
    out.mooring_m_per_min[i] = std::clamp(cs * out.tension_m_per_min[i], -vmax, vmax);
    mooring_sum += cs;
  }
  out.mooring_ideal_m_per_min = ideal * mooring_sum / 4.0;
  return out;
}

}  // namespace hil::control
