// Outcome of one control step, shared by the three layers.
#pragma once

#include <cmath>
#include <cstdint>

namespace hil::control {

/// What a layer's Step() did with its inputs.
enum class StepStatus : std::uint8_t {
  kOk,               ///< inputs valid, outputs computed
  kRejectedInput,    ///< a NaN or infinite input: the documented safe output was returned and
                     ///< the layer's internal state was left unchanged
  kInputsLost,       ///< the caller reported its inputs lost: the safe output, the state reset
  kNonFiniteOutput,  ///< the law gave a NaN or an infinity: the safe output instead
};

/// Counts of rejected inputs, per layer instance.
struct FaultCounters {
  std::uint64_t rejected_inputs = 0;
};

/// True when every argument is finite.
template <typename... T>
constexpr bool AllFinite(T... v) {
  return (std::isfinite(static_cast<double>(v)) && ...);
}

}  // namespace hil::control
