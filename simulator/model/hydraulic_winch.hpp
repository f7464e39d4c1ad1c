// Valve-controlled hydraulic winch, eqs. (13)-(16) and (22)-(27), and the compound
// uncertainties lambda_1, lambda_2 of (26)-(27) in the forms of Section IV.
//
// State x = [theta_m, x1 = d theta_m/dt, x2 = T_s]: motor angle (positive hauls cable in),
// motor speed and the motor torque T_s = D_m p_L. The winch hauls against the load torque
// T_L = R F / n of its own cable's tension F.
#pragma once

#include <limits>

#include "config/params.hpp"

namespace hil::model {

/// Motor angle, speed and torque of one winch.
struct WinchState {
  double angle_rad = 0.0;    ///< theta_m
  double speed_rad_s = 0.0;  ///< x1
  double torque_n_m = 0.0;   ///< x2 = T_s = D_m p_L
};

/// How the valve flow (14) is evaluated.
enum class ValveModel {
  kNonlinear,   ///< sqrt((p_s - p_L sgn(u)) / rho) at the actual load pressure, as in (23)
  kLinearized,  ///< b3 frozen at Table 9's p_L, as (25) defines it (Section IV's model)
};

/// One channel of a compound uncertainty: c * cos(x * x) regularly, a larger amplitude in a
/// sudden window, and a constant offset from a start time on (Section IV.B, IV.C).
struct UncertaintyChannel {
  double regular_amplitude = 0.0;
  double sudden_amplitude = 0.0;
  double offset = 0.0;
};

/// lambda_1 (rad/s^2, added to d x1/dt) and lambda_2 (N m/s, added to d x2/dt) of one winch.
struct CompoundUncertainty {
  UncertaintyChannel lambda1;
  UncertaintyChannel lambda2;
  double sudden_start_s = std::numeric_limits<double>::infinity();
  double sudden_duration_s = 0.0;
  double offset_start_s = std::numeric_limits<double>::infinity();

  /// lambda_1(t, x1).
  double Lambda1(double t, double x1) const;
  /// lambda_2(t, x2).
  double Lambda2(double t, double x2) const;

 private:
  double Eval(const UncertaintyChannel& c, double t, double x) const;
};

/// The winch's physics: derivative of its state for a valve voltage and cable tension.
class HydraulicWinch {
 public:
  /// Throws std::invalid_argument on non-positive physical constants.
  HydraulicWinch(const config::WinchParams& p, ValveModel valve);

  /// d/dt of the state, (13)-(16) with the uncertainties added as in (26).
  WinchState Derivative(const WinchState& x, double valve_v, double cable_tension_n, double lambda1,
                        double lambda2) const;

  /// Valve load flow Q_L (m^3/s) of (14) for voltage u at load pressure p_L.
  double ValveFlow(double valve_v, double load_pressure_pa) const;

  /// Load torque T_L = R F / n of a cable tension.
  double LoadTorque(double tension_n) const { return radius_ * tension_n / ratio_; }
  /// Cable speed (m/s, positive hauling in) of a motor speed.
  double CableSpeed(double speed_rad_s) const { return radius_ * speed_rad_s / ratio_; }
  /// Motor speed of a cable speed.
  double MotorSpeed(double cable_speed_m_s) const { return ratio_ * cable_speed_m_s / radius_; }
  /// D_m in m^3/rad.
  double Displacement() const { return displacement_; }
  /// The valve voltage limit.
  double ValveLimit() const { return p_.valve_limit_v; }
  /// The parameters.
  const config::WinchParams& Params() const { return p_; }

 private:
  config::WinchParams p_;
  ValveModel valve_;
  double displacement_;  // m^3/rad
  double radius_, ratio_;
  double damping_rot_;  // B_m referred to the motor shaft, N m s/rad
  double valve_gain_;   // C_d * omega * K / sqrt(rho)
  double stiffness_;    // 4 beta_e / V_m
  double inv_inertia_, inv_displacement_, linear_root_;
};

}  // namespace hil::model
