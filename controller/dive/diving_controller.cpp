#include "controller/dive/diving_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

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
                                   const config::SyncParams& sync, const config::WinchParams& winch)
    : p_(planner),
      planner_(planner, geometry),
      sync_tension_(sync.tension_gain, sync.min_speed_m_per_min),
      sync_mooring_(sync.mooring_gain, sync.min_speed_m_per_min) {
  // T_s = D_m p_L balances T_L = R F / n at rest: F = p_L D_m n / R.
  const double dm = winch.displacement_m3_per_rev / (2.0 * std::numbers::pi);
  newton_per_pa_ = dm * winch.reduction_ratio / winch.drum_radius_m;
  hold_n_ = newton_per_pa_ * winch.supply_pressure_pa;
  share_gain_per_n_ = sync.load_sharing_gain_m_per_min_per_kn / 1e3;
  share_time_s_ = sync.load_sharing_time_s;
}

std::uint8_t DivingController::WatchSlack(const std::array<double, 8>& load_pressure_pa, std::uint8_t reporting,
                                          double t) {
  // The load pressure chatters by several MPa about its mean (the hydraulic mode of the motor
  // and drum, docs/controller.md "Fault reactions"): the tension is low-passed over
  // planner.slack_time_s before it is compared.
  const double dt = last_slack_t_s_ < 0.0 ? 0.0 : std::max(0.0, t - last_slack_t_s_);
  last_slack_t_s_ = t;
  const double a = std::clamp(dt / p_.slack_time_s, 0.0, 1.0);
  std::uint8_t entered = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    const auto bit = static_cast<std::uint8_t>(1u << i);
    const bool seen = (reporting & bit) && std::isfinite(load_pressure_pa[i]);
    if (!seen) {
      slack_filtered_n_[i] = -1.0;  // starts again from the next sample
      slack_ &= static_cast<std::uint8_t>(~bit);
      continue;
    }
    const double f = load_pressure_pa[i] * newton_per_pa_;
    // The filter starts no lower than the threshold: one chattering sample is not a slack cable.
    slack_filtered_n_[i] = slack_filtered_n_[i] < 0.0 ? std::max(f, p_.slack_tension_n)
                                                      : slack_filtered_n_[i] + a * (f - slack_filtered_n_[i]);
    if (slack_filtered_n_[i] >= p_.slack_tension_n) {
      slack_ &= static_cast<std::uint8_t>(~bit);
    } else if (!(slack_ & bit)) {
      slack_ |= bit;
      entered |= bit;
    }
  }
  return entered;
}

TensionEvents DivingController::StepLoads(const std::array<double, 8>& load_pressure_pa, double ratio, double dt) {
  TensionEvents ev;
  std::uint8_t high = 0;
  for (std::size_t i = 0; i < 8; ++i) {
    const double f = std::isfinite(load_pressure_pa[i]) ? load_pressure_pa[i] * newton_per_pa_ : 0.0;
    ev.tension_n[i] = f;
    // Hysteresis of 5 % of the threshold, so that noise at the threshold raises it once.
    const double on = p_.tension_alarm_fraction * hold_n_, off = 0.95 * on;
    const bool was = (high_ >> i) & 1u;
    if (f > on || (was && f > off)) high |= static_cast<std::uint8_t>(1u << i);
  }
  ev.entered_high = static_cast<std::uint8_t>(high & ~high_);
  high_ = high;
  // The load pressure carries the motor's acceleration torque as well (J_m x1' is tens of kN of
  // apparent tension while the winches speed up): the sharing acts on the imbalance low-passed
  // over sync.load_sharing_time_s.
  const double a = std::clamp(dt / share_time_s_, 0.0, 1.0);
  for (std::size_t j = 0; j < 4; ++j) {
    const bool moving = plan_.tension_m_per_min[j] != 0.0;
    const bool seen = std::isfinite(load_pressure_pa[j]) && std::isfinite(load_pressure_pa[4 + j]);
    if (!moving || !seen) {
      imbalance_n_[j] = 0.0;
      share_[j] = 0.0;
      continue;
    }
    imbalance_n_[j] += a * (ratio * ev.tension_n[j] - ev.tension_n[4 + j] - imbalance_n_[j]);
    // The mooring winch hauls in faster while the tension cable carries more than its share.
    share_[j] = share_gain_per_n_ * imbalance_n_[j];
  }
  return ev;
}

AttitudeEvents DivingController::StepPlanner(const PlannerInput& in, PlannerState& state, double t) {
  // Section II.E's watch: entering the unsafe range and passing the hard limits, once each per
  // excursion.
  const double a = std::abs(in.heel_rad), b = std::abs(in.trim_rad);
  const bool unsafe = a > p_.safe_heel_rad || b > p_.safe_trim_rad;
  const bool beyond = a > p_.limit_heel_rad || b > p_.limit_trim_rad;
  // An excursion counts once the readings have stayed out for planner.alarm_persistence_s: an
  // attitude at a limit, read through the inclinometer's noise and 0.01 deg steps, would
  // otherwise raise an alarm at every other sample.
  const auto persisted = [&](bool out, double& since, bool& reported) {
    if (!out) {
      since = -1.0;
      reported = false;
      return false;
    }
    if (since < 0.0) since = t;
    if (reported || t - since < p_.alarm_persistence_s - 1e-9) return false;
    reported = true;
    return true;
  };
  const AttitudeEvents ev{persisted(unsafe, unsafe_since_, unsafe_), persisted(beyond, beyond_since_, beyond_)};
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
  // The load sharing goes on after layer 2: inside it, a correction that is not proportional to
  // the plan would change the ratios (32) normalises by and the synchronizer would fight it.
  std::array<double, 4> mooring = mo.instruction_m_per_min;
  for (std::size_t i = 0; i < 4; ++i) mooring[i] += share_[i];
  return Join(to.instruction_m_per_min, mooring);
}

WinchInstructions DivingController::PlanInstructions() const {
  std::array<double, 4> mooring = plan_.mooring_m_per_min;
  for (std::size_t i = 0; i < 4; ++i) mooring[i] += share_[i];
  return Join(plan_.tension_m_per_min, mooring);
}

}  // namespace hil::control
