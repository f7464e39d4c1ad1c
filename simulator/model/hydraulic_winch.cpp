#include "simulator/model/hydraulic_winch.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace hil::model {
namespace {
double Sgn(double v) { return (v > 0.0) - (v < 0.0); }

void RequirePositive(double v, const char* name) {
  if (!(v > 0.0)) throw std::invalid_argument(std::string("winch parameter ") + name + " must be > 0");
}
}  // namespace

double CompoundUncertainty::Eval(const UncertaintyChannel& c, double t, double x) const {
  const bool sudden = t >= sudden_start_s && t < sudden_start_s + sudden_duration_s;
  const double amp = sudden ? c.sudden_amplitude : c.regular_amplitude;
  double v = amp != 0.0 ? amp * std::cos(x * x) : 0.0;
  if (t >= offset_start_s) v += c.offset;
  return v;
}

double CompoundUncertainty::Lambda1(double t, double x1) const { return Eval(lambda1, t, x1); }
double CompoundUncertainty::Lambda2(double t, double x2) const { return Eval(lambda2, t, x2); }

HydraulicWinch::HydraulicWinch(const config::WinchParams& p, ValveModel valve) : p_(p), valve_(valve) {
  RequirePositive(p.drum_radius_m, "drum_radius_m");
  RequirePositive(p.reduction_ratio, "reduction_ratio");
  RequirePositive(p.displacement_m3_per_rev, "displacement_m3_per_rev");
  RequirePositive(p.volume_m3, "volume_m3");
  RequirePositive(p.bulk_modulus_pa, "bulk_modulus_pa");
  RequirePositive(p.inertia_kg_m2, "inertia_kg_m2");
  RequirePositive(p.oil_density_kg_m3, "oil_density_kg_m3");
  displacement_ = p.displacement_m3_per_rev / (2.0 * std::numbers::pi);
  radius_ = p.drum_radius_m;
  ratio_ = p.reduction_ratio;
  // Table 9 gives B_m in N s/m: a linear damping at the cable, referred here to the motor.
  damping_rot_ = p.damping_n_s_per_m * (radius_ / ratio_) * (radius_ / ratio_);
  valve_gain_ = p.flow_coefficient * p.area_gradient_m * p.valve_gain_m_per_v / std::sqrt(p.oil_density_kg_m3);
  stiffness_ = 4.0 * p.bulk_modulus_pa / p.volume_m3;
  inv_inertia_ = 1.0 / p.inertia_kg_m2;
  inv_displacement_ = 1.0 / displacement_;
  linear_root_ = std::sqrt(std::max(0.0, p.supply_pressure_pa - p.nominal_load_pressure_pa));
}

double HydraulicWinch::ValveFlow(double u, double p_load) const {
  if (valve_ == ValveModel::kLinearized) {
    return valve_gain_ * u * linear_root_;
  }
  // (14) with sgn(x_v) as in (23); past p_s the flow reverses through the valve (a 4-way
  // valve's back-flow to the supply), so the pressure stays bounded.
  const double dp = p_.supply_pressure_pa - p_load * Sgn(u);
  return valve_gain_ * u * Sgn(dp) * std::sqrt(std::abs(dp));
}

WinchState HydraulicWinch::Derivative(const WinchState& x, double u, double tension, double lambda1,
                                      double lambda2) const {
  WinchState d;
  d.angle_rad = x.speed_rad_s;
  // (16) with G_m = 0: J x1' = T_s - B x1 - T_L.
  d.speed_rad_s = (x.torque_n_m - damping_rot_ * x.speed_rad_s - LoadTorque(tension)) * inv_inertia_ + lambda1;
  // (15) times D_m: T_s' = 4 beta_e D_m / V_m (Q_L - D_m x1 - C_lm p_L).
  const double p_load = x.torque_n_m * inv_displacement_;
  d.torque_n_m = stiffness_ * displacement_ *
                     (ValveFlow(u, p_load) - displacement_ * x.speed_rad_s - p_.leakage_m5_per_n_s * p_load) +
                 lambda2;
  return d;
}

}  // namespace hil::model
