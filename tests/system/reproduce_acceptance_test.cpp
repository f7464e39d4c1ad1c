// The reproduction's acceptance checks (docs/reproduce.md), run against `hil-rig reproduce --json`
// (run by the ctest fixture `reproduce_run`, twice for the determinism check). Paths come from the
// environment. Tables 1-4 and Fig. 15 are checked in both readings of Section IV's units: the
// paper's (cable speed in m/min) and the motor's (rad/s); docs/reproduce.md, section 7, gives
// the reasons for the claims of the paper that a reading does not reproduce.
#include <gtest/gtest.h>

#include <string>

#include "config/params_loader.hpp"
#include "config/reproduce_loader.hpp"
#include "rig/cli/paper_values.hpp"
#include "tests/system/reproduce_json.hpp"

namespace {

using namespace hil::test;
namespace paper = hil::rig::paper;

constexpr const char* kCable = "cable_m_per_min";
constexpr const char* kMotor = "motor_rad_s";

double At(const Json& row, const char* key) { return row.at(key).get<double>(); }

TEST(ReproduceAcceptance, BothReadingsSayTheirUnits) {
  const Json j = Load(1);
  EXPECT_EQ(Variant(j, kCable).at("units").at("x1"), "cable speed, m/min");
  EXPECT_EQ(Variant(j, kCable).at("units").at("lambda1"), "m/min/s");
  EXPECT_EQ(Variant(j, kMotor).at("units").at("x1"), "motor speed, rad/s");
  EXPECT_EQ(Variant(j, kMotor).at("units").at("lambda1"), "rad/s^2");
}

// In the paper's units lambda_1 = 0.02 cos(v^2) m/min/s barely changes along the curves, so the
// PID's integral removes it while (40) leaves about lambda_1 / k1 (docs/reproduce.md, section 7):
// ARBFNN-BSMC takes the winch over without the PID's overshoot, and its steady-state error stays
// inside lambda_1's amplitude over k1.
TEST(ReproduceAcceptance, Table1CableArbfnnTakesOverWithoutOvershootAndKeepsLambda1OverK1) {
  const Json v = Variant(Load(1), kCable);
  const double bound =
      hil::config::DefaultReproduceParams().cable_units.lambda1_regular / hil::config::DefaultParams().arbfnn.k1;
  for (const char* c : kCurves) {
    const Json& a = Row(v.at("table1"), c, "arbfnn-bsmc");
    const Json& p = Row(v.at("table1"), c, "pid");
    SCOPED_TRACE(c);
    EXPECT_LT(10.0 * At(a, "max_overshoot_m_per_min"), At(p, "max_overshoot_m_per_min"));
    EXPECT_LE(At(a, "max_abs_steady_state_error_m_per_min"), bound);
    EXPECT_LE(At(a, "avg_abs_steady_state_error_m_per_min"), bound);
  }
}

TEST(ReproduceAcceptance, Table1MotorArbfnnBeatsPidWithinTwiceThePaper) {
  const Json v = Variant(Load(1), kMotor);
  for (int c = 0; c < 3; ++c) {
    const Json& a = Row(v.at("table1"), kCurves[c], "arbfnn-bsmc");
    const Json& p = Row(v.at("table1"), kCurves[c], "pid");
    const double aa = At(a, "avg_abs_steady_state_error_m_per_min"), pa = At(p, "avg_abs_steady_state_error_m_per_min");
    const double am = At(a, "max_abs_steady_state_error_m_per_min"), pm = At(p, "max_abs_steady_state_error_m_per_min");
    SCOPED_TRACE(kCurves[c]);
    EXPECT_LT(aa, pa);
    EXPECT_LT(am, pm);
    EXPECT_LE(aa, 2.0 * paper::kTable1Absmc[c][0]);
    EXPECT_LE(am, 2.0 * paper::kTable1Absmc[c][1]);
    EXPECT_LE(At(a, "max_overshoot_m_per_min"), 0.01);
  }
}

// Table 2 in the paper's units: a shorter adjustment and fewer oscillations for ARBFNN-BSMC,
// both peaks and both adjustment periods within a factor of 2 of the paper's. The two peaks are
// within 5 % of each other: both laws have the same bandwidth, and within the 100 ms window the
// command filter of (46) delays ARBFNN-BSMC's torque (docs/reproduce.md, section 7).
TEST(ReproduceAcceptance, Table2CableArbfnnRecoversFasterWithinTwiceThePaper) {
  const Json v = Variant(Load(1), kCable);
  for (int c = 0; c < 3; ++c) {
    const Json& a = Row(v.at("table2"), kCurves[c], "arbfnn-bsmc");
    const Json& p = Row(v.at("table2"), kCurves[c], "pid");
    const double ap = At(a, "max_abs_error_m_per_min"), pp = At(p, "max_abs_error_m_per_min");
    const double at = At(a, "adjustment_period_s"), pt = At(p, "adjustment_period_s");
    SCOPED_TRACE(kCurves[c]);
    EXPECT_NEAR(ap / pp, 1.0, 0.05);
    EXPECT_LT(at, pt);
    EXPECT_LT(At(a, "oscillation_times"), At(p, "oscillation_times"));
    EXPECT_GE(2.0 * ap, paper::kTable2Absmc[c][0]);
    EXPECT_LE(ap, 2.0 * paper::kTable2Absmc[c][0]);
    EXPECT_GE(2.0 * pp, paper::kTable2Pid[c][0]);
    EXPECT_LE(pp, 2.0 * paper::kTable2Pid[c][0]);
    EXPECT_GE(2.0 * at, paper::kTable2Absmc[c][1]);
    EXPECT_LE(at, 2.0 * paper::kTable2Absmc[c][1]);
    EXPECT_GE(2.0 * pt, paper::kTable2Pid[c][1]);
    EXPECT_LE(pt, 2.0 * paper::kTable2Pid[c][1]);
  }
}

// In the motor's units the peak is made within the first layer-3 periods of the 100 ms
// disturbance, before either law can act, and is the same for both to within 1 %
// (docs/reproduce.md, section 7); the recovery is where ARBFNN-BSMC is faster.
TEST(ReproduceAcceptance, Table2MotorArbfnnRecoversFasterThanPid) {
  const Json v = Variant(Load(1), kMotor);
  for (const char* c : kCurves) {
    const Json& a = Row(v.at("table2"), c, "arbfnn-bsmc");
    const Json& p = Row(v.at("table2"), c, "pid");
    SCOPED_TRACE(c);
    EXPECT_LE(At(a, "max_abs_error_m_per_min"), 1.01 * At(p, "max_abs_error_m_per_min"));
    EXPECT_LT(At(a, "adjustment_period_s"), At(p, "adjustment_period_s"));
  }
}

TEST(ReproduceAcceptance, Tables34SyncCutsDeviationThreefoldInBothReadings) {
  const Json j = Load(1);
  for (const char* u : {kCable, kMotor}) {
    const Json& v = Variant(j, u);
    for (int i = 1; i < 4; ++i) {
      const double without = std::abs(v.at("table3").at("e").at(0).at(i).get<double>());
      const double with = std::abs(v.at("table4").at("e").at(0).at(i).get<double>());
      SCOPED_TRACE(std::string(u) + " e1" + std::to_string(i + 1));
      EXPECT_GE(without, 3.0 * with);
    }
  }
}

TEST(ReproduceAcceptance, Table3CableWithinTwiceThePaper) {
  const Json v = Variant(Load(1), kCable);
  for (int i = 1; i < 4; ++i) {
    const double e = v.at("table3").at("e").at(0).at(i).get<double>();
    const double speed = v.at("table3").at("speeds_m_per_min").at(i).get<double>();
    SCOPED_TRACE(i);
    EXPECT_GE(2.0 * e, paper::kTable3E1[i - 1]);
    EXPECT_LE(e, 2.0 * paper::kTable3E1[i - 1]);
    EXPECT_GE(2.0 * speed, paper::kTable3Speeds[i]);
    EXPECT_LE(speed, 2.0 * paper::kTable3Speeds[i]);
  }
}

// Fig. 15 in the paper's units: layer 2 takes at least a quarter off the mean deviation after
// the transient; the peak is made before layer 2 can act.
TEST(ReproduceAcceptance, Fig15CableSyncCutsTheMeanDeviation) {
  const Json f = Variant(Load(1), kCable).at("fig15");
  EXPECT_LE(At(f, "mean_abs_e1_sync_m_per_min"), 0.75 * At(f, "mean_abs_e1_no_sync_m_per_min"));
  EXPECT_LT(At(f, "max_abs_e1_sync_m_per_min"), At(f, "max_abs_e1_no_sync_m_per_min"));
}

TEST(ReproduceAcceptance, Layer1ReachesSafetyRangeWithoutOvershoot) {
  const Json j = Load(1);
  double s60 = -1, s80 = -1, s100 = -1;
  for (const auto& r : j.at("layer1")) {
    EXPECT_GE(At(r, "settle_time_s"), 0.0) << r.dump();
    EXPECT_LE(At(r, "overshoot_deg"), 0.1) << r.dump();
    if (At(r, "alpha0_deg") > 0 && At(r, "beta0_deg") > 0) {
      const double e = At(r, "epsilon"), s = At(r, "settle_time_s");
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
    EXPECT_LT(At(d, "final_depth_error_m"), 0.5);
    EXPECT_LT(At(d.at("velocity_error_pct"), "avg"), 5.0);
    EXPECT_LE(At(d.at("alpha_deg"), "max"), 3.0);
    EXPECT_LE(At(d.at("beta_deg"), "max"), 2.0);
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
