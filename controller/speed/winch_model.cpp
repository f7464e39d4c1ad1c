#include "controller/speed/winch_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hil::control {

NominalWinchModel::NominalWinchModel(const config::WinchParams& p, B3 b3) : p_(p), b3_(b3) {
  displacement_ = p.displacement_m3_per_rev / (2.0 * std::numbers::pi);
  const double ratio = p.drum_radius_m / p.reduction_ratio;
  damping_rot_ = p.damping_n_s_per_m * ratio * ratio;
  valve_gain_ = p.flow_coefficient * p.area_gradient_m * p.valve_gain_m_per_v / std::sqrt(p.oil_density_kg_m3);
  stiffness_ = 4.0 * p.bulk_modulus_pa / p.volume_m3;
}

WinchCoefficients NominalWinchModel::At(double load_pressure_pa, double valve_sign) const {
  WinchCoefficients c;
  const double j = p_.inertia_kg_m2;  // the reflected platform inertia is < 3 % of J_m: left out
  c.a1 = -damping_rot_ / j;
  c.a2 = 1.0 / j;
  c.a3 = -NominalLoadTorque() / j;
  c.b1 = -stiffness_ * displacement_ * displacement_;
  c.b2 = -stiffness_ * p_.leakage_m5_per_n_s;
  const double dp = b3_ == B3::kNominalPressure
                        ? p_.supply_pressure_pa - p_.nominal_load_pressure_pa
                        : p_.supply_pressure_pa - load_pressure_pa * (valve_sign >= 0.0 ? 1.0 : -1.0);
  // Keep b3 away from zero near p_s, where the valve loses authority: the law divides by it.
  c.b3 = stiffness_ * displacement_ * valve_gain_ * std::sqrt(std::max(dp, 0.05 * p_.supply_pressure_pa));
  return c;
}

}  // namespace hil::control
