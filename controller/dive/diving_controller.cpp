#include "controller/dive/diving_controller.hpp"

#include <cmath>

namespace hil::control {
namespace {
// T1..T4 then M1..M4, a non-finite one as 0 (never pass on a NaN: the safe instruction is 0).
WinchInstructions Join(const std::array<double, 4>& tension, const std::array<double, 4>& mooring) {
  WinchInstructions out;
  for (std::size_t i = 0; i < 4; ++i) {
    out[i] = std::isfinite(tension[i]) ? tension[i] : 0.0;
    out[4 + i] = std::isfinite(mooring[i]) ? mooring[i] : 0.0;
  }
  return out;
}
}  // namespace

DivingController::DivingController(const config::DivePlannerParams& planner, const config::GeometryParams& geometry,
                                   const config::SyncParams& sync)
    : p_(planner),
      planner_(planner, geometry),
      sync_tension_(sync.tension_gain, sync.min_speed_m_per_min),
      sync_mooring_(sync.mooring_gain, sync.min_speed_m_per_min) {}

AttitudeEvents DivingController::StepPlanner(const PlannerInput& in, PlannerState& state, double t) {
  // Section II.E's watch: entering the unsafe range and passing the hard limits, once each per
  // excursion.
  const double a = std::abs(in.heel_rad), b = std::abs(in.trim_rad);
  const bool unsafe = a > p_.safe_heel_rad || b > p_.safe_trim_rad;
  const bool beyond = a > p_.limit_heel_rad || b > p_.limit_trim_rad;
  const AttitudeEvents ev{unsafe && !unsafe_, beyond && !beyond_};
  unsafe_ = unsafe;
  beyond_ = beyond;
  plan_ = planner_.Step(in, state, t);
  return ev;
}

WinchInstructions DivingController::StepSync(const WinchInstructions& measured_m_per_min) {
  SyncInput ti, mi;
  for (std::size_t i = 0; i < 4; ++i) {
    ti.instruction_m_per_min[i] = plan_.tension_m_per_min[i];
    mi.instruction_m_per_min[i] = plan_.mooring_m_per_min[i];
    ti.measured_m_per_min[i] = measured_m_per_min[i];
    mi.measured_m_per_min[i] = measured_m_per_min[4 + i];
  }
  ti.criterion_m_per_min = plan_.ideal_speed_m_per_min;
  mi.criterion_m_per_min = plan_.mooring_ideal_m_per_min;
  const SyncOutput to = sync_tension_.Step(ti), mo = sync_mooring_.Step(mi);
  return Join(to.instruction_m_per_min, mo.instruction_m_per_min);
}

WinchInstructions DivingController::PlanInstructions() const {
  return Join(plan_.tension_m_per_min, plan_.mooring_m_per_min);
}

}  // namespace hil::control
