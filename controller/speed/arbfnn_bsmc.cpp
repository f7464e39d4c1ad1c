#include "controller/speed/arbfnn_bsmc.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hil::control {
namespace {
double Sgn(double v) { return (v > 0.0) - (v < 0.0); }
double Clamp(double v, double lim) { return std::clamp(v, -lim, lim); }
// v with a band of half-width w around 0 taken out: 0 inside, v -+ w outside.
double DeadZone(double v, double w) { return v > w ? v - w : (v < -w ? v + w : 0.0); }
}  // namespace

ArbfnnBsmc::ArbfnnBsmc(const config::ArbfnnParams& p, const config::WinchParams& winch, NominalWinchModel::B3 b3)
    : p_(p), model_(winch, b3) {}

ArbfnnState ArbfnnBsmc::InitialState() const {
  ArbfnnState x;
  for (int j = 0; j < ArbfnnState::kNodes; ++j) {
    x.xi1[j] = (j - 1) * p_.rbf_spacing_1_rad_s;
    x.xi2[j] = (j - 1) * p_.rbf_spacing_2_n_m;
  }
  return x;
}

ValveCommand ArbfnnBsmc::Step(const SpeedReference& ref, const WinchFeedback& fb, ArbfnnState& x, double t, double dt) {
  if (!AllFinite(ref.speed_rad_s, ref.accel_rad_s2, ref.jerk_rad_s3, fb.speed_rad_s, fb.load_pressure_pa, t, dt) ||
      !(dt > 0.0)) {
    ++faults_.rejected_inputs;
    return {0.0, StepStatus::kRejectedInput};
  }
  const WinchCoefficients c = model_.At(fb.load_pressure_pa, x.last_valve_v);
  const double x1 = fb.speed_rad_s;
  const double x2 = fb.load_pressure_pa * model_.Displacement();
  const int n = ArbfnnState::kNodes;
  const double bw1 = 2.0 * p_.rbf_width_1_rad_s * p_.rbf_width_1_rad_s;
  const double bw2 = 2.0 * p_.rbf_width_2_n_m * p_.rbf_width_2_n_m;

  // Step 1, (37)-(45): virtual control x2d with the network estimate of lambda_1.
  const double z1 = x1 - ref.speed_rad_s;
  std::array<double, ArbfnnState::kNodes> phi1{}, phi2{};
  double le1 = 0.0;
  for (int j = 0; j < n; ++j) {
    const double d = z1 - x.xi1[j];
    phi1[j] = std::exp(-d * d / bw1);  // (42)
    le1 += x.w1[j] * phi1[j];          // (41)
  }
  // The smoothing term of (44), kept above tau1_floor: as tau1 e^(-a t) decays, lambda_s1 tends
  // to delta_hat1 sgn(z1), a switch of J_m delta_hat1 in x2d that the loop's delays turn into
  // chatter; the floor keeps a boundary layer of width tau1_floor / delta_hat1 around z1 = 0.
  const double decay = std::max(p_.tau1 * std::exp(-p_.a * t), p_.tau1_floor);
  const double ls1 = x.delta_hat1 * x.delta_hat1 * z1 / (x.delta_hat1 * std::abs(z1) + decay);  // (44)
  const double les1 = le1 + ls1;
  const double x2d_raw = (-c.a1 * x1 - c.a3 + ref.accel_rad_s2 - les1 - p_.k1 * z1) / c.a2;  // (40)
  // The motor cannot make more than D_m p_s, and close to it the valve has no pressure drop
  // left to make the flow the motor needs: the virtual control is clamped below it.
  const double t_max = p_.max_torque_fraction * model_.MaxTorque();
  const double x2d = std::clamp(x2d_raw, -t_max, t_max);
  // dx2d/dt of (46). x2d carries k1 J_m z1, so a backward difference of it is k1 J_m / dt
  // (4.6e5 N m s/rad at 5 ms) times the speed sensor's noise. The command filter instead passes
  // x2d through a critically damped 2nd-order filter at command_filter_hz and hands step 2 the
  // filter's output and its derivative (command-filtered backstepping, docs/controller.md). On
  // the first step the filter starts at x2d with the model's own estimate of dx2d/dt.
  double x2d_ref, x2d_dot;
  if (!x.primed) {
    const double x1_dot = c.a1 * x1 + c.a2 * x2 + c.a3 + les1;
    x.x2d_c = x2d;
    x.x2d_c_dot = (-c.a1 * x1_dot + ref.jerk_rad_s3 - p_.k1 * (x1_dot - ref.accel_rad_s2)) / c.a2;
    x2d_ref = x.x2d_c;
    x2d_dot = x.x2d_c_dot;
  } else if (p_.command_filter_hz > 0.0) {
    const double w = 2.0 * std::numbers::pi * p_.command_filter_hz;
    // Semi-implicit Euler, stable for w dt < 2 (the loader keeps w dt <= 1).
    x.x2d_c_dot += dt * (w * w * (x2d - x.x2d_c) - 2.0 * w * x.x2d_c_dot);
    x.x2d_c += dt * x.x2d_c_dot;
    x2d_ref = x.x2d_c;
    x2d_dot = x.x2d_c_dot;
  } else {
    x2d_ref = x2d;
    x2d_dot = (x2d - x.last_x2d) / dt;
  }

  // Step 2, (46)-(55): integral sliding surface, exponential reaching law.
  const double z2 = x2 - x2d_ref;
  // Anti-windup: the sliding surface's integral is held while the valve is at its limit and
  // z2 would wind it further that way (the actuator, not the clamp of x2d, is what cannot
  // follow). With x2d at D_m p_s the integral must go on: it is what makes up a winch whose
  // leakage or valve gain differs from the model's (a few percent of C_lm p_L is several
  // hundred N m/s, as much as the feedback terms give).
  const double u_lim = model_.ValveLimit();
  const bool winding = (x.last_valve_v >= u_lim && z2 < 0.0) || (x.last_valve_v <= -u_lim && z2 > 0.0);
  const double z2_integral = winding ? x.z2_integral : x.z2_integral + z2 * dt;
  const double s = z2 + p_.lambda_s * z2_integral;  // (47)
  double le2 = 0.0;
  for (int j = 0; j < n; ++j) {
    const double d = z2 - x.xi2[j];
    phi2[j] = std::exp(-d * d / bw2);
    le2 += x.w2[j] * phi2[j];  // (52)
  }
  const double u_eq = -(c.b1 * x1 + c.b2 * x2 - x2d_dot + p_.lambda_s * z2 + le2) / c.b3;  // (51)
  const double u_k = -p_.k2 * s / c.b3;                                                    // (54)
  const double u_s = -(x.phi_hat2 + p_.eta_s) * Sgn(s) / c.b3;                             // (55)
  const double u = Clamp(u_eq + u_k + u_s, model_.ValveLimit());                           // (50)

  // Adaptation laws (43), (45), (53), (69), with a projection bound and a leakage
  // (sigma-modification): each state also decays at leakage_per_s, the weights and estimates
  // towards 0 and the centres towards their initial places, so that an error that never quite
  // vanishes (chatter, delay, quantisation) cannot integrate them up to the bound.
  const double lim = p_.adaptation_limit;
  const double forget = dt * p_.leakage_per_s;
  // Dead zones: inside the band the sensors' noise keeps z1 and s in, the laws learn nothing
  // (a noise that is never zero would otherwise integrate delta_hat1 and phi_hat2 up, and with
  // them the gains that amplify the noise); outside it they learn from the excess.
  const double z1a = DeadZone(z1, p_.dead_zone_z1_rad_s);
  const double sa = DeadZone(s, p_.dead_zone_s_n_m);
  for (int j = 0; j < n; ++j) {
    const double dphi1 = phi1[j] * (z1 - x.xi1[j]) / (p_.rbf_width_1_rad_s * p_.rbf_width_1_rad_s);
    const double dphi2 = phi2[j] * (z2 - x.xi2[j]) / (p_.rbf_width_2_n_m * p_.rbf_width_2_n_m);
    const double w1 = x.w1[j], w2 = x.w2[j];
    const double xi1_0 = (j - 1) * p_.rbf_spacing_1_rad_s, xi2_0 = (j - 1) * p_.rbf_spacing_2_n_m;
    x.w1[j] = Clamp(w1 + dt * p_.mu11 * phi1[j] * z1a - forget * w1, lim);
    x.xi1[j] = Clamp(x.xi1[j] + dt * p_.mu12 * z1a * w1 * dphi1 - forget * (x.xi1[j] - xi1_0), lim);
    x.w2[j] = Clamp(w2 + dt * p_.mu21 * phi2[j] * sa - forget * w2, lim);
    x.xi2[j] = Clamp(x.xi2[j] + dt * p_.mu22 * sa * w2 * dphi2 - forget * (x.xi2[j] - xi2_0), lim);
  }
  x.delta_hat1 = std::min(x.delta_hat1 + dt * p_.r1 * std::abs(z1a) - forget * x.delta_hat1, lim);
  x.phi_hat2 = std::min(x.phi_hat2 + dt * p_.r2 * std::abs(sa) - forget * x.phi_hat2, lim);
  x.z2_integral = z2_integral;
  x.last_valve_v = u;
  x.last_x2d = x2d;
  x.primed = true;
  x.z1 = z1;
  x.z2 = z2;
  x.s = s;
  x.x2d = x2d;
  x.lambda_e1 = le1;
  x.lambda_e2 = le2;
  return {u, StepStatus::kOk};
}

}  // namespace hil::control
