// Unit tests of rig/monitor/verdict: hil/verdict packed from the requirements as evaluated.
#include "rig/monitor/verdict.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "config/params_loader.hpp"

namespace hil::rig {
namespace {

using control::DivePhase;
using control::MissionState;

config::Criteria Defaults() { return config::DefaultCriteria(config::DefaultParams()); }

// One second of cruise at 1.5 m/min from 10 m towards 40 m, measured as planned.
RequirementSample Cruise(double t_s) {
  RequirementSample s;
  s.t_s = t_s;
  s.target_depth_m = 40.0;
  s.speed_m_per_min = 1.5;
  s.phase = DivePhase::kCruising;
  s.state = MissionState::kDiving;
  s.planned_depth_m = 10.0 + 1.5 / 60.0 * t_s;
  s.measured_depth_m = s.planned_depth_m;
  s.true_depth_rate_m_per_s = 1.5 / 60.0;
  s.true_heel_rad = 0.01;
  s.true_trim_rad = -0.005;
  return s;
}

TEST(Verdict, BeforeAnySampleEveryCriterionIsNamedAndNoValueIsNaN) {
  const RequirementsMonitor req(Defaults());
  hil_Verdict v{};
  PackVerdict(req, 0, v);
  EXPECT_EQ(v.samples, 0u);
  EXPECT_FALSE(v.passed);
  ASSERT_EQ(v.criteria_count, req.Criteria().size());
  for (std::uint32_t i = 0; i < v.criteria_count; ++i) {
    EXPECT_STREQ(v.criteria[i].name, req.Criteria()[i].name);
    EXPECT_TRUE(std::isfinite(v.criteria[i].value)) << v.criteria[i].name;
    EXPECT_EQ(v.criteria[i].limit, req.Criteria()[i].limit);
  }
}

TEST(Verdict, CarriesTheStatisticsAndCriteriaOfTheSamples) {
  RequirementsMonitor req(Defaults());
  for (int i = 0; i < 20; ++i) req.Add(Cruise(i));
  req.AddCriticalAlarm();
  hil_Verdict v{};
  PackVerdict(req, 19'000'000'000, v);
  EXPECT_EQ(v.sample_time_ns, 19'000'000'000);
  EXPECT_EQ(v.samples, 20u);
  EXPECT_EQ(v.passed, req.Passed());
  EXPECT_EQ(v.critical_alarms, 1u);
  EXPECT_DOUBLE_EQ(v.start_depth_m, req.start_depth_m());
  EXPECT_DOUBLE_EQ(v.target_depth_m, 40.0);
  EXPECT_DOUBLE_EQ(v.speed_m_per_min, 1.5);
  EXPECT_EQ(v.heel_rad.count, req.heel_rad().count);
  EXPECT_DOUBLE_EQ(v.heel_rad.max, req.heel_rad().max);
  EXPECT_DOUBLE_EQ(v.heel_rad.avg, req.heel_rad().avg());
  EXPECT_DOUBLE_EQ(v.trim_rad.min, req.trim_rad().min);
  EXPECT_DOUBLE_EQ(v.speed_error_pct.avg, req.speed_error_pct().avg());
  EXPECT_EQ(v.depth_error_m.count, req.depth_error_m().count);
  const auto crit = req.Criteria();
  for (std::size_t i = 0; i < crit.size(); ++i) {
    EXPECT_EQ(v.criteria[i].evaluated, crit[i].evaluated) << crit[i].name;
    EXPECT_EQ(v.criteria[i].passed, crit[i].passed) << crit[i].name;
    EXPECT_EQ(v.criteria[i].upper_bound, crit[i].upper_bound) << crit[i].name;
    if (std::isfinite(crit[i].value)) {
      EXPECT_DOUBLE_EQ(v.criteria[i].value, crit[i].value) << crit[i].name;
    }
  }
}

TEST(Verdict, LeavesTheScenarioNameAndOverwritesALongerCriterionName) {
  const RequirementsMonitor req(Defaults());
  hil_Verdict v{};
  std::strncpy(v.scenario, "default", sizeof v.scenario - 1);
  std::memset(v.criteria[0].name, 'x', sizeof v.criteria[0].name - 1);
  PackVerdict(req, 0, v);
  EXPECT_STREQ(v.scenario, "default");
  EXPECT_EQ(std::string(v.criteria[0].name), req.Criteria()[0].name);
}

}  // namespace
}  // namespace hil::rig
