// The diving controller's step, as every caller steps it: layer 1 (DivePlanner, eqs. (28)-(31),
// with the attitude watch of Section II.E) at its period and layer 2 (one RelativeCoupling for
// the tension winches, one for the mooring winches, eqs. (32)-(35)) at its period, with the
// guard that no instruction is ever a NaN. hil-master steps it on DDS samples, the in-process
// closed loop (rig/scenario/closed_loop.hpp) on the simulated sensors.
#pragma once

#include <array>

#include "config/params.hpp"
#include "controller/dive/dive_planner.hpp"
#include "controller/sync/relative_coupling.hpp"

namespace hil::control {

/// What the attitude watch saw at one layer-1 step: each flag is set once per excursion, on
/// the step that enters it.
struct AttitudeEvents {
  bool entered_unsafe = false;  ///< |alpha| or |beta| left the safety range (planner.safe_*)
  bool entered_beyond = false;  ///< |alpha| or |beta| passed Section II.E's limits (planner.limit_*)
};

/// Instructions of the eight winches, T1..T4 then M1..M4, m/min.
using WinchInstructions = std::array<double, 8>;

/// Layer 1 and layer 2 of one platform.
class DivingController {
 public:
  DivingController(const config::DivePlannerParams& planner, const config::GeometryParams& geometry,
                   const config::SyncParams& sync);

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

 private:
  config::DivePlannerParams p_;
  DivePlanner planner_;
  RelativeCoupling sync_tension_, sync_mooring_;
  PlannerOutput plan_{};
  bool unsafe_ = false, beyond_ = false;  ///< the watch's last state
};

}  // namespace hil::control
