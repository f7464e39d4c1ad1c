// The run's verdict as hil/verdict carries it (idl/hil.idl, Verdict), packed from Section II.E's
// requirements as evaluated so far.
#pragma once

#include <cstdint>

#include "hil.h"
#include "rig/monitor/expectations.hpp"
#include "rig/monitor/reactions.hpp"
#include "rig/monitor/requirements.hpp"

namespace hil::rig {

/// Fills `v` (all but its scenario name) from `req` at rig time `t_ns`: the pass flag, the
/// statistics and every criterion, Section II.E's, then the reactions of `reactions` and the
/// expectations of `expectations` (each if given; at most the verdict's 48 criteria in all). A
/// criterion value that is not finite (not evaluated yet) is sent as 0. Each criterion's `at_s`
/// is rig time: the requirements' and reactions' sample times less `origin_s` (real time: the
/// first ground truth's), the expectations' as their rows have it.
void PackVerdict(const RequirementsMonitor& req, std::int64_t t_ns, hil_Verdict& v,
                 const ReactionMonitor* reactions = nullptr, const ExpectationMonitor* expectations = nullptr,
                 double origin_s = 0.0);

}  // namespace hil::rig
