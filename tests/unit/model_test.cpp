// Unit tests of the plant model: kinematics (1)-(10), the hydraulic winch (13)-(27) against the
// controllers' nominal model (25), the RK4 plant and the sensors.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>

#include "config/params.hpp"
#include "config/units.hpp"
#include "config/world.hpp"
#include "controller/speed/winch_model.hpp"
#include "interfaces/platform/kinematics.hpp"
#include "simulator/model/hydraulic_winch.hpp"
#include "simulator/model/plant.hpp"
#include "simulator/model/sensors.hpp"

namespace hil::model {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// |actual - expected| <= tol * |expected|, with the numbers in the message.
::testing::AssertionResult RelNear(double actual, double expected, double tol) {
  const double err = std::abs(actual - expected);
  if (std::isfinite(actual) && err <= tol * std::abs(expected)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "actual " << actual << " expected " << expected << " relative error "
                                       << err / std::abs(expected) << " > " << tol;
}

// ---------------------------------------------------------------------------------------------
// Kinematics
// ---------------------------------------------------------------------------------------------

TEST(Kinematics, TensionCablesAreVerticalAtZeroAttitude) {
  const config::GeometryParams g;
  const CableGeometry geo = MakeCableGeometry(g);
  for (double depth : {0.0, 10.0, 20.0, 57.3, 100.0}) {
    const Pose pose{depth, 0.0, 0.0};
    for (std::size_t i = 0; i < kCorners; ++i) {
      const CableState c = Cable(geo, i, pose, PoseRate{});
      EXPECT_NEAR(c.unit.x, 0.0, 1e-12) << "cable " << i << " depth " << depth;
      EXPECT_NEAR(c.unit.y, 0.0, 1e-12) << "cable " << i << " depth " << depth;
      EXPECT_NEAR(c.unit.z, 1.0, 1e-12) << "cable " << i << " depth " << depth;
      EXPECT_NEAR(c.length_m, g.anchor_depth_m - (depth + g.fairlead_depth_m), 1e-9)
          << "cable " << i << " depth " << depth;
      EXPECT_DOUBLE_EQ(c.length_rate_m_s, 0.0);
    }
    const auto lengths = CableLengths(geo, pose);
    for (std::size_t i = 0; i < kCorners; ++i)
      EXPECT_NEAR(lengths[i], g.anchor_depth_m - (depth + g.fairlead_depth_m), 1e-9);
  }
}

TEST(Kinematics, HeelLowersStarboardCornersBySine) {
  const config::GeometryParams g;
  const CableGeometry geo = MakeCableGeometry(g);
  int starboard = 0, port = 0;
  for (double alpha : {0.5 * kRadPerDeg, 3.0 * kRadPerDeg, -2.0 * kRadPerDeg, 10.0 * kRadPerDeg}) {
    const Pose level{20.0, 0.0, 0.0};
    const Pose heeled{20.0, alpha, 0.0};
    for (std::size_t i = 0; i < kCorners; ++i) {
      const Vec3& m = geo.depth_meter_body[i];
      ASSERT_NEAR(std::abs(m.y), g.tension_arm_y_m, 1e-12);
      ASSERT_NEAR(std::abs(m.x), g.tension_arm_x_m, 1e-12);
      const double drop = PointDepth(heeled, m) - PointDepth(level, m);
      const double expected = g.tension_arm_y_m * std::sin(alpha);
      if (m.y > 0.0) {
        EXPECT_NEAR(drop, expected, 1e-9) << "starboard corner " << i << " alpha " << alpha;
        ++starboard;
      } else {
        EXPECT_NEAR(drop, -expected, 1e-9) << "port corner " << i << " alpha " << alpha;
        ++port;
      }
    }
  }
  EXPECT_EQ(starboard, 8);
  EXPECT_EQ(port, 8);
}

TEST(Kinematics, TrimLowersSternCornersBySine) {
  const config::GeometryParams g;
  const CableGeometry geo = MakeCableGeometry(g);
  int stern = 0, bow = 0;
  for (double beta : {0.5 * kRadPerDeg, 2.0 * kRadPerDeg, -1.5 * kRadPerDeg, 8.0 * kRadPerDeg}) {
    const Pose level{20.0, 0.0, 0.0};
    const Pose trimmed{20.0, 0.0, beta};
    for (std::size_t i = 0; i < kCorners; ++i) {
      const Vec3& m = geo.depth_meter_body[i];
      const double drop = PointDepth(trimmed, m) - PointDepth(level, m);
      const double expected = g.tension_arm_x_m * std::sin(beta);
      if (m.x < 0.0) {
        EXPECT_NEAR(drop, expected, 1e-9) << "stern corner " << i << " beta " << beta;
        ++stern;
      } else {
        EXPECT_NEAR(drop, -expected, 1e-9) << "bow corner " << i << " beta " << beta;
        ++bow;
      }
    }
  }
  EXPECT_EQ(stern, 8);
  EXPECT_EQ(bow, 8);
}

TEST(Kinematics, MooringLengthEq8MatchesEq1) {
  const config::GeometryParams g;
  const CableGeometry geo = MakeCableGeometry(g);
  for (double depth : {5.0, 20.0, 40.0, 90.0}) {
    const Pose pose{depth, 0.0, 0.0};
    const double run = g.anchor_depth_m - (depth + g.fairlead_depth_m);
    for (std::size_t j = 0; j < kCorners; ++j) {
      const CableState c = Cable(geo, kCorners + j, pose, PoseRate{});
      const auto off = MooringOffsets(geo, j);
      // The mooring cables do run at an angle: the offsets are not both zero.
      EXPECT_GT(std::hypot(off[0], off[1]), 1.0) << "mooring " << j;
      EXPECT_NEAR(MooringLengthEq8(run, off[0], off[1]), c.length_m, 1e-9) << "mooring " << j << " depth " << depth;
      EXPECT_NEAR(MooringCosSigma(run, off[0], off[1]), c.unit.z, 1e-12) << "mooring " << j;
    }
  }
}

TEST(Kinematics, LengthRateMatchesCentralDifference) {
  const config::GeometryParams g;
  const CableGeometry geo = MakeCableGeometry(g);
  const Pose poses[] = {
      {20.0, 0.0, 0.0}, {20.0, 2.0 * kRadPerDeg, -1.5 * kRadPerDeg}, {63.0, -3.0 * kRadPerDeg, 2.0 * kRadPerDeg}};
  const PoseRate rates[] = {{0.025, 0.0, 0.0}, {0.0, 0.004, 0.0}, {0.0, 0.0, -0.003}, {0.03, -0.002, 0.0015}};
  const double h = 1e-3;  // s along the pose rate
  for (const Pose& pose : poses) {
    for (const PoseRate& rate : rates) {
      const Pose plus{pose.depth_m + h * rate.depth_m_s, pose.heel_rad + h * rate.heel_rad_s,
                      pose.trim_rad + h * rate.trim_rad_s};
      const Pose minus{pose.depth_m - h * rate.depth_m_s, pose.heel_rad - h * rate.heel_rad_s,
                       pose.trim_rad - h * rate.trim_rad_s};
      for (std::size_t i = 0; i < kCables; ++i) {
        const double analytic = Cable(geo, i, pose, rate).length_rate_m_s;
        const double fd =
            (Cable(geo, i, plus, PoseRate{}).length_m - Cable(geo, i, minus, PoseRate{}).length_m) / (2.0 * h);
        // Relative to the rate's own size, but never tighter than 1e-6 of a 1 mm/s rate (some
        // cables are nearly insensitive to a pure heel or trim rate at zero attitude).
        const double scale = std::max(std::abs(fd), 1e-3);
        EXPECT_LE(std::abs(analytic - fd), 1e-6 * scale)
            << "cable " << i << " analytic " << analytic << " fd " << fd << " pose (" << pose.depth_m << ", "
            << pose.heel_rad << ", " << pose.trim_rad << ")";
      }
    }
  }
}

TEST(Kinematics, LengthShortensWhenDiving) {
  const CableGeometry geo = MakeCableGeometry(config::GeometryParams{});
  // Diving (depth increasing) shortens every cable: the length rate is negative.
  for (std::size_t i = 0; i < kCables; ++i)
    EXPECT_LT(Cable(geo, i, Pose{20.0, 0.0, 0.0}, PoseRate{0.025, 0.0, 0.0}).length_rate_m_s, 0.0);
}

TEST(Kinematics, WinchAngleChangeIsRatioTimesLengthOverRadius) {
  const config::WinchParams w;
  for (double dl : {-1.25, 0.0, 0.01, 3.7}) {
    EXPECT_DOUBLE_EQ(WinchAngleChange(dl, w.drum_radius_m, w.reduction_ratio),
                     w.reduction_ratio * dl / w.drum_radius_m);
  }
  EXPECT_DOUBLE_EQ(WinchAngleChange(0.768, 0.768, 536.0), 536.0);
  EXPECT_DOUBLE_EQ(CableLengthChange(120.0, 118.5), -1.5);
}

// ---------------------------------------------------------------------------------------------
// Hydraulic winch
// ---------------------------------------------------------------------------------------------

TEST(HydraulicWinch, BalancedStateIsStationary) {
  const config::WinchParams p;
  for (ValveModel valve : {ValveModel::kNonlinear, ValveModel::kLinearized}) {
    const HydraulicWinch w(p, valve);
    for (double tension : {5.0e4, 1.75e5, 2.2e5}) {  // below D_m p_s n / R ~ 250 kN
      EXPECT_DOUBLE_EQ(w.LoadTorque(tension), p.drum_radius_m * tension / p.reduction_ratio);
      const WinchState x{1.0, 0.0, w.LoadTorque(tension)};
      const double p_load = x.torque_n_m / w.Displacement();
      const double u = p.leakage_m5_per_n_s * p_load / w.ValveFlow(1.0, p_load);
      EXPECT_GT(u, 0.0);
      const WinchState d = w.Derivative(x, u, tension, 0.0, 0.0);
      // Scale of the torque rate: the leakage term alone.
      const double leak_rate = 4.0 * p.bulk_modulus_pa / p.volume_m3 * p.leakage_m5_per_n_s * x.torque_n_m;
      EXPECT_NEAR(d.angle_rad, 0.0, 1e-15);
      EXPECT_NEAR(d.speed_rad_s, 0.0, 1e-12);
      EXPECT_NEAR(d.torque_n_m, 0.0, 1e-9 * leak_rate);
      // Erratum of (25): a positive valve voltage raises T_s, so b3 > 0.
      const WinchState up = w.Derivative(x, u + 0.01, tension, 0.0, 0.0);
      EXPECT_GT(up.torque_n_m, 0.0);
      const WinchState down = w.Derivative(x, u - 0.01, tension, 0.0, 0.0);
      EXPECT_LT(down.torque_n_m, 0.0);
    }
  }
}

TEST(HydraulicWinch, NominalModelCoefficientsMatchFiniteDifferences) {
  const config::WinchParams p;
  const HydraulicWinch w(p, ValveModel::kLinearized);
  const control::NominalWinchModel m(p);
  const control::WinchCoefficients c = m.At(p.nominal_load_pressure_pa, 1.0);
  ASSERT_DOUBLE_EQ(m.Displacement(), w.Displacement());

  // The nominal load: T_L = D_m p_L, i.e. a tension D_m p_L n / R.
  const double tension = w.Displacement() * p.nominal_load_pressure_pa * p.reduction_ratio / p.drum_radius_m;
  const WinchState x0{0.0, 5.0, 0.9 * m.NominalLoadTorque()};
  const double u0 = 0.02;
  auto der = [&](double dx1, double dx2, double du) {
    return w.Derivative({x0.angle_rad, x0.speed_rad_s + dx1, x0.torque_n_m + dx2}, u0 + du, tension, 0.0, 0.0);
  };
  const double h1 = 0.1, h2 = 5.0, hu = 1e-3;
  const WinchState p1 = der(h1, 0, 0), m1 = der(-h1, 0, 0);
  const WinchState p2 = der(0, h2, 0), m2 = der(0, -h2, 0);
  const WinchState pu = der(0, 0, hu), mu = der(0, 0, -hu);
  const double a1 = (p1.speed_rad_s - m1.speed_rad_s) / (2 * h1);
  const double b1 = (p1.torque_n_m - m1.torque_n_m) / (2 * h1);
  const double a2 = (p2.speed_rad_s - m2.speed_rad_s) / (2 * h2);
  const double b2 = (p2.torque_n_m - m2.torque_n_m) / (2 * h2);
  const double b3 = (pu.torque_n_m - mu.torque_n_m) / (2 * hu);
  EXPECT_TRUE(RelNear(c.a1, a1, 1e-6));
  EXPECT_TRUE(RelNear(c.a2, a2, 1e-6));
  EXPECT_TRUE(RelNear(c.b1, b1, 1e-6));
  EXPECT_TRUE(RelNear(c.b2, b2, 1e-6));
  EXPECT_TRUE(RelNear(c.b3, b3, 1e-6));
  // The paper prints b3 with a minus sign; the physics (and the code) has it positive.
  EXPECT_GT(c.b3, 0.0);
  EXPECT_GT(b3, 0.0);
  EXPECT_LT(c.b1, 0.0);
  EXPECT_LT(c.b2, 0.0);
  // The valve does not act on the speed directly.
  EXPECT_NEAR((pu.speed_rad_s - mu.speed_rad_s) / (2 * hu), 0.0, 1e-9);
  // a3 = -D_m p_L / J at the nominal load: dx1/dt with x1 = x2 = 0.
  const WinchState d_load = w.Derivative({0.0, 0.0, 0.0}, 0.0, tension, 0.0, 0.0);
  EXPECT_TRUE(RelNear(c.a3, d_load.speed_rad_s, 1e-6));
  EXPECT_TRUE(RelNear(c.a3, -w.Displacement() * p.nominal_load_pressure_pa / p.inertia_kg_m2, 1e-12));
}

TEST(HydraulicWinch, FrozenB3MatchesLinearizedValveAtAnyPressure) {
  const config::WinchParams p;
  const HydraulicWinch w(p, ValveModel::kLinearized);
  const control::NominalWinchModel m(p, control::NominalWinchModel::B3::kNominalPressure);
  for (double p_load : {2.0e6, 1.1e7, 1.3e7}) {
    const WinchState x{0.0, 3.0, p_load * w.Displacement()};
    const double u0 = 0.05, hu = 1e-3;
    const double fd =
        (w.Derivative(x, u0 + hu, 1e5, 0, 0).torque_n_m - w.Derivative(x, u0 - hu, 1e5, 0, 0).torque_n_m) / (2 * hu);
    EXPECT_TRUE(RelNear(m.At(p_load, 1.0).b3, fd, 1e-6)) << "p_L " << p_load;
    EXPECT_TRUE(RelNear(m.At(p_load, -1.0).b3, fd, 1e-6)) << "p_L " << p_load;
  }
}

TEST(HydraulicWinch, NominalB3MatchesNonlinearValveAtMeasuredPressure) {
  const config::WinchParams p;
  const HydraulicWinch w(p, ValveModel::kNonlinear);
  const control::NominalWinchModel m(p);
  for (double p_load : {2.0e6, 8.0e6, 1.2e7}) {
    const WinchState x{0.0, 3.0, p_load * w.Displacement()};
    const double u0 = 0.05, hu = 1e-3;
    const double fd =
        (w.Derivative(x, u0 + hu, 1e5, 0, 0).torque_n_m - w.Derivative(x, u0 - hu, 1e5, 0, 0).torque_n_m) / (2 * hu);
    EXPECT_TRUE(RelNear(m.At(p_load, 1.0).b3, fd, 1e-6)) << "p_L " << p_load;
  }
}

TEST(CompoundUncertainty, RegularSuddenAndOffset) {
  CompoundUncertainty u;
  u.lambda1 = {2.0, 5.0, 0.3};
  u.lambda2 = {100.0, 400.0, -50.0};
  u.sudden_start_s = 3.0;
  u.sudden_duration_s = 1.0;
  u.offset_start_s = 6.0;
  const double x = 1.3, y = 0.7;
  const double reg1 = 2.0 * std::cos(x * x), sud1 = 5.0 * std::cos(x * x);
  const double reg2 = 100.0 * std::cos(y * y), sud2 = 400.0 * std::cos(y * y);
  EXPECT_DOUBLE_EQ(u.Lambda1(0.0, x), reg1);
  EXPECT_DOUBLE_EQ(u.Lambda2(0.0, y), reg2);
  EXPECT_DOUBLE_EQ(u.Lambda1(2.999, x), reg1);
  EXPECT_DOUBLE_EQ(u.Lambda1(3.0, x), sud1);  // window starts inclusive
  EXPECT_DOUBLE_EQ(u.Lambda2(3.0, y), sud2);
  EXPECT_DOUBLE_EQ(u.Lambda1(3.5, x), sud1);
  EXPECT_DOUBLE_EQ(u.Lambda1(3.999, x), sud1);
  EXPECT_DOUBLE_EQ(u.Lambda1(4.0, x), reg1);  // and ends exclusive
  EXPECT_DOUBLE_EQ(u.Lambda2(4.0, y), reg2);
  EXPECT_DOUBLE_EQ(u.Lambda1(5.999, x), reg1);
  EXPECT_DOUBLE_EQ(u.Lambda1(6.0, x), reg1 + 0.3);  // offset from its start on
  EXPECT_DOUBLE_EQ(u.Lambda2(6.0, y), reg2 - 50.0);
  EXPECT_DOUBLE_EQ(u.Lambda1(1000.0, x), reg1 + 0.3);
  // The dependence on the state is cos(x^2).
  EXPECT_DOUBLE_EQ(u.Lambda1(0.0, 0.0), 2.0);
  EXPECT_DOUBLE_EQ(u.Lambda1(0.0, std::sqrt(std::numbers::pi)), -2.0);
  // A sudden window that overlaps the offset adds both.
  u.sudden_start_s = 10.0;
  EXPECT_DOUBLE_EQ(u.Lambda1(10.5, x), sud1 + 0.3);
  // The default is no uncertainty at all.
  const CompoundUncertainty none;
  for (double t : {0.0, 1.0, 1e6}) {
    EXPECT_EQ(none.Lambda1(t, 17.0), 0.0);
    EXPECT_EQ(none.Lambda2(t, 260.0), 0.0);
  }
}

// ---------------------------------------------------------------------------------------------
// Plant
// ---------------------------------------------------------------------------------------------

struct RestCase {
  Pose pose;
  double tol;      ///< depth (m), pose rates and winch speeds
  double att_tol;  ///< heel and trim change, rad
};

void ExpectStaysAtRest(const RestCase& rc) {
  const config::Params p;
  const Plant plant(p);
  PlantState x = plant.Equilibrium(rc.pose);
  const PlantState x0 = x;
  const PlantInput in = plant.HoldingInput(x);
  const double dt = 0.001;
  for (int k = 0; k < 60000; ++k) {
    ASSERT_EQ(plant.Step(in, x, k * dt, dt), PlantStatus::kOk) << "step " << k;
  }
  const double att_tol = rc.att_tol;
  EXPECT_LT(std::abs(x.pose.depth_m - x0.pose.depth_m), rc.tol);
  EXPECT_LT(std::abs(x.pose.heel_rad - x0.pose.heel_rad), att_tol);
  EXPECT_LT(std::abs(x.pose.trim_rad - x0.pose.trim_rad), att_tol);
  EXPECT_LT(std::abs(x.rate.depth_m_s), rc.tol);
  EXPECT_LT(std::abs(x.rate.heel_rad_s), rc.tol);
  EXPECT_LT(std::abs(x.rate.trim_rad_s), rc.tol);
  for (std::size_t i = 0; i < kCables; ++i) {
    EXPECT_LT(std::abs(x.winch[i].speed_rad_s), rc.tol) << "winch " << i;
    EXPECT_LT(std::abs(x.winch[i].torque_n_m - x0.winch[i].torque_n_m), 1e-6 * std::abs(x0.winch[i].torque_n_m))
        << "winch " << i;
  }
}

TEST(Plant, EquilibriumAtZeroAttitudeStaysAtRest) { ExpectStaysAtRest({{20.0, 0.0, 0.0}, 1e-6, 1e-9}); }

TEST(Plant, EquilibriumHeeledAndTrimmedStaysAtRest) {
  ExpectStaysAtRest({{20.0, 3.0 * kRadPerDeg, 2.0 * kRadPerDeg}, 1e-5, 1e-5});
}

TEST(Plant, EquilibriumTensionsBalanceBuoyancy) {
  const config::Params p;
  const Plant plant(p);
  const PlantState x = plant.Equilibrium({20.0, 0.0, 0.0});
  const PlantTruth t = plant.Observe(x);
  double vertical = 0.0;
  for (std::size_t i = 0; i < kCables; ++i) {
    EXPECT_GT(t.tension_n[i], 0.0) << "cable " << i;
    const CableState c = Cable(plant.Geometry(), i, x.pose, PoseRate{});
    vertical += t.tension_n[i] * c.unit.z;
  }
  // At zero attitude every tension cable carries the same tension.
  for (std::size_t i = 1; i < kCorners; ++i)
    EXPECT_TRUE(RelNear(t.tension_n[i], t.tension_n[0], 1e-9)) << "cable " << i;
  EXPECT_TRUE(RelNear(vertical, p.platform.net_buoyancy_n, 1e-9));
  // The winches hold their own cable's load torque.
  for (std::size_t i = 0; i < kCables; ++i)
    EXPECT_TRUE(RelNear(x.winch[i].torque_n_m, plant.Winch().LoadTorque(t.tension_n[i]), 1e-9));
}

// Runs 60 s of a smooth valve input, held over each 1 ms interval at its midpoint value so
// that both step sizes see the same input and only the integration error differs.
PlantState RunSmoothInput(const Plant& plant, const PlantState& start, int substeps) {
  PlantState x = start;
  const PlantInput hold = plant.HoldingInput(start);
  const double interval = 0.001;
  const double dt = interval / substeps;
  PlantInput in;
  for (int k = 0; k < 60000; ++k) {
    const double tm = (k + 0.5) * interval;
    for (std::size_t i = 0; i < kCables; ++i) in.valve_v[i] = hold.valve_v[i] + 0.003 * std::sin(0.5 * tm);
    for (int s = 0; s < substeps; ++s) {
      const PlantStatus st = plant.Step(in, x, k * interval + s * dt, dt);
      if (st != PlantStatus::kOk) {
        ADD_FAILURE() << "step " << k << " status " << static_cast<int>(st);
        return x;
      }
    }
  }
  return x;
}

TEST(Plant, StepHalvingConverges) {
  const config::Params p;
  const Plant plant(p);
  const PlantState start = plant.Equilibrium({20.0, 1.0 * kRadPerDeg, -0.5 * kRadPerDeg});
  const PlantState a = RunSmoothInput(plant, start, 1);
  const PlantState b = RunSmoothInput(plant, start, 2);
  // The input did move the platform (the comparison is not trivially between rest states).
  EXPECT_GT(std::abs(a.pose.depth_m - start.pose.depth_m), 1e-3);

  // Max-norm of the difference, each group relative to its own scale.
  auto scale_of = [](std::initializer_list<double> v, double floor) {
    double s = floor;
    for (double d : v) s = std::max(s, std::abs(d));
    return s;
  };
  double worst = 0.0;
  auto track = [&](double va, double vb, double scale) { worst = std::max(worst, std::abs(va - vb) / scale); };
  const double depth_scale = scale_of({a.pose.depth_m}, 1.0);
  const double att_scale = scale_of({a.pose.heel_rad, a.pose.trim_rad}, 1e-3);
  const double rate_scale = scale_of({a.rate.depth_m_s}, 1e-3);
  const double att_rate_scale = scale_of({a.rate.heel_rad_s, a.rate.trim_rad_s}, 1e-5);
  double speed_scale = 1e-2, torque_scale = 1.0;
  for (const WinchState& w : a.winch) {
    speed_scale = std::max(speed_scale, std::abs(w.speed_rad_s));
    torque_scale = std::max(torque_scale, std::abs(w.torque_n_m));
  }
  track(a.pose.depth_m, b.pose.depth_m, depth_scale);
  track(a.pose.heel_rad, b.pose.heel_rad, att_scale);
  track(a.pose.trim_rad, b.pose.trim_rad, att_scale);
  track(a.rate.depth_m_s, b.rate.depth_m_s, rate_scale);
  track(a.rate.heel_rad_s, b.rate.heel_rad_s, att_rate_scale);
  track(a.rate.trim_rad_s, b.rate.trim_rad_s, att_rate_scale);
  for (std::size_t i = 0; i < kCables; ++i) {
    track(a.winch[i].speed_rad_s, b.winch[i].speed_rad_s, speed_scale);
    track(a.winch[i].torque_n_m, b.winch[i].torque_n_m, torque_scale);
  }
  EXPECT_LT(worst, 1e-6) << "depth " << a.pose.depth_m << " vs " << b.pose.depth_m;
}

TEST(Plant, NonFiniteValveIsRejectedAndTreatedAsClosed) {
  const config::Params p;
  const Plant plant(p);
  const PlantState start = plant.Equilibrium({20.0, 0.0, 0.0});
  for (double bad : {kNaN, kInf, -kInf}) {
    PlantInput in = plant.HoldingInput(start);
    in.valve_v[3] = bad;
    PlantState x = start;
    EXPECT_EQ(plant.Step(in, x, 0.0, 0.001), PlantStatus::kRejectedInput);
    EXPECT_TRUE(std::isfinite(x.pose.depth_m) && std::isfinite(x.pose.heel_rad) && std::isfinite(x.pose.trim_rad) &&
                std::isfinite(x.rate.depth_m_s) && std::isfinite(x.rate.heel_rad_s) &&
                std::isfinite(x.rate.trim_rad_s));
    for (const WinchState& w : x.winch)
      EXPECT_TRUE(std::isfinite(w.angle_rad) && std::isfinite(w.speed_rad_s) && std::isfinite(w.torque_n_m));
    // The documented treatment: the step ran with that valve closed.
    PlantInput closed = in;
    closed.valve_v[3] = 0.0;
    PlantState y = start;
    EXPECT_EQ(plant.Step(closed, y, 0.0, 0.001), PlantStatus::kOk);
    EXPECT_EQ(x.winch[3].torque_n_m, y.winch[3].torque_n_m);
    EXPECT_EQ(x.pose.depth_m, y.pose.depth_m);
  }
}

TEST(Plant, PayingOutMakesCableSlackNeverNegative) {
  const config::Params p;
  const Plant plant(p);
  PlantState x = plant.Equilibrium({20.0, 0.0, 0.0});
  PlantInput in = plant.HoldingInput(x);
  in.valve_v[0] -= 0.02;  // winch T1 pays out at ~34 rad/s (~3 m/min)
  const double dt = 0.001;
  bool went_slack = false;
  double min_tension = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 40000; ++k) {
    ASSERT_NE(plant.Step(in, x, k * dt, dt), PlantStatus::kDiverged) << "step " << k;
    if (k % 10 == 0) {
      const PlantTruth t = plant.Observe(x);
      for (double f : t.tension_n) min_tension = std::min(min_tension, f);
      if (t.tension_n[0] == 0.0) went_slack = true;
    }
  }
  const PlantTruth t = plant.Observe(x);
  EXPECT_TRUE(went_slack);
  EXPECT_EQ(t.tension_n[0], 0.0);
  EXPECT_GT(t.paid_out_m[0], t.length_m[0]);
  EXPECT_GE(min_tension, 0.0);

  // Statically: far more cable paid out than the geometric length is slack, not negative.
  PlantState y = plant.Equilibrium({20.0, 0.0, 0.0});
  y.winch[5].angle_rad = -WinchAngleChange(10.0, p.winch.drum_radius_m, p.winch.reduction_ratio);
  y.winch[5].speed_rad_s = -30.0;
  const PlantTruth ty = plant.Observe(y);
  EXPECT_EQ(ty.tension_n[5], 0.0);
  EXPECT_NEAR(ty.paid_out_m[5] - plant.Observe(plant.Equilibrium({20.0, 0.0, 0.0})).paid_out_m[5], 10.0, 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Sensors
// ---------------------------------------------------------------------------------------------

PlantState StateAt(const Plant& plant, const Pose& pose) {
  PlantState x = plant.Equilibrium({20.0, 0.0, 0.0});
  x.pose = pose;
  for (std::size_t i = 0; i < kCables; ++i) x.winch[i].speed_rad_s = 0.37 * static_cast<double>(i) - 1.1;
  return x;
}

bool IsMultiple(double v, double res) {
  const double q = v / res;
  return std::abs(q - std::round(q)) < 1e-6;
}

// The ideal world's sensors: noiseless, sampled fresh every time.
config::Params IdealWorld() { return config::PlantParams(config::Params{}, config::WorldSpec::Ideal()); }

TEST(Sensors, QuantisedToResolution) {
  const config::Params p = IdealWorld();
  const Plant plant(p);
  Sensors sensors(p.sensors, 7);
  EXPECT_NEAR(p.sensors.depth_resolution_m, 0.01, 1e-15);
  EXPECT_NEAR(p.sensors.inclinometer_resolution_rad, 0.01 * kRadPerDeg, 1e-9);
  const Pose poses[] = {
      {20.123456, 0.0123456, -0.00654321}, {37.777, -2.345 * kRadPerDeg, 1.234 * kRadPerDeg}, {0.5, 0.0, 0.0}};
  for (const Pose& pose : poses) {
    const PlantState x = StateAt(plant, pose);
    const SensorReadings r = sensors.Sample(plant, x, 0.0);
    EXPECT_EQ(r.out_of_range, 0u);
    for (std::size_t i = 0; i < kCorners; ++i) {
      const double truth = PointDepth(pose, plant.Geometry().depth_meter_body[i]);
      EXPECT_TRUE(IsMultiple(r.depth_m[i], 0.01)) << r.depth_m[i];
      EXPECT_LE(std::abs(r.depth_m[i] - truth), 0.005 + 1e-12) << "meter " << i;
    }
    const double res = p.sensors.inclinometer_resolution_rad;
    EXPECT_TRUE(IsMultiple(r.heel_rad, res)) << r.heel_rad;
    EXPECT_TRUE(IsMultiple(r.trim_rad, res)) << r.trim_rad;
    EXPECT_LE(std::abs(r.heel_rad - pose.heel_rad), 0.5 * res + 1e-15);
    EXPECT_LE(std::abs(r.trim_rad - pose.trim_rad), 0.5 * res + 1e-15);
  }
}

TEST(Sensors, ZeroNoiseGivesExactQuantisedTruth) {
  const config::Params p = IdealWorld();
  ASSERT_EQ(p.sensors.depth_noise_std_m, 0.0);
  ASSERT_EQ(p.sensors.depth_sample_period_s, 0.0);
  const Plant plant(p);
  Sensors sensors(p.sensors, 123);
  const Pose pose{25.4321, 1.2345 * kRadPerDeg, -0.4321 * kRadPerDeg};
  const PlantState x = StateAt(plant, pose);
  for (int rep = 0; rep < 3; ++rep) {
    const SensorReadings r = sensors.Sample(plant, x, 0.0);
    for (std::size_t i = 0; i < kCorners; ++i) {
      const double truth = PointDepth(pose, plant.Geometry().depth_meter_body[i]);
      EXPECT_DOUBLE_EQ(r.depth_m[i], std::round(truth / 0.01) * 0.01);
    }
    const double res = p.sensors.inclinometer_resolution_rad;
    EXPECT_DOUBLE_EQ(r.heel_rad, std::round(pose.heel_rad / res) * res);
    EXPECT_DOUBLE_EQ(r.trim_rad, std::round(pose.trim_rad / res) * res);
    for (std::size_t i = 0; i < kCables; ++i) {
      EXPECT_EQ(r.speed_rad_s[i], x.winch[i].speed_rad_s);
      EXPECT_DOUBLE_EQ(r.load_pressure_pa[i], x.winch[i].torque_n_m / plant.Winch().Displacement());
    }
  }
}

TEST(Sensors, ClippingSetsOutOfRangeBits) {
  const config::Params p = IdealWorld();
  const Plant plant(p);
  Sensors sensors(p.sensors, 1);
  {
    const SensorReadings r = sensors.Sample(plant, StateAt(plant, {120.0, 0.0, 0.0}), 0.0);
    EXPECT_EQ(r.out_of_range, 0x0Fu);
    for (double d : r.depth_m) EXPECT_DOUBLE_EQ(d, p.sensors.depth_range_max_m);
  }
  {
    const SensorReadings r = sensors.Sample(plant, StateAt(plant, {-1.0, 0.0, 0.0}), 0.0);
    EXPECT_EQ(r.out_of_range, 0x0Fu);
    for (double d : r.depth_m) EXPECT_DOUBLE_EQ(d, 0.0);
  }
  {
    // Heeled 3 deg at 99.8 m: only the starboard meters (y > 0) pass 100 m.
    const Pose pose{99.8, 3.0 * kRadPerDeg, 0.0};
    const SensorReadings r = sensors.Sample(plant, StateAt(plant, pose), 0.0);
    std::uint32_t expected = 0;
    for (std::size_t i = 0; i < kCorners; ++i)
      if (plant.Geometry().depth_meter_body[i].y > 0.0) expected |= 1u << i;
    EXPECT_EQ(r.out_of_range, expected);
  }
  {
    const SensorReadings r = sensors.Sample(plant, StateAt(plant, {20.0, 15.0 * kRadPerDeg, 0.0}), 0.0);
    EXPECT_EQ(r.out_of_range, 1u << 4);
    EXPECT_NEAR(r.heel_rad, p.sensors.inclinometer_range_rad, p.sensors.inclinometer_resolution_rad);
    EXPECT_LE(r.heel_rad, p.sensors.inclinometer_range_rad + 0.5 * p.sensors.inclinometer_resolution_rad);
  }
  {
    const SensorReadings r = sensors.Sample(plant, StateAt(plant, {20.0, 0.0, -12.0 * kRadPerDeg}), 0.0);
    EXPECT_EQ(r.out_of_range & (1u << 4), 1u << 4);
    EXPECT_NEAR(r.trim_rad, -p.sensors.inclinometer_range_rad, p.sensors.inclinometer_resolution_rad);
  }
  {
    // Just inside the range: nothing clipped.
    const SensorReadings r = sensors.Sample(plant, StateAt(plant, {20.0, 9.9 * kRadPerDeg, -9.9 * kRadPerDeg}), 0.0);
    EXPECT_EQ(r.out_of_range & (1u << 4), 0u);
  }
}

bool SameReadings(const SensorReadings& a, const SensorReadings& b) {
  return a.depth_m == b.depth_m && a.heel_rad == b.heel_rad && a.trim_rad == b.trim_rad &&
         a.speed_rad_s == b.speed_rad_s && a.load_pressure_pa == b.load_pressure_pa && a.out_of_range == b.out_of_range;
}

TEST(Sensors, NoiseIsSeeded) {
  config::Params p = IdealWorld();
  p.sensors.depth_noise_std_m = 0.02;
  p.sensors.inclinometer_noise_std_rad = 1e-3;
  p.sensors.speed_noise_std_rad_s = 0.1;
  p.sensors.pressure_noise_std_pa = 1e4;
  const Plant plant(p);
  const PlantState x = StateAt(plant, {30.0, 0.5 * kRadPerDeg, -0.3 * kRadPerDeg});
  Sensors a(p.sensors, 42), b(p.sensors, 42), c(p.sensors, 43);
  Sensors quiet(IdealWorld().sensors, 42);
  const SensorReadings truth = quiet.Sample(plant, x, 0.0);
  int differ_seed = 0, differ_truth = 0;
  for (int k = 0; k < 50; ++k) {
    const SensorReadings ra = a.Sample(plant, x, 0.005 * k);
    const SensorReadings rb = b.Sample(plant, x, 0.005 * k);
    const SensorReadings rc = c.Sample(plant, x, 0.005 * k);
    EXPECT_TRUE(SameReadings(ra, rb)) << "sample " << k;
    if (!SameReadings(ra, rc)) ++differ_seed;
    if (!SameReadings(ra, truth)) ++differ_truth;
    // Noise is added before quantisation: depths stay on the 0.01 m grid.
    for (double d : ra.depth_m) EXPECT_TRUE(IsMultiple(d, 0.01)) << d;
  }
  EXPECT_EQ(differ_seed, 50);
  EXPECT_EQ(differ_truth, 50);
}

TEST(Sensors, DefaultsAreTheLakesNoisyHeldSensors) {
  // The default parameters are the lake's: every sensor noisy, depth and attitude held between
  // their samples at 10 Hz and 20 Hz, speed and pressure fresh at every sample.
  const config::Params p;
  EXPECT_GT(p.sensors.depth_noise_std_m, 0.0);
  EXPECT_GT(p.sensors.speed_noise_std_rad_s, 0.0);
  const Plant plant(p);
  Sensors sensors(p.sensors, 5);
  const PlantState x = StateAt(plant, {30.0, 0.4 * kRadPerDeg, -0.2 * kRadPerDeg});
  const SensorReadings first = sensors.Sample(plant, x, 0.0);
  int depth_changes = 0, speed_changes = 0;
  SensorReadings last = first;
  for (int k = 1; k <= 40; ++k) {  // 200 ms at the 5 ms speed period
    const SensorReadings r = sensors.Sample(plant, x, 0.005 * k);
    if (r.depth_m != last.depth_m) ++depth_changes;
    if (r.speed_rad_s != last.speed_rad_s) ++speed_changes;
    if (k < 20) EXPECT_EQ(r.depth_m, first.depth_m) << "held until 100 ms, at " << 5 * k << " ms";
    last = r;
  }
  EXPECT_LE(depth_changes, 2) << "a new depth sample at 100 ms and 200 ms only";
  EXPECT_EQ(speed_changes, 40) << "the speed is sampled every time";
}

}  // namespace
}  // namespace hil::model

namespace hil::model {
namespace {

// Plant::Observe (the vectorised ComputeCables) and kinematics' Cable() compute (1) separately:
// they must agree on every cable's length, and the mooring angles must follow from Cable()'s e_z.
TEST(PlantObserve, AgreesWithCableKinematics) {
  const config::Params p;
  const Plant plant(p);
  PlantState x = plant.Equilibrium({30.0, 0.02, -0.015});
  x.rate = {0.01, 0.001, -0.002};
  const PlantTruth o = plant.Observe(x);
  for (std::size_t i = 0; i < kCables; ++i) {
    const CableState c = Cable(plant.Geometry(), i, x.pose, x.rate);
    EXPECT_NEAR(o.length_m[i], c.length_m, 1e-9 * c.length_m) << "cable " << i;
    if (i >= kCorners) {
      EXPECT_NEAR(o.mooring_sigma_rad[i - kCorners], std::acos(std::abs(c.unit.z)), 1e-12) << "cable " << i;
    }
  }
}

}  // namespace
}  // namespace hil::model
