#include "rig/monitor/lockstep_inputs.hpp"

namespace hil::rig {

LockstepInputs::LockstepInputs(std::int64_t step_ns, std::int64_t truth_every, std::int64_t status_every)
    : step_ns_(step_ns), status_every_(status_every), truth_(step_ns, truth_every), status_(step_ns, status_every) {}

std::optional<LockstepInputs::Step> LockstepInputs::Due(std::int64_t k) const {
  const std::int64_t t = k * step_ns_;
  const hil_GroundTruth* g = truth_.At(k);
  if (!g && truth_out_of_range_at_ != t) return std::nullopt;
  const hil_MissionStatus* st = status_.At(StatusStepOf(k));
  if (g && !st) return std::nullopt;
  return Step{t, g, g ? st : nullptr};
}

void LockstepInputs::Release(std::int64_t k) {
  truth_.Release(k + 1);
  status_.Release(StatusStepOf(k));
}

}  // namespace hil::rig
