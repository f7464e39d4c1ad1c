// The run's verdict as hil/verdict carries it (idl/hil.idl, Verdict), packed from Section II.E's
// requirements as evaluated so far.
#pragma once

#include <cstdint>

#include "hil.h"
#include "rig/monitor/reactions.hpp"
#include "rig/monitor/requirements.hpp"

namespace hil::rig {

/// Fills `v` (all but its scenario name) from `req` at rig time `t_ns`: the pass flag, the
/// statistics and every criterion, Section II.E's and then the reactions of `reactions` (if
/// given; at most the verdict's 24 criteria in all). A criterion value that is not finite (not
/// evaluated yet) is sent as 0.
void PackVerdict(const RequirementsMonitor& req, std::int64_t t_ns, hil_Verdict& v,
                 const ReactionMonitor* reactions = nullptr);

}  // namespace hil::rig
