#include "rig/monitor/verdict.hpp"

#include <cmath>
#include <cstring>

namespace hil::rig {
namespace {

void Fill(hil_AbsStats& o, const AbsStatistics& s) {
  o.avg = s.avg();
  o.max = s.max;
  o.min = s.min;
  o.count = s.count;
}

}  // namespace

void PackVerdict(const RequirementsMonitor& req, std::int64_t t_ns, hil_Verdict& v) {
  v.sample_time_ns = t_ns;
  v.passed = req.Passed();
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
}

}  // namespace hil::rig
