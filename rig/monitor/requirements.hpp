// Section II.E's requirements, evaluated as a run goes (the monitoring center's verdict): final
// depth error, steady (cruise-phase) speed error, and the largest heel and trim, each against a
// scenario's criteria. Pure: samples come in as arguments; no clock, no I/O, no allocation
// after construction.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "config/scenario.hpp"
#include "controller/dive/dive_planner.hpp"
#include "controller/mission/mission_manager.hpp"

namespace hil::rig {

/// One evaluation instant: what the monitor knows at a ground-truth sample.
struct RequirementSample {
  double t_s = 0.0;
  double measured_depth_m = 0.0;  ///< d_0, the mean of the depth meters
  double planned_depth_m = 0.0;   ///< z_d (layer 1)
  control::DivePhase phase = control::DivePhase::kIdle;
  control::MissionState state = control::MissionState::kIdle;
  double target_depth_m = 0.0;
  double speed_m_per_min = 0.0;  ///< commanded magnitude
  double true_depth_rate_m_per_s = 0.0;
  double true_heel_rad = 0.0, true_trim_rad = 0.0;
};

/// |x| statistics.
struct AbsStatistics {
  double sum = 0.0, max = 0.0, min = 0.0;
  std::uint64_t count = 0;
  void Add(double x);
  double avg() const { return count ? sum / static_cast<double>(count) : 0.0; }
};

/// One criterion's state.
struct CriterionResult {
  const char* name = "";
  double value = 0.0, limit = 0.0;
  bool upper_bound = true, evaluated = false, passed = false;
  double at_s = -1.0;  ///< the sample time of `value` (the largest heel, the latest sample); -1: none (a mean, a count)
};

class RequirementsMonitor {
 public:
  static constexpr int kCriteria = 5;
  explicit RequirementsMonitor(const config::Criteria& c);

  void Add(const RequirementSample& s);
  void AddCriticalAlarm() { ++critical_alarms_; }

  /// The criteria now: final_depth_error_m, speed_error_avg_pct, heel_max_deg, trim_max_deg,
  /// critical_alarms.
  std::array<CriterionResult, kCriteria> Criteria() const;
  /// Every criterion evaluated and passed.
  bool Passed() const;

  const AbsStatistics& depth_error_m() const { return depth_error_; }
  const AbsStatistics& speed_error_m_per_min() const { return speed_error_; }
  const AbsStatistics& speed_error_pct() const { return speed_pct_; }
  const AbsStatistics& heel_rad() const { return heel_; }
  const AbsStatistics& trim_rad() const { return trim_; }
  double final_depth_error_m() const { return final_error_; }
  double start_depth_m() const { return start_depth_; }
  double target_depth_m() const { return target_; }
  double speed_m_per_min() const { return speed_; }
  std::uint64_t samples() const { return samples_; }
  std::uint32_t critical_alarms() const { return critical_alarms_; }
  bool mission_seen() const { return mission_seen_; }

 private:
  config::Criteria c_;
  AbsStatistics depth_error_, speed_error_, speed_pct_, heel_, trim_;
  double final_error_ = 0.0, start_depth_ = 0.0, target_ = 0.0, speed_ = 0.0;
  double heel_max_t_ = -1.0, trim_max_t_ = -1.0, final_t_ = -1.0;  ///< when those were sampled, s
  std::uint64_t samples_ = 0;
  std::uint32_t critical_alarms_ = 0;
  bool mission_seen_ = false;
};

}  // namespace hil::rig
