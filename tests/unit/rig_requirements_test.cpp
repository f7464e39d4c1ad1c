// Unit tests of rig/monitor/requirements: the RequirementsMonitor over hand-made sample
// sequences (a dive 10 m -> 40 m at 1.5 m/min with 60 s ramps, sampled every second).
#include "rig/monitor/requirements.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "config/params_loader.hpp"

namespace hil::rig {
namespace {

using control::DivePhase;
using control::MissionState;

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

enum Index { kFinal = 0, kSpeed = 1, kHeel = 2, kTrim = 3, kAlarms = 4 };

config::Criteria Defaults() { return config::DefaultCriteria(config::DefaultParams()); }

struct Dive {
  double start = 10.0, target = 40.0, speed = 1.5;  // m, m, m/min
  double ramp_s = 60.0;
  double speed_factor = 1.0;  // true speed / commanded speed in the cruise phase
  double heel_deg = 1.0, trim_deg = 0.5;
  double final_depth_offset_m = 0.0;  // measured - target at the end
  bool cruise = true;                 // false: no sample is in the cruise phase
};

// The samples of a dive: planned trapezoid, measured = planned, then 60 s holding.
std::vector<RequirementSample> Samples(const Dive& d) {
  const double dir = d.target >= d.start ? 1.0 : -1.0;
  const double v = d.speed / 60.0;  // m/s
  const double distance = std::abs(d.target - d.start);
  const double total = distance / v + d.ramp_s;  // trapezoid with ramps of ramp_s
  std::vector<RequirementSample> out;
  for (int i = 0; i <= static_cast<int>(total) + 60; ++i) {
    const double t = i;
    RequirementSample s;
    s.t_s = t;
    s.target_depth_m = d.target;
    s.speed_m_per_min = d.speed;
    s.true_heel_rad = d.heel_deg * kRadPerDeg * (i % 2 ? 1.0 : -1.0);
    s.true_trim_rad = d.trim_deg * kRadPerDeg * (i % 3 ? 1.0 : -1.0);
    double travelled, rate;
    if (t < d.ramp_s) {
      travelled = 0.5 * v * t * t / d.ramp_s;
      rate = v * t / d.ramp_s;
      s.phase = DivePhase::kAccelerating;
    } else if (t < total - d.ramp_s) {
      travelled = 0.5 * v * d.ramp_s + v * (t - d.ramp_s);
      rate = v * d.speed_factor;
      s.phase = d.cruise ? DivePhase::kCruising : DivePhase::kDecelerating;
    } else if (t < total) {
      const double left = total - t;
      travelled = distance - 0.5 * v * left * left / d.ramp_s;
      rate = v * left / d.ramp_s;
      s.phase = DivePhase::kDecelerating;
    } else {
      travelled = distance;
      rate = 0.0;
      s.phase = DivePhase::kArrived;
    }
    s.state = s.phase == DivePhase::kArrived ? MissionState::kHolding : MissionState::kDiving;
    s.planned_depth_m = d.start + dir * travelled;
    s.measured_depth_m = s.planned_depth_m;
    s.true_depth_rate_m_per_s = dir * rate;
    out.push_back(s);
  }
  out.back().measured_depth_m += d.final_depth_offset_m;
  return out;
}

RequirementsMonitor Monitor(const Dive& d, const config::Criteria& c = Defaults(),
                            const std::function<void(RequirementsMonitor&)>& also = {}) {
  RequirementsMonitor m(c);
  for (const RequirementSample& s : Samples(d)) m.Add(s);
  if (also) also(m);
  return m;
}

TEST(Requirements, CriteriaAreNamedInOrder) {
  const RequirementsMonitor m(Defaults());
  const auto r = m.Criteria();
  EXPECT_STREQ(r[kFinal].name, "final_depth_error_m");
  EXPECT_STREQ(r[kSpeed].name, "speed_error_avg_pct");
  EXPECT_STREQ(r[kHeel].name, "heel_max_deg");
  EXPECT_STREQ(r[kTrim].name, "trim_max_deg");
  EXPECT_STREQ(r[kAlarms].name, "critical_alarms");
  for (const CriterionResult& c : r) EXPECT_TRUE(c.upper_bound) << c.name;
}

TEST(Requirements, ADiveAtTheCommandedSpeedPassesEveryCriterion) {
  const RequirementsMonitor m = Monitor(Dive{});
  const auto r = m.Criteria();
  for (const CriterionResult& c : r) {
    EXPECT_TRUE(c.evaluated) << c.name;
    EXPECT_TRUE(c.passed) << c.name << " = " << c.value << " (limit " << c.limit << ")";
  }
  EXPECT_TRUE(m.Passed());
  EXPECT_NEAR(r[kFinal].value, 0.0, 1e-9);
  EXPECT_NEAR(r[kFinal].limit, 0.5, 1e-12);
  EXPECT_NEAR(r[kSpeed].value, 0.0, 1e-9);
  EXPECT_NEAR(r[kSpeed].limit, 5.0, 1e-12);
  EXPECT_NEAR(r[kHeel].value, 1.0, 1e-9);
  EXPECT_NEAR(r[kHeel].limit, 3.0, 1e-4);
  EXPECT_NEAR(r[kTrim].value, 0.5, 1e-9);
  EXPECT_NEAR(r[kTrim].limit, 2.0, 1e-4);
  EXPECT_EQ(r[kAlarms].value, 0.0);
  EXPECT_TRUE(m.mission_seen());
  EXPECT_EQ(m.start_depth_m(), 10.0);
  EXPECT_EQ(m.target_depth_m(), 40.0);
  EXPECT_EQ(m.speed_m_per_min(), 1.5);
  EXPECT_EQ(m.samples(), Samples(Dive{}).size());
  // Cruise from 60 s to 1200 s: 1140 one-second samples.
  EXPECT_EQ(m.speed_error_pct().count, 1140u);
  EXPECT_GT(m.depth_error_m().count, m.speed_error_pct().count);  // ramps too, not holding
}

TEST(Requirements, AnAscentAtTheCommandedSpeedPasses) {
  Dive d;
  d.start = 40.0;
  d.target = 10.0;
  const RequirementsMonitor m = Monitor(d);
  EXPECT_NEAR(m.Criteria()[kSpeed].value, 0.0, 1e-9);
  EXPECT_TRUE(m.Passed());
  EXPECT_EQ(m.start_depth_m(), 40.0);
}

TEST(Requirements, CruiseTenPercentFastFailsTheSpeedCriterion) {
  Dive d;
  d.speed_factor = 1.1;
  const RequirementsMonitor m = Monitor(d);
  const auto r = m.Criteria();
  EXPECT_TRUE(r[kSpeed].evaluated);
  EXPECT_FALSE(r[kSpeed].passed);
  EXPECT_NEAR(r[kSpeed].value, 10.0, 1e-9);
  EXPECT_NEAR(m.speed_error_m_per_min().avg(), 0.15, 1e-9);
  EXPECT_TRUE(r[kFinal].passed);
  EXPECT_TRUE(r[kHeel].passed);
  EXPECT_FALSE(m.Passed());
}

TEST(Requirements, CruiseTenPercentSlowFailsTheSpeedCriterion) {
  Dive d;
  d.speed_factor = 0.9;
  const RequirementsMonitor m = Monitor(d);
  EXPECT_NEAR(m.Criteria()[kSpeed].value, 10.0, 1e-9);
  EXPECT_FALSE(m.Criteria()[kSpeed].passed);
  EXPECT_FALSE(m.Passed());
}

TEST(Requirements, AscentTenPercentSlowFailsTheSpeedCriterion) {
  Dive d;
  d.start = 40.0;
  d.target = 10.0;
  d.speed_factor = 0.9;
  const RequirementsMonitor m = Monitor(d);
  EXPECT_NEAR(m.Criteria()[kSpeed].value, 10.0, 1e-9);
  EXPECT_FALSE(m.Passed());
}

TEST(Requirements, SpeedErrorWithinTheLimitPasses) {
  Dive d;
  d.speed_factor = 1.04;
  const RequirementsMonitor m = Monitor(d);
  EXPECT_NEAR(m.Criteria()[kSpeed].value, 4.0, 1e-9);
  EXPECT_TRUE(m.Criteria()[kSpeed].passed);
  EXPECT_TRUE(m.Passed());
}

TEST(Requirements, HeelBeyondTheLimitFails) {
  Dive d;
  d.heel_deg = 3.5;
  const RequirementsMonitor m = Monitor(d);
  const auto r = m.Criteria();
  EXPECT_TRUE(r[kHeel].evaluated);
  EXPECT_FALSE(r[kHeel].passed);
  EXPECT_NEAR(r[kHeel].value, 3.5, 1e-9);
  EXPECT_TRUE(r[kTrim].passed);
  EXPECT_TRUE(r[kSpeed].passed);
  EXPECT_FALSE(m.Passed());
}

TEST(Requirements, OneHeelSampleBeyondTheLimitFails) {
  std::vector<RequirementSample> s = Samples(Dive{});
  s[s.size() / 2].true_heel_rad = -3.2 * kRadPerDeg;
  RequirementsMonitor m(Defaults());
  for (const auto& x : s) m.Add(x);
  EXPECT_NEAR(m.Criteria()[kHeel].value, 3.2, 1e-9);
  EXPECT_FALSE(m.Criteria()[kHeel].passed);
  EXPECT_FALSE(m.Passed());
}

TEST(Requirements, HeelAtTheLimitPasses) {
  config::Criteria c = Defaults();
  c.heel_max_deg = 2.0;
  Dive d;
  d.heel_deg = 2.0;
  const RequirementsMonitor m = Monitor(d, c);
  EXPECT_TRUE(m.Criteria()[kHeel].passed) << m.Criteria()[kHeel].value;
}

TEST(Requirements, TrimBeyondTheLimitFails) {
  Dive d;
  d.trim_deg = 2.5;
  const RequirementsMonitor m = Monitor(d);
  EXPECT_FALSE(m.Criteria()[kTrim].passed);
  EXPECT_NEAR(m.Criteria()[kTrim].value, 2.5, 1e-9);
  EXPECT_TRUE(m.Criteria()[kHeel].passed);
  EXPECT_FALSE(m.Passed());
}

TEST(Requirements, NoCruisePhaseLeavesTheSpeedCriterionUnevaluated) {
  Dive d;
  d.cruise = false;
  const RequirementsMonitor m = Monitor(d);
  const auto r = m.Criteria();
  EXPECT_EQ(m.speed_error_pct().count, 0u);
  EXPECT_FALSE(r[kSpeed].evaluated);
  EXPECT_FALSE(r[kSpeed].passed);
  EXPECT_TRUE(r[kFinal].passed);
  EXPECT_TRUE(r[kHeel].passed);
  EXPECT_FALSE(m.Passed());
}

TEST(Requirements, NoCruisePhaseIsFineWhenNotRequired) {
  Dive d;
  d.cruise = false;
  config::Criteria c = Defaults();
  c.require_cruise = false;
  const RequirementsMonitor m = Monitor(d, c);
  EXPECT_TRUE(m.Criteria()[kSpeed].evaluated);
  EXPECT_TRUE(m.Criteria()[kSpeed].passed);
  EXPECT_TRUE(m.Passed());
}

TEST(Requirements, ACriticalAlarmFails) {
  const RequirementsMonitor m = Monitor(Dive{}, Defaults(), [](RequirementsMonitor& r) { r.AddCriticalAlarm(); });
  const auto r = m.Criteria();
  EXPECT_EQ(m.critical_alarms(), 1u);
  EXPECT_TRUE(r[kAlarms].evaluated);
  EXPECT_FALSE(r[kAlarms].passed);
  EXPECT_EQ(r[kAlarms].value, 1.0);
  EXPECT_EQ(r[kAlarms].limit, 0.0);
  EXPECT_TRUE(r[kFinal].passed);
  EXPECT_FALSE(m.Passed());
}

TEST(Requirements, CriticalAlarmsIgnoredWhenAllowed) {
  config::Criteria c = Defaults();
  c.no_critical_alarms = false;
  const RequirementsMonitor m = Monitor(Dive{}, c, [](RequirementsMonitor& r) {
    r.AddCriticalAlarm();
    r.AddCriticalAlarm();
  });
  EXPECT_EQ(m.Criteria()[kAlarms].value, 2.0);
  EXPECT_TRUE(m.Criteria()[kAlarms].passed);
  EXPECT_TRUE(m.Passed());
}

TEST(Requirements, FinalDepthErrorIsThatOfTheLastSample) {
  Dive shallow;
  shallow.final_depth_offset_m = -0.7;
  const RequirementsMonitor a = Monitor(shallow);
  EXPECT_NEAR(a.final_depth_error_m(), 0.7, 1e-9);
  EXPECT_NEAR(a.Criteria()[kFinal].value, 0.7, 1e-9);
  EXPECT_FALSE(a.Criteria()[kFinal].passed);
  EXPECT_FALSE(a.Passed());

  Dive deep;
  deep.final_depth_offset_m = 0.6;
  EXPECT_NEAR(Monitor(deep).Criteria()[kFinal].value, 0.6, 1e-9);
  EXPECT_FALSE(Monitor(deep).Criteria()[kFinal].passed);

  Dive close;
  close.final_depth_offset_m = -0.3;
  EXPECT_NEAR(Monitor(close).Criteria()[kFinal].value, 0.3, 1e-9);
  EXPECT_TRUE(Monitor(close).Criteria()[kFinal].passed);

  // A large error earlier on does not count once the last sample is on target.
  std::vector<RequirementSample> s = Samples(Dive{});
  s[s.size() - 2].measured_depth_m = 35.0;
  RequirementsMonitor m(Defaults());
  for (const auto& x : s) m.Add(x);
  EXPECT_NEAR(m.Criteria()[kFinal].value, 0.0, 1e-9);
  EXPECT_TRUE(m.Criteria()[kFinal].passed);
  // ... and the last sample decides even if it is a worse one.
  RequirementSample late = s.back();
  late.t_s += 1.0;
  late.measured_depth_m = 38.0;
  m.Add(late);
  EXPECT_NEAR(m.Criteria()[kFinal].value, 2.0, 1e-9);
  EXPECT_FALSE(m.Criteria()[kFinal].passed);
}

TEST(Requirements, NothingIsEvaluatedBeforeTheMissionStarts) {
  RequirementsMonitor m(Defaults());
  {
    const auto r = m.Criteria();
    EXPECT_FALSE(r[kFinal].evaluated);
    EXPECT_FALSE(r[kSpeed].evaluated);
    EXPECT_FALSE(r[kHeel].evaluated);
    EXPECT_FALSE(r[kTrim].evaluated);
    EXPECT_FALSE(m.Passed());
  }
  // Waiting at the surface, READY, far from the target and with the phase claiming cruise.
  for (int i = 0; i < 20; ++i) {
    RequirementSample s;
    s.t_s = i;
    s.state = i < 10 ? MissionState::kIdle : MissionState::kReady;
    s.phase = DivePhase::kCruising;
    s.measured_depth_m = 10.0;
    s.planned_depth_m = 12.0;
    s.target_depth_m = 40.0;
    s.speed_m_per_min = 1.5;
    s.true_depth_rate_m_per_s = 1.0;
    m.Add(s);
  }
  EXPECT_FALSE(m.mission_seen());
  EXPECT_EQ(m.samples(), 20u);
  EXPECT_EQ(m.depth_error_m().count, 0u);
  EXPECT_EQ(m.speed_error_pct().count, 0u);
  EXPECT_EQ(m.final_depth_error_m(), 0.0);
  const auto r = m.Criteria();
  EXPECT_FALSE(r[kFinal].evaluated);
  EXPECT_FALSE(r[kFinal].passed);
  EXPECT_FALSE(r[kSpeed].evaluated);
  EXPECT_FALSE(m.Passed());

  // The first DIVING sample starts the mission and fixes the start depth.
  RequirementSample first;
  first.t_s = 20.0;
  first.state = MissionState::kDiving;
  first.phase = DivePhase::kAccelerating;
  first.measured_depth_m = 10.25;
  first.planned_depth_m = 10.0;
  first.target_depth_m = 40.0;
  first.speed_m_per_min = 1.5;
  m.Add(first);
  EXPECT_TRUE(m.mission_seen());
  EXPECT_EQ(m.start_depth_m(), 10.25);
  EXPECT_EQ(m.depth_error_m().count, 1u);
  EXPECT_NEAR(m.depth_error_m().max, 0.25, 1e-12);
  EXPECT_TRUE(m.Criteria()[kFinal].evaluated);
  EXPECT_NEAR(m.Criteria()[kFinal].value, 29.75, 1e-12);
}

TEST(Requirements, StatisticsAreOfAbsoluteValues) {
  AbsStatistics s;
  EXPECT_EQ(s.avg(), 0.0);
  s.Add(-2.0);
  s.Add(1.0);
  s.Add(-0.5);
  EXPECT_EQ(s.count, 3u);
  EXPECT_DOUBLE_EQ(s.sum, 3.5);
  EXPECT_DOUBLE_EQ(s.max, 2.0);
  EXPECT_DOUBLE_EQ(s.min, 0.5);
  EXPECT_DOUBLE_EQ(s.avg(), 3.5 / 3.0);
}

}  // namespace
}  // namespace hil::rig
