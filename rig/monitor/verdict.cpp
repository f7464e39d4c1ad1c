#include "rig/monitor/verdict.hpp"

#include <cmath>
#include <cstring>
#include <iterator>

namespace hil::rig {
namespace {

void Fill(hil_AbsStats& o, const AbsStatistics& s) {
  o.avg = s.avg();
  o.max = s.max;
  o.min = s.min;
  o.count = s.count;
}

}  // namespace

void PackVerdict(const RequirementsMonitor& req, std::int64_t t_ns, hil_Verdict& v, const ReactionMonitor* reactions) {
  v.sample_time_ns = t_ns;
  v.passed = req.Passed() && (!reactions || reactions->Passed());
  v.samples = req.samples();
  v.start_depth_m = req.start_depth_m();
  v.target_depth_m = req.target_depth_m();
  v.speed_m_per_min = req.speed_m_per_min();
  Fill(v.depth_error_m, req.depth_error_m());
  Fill(v.speed_error_m_per_min, req.speed_error_m_per_min());
  Fill(v.speed_error_pct, req.speed_error_pct());
  Fill(v.heel_rad, req.heel_rad());
  Fill(v.trim_rad, req.trim_rad());
  v.final_depth_error_m = req.final_depth_error_m();
  v.critical_alarms = req.critical_alarms();
  const auto crit = req.Criteria();
  v.criteria_count = static_cast<std::uint32_t>(crit.size());
  for (std::size_t i = 0; i < crit.size(); ++i) {
    hil_Criterion& c = v.criteria[i];
    std::memset(c.name, 0, sizeof c.name);
    std::strncpy(c.name, crit[i].name, sizeof(c.name) - 1);
    c.value = std::isfinite(crit[i].value) ? crit[i].value : 0.0;
    c.limit = crit[i].limit;
    c.upper_bound = crit[i].upper_bound;
    c.evaluated = crit[i].evaluated;
    c.passed = crit[i].passed;
  }
  if (!reactions) return;
  for (const ReactionResult& r : reactions->Results()) {
    if (v.criteria_count >= std::size(v.criteria)) {
      v.passed = false;  // more reactions than the verdict carries: the loader refuses them
      break;
    }
    hil_Criterion& c = v.criteria[v.criteria_count++];
    std::memset(c.name, 0, sizeof c.name);
    std::strncpy(c.name, r.name.c_str(), sizeof(c.name) - 1);
    c.value = std::isfinite(r.value) ? r.value : 0.0;
    c.limit = r.limit;
    c.upper_bound = true;
    c.evaluated = r.evaluated;
    c.passed = r.passed;
  }
}

}  // namespace hil::rig
