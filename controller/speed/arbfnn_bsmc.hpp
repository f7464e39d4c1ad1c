// Layer 3: the adaptive RBF neural network backstepping sliding mode controller (ARBFNN-BSMC)
// of Section III.D, eqs. (37)-(55) and (69), for one winch.
#pragma once

#include <array>

#include "config/params.hpp"
#include "controller/speed/speed_types.hpp"
#include "controller/speed/winch_model.hpp"

namespace hil::control {

/// Everything ARBFNN-BSMC adapts or integrates; plain data, owned by the caller.
struct ArbfnnState {
  static constexpr int kNodes = 3;         ///< hidden nodes (Section IV.B)
  std::array<double, kNodes> w1{}, xi1{};  ///< network 1 weights and centres, (41)-(43)
  std::array<double, kNodes> w2{}, xi2{};  ///< network 2 weights and centres, (52)-(53)
  double delta_hat1 = 0.0;                 ///< (45)
  double phi_hat2 = 0.0;                   ///< (69)
  double z2_integral = 0.0;                ///< int z2 dt of the sliding surface (47)
  double last_valve_v = 0.0;               ///< for sgn(u) in b3
  double last_x2d = 0.0;                   ///< x2d of the previous step, for dx2d/dt
  double x2d_c = 0.0;                      ///< the command filter's x2d (step 2's reference)
  double x2d_c_dot = 0.0;                  ///< the command filter's dx2d/dt
  bool primed = false;                     ///< a previous step exists
  // Diagnostics of the last step.
  double z1 = 0.0, z2 = 0.0, s = 0.0, x2d = 0.0, lambda_e1 = 0.0, lambda_e2 = 0.0;
};

/// The control law. Stateless apart from its parameters: the adaptive state is an argument.
class ArbfnnBsmc {
 public:
  /// b3: how the law's model evaluates b3; it should match the valve of the plant it drives.
  ArbfnnBsmc(const config::ArbfnnParams& p, const config::WinchParams& winch,
             NominalWinchModel::B3 b3 = NominalWinchModel::B3::kMeasuredPressure);

  /// The initial state: zero weights, centres at (-s, 0, +s), zero estimates.
  ArbfnnState InitialState() const;

  /// One control step at time t (s, since the controller started; the tau_1 e^{-a t} of (44))
  /// over dt seconds. A non-finite input returns 0 V (valve centred), leaves the state as it
  /// was and counts the event. Does not allocate.
  ValveCommand Step(const SpeedReference& ref, const WinchFeedback& fb, ArbfnnState& x, double t, double dt);

  /// Rejected inputs so far.
  const FaultCounters& Faults() const { return faults_; }

 private:
  config::ArbfnnParams p_;
  NominalWinchModel model_;
  FaultCounters faults_;
};

}  // namespace hil::control
