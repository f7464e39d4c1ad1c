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

void PackVerdict(const RequirementsMonitor& req, std::int64_t t_ns, hil_Verdict& v, const ReactionMonitor* reactions,
                 const ExpectationMonitor* expectations, double origin_s) {
  v.sample_time_ns = t_ns;
  v.passed = req.Passed() && (!reactions || reactions->Passed()) && (!expectations || expectations->Passed());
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
  v.criteria_count = 0;
  const auto add = [&](const std::string& name, double value, double limit, bool upper, bool evaluated, bool passed,
                       double at_s) {
    if (v.criteria_count >= std::size(v.criteria)) {
      v.passed = false;  // more than the verdict carries: the scenario loader refuses them
      return;
    }
    hil_Criterion& c = v.criteria[v.criteria_count++];
    std::memset(c.name, 0, sizeof c.name);
    std::strncpy(c.name, name.c_str(), sizeof(c.name) - 1);
    c.value = std::isfinite(value) ? value : 0.0;
    c.limit = limit;
    c.upper_bound = upper;
    c.evaluated = evaluated;
    c.passed = passed;
    c.at_s = std::isfinite(at_s) && at_s >= 0.0 ? at_s : -1.0;
  };
  const auto rig_time = [&](double t) { return t >= 0.0 ? t - origin_s : -1.0; };
  for (const CriterionResult& c : req.Criteria())
    add(c.name, c.value, c.limit, c.upper_bound, c.evaluated, c.passed, rig_time(c.at_s));
  if (reactions)
    for (const ReactionResult& r : reactions->Results())
      add(r.name, r.value, r.limit, true, r.evaluated, r.passed, rig_time(r.at_s));
  if (expectations)
    for (const ExpectationResult& e : expectations->Results())
      add(e.name, e.value, e.limit, e.upper_bound, e.evaluated, e.passed, e.at_s);
}

}  // namespace hil::rig
