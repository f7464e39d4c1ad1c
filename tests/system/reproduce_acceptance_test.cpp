// The reproduction's acceptance checks (docs/reproduce.md), run against `hil-rig reproduce --json`
// (run by the ctest fixture `reproduce_run`, twice for the determinism check). Paths come from the
// environment.
#include <gtest/gtest.h>

#include <string>

#include "tests/system/reproduce_json.hpp"

#include "rig/cli/paper_values.hpp"

namespace {

using namespace hil::test;

TEST(ReproduceAcceptance, Table1ArbfnnBeatsPidWithinTwiceThePaper) {
  const Json j = Load(1);
  for (int c = 0; c < 3; ++c) {
    const Json& a = Row(j.at("table1"), kCurves[c], "arbfnn-bsmc");
    const Json& p = Row(j.at("table1"), kCurves[c], "pid");
    const double aa = a.at("avg_abs_steady_state_error_m_per_min"), pa = p.at("avg_abs_steady_state_error_m_per_min");
    const double am = a.at("max_abs_steady_state_error_m_per_min"), pm = p.at("max_abs_steady_state_error_m_per_min");
    SCOPED_TRACE(kCurves[c]);
    EXPECT_LT(aa, pa);
    EXPECT_LT(am, pm);
    EXPECT_LE(aa, 2.0 * hil::rig::paper::kTable1Absmc[c][0]);
    EXPECT_LE(am, 2.0 * hil::rig::paper::kTable1Absmc[c][1]);
    EXPECT_LE(double(a.at("max_overshoot_m_per_min")), 0.01);
  }
}

TEST(ReproduceAcceptance, Table2ArbfnnRecoversFasterThanPid) {
  const Json j = Load(1);
  for (const char* c : kCurves) {
    const Json& a = Row(j.at("table2"), c, "arbfnn-bsmc");
    const Json& p = Row(j.at("table2"), c, "pid");
    SCOPED_TRACE(c);
    // The peak error is made within the first layer-3 periods of the 100 ms disturbance, before
    // either law can act, and is the same for both to within 1 % (docs/reproduce.md, section 7);
    // the recovery is where ARBFNN-BSMC is faster.
    EXPECT_LE(double(a.at("max_abs_error_m_per_min")), 1.01 * double(p.at("max_abs_error_m_per_min")));
    EXPECT_LT(double(a.at("adjustment_period_s")), double(p.at("adjustment_period_s")));
  }
}

TEST(ReproduceAcceptance, Tables34SyncCutsDeviationThreefold) {
  const Json j = Load(1);
  for (int i = 1; i < 4; ++i) {
    const double without = std::abs(double(j.at("table3").at("e").at(0).at(i)));
    const double with = std::abs(double(j.at("table4").at("e").at(0).at(i)));
    SCOPED_TRACE(i);
    EXPECT_GE(without, 3.0 * with);
  }
}

TEST(ReproduceAcceptance, Layer1ReachesSafetyRangeWithoutOvershoot) {
  const Json j = Load(1);
  double s60 = -1, s80 = -1, s100 = -1;
  for (const auto& r : j.at("layer1")) {
    EXPECT_GE(double(r.at("settle_time_s")), 0.0) << r.dump();
    EXPECT_LE(double(r.at("overshoot_deg")), 0.1) << r.dump();
    if (double(r.at("alpha0_deg")) > 0 && double(r.at("beta0_deg")) > 0) {
      const double e = r.at("epsilon"), s = r.at("settle_time_s");
      (e == 60 ? s60 : e == 80 ? s80 : s100) = s;
    }
  }
  EXPECT_LT(s60, s80);
  EXPECT_LT(s80, s100);
}

TEST(ReproduceAcceptance, BothDivesMeetSectionIIE) {
  const Json j = Load(1);
  ASSERT_EQ(j.at("dives").size(), 2u);
  for (const auto& d : j.at("dives")) {
    EXPECT_LT(double(d.at("final_depth_error_m")), 0.5);
    EXPECT_LT(double(d.at("velocity_error_pct").at("avg")), 5.0);
    EXPECT_LE(double(d.at("alpha_deg").at("max")), 3.0);
    EXPECT_LE(double(d.at("beta_deg").at("max")), 2.0);
    EXPECT_TRUE(d.at("requirements").at("depth") && d.at("requirements").at("speed") &&
                d.at("requirements").at("attitude"));
  }
}

void DropWallTime(Json& j) {
  if (j.is_object()) {
    j.erase("wall_time_s");
    for (auto& [k, v] : j.items()) DropWallTime(v);
  } else if (j.is_array()) {
    for (auto& v : j) DropWallTime(v);
  }
}

TEST(ReproduceAcceptance, TwoRunsAreIdenticalApartFromWallTime) {
  Json a = Load(1), b = Load(2);
  DropWallTime(a);
  DropWallTime(b);
  EXPECT_EQ(a.dump(), b.dump());
}

}  // namespace
