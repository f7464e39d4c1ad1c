// Lockstep: the inputs of the step hil-monitor is due at (every ground-truth period), by their
// times: the step's ground truth and hil-master's mission status of its instant.
#pragma once

#include <cstdint>
#include <optional>

#include "hil.h"
#include "interfaces/node/step_window.hpp"

namespace hil::rig {

/// Holds the ground truth and mission status samples by step (node::StepWindow), so that samples
/// from outside the rig, copies and a flood can neither stand in for them nor push them out, and
/// says when a step's inputs are all in. A ground truth of the step that was out of its
/// documented range stands for the step (the run then ends with a verdict, not a watchdog).
class LockstepInputs {
 public:
  /// `step_ns`: the lockstep step; `truth_every`, `status_every`: the ground truth's and the
  /// mission status's periods, in steps.
  LockstepInputs(std::int64_t step_ns, std::int64_t truth_every, std::int64_t status_every);

  /// A ground truth, kept by its step unless refused.
  node::StepAdmission PutTruth(const hil_GroundTruth& g) { return truth_.Put(g); }
  /// A mission status, kept by its step unless refused.
  node::StepAdmission PutStatus(const hil_MissionStatus& s) { return status_.Put(s); }
  /// The ground truth of time `t_ns` was out of its documented range.
  void MarkTruthOutOfRange(std::int64_t t_ns) { truth_out_of_range_at_ = t_ns; }

  /// The inputs of one step.
  struct Step {
    std::int64_t t_ns;                ///< the step's time
    const hil_GroundTruth* truth;     ///< nullptr: its ground truth was out of range
    const hil_MissionStatus* status;  ///< the mission status of its instant (with `truth`)
  };
  /// Step `k`'s inputs once they are in; nothing while one is missing.
  std::optional<Step> Due(std::int64_t k) const;
  /// Step `k` is done: its samples and the older ones are let go.
  void Release(std::int64_t k);

  /// The mission status step k uses: hil-master's of that instant, or the last one before it.
  std::int64_t StatusStepOf(std::int64_t k) const { return k - k % status_every_; }
  /// Ground-truth samples refused (not of a step this node waits for).
  std::uint64_t truth_refused() const { return truth_.refused(); }
  /// Mission status samples refused.
  std::uint64_t status_refused() const { return status_.refused(); }

 private:
  std::int64_t step_ns_;
  std::int64_t status_every_;
  node::StepWindow<hil_GroundTruth, 4> truth_;
  node::StepWindow<hil_MissionStatus, 4> status_;
  std::int64_t truth_out_of_range_at_ = -1;
};

}  // namespace hil::rig
