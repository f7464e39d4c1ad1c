#include "rig/monitor/requirements.hpp"
#include "config/units.hpp"

#include <algorithm>
#include <cmath>

namespace hil::rig {
namespace {}

void AbsStatistics::Add(double x) {
  const double a = std::abs(x);
  sum += a;
  max = count ? std::max(max, a) : a;
  min = count ? std::min(min, a) : a;
  ++count;
}

RequirementsMonitor::RequirementsMonitor(const config::Criteria& c) : c_(c) {}

void RequirementsMonitor::Add(const RequirementSample& s) {
  ++samples_;
  if (heel_.count == 0 || std::abs(s.true_heel_rad) > heel_.max) heel_max_t_ = s.t_s;
  if (trim_.count == 0 || std::abs(s.true_trim_rad) > trim_.max) trim_max_t_ = s.t_s;
  heel_.Add(s.true_heel_rad);
  trim_.Add(s.true_trim_rad);
  using control::MissionState;
  const bool moving = s.state == MissionState::kDiving || s.state == MissionState::kSurfacing;
  if (!mission_seen_ && moving) {
    mission_seen_ = true;
    start_depth_ = s.measured_depth_m;
  }
  if (!mission_seen_) return;
  target_ = s.target_depth_m;
  speed_ = s.speed_m_per_min;
  final_error_ = std::abs(s.measured_depth_m - s.target_depth_m);
  final_t_ = s.t_s;
  if (moving && s.phase != control::DivePhase::kIdle && s.phase != control::DivePhase::kArrived) {
    depth_error_.Add(s.measured_depth_m - s.planned_depth_m);
    if (s.phase == control::DivePhase::kCruising && s.speed_m_per_min > 0.0) {
      // Positive towards the target, as the commanded speed is.
      const double dir = s.target_depth_m >= s.planned_depth_m ? 1.0 : -1.0;
      const double v = s.true_depth_rate_m_per_s * 60.0 * dir;
      speed_error_.Add(v - s.speed_m_per_min);
      speed_pct_.Add(100.0 * (v - s.speed_m_per_min) / s.speed_m_per_min);
    }
  }
}

std::array<CriterionResult, RequirementsMonitor::kCriteria> RequirementsMonitor::Criteria() const {
  std::array<CriterionResult, kCriteria> r{};
  r[0] = {"final_depth_error_m",
          final_error_,
          c_.final_depth_error_m,
          true,
          mission_seen_,
          mission_seen_ && final_error_ < c_.final_depth_error_m,
          final_t_};
  const bool cruise = speed_pct_.count > 0;
  r[1] = {"speed_error_avg_pct",        speed_pct_.avg(),
          c_.speed_error_avg_pct,       true,
          cruise || !c_.require_cruise, cruise ? speed_pct_.avg() < c_.speed_error_avg_pct : !c_.require_cruise};
  r[2] = {"heel_max_deg", heel_.max * kDegPerRad, c_.heel_max_deg,
          true,           samples_ > 0,           samples_ > 0 && heel_.max * kDegPerRad <= c_.heel_max_deg + 1e-9,
          heel_max_t_};
  r[3] = {"trim_max_deg", trim_.max * kDegPerRad, c_.trim_max_deg,
          true,           samples_ > 0,           samples_ > 0 && trim_.max * kDegPerRad <= c_.trim_max_deg + 1e-9,
          trim_max_t_};
  r[4] = {"critical_alarms",
          static_cast<double>(critical_alarms_),
          0.0,
          true,
          true,
          !c_.no_critical_alarms || critical_alarms_ == 0};
  return r;
}

bool RequirementsMonitor::Passed() const {
  for (const CriterionResult& c : Criteria())
    if (!c.evaluated || !c.passed) return false;
  return true;
}

}  // namespace hil::rig
