// Unit tests of the three control layers: the speed controllers (ARBFNN-BSMC, PID) and their
// reference filter, the relative coupling synchronizer and the dive planner.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "config/params.hpp"
#include "config/units.hpp"
#include "controller/dive/dive_planner.hpp"
#include "controller/speed/arbfnn_bsmc.hpp"
#include "controller/speed/pid_speed.hpp"
#include "controller/speed/reference_filter.hpp"
#include "controller/speed/speed_types.hpp"
#include "controller/sync/relative_coupling.hpp"
#include "interfaces/platform/kinematics.hpp"
#include "simulator/model/winch_test_stand.hpp"

namespace hil::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kBad[] = {kNaN, kInf, -kInf};

std::string Name(double bad) { return std::isnan(bad) ? "NaN" : (bad > 0 ? "+inf" : "-inf"); }

// Bitwise equality of two doubles (so that a state that became NaN is caught too).
bool Same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

template <std::size_t N>
bool Same(const std::array<double, N>& a, const std::array<double, N>& b) {
  for (std::size_t i = 0; i < N; ++i)
    if (!Same(a[i], b[i])) return false;
  return true;
}

bool Same(const ArbfnnState& a, const ArbfnnState& b) {
  return Same(a.w1, b.w1) && Same(a.xi1, b.xi1) && Same(a.w2, b.w2) && Same(a.xi2, b.xi2) &&
         Same(a.delta_hat1, b.delta_hat1) && Same(a.phi_hat2, b.phi_hat2) && Same(a.z2_integral, b.z2_integral) &&
         Same(a.last_valve_v, b.last_valve_v) && Same(a.z1, b.z1) && Same(a.z2, b.z2) && Same(a.s, b.s) &&
         Same(a.x2d, b.x2d) && Same(a.lambda_e1, b.lambda_e1) && Same(a.lambda_e2, b.lambda_e2);
}

bool Same(const PidState& a, const PidState& b) {
  return Same(a.integral, b.integral) && Same(a.filtered_derivative, b.filtered_derivative) &&
         Same(a.last_error, b.last_error) && a.primed == b.primed;
}

bool Same(const ReferenceFilterState& a, const ReferenceFilterState& b) {
  return Same(a.speed_rad_s, b.speed_rad_s) && Same(a.accel_rad_s2, b.accel_rad_s2);
}

bool Same(const PlannerState& a, const PlannerState& b) {
  return Same(a.mission.target_depth_m, b.mission.target_depth_m) &&
         Same(a.mission.speed_m_per_min, b.mission.speed_m_per_min) && Same(a.start_depth_m, b.start_depth_m) &&
         Same(a.start_time_s, b.start_time_s) && a.active == b.active && a.phase == b.phase;
}

// A speed-loop input with one field replaced.
struct SpeedCase {
  std::string field;
  std::function<void(SpeedReference&, WinchFeedback&, double bad)> poison;
};

const std::vector<SpeedCase>& SpeedCases() {
  static const std::vector<SpeedCase> cases = {
      {"ref.speed_rad_s", [](SpeedReference& r, WinchFeedback&, double b) { r.speed_rad_s = b; }},
      {"ref.accel_rad_s2", [](SpeedReference& r, WinchFeedback&, double b) { r.accel_rad_s2 = b; }},
      {"ref.jerk_rad_s3", [](SpeedReference& r, WinchFeedback&, double b) { r.jerk_rad_s3 = b; }},
      {"fb.speed_rad_s", [](SpeedReference&, WinchFeedback& f, double b) { f.speed_rad_s = b; }},
      {"fb.load_pressure_pa", [](SpeedReference&, WinchFeedback& f, double b) { f.load_pressure_pa = b; }},
  };
  return cases;
}

// ---------------------------------------------------------------------------------------------
// Layer 3: ARBFNN-BSMC
// ---------------------------------------------------------------------------------------------

double NominalTension(const config::WinchParams& wp) {
  const double dm = wp.displacement_m3_per_rev / (2.0 * std::numbers::pi);
  return dm * wp.nominal_load_pressure_pa * wp.reduction_ratio / wp.drum_radius_m;
}

TEST(ArbfnnBsmc, NonFiniteInputsAreRejected) {
  const config::WinchParams wp;
  ArbfnnBsmc ctl(config::ArbfnnParams{}, wp);
  ArbfnnState x = ctl.InitialState();
  // A few valid steps so that the state is not the initial one.
  for (int k = 0; k < 20; ++k) {
    const ValveCommand c = ctl.Step({17.0, 0.5, 0.0}, {16.5, 1.1e7 + 1e4 * k}, x, 0.005 * k, 0.005);
    ASSERT_EQ(c.status, StepStatus::kOk);
  }
  ASSERT_NE(x.delta_hat1, 0.0);
  std::uint64_t expected_faults = ctl.Faults().rejected_inputs;
  ASSERT_EQ(expected_faults, 0u);
  for (const SpeedCase& sc : SpeedCases()) {
    for (double bad : kBad) {
      SpeedReference ref{17.0, 0.5, 0.0};
      WinchFeedback fb{16.5, 1.1e7};
      sc.poison(ref, fb, bad);
      const ArbfnnState before = x;
      const ValveCommand c = ctl.Step(ref, fb, x, 0.2, 0.005);
      ++expected_faults;
      EXPECT_EQ(c.status, StepStatus::kRejectedInput) << sc.field << " = " << Name(bad);
      EXPECT_EQ(c.valve_v, 0.0) << sc.field << " = " << Name(bad);
      EXPECT_TRUE(Same(before, x)) << sc.field << " = " << Name(bad);
      EXPECT_EQ(ctl.Faults().rejected_inputs, expected_faults) << sc.field << " = " << Name(bad);
    }
  }
  // The time and step arguments are inputs too.
  for (double bad : kBad) {
    for (int which = 0; which < 2; ++which) {
      const ArbfnnState before = x;
      const ValveCommand c =
          ctl.Step({17.0, 0.0, 0.0}, {16.5, 1.1e7}, x, which == 0 ? bad : 0.2, which == 1 ? bad : 0.005);
      ++expected_faults;
      EXPECT_EQ(c.status, StepStatus::kRejectedInput) << (which ? "dt" : "t") << " = " << Name(bad);
      EXPECT_EQ(c.valve_v, 0.0);
      EXPECT_TRUE(Same(before, x));
      EXPECT_EQ(ctl.Faults().rejected_inputs, expected_faults);
    }
  }
}

// Tracks a constant speed from the balanced state at that speed: controller at h, stand at dt.
double WorstTrackingError(model::ValveModel valve, NominalWinchModel::B3 b3, double target) {
  const config::WinchParams wp;
  const model::WinchTestStand stand(wp, valve, NominalTension(wp));
  ArbfnnBsmc ctl(config::ArbfnnParams{}, wp, b3);
  ArbfnnState s = ctl.InitialState();
  model::WinchState x = stand.Balanced(target);
  const double dm = stand.Winch().Displacement();
  const double h = 0.005, dt = 0.001;
  const int sub = 5;
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {  // 10 s
    const double t = k * h;
    const ValveCommand cmd = ctl.Step({target, 0.0, 0.0}, {x.speed_rad_s, x.torque_n_m / dm}, s, t, h);
    if (cmd.status != StepStatus::kOk) {
      ADD_FAILURE() << "rejected at step " << k;
      return std::numeric_limits<double>::infinity();
    }
    for (int j = 0; j < sub; ++j) {
      if (!stand.Step(cmd.valve_v, x, t + j * dt, dt)) return std::numeric_limits<double>::infinity();
      worst = std::max(worst, std::abs(x.speed_rad_s - target));
    }
  }
  return worst;
}

TEST(ArbfnnBsmc, TracksConstantSpeedOnLinearizedTestStand) {
  const config::WinchParams wp;
  EXPECT_NEAR(NominalTension(wp), 183e3, 1e3);  // Table 9: D_m p_L n / R ~ 183 kN
  // Section IV's plant: b3 frozen at Table 9's p_L, and the law's model to match.
  EXPECT_LT(WorstTrackingError(model::ValveModel::kLinearized, NominalWinchModel::B3::kNominalPressure, 17.0), 0.05);
}

TEST(ArbfnnBsmc, TracksConstantSpeedOnNonlinearTestStand) {
  // The physical valve (23), with b3 at the measured load pressure (the default).
  EXPECT_LT(WorstTrackingError(model::ValveModel::kNonlinear, NominalWinchModel::B3::kMeasuredPressure, 17.0), 0.05);
}

// (45) with leakage: under a constant speed error delta_hat1 does not integrate without end; it
// settles at r1 |z1| / leakage. Without leakage (the paper's law) it grows as r1 |z1| t.
double DeltaHat1After(double leakage_per_s, double seconds, double dead_zone_rad_s = 0.0) {
  config::ArbfnnParams p;
  p.leakage_per_s = leakage_per_s;
  p.dead_zone_z1_rad_s = dead_zone_rad_s;
  p.adaptation_limit = 1e6;
  const config::WinchParams wp;
  ArbfnnBsmc ctl(p, wp);
  ArbfnnState x = ctl.InitialState();
  const double h = 0.005;
  const auto n = static_cast<int>(seconds / h);
  for (int k = 0; k < n; ++k) {
    // Open loop: the same 0.1 rad/s speed error on every step.
    if (ctl.Step({17.0, 0.0, 0.0}, {16.9, 1.1e7}, x, k * h, h).status != StepStatus::kOk) return kNaN;
  }
  return x.delta_hat1;
}

TEST(ArbfnnBsmc, LeakageBoundsTheAdaptiveEstimates) {
  const config::ArbfnnParams p;
  ASSERT_GT(p.leakage_per_s, 0.0) << "the default has leakage";
  const double leakage = 0.01;                      // 1/s: 100 s memory, settled after 1000 s
  const double equilibrium = p.r1 * 0.1 / leakage;  // 2.0
  EXPECT_NEAR(DeltaHat1After(leakage, 2000.0), equilibrium, 0.01 * equilibrium);
  EXPECT_NEAR(DeltaHat1After(leakage, 1000.0), DeltaHat1After(leakage, 2000.0), 0.01 * equilibrium);
  // The default's equilibrium is ten times higher, and reached ten times more slowly.
  EXPECT_LT(DeltaHat1After(p.leakage_per_s, 2000.0), p.r1 * 0.1 / p.leakage_per_s);
  // The paper's pure integrator: r1 |z1| t = 40 after 2000 s, twice the value after 1000 s.
  EXPECT_NEAR(DeltaHat1After(0.0, 2000.0), p.r1 * 0.1 * 2000.0, 0.01);
}

// The dead zone: a speed error inside it (the sensor noise's band) teaches (45) nothing; outside
// it, (45) learns from the excess only.
TEST(ArbfnnBsmc, TheDeadZoneKeepsNoiseOutOfTheRobustTerm) {
  const config::ArbfnnParams p;
  ASSERT_GT(p.dead_zone_z1_rad_s, 0.0) << "the default has a dead zone";
  EXPECT_EQ(DeltaHat1After(0.0, 100.0, 0.2), 0.0) << "|z1| = 0.1 rad/s inside a 0.2 rad/s band";
  EXPECT_NEAR(DeltaHat1After(0.0, 100.0, 0.05), p.r1 * (0.1 - 0.05) * 100.0, 1e-3);
}

// (44) with a floor on tau1 e^(-a t): long after the start, a speed error that changes sign by
// 2e-6 rad/s must not switch the valve command (the chatter of the distributed rig).
double ValveJumpAcrossZeroSpeedError(double tau1_floor) {
  config::ArbfnnParams p;
  p.tau1_floor = tau1_floor;
  const config::WinchParams wp;
  ArbfnnBsmc ctl(p, wp);
  ArbfnnState base = ctl.InitialState();
  base.delta_hat1 = 0.2;  // what a dive adapts to (docs/controller.md)
  const double t = 1e4;   // tau1 e^(-a t) = e^-100: decayed
  ArbfnnState above = base, below = base;
  const ValveCommand a = ctl.Step({17.0, 0.0, 0.0}, {17.0 + 1e-6, 1.1e7}, above, t, 0.005);
  const ValveCommand b = ctl.Step({17.0, 0.0, 0.0}, {17.0 - 1e-6, 1.1e7}, below, t, 0.005);
  if (a.status != StepStatus::kOk || b.status != StepStatus::kOk) return kNaN;
  return std::abs(a.valve_v - b.valve_v);
}

TEST(ArbfnnBsmc, BoundaryLayerKeepsLambdaS1Continuous) {
  const config::ArbfnnParams p;
  ASSERT_GT(p.tau1_floor, 0.0) << "the default has a boundary layer";
  const double with_floor = ValveJumpAcrossZeroSpeedError(p.tau1_floor);
  const double without = ValveJumpAcrossZeroSpeedError(0.0);
  EXPECT_LT(with_floor, 1e-6);  // V
  EXPECT_GT(without, 1e-4);     // V: the switch J_m delta_hat1 sgn(z1)
}

// ---------------------------------------------------------------------------------------------
// Layer 3: PID and the reference filter
// ---------------------------------------------------------------------------------------------

TEST(PidSpeed, NonFiniteInputsAreRejected) {
  const config::WinchParams wp;
  PidSpeed pid(config::PidParams{.kd_v_s_per_rad = 1e-4}, wp.valve_limit_v);
  PidState x;
  for (int k = 0; k < 10; ++k) {
    ASSERT_EQ(pid.Step({17.0, 0.0, 0.0}, {16.0 + 0.1 * k, 1e7}, x, 0.005).status, StepStatus::kOk);
  }
  ASSERT_TRUE(x.primed);
  std::uint64_t expected_faults = 0;
  for (const SpeedCase& sc : SpeedCases()) {
    for (double bad : kBad) {
      SpeedReference ref{17.0, 0.0, 0.0};
      WinchFeedback fb{16.5, 1.1e7};
      sc.poison(ref, fb, bad);
      const PidState before = x;
      const ValveCommand c = pid.Step(ref, fb, x, 0.005);
      ++expected_faults;
      EXPECT_EQ(c.status, StepStatus::kRejectedInput) << sc.field << " = " << Name(bad);
      EXPECT_EQ(c.valve_v, 0.0) << sc.field << " = " << Name(bad);
      EXPECT_TRUE(Same(before, x)) << sc.field << " = " << Name(bad);
      EXPECT_EQ(pid.Faults().rejected_inputs, expected_faults) << sc.field << " = " << Name(bad);
      expected_faults = pid.Faults().rejected_inputs;  // report each field once
    }
  }
  for (double bad : kBad) {
    const PidState before = x;
    const ValveCommand c = pid.Step({17.0, 0.0, 0.0}, {16.5, 1.1e7}, x, bad);
    ++expected_faults;
    EXPECT_EQ(c.status, StepStatus::kRejectedInput) << "dt = " << Name(bad);
    EXPECT_EQ(c.valve_v, 0.0);
    EXPECT_TRUE(Same(before, x));
    EXPECT_EQ(pid.Faults().rejected_inputs, expected_faults);
  }
}

TEST(PidSpeed, ProportionalSignAndAntiWindup) {
  const config::PidParams pp;
  PidSpeed pid(pp, 10.0);
  PidState x;
  const ValveCommand c = pid.Step({20.0, 0.0, 0.0}, {19.0, 0.0}, x, 0.005);
  EXPECT_EQ(c.status, StepStatus::kOk);
  EXPECT_NEAR(c.valve_v, pp.kp_v_per_rad_s * 1.0 + pp.ki_v_per_rad * 0.005, 1e-15);
  // A huge error saturates the valve; the integrator is then held.
  PidState y;
  for (int k = 0; k < 100; ++k) {
    const ValveCommand s = pid.Step({1e5, 0.0, 0.0}, {0.0, 0.0}, y, 0.005);
    EXPECT_EQ(s.valve_v, 10.0);
  }
  EXPECT_EQ(y.integral, 0.0);
}

TEST(ReferenceFilter, NonFiniteInputsHoldTheFilter) {
  ReferenceFilter f(config::SpeedLoopParams{});
  ReferenceFilterState x;
  for (int k = 0; k < 50; ++k) f.Step(17.0, x, 0.005);
  ASSERT_GT(x.speed_rad_s, 0.0);
  for (double bad : kBad) {
    for (int which = 0; which < 2; ++which) {
      const ReferenceFilterState before = x;
      StepStatus st = StepStatus::kOk;
      const SpeedReference r = f.Step(which == 0 ? bad : 17.0, x, which == 1 ? bad : 0.005, &st);
      const char* field = which == 0 ? "instruction" : "dt";
      EXPECT_EQ(st, StepStatus::kRejectedInput) << field << " = " << Name(bad);
      EXPECT_TRUE(Same(before, x)) << field << " = " << Name(bad);
      // The documented safe output: the filter held, x1d unchanged, no derivatives.
      EXPECT_EQ(r.speed_rad_s, before.speed_rad_s);
      EXPECT_EQ(r.accel_rad_s2, 0.0);
      EXPECT_EQ(r.jerk_rad_s3, 0.0);
    }
  }
  EXPECT_EQ(f.Faults().rejected_inputs, 2 * std::size(kBad));
}

TEST(ReferenceFilter, ConvergesToStepWithoutOvershoot) {
  config::SpeedLoopParams unbounded;
  unbounded.max_accel_rad_s2 = 0.0;  // the linear filter alone
  ReferenceFilter f(unbounded);
  ReferenceFilterState x;
  double peak = 0.0;
  StepStatus st = StepStatus::kRejectedInput;
  SpeedReference r;
  for (int k = 0; k < 2000; ++k) {  // 10 s at 1 Hz
    r = f.Step(17.0, x, 0.005, &st);
    ASSERT_EQ(st, StepStatus::kOk);
    peak = std::max(peak, r.speed_rad_s);
  }
  EXPECT_NEAR(r.speed_rad_s, 17.0, 1e-3);
  EXPECT_NEAR(r.accel_rad_s2, 0.0, 1e-3);
  EXPECT_LT(peak, 17.0 * 1.001);
}

// The attitude correction of layer 1 switches in and out as a step of up to 0.15 m/min
// (1.7 rad/s at the motor); unbounded, the 1 Hz filter would ask 4 rad/s^2 of the motor, about
// 600 N m and 25 MPa, far past the 4 MPa the supply leaves above Table 9's load pressure.
TEST(ReferenceFilter, BoundsTheAccelerationItAsksForAndStillConvergesWithoutOvershoot) {
  const config::SpeedLoopParams p;  // the defaults: 1 Hz, 0.6 rad/s^2
  ASSERT_GT(p.max_accel_rad_s2, 0.0);
  ReferenceFilter f(p);
  ReferenceFilterState x;
  x.speed_rad_s = 23.0;  // cruising at 2 m/min
  double peak = 0.0, max_accel = 0.0;
  SpeedReference r;
  bool reached_bound = false;
  for (int k = 0; k < 2000; ++k) {  // 10 s
    r = f.Step(24.7, x, 0.005);
    peak = std::max(peak, r.speed_rad_s);
    max_accel = std::max(max_accel, std::abs(r.accel_rad_s2));
    if (r.accel_rad_s2 == p.max_accel_rad_s2) {
      reached_bound = true;
      EXPECT_LE(r.jerk_rad_s3, 0.0) << "at the bound x1d'' may only take it back, k = " << k;
    }
  }
  EXPECT_TRUE(reached_bound);
  EXPECT_LE(max_accel, p.max_accel_rad_s2);
  EXPECT_NEAR(r.speed_rad_s, 24.7, 1e-3);
  EXPECT_LT(peak, 24.7 + 1e-3);
  // The same step without the bound asks for far more.
  config::SpeedLoopParams unbounded = p;
  unbounded.max_accel_rad_s2 = 0.0;
  ReferenceFilter g(unbounded);
  ReferenceFilterState y;
  y.speed_rad_s = 23.0;
  double max_unbounded = 0.0;
  for (int k = 0; k < 400; ++k) max_unbounded = std::max(max_unbounded, g.Step(24.7, y, 0.005).accel_rad_s2);
  EXPECT_GT(max_unbounded, 3.0 * p.max_accel_rad_s2);
}

// ---------------------------------------------------------------------------------------------
// Layer 2: relative coupling
// ---------------------------------------------------------------------------------------------

TEST(RelativeCoupling, NonFiniteInputsAreRejected) {
  RelativeCoupling sync(1.0, 0.05);
  const SyncInput good{{1.5, 1.6, 1.4, 1.5}, {1.45, 1.5, 1.42, 1.55}, 1.5};
  std::uint64_t expected_faults = 0;
  for (int field = 0; field < 9; ++field) {
    for (double bad : kBad) {
      SyncInput in = good;
      std::string name;
      if (field < 4) {
        in.instruction_m_per_min[field] = bad;
        name = "instruction[" + std::to_string(field) + "]";
      } else if (field < 8) {
        in.measured_m_per_min[field - 4] = bad;
        name = "measured[" + std::to_string(field - 4) + "]";
      } else {
        in.criterion_m_per_min = bad;
        name = "criterion";
      }
      const SyncOutput out = sync.Step(in);
      ++expected_faults;
      EXPECT_EQ(out.status, StepStatus::kRejectedInput) << name << " = " << Name(bad);
      EXPECT_FALSE(out.active) << name;
      // The documented safe output: the instructions unchanged if finite, else zero.
      const std::array<double, 4> expected = field < 4 ? std::array<double, 4>{} : good.instruction_m_per_min;
      EXPECT_EQ(out.instruction_m_per_min, expected) << name << " = " << Name(bad);
      EXPECT_EQ(out.compensation_m_per_min, (std::array<double, 4>{})) << name;
      EXPECT_EQ(sync.Faults().rejected_inputs, expected_faults) << name << " = " << Name(bad);
    }
  }
  // Stateless between steps: a valid step after the faults gives what a fresh one gives.
  RelativeCoupling fresh(1.0, 0.05);
  const SyncOutput a = sync.Step(good), b = fresh.Step(good);
  EXPECT_EQ(a.status, StepStatus::kOk);
  EXPECT_EQ(a.instruction_m_per_min, b.instruction_m_per_min);
  EXPECT_EQ(sync.Faults().rejected_inputs, expected_faults);
}

TEST(RelativeCoupling, EqualSpeedsGiveNoCompensation) {
  RelativeCoupling sync(1.0, 0.05);
  const SyncOutput out = sync.Step({{1.5, 1.5, 1.5, 1.5}, {1.3, 1.3, 1.3, 1.3}, 1.5});
  EXPECT_EQ(out.status, StepStatus::kOk);
  EXPECT_TRUE(out.active);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(out.compensation_m_per_min[i], 0.0);
    EXPECT_EQ(out.instruction_m_per_min[i], 1.5);
  }
  // Scale quantisation (32): speeds in proportion to unequal instructions are synchronous too.
  const SyncOutput prop = sync.Step({{1.0, 2.0, 1.5, 3.0}, {0.9, 1.8, 1.35, 2.7}, 1.5});
  EXPECT_TRUE(prop.active);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(prop.compensation_m_per_min[i], 0.0, 1e-12) << i;
}

TEST(RelativeCoupling, SlowWinchIsSpedUpOthersSlowed) {
  const double k = 0.8;
  RelativeCoupling sync(k, 0.05);
  // Winch 2 (index 1) lags.
  const SyncOutput out = sync.Step({{1.5, 1.5, 1.5, 1.5}, {1.5, 1.4, 1.5, 1.5}, 1.5});
  ASSERT_TRUE(out.active);
  EXPECT_GT(out.instruction_m_per_min[1], 1.5);  // raised
  EXPECT_LT(out.instruction_m_per_min[0], 1.5);  // lowered
  EXPECT_LT(out.instruction_m_per_min[2], 1.5);
  EXPECT_LT(out.instruction_m_per_min[3], 1.5);
  // (33): e_ij = v_i/lambda_i - v_j/lambda_j; (34): V_ci = sum_j K e_ij; (35): v_i = V_si - V_ci.
  EXPECT_NEAR(out.deviation[1][0], -0.1, 1e-12);
  EXPECT_NEAR(out.deviation[0][1], 0.1, 1e-12);
  EXPECT_NEAR(out.compensation_m_per_min[1], -3.0 * k * 0.1, 1e-12);
  EXPECT_NEAR(out.compensation_m_per_min[0], k * 0.1, 1e-12);
  EXPECT_NEAR(out.instruction_m_per_min[1], 1.5 + 3.0 * k * 0.1, 1e-12);
  EXPECT_NEAR(out.instruction_m_per_min[0], 1.5 - k * 0.1, 1e-12);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(out.deviation[i][i], 0.0);
  // The compensations sum to zero: the group's mean instruction is kept.
  double sum = 0.0;
  for (double c : out.compensation_m_per_min) sum += c;
  EXPECT_NEAR(sum, 0.0, 1e-12);
}

TEST(RelativeCoupling, PassesThroughBelowMinSpeed) {
  RelativeCoupling sync(1.0, 0.05);
  const SyncInput in{{0.02, 0.01, 0.03, 0.02}, {0.0, 0.04, 0.01, 0.0}, 0.02};
  const SyncOutput out = sync.Step(in);
  EXPECT_EQ(out.status, StepStatus::kOk);
  EXPECT_FALSE(out.active);
  EXPECT_EQ(out.instruction_m_per_min, in.instruction_m_per_min);
  EXPECT_EQ(out.compensation_m_per_min, (std::array<double, 4>{}));
  // At rest (V_s = 0) too: (32) would divide by zero.
  const SyncOutput rest = sync.Step({{0.0, 0.0, 0.0, 0.0}, {0.3, -0.2, 0.0, 0.1}, 0.0});
  EXPECT_FALSE(rest.active);
  EXPECT_EQ(rest.status, StepStatus::kOk);
  EXPECT_EQ(rest.instruction_m_per_min, (std::array<double, 4>{}));
  EXPECT_EQ(sync.Faults().rejected_inputs, 0u);
}

// ---------------------------------------------------------------------------------------------
// Layer 1: dive planner
// ---------------------------------------------------------------------------------------------

PlannerInput InputAt(const model::Pose& pose) {
  const model::CableGeometry geo = model::MakeCableGeometry(config::GeometryParams{});
  PlannerInput in;
  for (std::size_t i = 0; i < 4; ++i) in.depth_m[i] = model::PointDepth(pose, geo.depth_meter_body[i]);
  in.heel_rad = pose.heel_rad;
  in.trim_rad = pose.trim_rad;
  return in;
}

TEST(DivePlanner, NonFiniteInputsStopEveryWinch) {
  DivePlanner planner(config::DivePlannerParams{}, config::GeometryParams{});
  PlannerState x = planner.Start({40.0, 1.5}, 10.0, 0.0);
  const PlannerInput good = InputAt({10.5, 0.3 * kRadPerDeg, 0.2 * kRadPerDeg});
  // A valid step first: it gives non-zero instructions, so the zeros below are the safe output.
  const PlannerOutput ok = planner.Step(good, x, 30.0);
  ASSERT_EQ(ok.status, StepStatus::kOk);
  ASSERT_GT(ok.tension_m_per_min[0], 0.0);
  std::uint64_t expected_faults = 0;
  for (int field = 0; field < 6; ++field) {
    for (double bad : kBad) {
      PlannerInput in = good;
      double t = 30.1;
      std::string name;
      if (field < 4) {
        in.depth_m[field] = bad;
        name = "depth_m[" + std::to_string(field) + "]";
      } else if (field == 4) {
        in.heel_rad = bad;
        name = "heel_rad";
      } else {
        in.trim_rad = bad;
        name = "trim_rad";
      }
      const PlannerState before = x;
      const PlannerOutput out = planner.Step(in, x, t);
      ++expected_faults;
      EXPECT_EQ(out.status, StepStatus::kRejectedInput) << name << " = " << Name(bad);
      EXPECT_EQ(out.tension_m_per_min, (std::array<double, 4>{})) << name << " = " << Name(bad);
      EXPECT_EQ(out.mooring_m_per_min, (std::array<double, 4>{})) << name << " = " << Name(bad);
      EXPECT_EQ(out.ideal_speed_m_per_min, 0.0) << name;
      EXPECT_EQ(out.mooring_ideal_m_per_min, 0.0) << name;
      EXPECT_TRUE(Same(before, x)) << name << " = " << Name(bad);
      EXPECT_EQ(planner.Faults().rejected_inputs, expected_faults) << name << " = " << Name(bad);
    }
  }
  for (double bad : kBad) {
    const PlannerState before = x;
    const PlannerOutput out = planner.Step(good, x, bad);
    ++expected_faults;
    EXPECT_EQ(out.status, StepStatus::kRejectedInput) << "t = " << Name(bad);
    EXPECT_EQ(out.tension_m_per_min, (std::array<double, 4>{}));
    EXPECT_TRUE(Same(before, x));
    EXPECT_EQ(planner.Faults().rejected_inputs, expected_faults);
  }
}

void CheckProfile(double start, double target, double speed) {
  DivePlanner planner(config::DivePlannerParams{}, config::GeometryParams{});
  const double t0 = 12.5;
  const PlannerState x = planner.Start({target, speed}, start, t0);
  const auto at_start = planner.Profile(x, t0);
  EXPECT_DOUBLE_EQ(at_start[0], start);
  EXPECT_DOUBLE_EQ(at_start[1], 0.0);
  const double dir = target >= start ? 1.0 : -1.0;
  double prev = start, max_speed = 0.0, end_time = -1.0;
  const double step = 0.05;
  for (double t = t0; t < t0 + 4000.0; t += step) {
    const auto p = planner.Profile(x, t);
    ASSERT_LE(std::abs(p[1]), speed + 1e-9) << "t " << t;
    max_speed = std::max(max_speed, std::abs(p[1]));
    EXPECT_GE(dir * (p[0] - prev), -1e-12) << "profile reverses at t " << t;
    EXPECT_LE(dir * (p[0] - target), 1e-12) << "overshoots at t " << t;
    // The depth is the integral of the speed (m/min).
    if (t > t0) {
      EXPECT_NEAR((p[0] - prev) / step, planner.Profile(x, t - 0.5 * step)[1] / 60.0, 1e-5);
    }
    if (end_time < 0.0 && std::abs(p[0] - target) < 1e-12 && p[1] == 0.0) end_time = t;
    prev = p[0];
  }
  ASSERT_GT(end_time, t0);
  const auto at_end = planner.Profile(x, end_time + 100.0);
  EXPECT_NEAR(at_end[0], target, 1e-12);
  EXPECT_EQ(at_end[1], 0.0);
  EXPECT_GT(max_speed, 0.0);
}

TEST(DivePlanner, ProfileStartsStopsAndRespectsMissionSpeed) {
  CheckProfile(10.0, 40.0, 1.5);  // trapezoidal dive
  CheckProfile(40.0, 12.0, 2.0);  // trapezoidal ascent
  CheckProfile(10.0, 10.4, 1.5);  // too short for the cruise speed: triangular
}

// A hold plans a "mission" from the depth reached to itself: nothing to travel. The triangular
// profile must not divide 0 by 0 there: a NaN plan would send the platform up after a resume
// (scenario hold_and_resume).
TEST(DivePlanner, ZeroLengthMissionIsArrivedNotNaN) {
  DivePlanner planner(config::DivePlannerParams{}, config::GeometryParams{});
  PlannerState x = planner.Start({19.5, 1.5}, 19.5, 400.0);
  for (const double t : {400.0, 400.1, 460.0, 1000.0}) {
    const auto prof = planner.Profile(x, t);
    EXPECT_EQ(prof[0], 19.5) << t;
    EXPECT_EQ(prof[1], 0.0) << t;
  }
  PlannerInput in;
  in.depth_m = {19.5, 19.5, 19.5, 19.5};
  const PlannerOutput out = planner.Step(in, x, 400.1);
  EXPECT_EQ(out.phase, DivePhase::kArrived);
  for (const double v : out.tension_m_per_min) EXPECT_TRUE(std::isfinite(v));
  EXPECT_TRUE(std::isfinite(out.planned_depth_m));
}

// A hold decelerates on the profile's own ramp from the speed it had, without a jump, and rests
// v ta / 2 further on (scenario hold_and_resume: an instant stop back-drove a winch).
TEST(DivePlanner, StopDeceleratesOnTheRampAndHolds) {
  config::DivePlannerParams p;
  DivePlanner planner(p, config::GeometryParams{});
  PlannerState x = planner.Start({40.0, 1.5}, 10.0, 0.0);
  const double t_stop = 400.0;  // cruising
  const auto before = planner.Profile(x, t_stop);
  ASSERT_NEAR(before[1], 1.5, 1e-12);
  planner.Stop(x, t_stop);
  const auto at = planner.Profile(x, t_stop);
  EXPECT_NEAR(at[0], before[0], 1e-12);
  const auto just_after = planner.Profile(x, t_stop + 0.1);
  EXPECT_NEAR(just_after[1], 1.5 * (1.0 - 0.1 / p.accel_time_s), 1e-9) << "no jump in speed";
  const auto rest = planner.Profile(x, t_stop + p.accel_time_s + 1.0);
  EXPECT_EQ(rest[1], 0.0);
  EXPECT_NEAR(rest[0], before[0] + 1.5 / 60.0 * p.accel_time_s / 2.0, 1e-9);
  EXPECT_EQ(planner.Profile(x, t_stop + 1000.0)[0], rest[0]) << "holds";
  // Stopping again later changes nothing; a new Start clears the stop.
  planner.Stop(x, t_stop + 500.0);
  EXPECT_EQ(planner.Profile(x, t_stop + 1000.0)[0], rest[0]);
  x = planner.Start({40.0, 1.5}, rest[0], 600.0);
  EXPECT_GT(planner.Profile(x, 700.0)[1], 0.0);
}

TEST(DivePlanner, CruisingInstructionMatchesMissionSpeed) {
  DivePlanner planner(config::DivePlannerParams{}, config::GeometryParams{});
  PlannerState x = planner.Start({40.0, 1.5}, 10.0, 0.0);
  const double t = 300.0;
  const auto prof = planner.Profile(x, t);
  ASSERT_DOUBLE_EQ(prof[1], 1.5);
  const PlannerOutput out = planner.Step(InputAt({prof[0], 0.0, 0.0}), x, t);
  EXPECT_EQ(out.status, StepStatus::kOk);
  EXPECT_FALSE(out.adjusting_attitude);
  EXPECT_NEAR(out.ideal_speed_m_per_min, 1.5, 1e-9);
  // Zero attitude: the four tension instructions are identical.
  for (int i = 1; i < 4; ++i) EXPECT_EQ(out.tension_m_per_min[i], out.tension_m_per_min[0]);
  EXPECT_NEAR(out.tension_m_per_min[0], out.ideal_speed_m_per_min, 1e-4);
  // Mooring follow-up: slower than the tension winches by cos(sigma) of (8).
  for (int i = 0; i < 4; ++i) {
    EXPECT_GT(out.mooring_m_per_min[i], 0.0);
    EXPECT_LT(out.mooring_m_per_min[i], out.tension_m_per_min[i]);
  }
}

TEST(DivePlanner, HeaveDampingAddsTheDepthErrorsSwingAboutItsRecentMean) {
  config::DivePlannerParams pp;
  DivePlanner planner(pp, config::GeometryParams{});
  PlannerState x = planner.Start({40.0, 1.5}, 10.0, 0.0);
  const double dt = 0.1;
  double t = 300.0;  // cruising at 1.5 m/min
  auto step_with_error = [&](double error_m) {
    const auto prof = planner.Profile(x, t);
    const PlannerOutput out = planner.Step(InputAt({prof[0] + error_m, 0.0, 0.0}), x, t);
    t += dt;
    return out.ideal_speed_m_per_min;
  };
  // On the plan the term is 0 and the ideal speed is the mission's.
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(step_with_error(0.0), 1.5, 1e-9);
  // 2 cm deeper than planned: the depth feedback slows the winches by K e, the heave damping
  // hauls in faster by G (e_f - mean), the filtered error e_f moving dt / T_f of the way to e and
  // the mean dt / T_w of the way to e_f.
  const double e = 0.02, f = dt / pp.heave_damping_filter_s, a = dt / pp.heave_damping_washout_s;
  const double expected = 1.5 - pp.depth_gain_per_s * 60.0 * e + pp.heave_damping_gain_per_s * 60.0 * f * (1.0 - a) * e;
  EXPECT_NEAR(step_with_error(e), expected, 1e-6);
  EXPECT_GT(expected, 1.5) << "the swing outweighs the slow depth feedback";
  // A depth error that stays: the mean catches up and the depth feedback alone is left.
  double v = 0.0;
  for (int k = 0; k < 400; ++k) v = step_with_error(e);
  EXPECT_NEAR(v, 1.5 - pp.depth_gain_per_s * 60.0 * e, 1e-6);
  // Off (gain 0): the depth feedback alone from the first step.
  pp.heave_damping_gain_per_s = 0.0;
  DivePlanner off(pp, config::GeometryParams{});
  PlannerState y = off.Start({40.0, 1.5}, 10.0, 0.0);
  const auto prof = off.Profile(y, 300.0);
  EXPECT_NEAR(off.Step(InputAt({prof[0] + e, 0.0, 0.0}), y, 300.0).ideal_speed_m_per_min,
              1.5 - pp.depth_gain_per_s * 60.0 * e, 1e-6);
}

struct AttitudeCase {
  double heel, trim;
};

TEST(DivePlanner, AttitudeOutsideSafetyRangeSlowsDeeperCornersWhenDiving) {
  DivePlanner planner(config::DivePlannerParams{}, config::GeometryParams{});
  for (const AttitudeCase ac :
       {AttitudeCase{2.0 * kRadPerDeg, 0.0}, AttitudeCase{-2.0 * kRadPerDeg, 0.0}, AttitudeCase{0.0, 1.5 * kRadPerDeg},
        AttitudeCase{0.0, -1.5 * kRadPerDeg}, AttitudeCase{3.0 * kRadPerDeg, 2.0 * kRadPerDeg}}) {
    PlannerState x = planner.Start({40.0, 1.5}, 10.0, 0.0);
    const double t = 300.0;
    const model::Pose pose{planner.Profile(x, t)[0], ac.heel, ac.trim};
    const PlannerInput in = InputAt(pose);
    const PlannerOutput out = planner.Step(in, x, t);
    ASSERT_EQ(out.status, StepStatus::kOk);
    EXPECT_TRUE(out.adjusting_attitude);
    ASSERT_GT(out.ideal_speed_m_per_min, 0.0);
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        if (in.depth_m[i] > in.depth_m[j] + 1e-6) {
          EXPECT_LT(out.tension_m_per_min[i], out.tension_m_per_min[j])
              << "corner " << i << " is deeper than " << j << " (heel " << ac.heel / kRadPerDeg << " deg, trim "
              << ac.trim / kRadPerDeg << " deg)";
        }
      }
    }
  }
}

TEST(DivePlanner, AttitudeOutsideSafetyRangeOnAscentFollows29) {
  // (29): f(Delta d) > 0 for a deeper corner whatever the direction, so the deeper corner's
  // instruction (positive hauling in) is the lower one on an ascent too: it pays out faster.
  DivePlanner planner(config::DivePlannerParams{}, config::GeometryParams{});
  PlannerState x = planner.Start({10.0, 1.5}, 40.0, 0.0);
  const double t = 300.0;
  const model::Pose pose{planner.Profile(x, t)[0], 2.0 * kRadPerDeg, 0.0};
  const PlannerInput in = InputAt(pose);
  const PlannerOutput out = planner.Step(in, x, t);
  ASSERT_EQ(out.status, StepStatus::kOk);
  ASSERT_TRUE(out.adjusting_attitude);
  ASSERT_LT(out.ideal_speed_m_per_min, 0.0);
  // Corner 1 (index 0) is starboard, deeper; corner 2 (index 1) is port, shallower.
  ASSERT_GT(in.depth_m[0], in.depth_m[1]);
  EXPECT_LT(out.tension_m_per_min[0], out.tension_m_per_min[1])
      << "deeper " << out.tension_m_per_min[0] << " shallower " << out.tension_m_per_min[1];
}

TEST(DivePlanner, AttitudeInsideSafetyRangeGivesEqualInstructions) {
  DivePlanner planner(config::DivePlannerParams{}, config::GeometryParams{});
  for (const AttitudeCase ac :
       {AttitudeCase{0.0, 0.0}, AttitudeCase{1.0 * kRadPerDeg, 0.0}, AttitudeCase{0.0, -0.8 * kRadPerDeg},
        AttitudeCase{-1.2 * kRadPerDeg, 0.6 * kRadPerDeg}}) {
    PlannerState x = planner.Start({40.0, 1.5}, 10.0, 0.0);
    const double t = 300.0;
    const PlannerInput in = InputAt({planner.Profile(x, t)[0], ac.heel, ac.trim});
    const PlannerOutput out = planner.Step(in, x, t);
    ASSERT_EQ(out.status, StepStatus::kOk);
    EXPECT_FALSE(out.adjusting_attitude);
    ASSERT_GT(out.tension_m_per_min[0], 0.0);
    // (31) would change them by V/epsilon * Delta d ~ 1e-3 m/min: equal to far better than that.
    for (int i = 1; i < 4; ++i)
      EXPECT_NEAR(out.tension_m_per_min[i], out.tension_m_per_min[0], 1e-6)
          << "corner " << i << " heel " << ac.heel / kRadPerDeg << " trim " << ac.trim / kRadPerDeg;
  }
}

TEST(DivePlanner, ArrivesAndStops) {
  DivePlanner planner(config::DivePlannerParams{}, config::GeometryParams{});
  PlannerState x = planner.Start({40.0, 1.5}, 10.0, 0.0);
  const PlannerOutput out = planner.Step(InputAt({40.0, 0.0, 0.0}), x, 5000.0);
  EXPECT_EQ(out.phase, DivePhase::kArrived);
  EXPECT_EQ(x.phase, DivePhase::kArrived);
  for (double v : out.tension_m_per_min) EXPECT_EQ(v, 0.0);
  for (double v : out.mooring_m_per_min) EXPECT_EQ(v, 0.0);
}

}  // namespace
}  // namespace hil::control
