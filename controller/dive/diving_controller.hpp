// The diving controller's step, as every caller steps it: layer 1 (DivePlanner, eqs. (28)-(31),
// with the attitude watch of Section II.E) at its period and layer 2 (one RelativeCoupling for
// the tension winches, one for the mooring winches, eqs. (32)-(35)) at its period, with the
// guard that no instruction is ever a NaN. hil-master steps it on DDS samples, the in-process
// closed loop (rig/scenario/closed_loop.hpp) on the simulated sensors.
#pragma once

#include <array>
#include <cstdint>

#include "config/params.hpp"
#include "controller/dive/dive_planner.hpp"
#include "controller/sync/relative_coupling.hpp"

namespace hil::control {

/// What the attitude watch saw at one layer-1 step: each flag is set once per excursion, on
/// the step at which the readings have been out for planner.alarm_persistence_s.
struct AttitudeEvents {
  bool entered_unsafe = false;  ///< |alpha| or |beta| left the safety range (planner.safe_*)
  bool entered_beyond = false;  ///< |alpha| or |beta| passed Section II.E's limits (planner.limit_*)
};

/// Instructions of the eight winches, T1..T4 then M1..M4, m/min.
using WinchInstructions = std::array<double, 8>;

/// What the load watch saw at one step: bit i (T1..T4, M1..M4) set on the step winch i's cable
/// tension passed planner.tension_alarm_fraction of what the winch holds at p_s (once per
/// excursion).
struct TensionEvents {
  std::uint8_t entered_high = 0;
  std::array<double, 8> tension_n{};  ///< each cable's tension as the load pressure gives it, N
};

/// Layer 1 and layer 2 of one platform.
class DivingController {
 public:
  /// `winch` gives the tension a load pressure means (F = p_L D_m n / R) and what a winch holds
  /// (D_m p_s n / R).
  DivingController(const config::DivePlannerParams& planner, const config::GeometryParams& geometry,
                   const config::SyncParams& sync, const config::WinchParams& winch);

  /// Layer 1's planner (mission management starts and stops its profile).
  const DivePlanner& planner() const { return planner_; }
  /// The same, to step outside StepPlanner (a probe of the plan at a mission's start).
  DivePlanner& planner() { return planner_; }

  /// One layer-1 step at time t (s): the attitude watch on `in`, then the planner on `state`.
  /// The plan is kept for the layer-2 steps that follow.
  AttitudeEvents StepPlanner(const PlannerInput& in, PlannerState& state, double t);
  /// Sets the plan the layer-2 steps use (a plan computed elsewhere, e.g. at a mission start).
  void SetPlan(const PlannerOutput& plan) { plan_ = plan; }
  /// The last plan.
  const PlannerOutput& plan() const { return plan_; }

  /// One layer-2 step: the two synchronizers on the last plan's instructions against the
  /// measured winch speeds (T1..T4, M1..M4, m/min). A non-finite instruction is given as 0.
  WinchInstructions StepSync(const WinchInstructions& measured_m_per_min);
  /// The last plan's instructions without synchronization (layer 2 off), non-finite ones as 0.
  WinchInstructions PlanInstructions() const;

  /// The load watch and the load sharing, on the measured load pressures (T1..T4, M1..M4, Pa;
  /// a non-finite one is left out): each cable's tension against the alarm threshold, and per
  /// corner the correction of the mooring winch's instruction that keeps its tension at
  /// cable.mooring_tension_ratio times the tension winch's (sync.load_sharing_gain_*, on the
  /// imbalance low-passed over sync.load_sharing_time_s; dt is the time since the last call),
  /// added by the next StepSync (after layer 2) and PlanInstructions while the corner's tension
  /// winch is instructed to move.
  TensionEvents StepLoads(const std::array<double, 8>& load_pressure_pa, double mooring_tension_ratio, double dt);
  /// Slack or broken cables: each cable whose tension (its load pressure times D_m n / R),
  /// low-passed over planner.slack_time_s, falls below planner.slack_tension_n while its drive
  /// reports (bit i of `reporting`; a non-finite pressure is not reporting). Returns the cables
  /// that became slack at time t (s), each once until it is taut again.
  std::uint8_t WatchSlack(const std::array<double, 8>& load_pressure_pa, std::uint8_t reporting, double t);
  /// A cable's tension per pascal of its winch's load pressure, D_m n / R (N/Pa).
  double NewtonPerPascal() const { return newton_per_pa_; }
  /// The mooring winches' load-sharing corrections, m/min.
  const std::array<double, 4>& LoadSharing() const { return share_; }

 private:
  config::DivePlannerParams p_;
  DivePlanner planner_;
  RelativeCoupling sync_tension_, sync_mooring_;
  PlannerOutput plan_{};
  bool unsafe_ = false, beyond_ = false;              ///< the watch reported the present excursion
  double unsafe_since_ = -1.0, beyond_since_ = -1.0;  ///< when the present excursion began (-1: none)
  double newton_per_pa_, hold_n_, share_gain_per_n_, share_time_s_;
  std::array<double, 4> imbalance_n_{};  ///< low-passed ratio F_T - F_M per corner, N
  std::array<double, 4> share_{};        ///< load-sharing correction of M1..M4, m/min
  std::uint8_t high_ = 0;                ///< winches above the alarm threshold
  std::uint8_t slack_ = 0;               ///< cables found slack
  std::array<double, 8> slack_filtered_n_{-1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0};  ///< < 0: none yet
  double last_slack_t_s_ = -1.0;
};

}  // namespace hil::control
