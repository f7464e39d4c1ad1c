// Layer 2: improved relative coupling synchronous control (Section III.C, eqs. (32)-(35)) for
// one group of four winches (one instance for the tension winches, one for the mooring winches).
#pragma once

#include <array>

#include "config/params.hpp"
#include "controller/status.hpp"

namespace hil::control {

/// Inputs of one synchronizer step, speeds in m/min (positive hauling in).
struct SyncInput {
  std::array<double, 4> instruction_m_per_min{};  ///< V_si from layer 1
  std::array<double, 4> measured_m_per_min{};     ///< V_i, the winches' actual speeds
  double criterion_m_per_min = 0.0;               ///< V_s, the ideal dive speed of (32)
};

/// Outputs: the corrected instructions v_i of (35) and the deviations of (33).
struct SyncOutput {
  std::array<double, 4> instruction_m_per_min{};     ///< v_i = V_si - V_ci
  std::array<double, 4> compensation_m_per_min{};    ///< V_ci of (34)
  std::array<std::array<double, 4>, 4> deviation{};  ///< e_ij of (33), m/min
  bool active = false;  ///< false when |V_s| is too small for (32): instructions pass through
  StepStatus status = StepStatus::kOk;
};

/// Relative coupling synchronizer; stateless between steps.
class RelativeCoupling {
 public:
  /// gain: the compensation factor K_ij, equal for every pair; min_speed: below this |V_s| or
  /// |V_si| the quantisation factor (32) is undefined and the synchronizer passes through.
  RelativeCoupling(double gain, double min_speed_m_per_min);

  /// (32)-(35). A non-finite input returns the instructions unchanged if they are finite, else
  /// zero speed, and counts the event. Does not allocate.
  SyncOutput Step(const SyncInput& in);

  /// Rejected inputs so far.
  const FaultCounters& Faults() const { return faults_; }

 private:
  double gain_, min_speed_;
  FaultCounters faults_;
};

}  // namespace hil::control
