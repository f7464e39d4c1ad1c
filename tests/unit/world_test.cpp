// The world a plant lives in: config::WorldSpec and PlantParams (config/world.*), model::World
// (simulator/model/world.*), the plant's brakes, a scenario's `world` section, and what the
// in-process loop does at rest in the lake (the depth hold with the brakes).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "config/config_error.hpp"
#include "config/params.hpp"
#include "config/scenario.hpp"
#include "config/units.hpp"
#include "config/world.hpp"
#include "rig/scenario/closed_loop.hpp"
#include "simulator/model/plant.hpp"
#include "simulator/model/world.hpp"

namespace hil {
namespace {

TEST(WorldSpec, IdealZeroesEveryPartAndKeepsTheDepthAndAttitudeResolutions) {
  const config::Params p;
  const config::Params q = config::PlantParams(p, config::WorldSpec::Ideal());
  EXPECT_EQ(q.sensors.depth_noise_std_m, 0.0);
  EXPECT_EQ(q.sensors.inclinometer_noise_std_rad, 0.0);
  EXPECT_EQ(q.sensors.speed_noise_std_rad_s, 0.0);
  EXPECT_EQ(q.sensors.pressure_noise_std_pa, 0.0);
  EXPECT_EQ(q.sensors.speed_resolution_rad_s, 0.0);
  EXPECT_EQ(q.sensors.depth_sample_period_s, 0.0);
  EXPECT_EQ(q.world.current_speed_m_s, 0.0);
  EXPECT_EQ(q.world.cog_offset_x_m, 0.0);
  EXPECT_EQ(q.world.winch_spread_pct, 0.0);
  EXPECT_EQ(q.sensors.depth_resolution_m, p.sensors.depth_resolution_m);
  EXPECT_EQ(q.sensors.inclinometer_resolution_rad, p.sensors.inclinometer_resolution_rad);
  // The lake keeps everything; the noise scale multiplies every noise.
  config::WorldSpec w;
  w.noise_scale = 5.0;
  const config::Params r = config::PlantParams(p, w);
  EXPECT_DOUBLE_EQ(r.sensors.speed_noise_std_rad_s, 5.0 * p.sensors.speed_noise_std_rad_s);
  EXPECT_DOUBLE_EQ(r.sensors.depth_noise_std_m, 5.0 * p.sensors.depth_noise_std_m);
  EXPECT_EQ(r.world.cog_offset_x_m, p.world.cog_offset_x_m);
}

TEST(World, TheSameSeedGivesTheSameWorldAndAnotherSeedAnother) {
  const config::Params p;
  const model::World a(p.world, p.platform, 7), b(p.world, p.platform, 7), c(p.world, p.platform, 8);
  int differ = 0;
  for (std::size_t i = 0; i < model::kCables; ++i) {
    EXPECT_EQ(a.Winch(i).valve_gain, b.Winch(i).valve_gain);
    EXPECT_EQ(a.Winch(i).leakage, b.Winch(i).leakage);
    if (a.Winch(i).valve_gain != c.Winch(i).valve_gain) ++differ;
    // 3 % spread, clipped at 3 sigma.
    EXPECT_NEAR(a.Winch(i).valve_gain, 1.0, 0.09 + 1e-12);
  }
  EXPECT_EQ(differ, 8);
  for (double t : {0.0, 100.0, 1000.0}) {
    EXPECT_EQ(a.Current(t).speed_m_s, b.Current(t).speed_m_s);
    EXPECT_NE(a.Current(t).speed_m_s, c.Current(t).speed_m_s);
  }
}

TEST(World, TheCurrentStaysWithinItsAmplitudesAndVariesSlowly) {
  const config::Params p;
  const model::World w(p.world, p.platform, 3);
  const config::WorldParams& c = p.world;
  double lo = 1e9, hi = -1e9;
  for (double t = 0.0; t < 7200.0; t += 10.0) {
    const model::CurrentSample s = w.Current(t);
    lo = std::min(lo, s.speed_m_s);
    hi = std::max(hi, s.speed_m_s);
    EXPECT_LE(std::abs(s.direction_rad - c.current_direction_rad), c.current_direction_variation_rad + 1e-12);
    EXPECT_LE(std::abs(w.Current(t + 1.0).speed_m_s - s.speed_m_s), 1e-3) << "slow: less than 1 mm/s per s";
  }
  EXPECT_GE(lo, c.current_speed_m_s * (1.0 - c.current_speed_variation) - 1e-12);
  EXPECT_LE(hi, c.current_speed_m_s * (1.0 + c.current_speed_variation) + 1e-12);
  EXPECT_GT(hi - lo, 0.2 * c.current_speed_m_s * c.current_speed_variation) << "it does vary";
}

TEST(World, TheWeightsOffsetGivesItsMomentAndTheIdealWorldNone) {
  const config::Params p;
  config::WorldParams wp = p.world;
  wp.current_speed_m_s = 0.0;
  const model::World w(wp, p.platform, 1);
  const model::WorldLoad l = w.Load(0.0, {30.0, 0.0, 0.0}, model::Attitude::Of({30.0, 0.0, 0.0}));
  const double weight = p.platform.mass_kg * kStandardGravity;
  EXPECT_NEAR(l.heel_n_m, weight * wp.cog_offset_y_m, 1e-6 * weight);
  EXPECT_NEAR(l.trim_n_m, -weight * wp.cog_offset_x_m, 1e-6 * weight);
  EXPECT_EQ(l.heave_n, 0.0);
  const model::World ideal;
  const model::WorldLoad z = ideal.Load(100.0, {30.0, 0.01, 0.01}, model::Attitude::Of({30.0, 0.01, 0.01}));
  EXPECT_EQ(z.heel_n_m, 0.0);
  EXPECT_EQ(z.trim_n_m, 0.0);
  EXPECT_EQ(ideal.Winch(3).valve_gain, 1.0);
}

TEST(World, ThePlantInTheLakeStartsAtRestWithItsTensionsSpread) {
  const config::Params p;
  const model::World w(p.world, p.platform, 1);
  const model::Plant plant(p, model::ValveModel::kNonlinear, {}, w);
  model::PlantState x = plant.Equilibrium({30.0, 0.0, 0.0});
  const model::PlantTruth t0 = plant.Observe(x);
  double lo = 1e12, hi = 0.0;
  for (double f : t0.tension_n) lo = std::min(lo, f), hi = std::max(hi, f);
  EXPECT_GT(hi / lo, 1.05) << "the weight's offset loads the corners unevenly";
  model::PlantInput in;
  in.brake.fill(true);  // drums held: the platform stays where the equilibrium put it
  for (int k = 0; k < 2000; ++k) ASSERT_NE(plant.Step(in, x, k * 1e-3, 1e-3), model::PlantStatus::kDiverged);
  EXPECT_NEAR(x.pose.depth_m, 30.0, 1e-3);
  EXPECT_NEAR(x.pose.heel_rad, 0.0, 1e-4);
  EXPECT_NEAR(x.pose.trim_rad, 0.0, 1e-4);
}

TEST(Plant, BrakedWinchHoldsItsDrum) {
  const config::Params p;
  const model::Plant plant(p);
  model::PlantState x = plant.Equilibrium({30.0, 0.0, 0.0});
  x.winch[2].speed_rad_s = 1.0;  // moving when the brake comes on
  model::PlantInput in = plant.HoldingInput(x);
  in.valve_v[2] = 5.0;  // a valve command that would drive it: ignored while braked
  in.brake[2] = true;
  const double angle = x.winch[2].angle_rad;
  for (int k = 0; k < 500; ++k) ASSERT_EQ(plant.Step(in, x, k * 1e-3, 1e-3), model::PlantStatus::kOk);
  EXPECT_EQ(x.winch[2].speed_rad_s, 0.0);
  EXPECT_EQ(x.winch[2].angle_rad, angle);
  EXPECT_TRUE(x.braked[2]);
  EXPECT_FALSE(x.braked[0]);
  // Released: the held valve voltage kept the pressure, so the drum does not run away.
  in = plant.HoldingInput(x);
  for (int k = 0; k < 500; ++k) ASSERT_EQ(plant.Step(in, x, 0.5 + k * 1e-3, 1e-3), model::PlantStatus::kOk);
  EXPECT_LT(std::abs(x.winch[2].speed_rad_s), 0.5);
}

config::Scenario Parse(const std::string& body) {
  return config::ParseScenario(
      "name: w\nduration_s: 100\ninitial: {depth_m: 10}\n"
      "mission:\n  - {at_s: 0, command: start, target_depth_m: 40, speed_m_per_min: 1.5}\n" +
          body,
      "w.yaml", config::DefaultCriteria({}));
}

TEST(ScenarioWorld, LakeIdealAndAMappingOfParts) {
  EXPECT_FALSE(Parse("").world.ideal) << "the lake by default";
  EXPECT_EQ(Parse("").world.noise_scale, 1.0);
  EXPECT_FALSE(Parse("world: lake\n").world.ideal);
  const config::WorldSpec ideal = Parse("world: ideal\n").world;
  EXPECT_TRUE(ideal.ideal);
  EXPECT_FALSE(ideal.current);
  const config::WorldSpec m = Parse("world:\n  noise_scale: 5\n  current: false\n").world;
  EXPECT_FALSE(m.ideal);
  EXPECT_EQ(m.noise_scale, 5.0);
  EXPECT_FALSE(m.current);
  EXPECT_TRUE(m.asymmetry);
}

TEST(ScenarioWorld, BadWorldsAreRefusedWithTheKey) {
  const auto refused = [](const std::string& body, const std::string& key) {
    try {
      Parse(body);
      ADD_FAILURE() << "accepted: " << body;
    } catch (const config::ConfigError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
    }
  };
  refused("world: sea\n", "world");
  refused("world:\n  noise_scale: -1\n", "world.noise_scale");
  refused("world:\n  noise_scale: 1000\n", "world.noise_scale");
  refused("world:\n  current: maybe\n", "world.current");
  refused("world:\n  waves: true\n", "world.waves");
}

// Holding means holding: after arrival the platform stays within 0.1 m of its depth for ten
// minutes, in the lake (noise, current, asymmetry, spread), with the depth hold and the brakes.
TEST(ClosedLoopHold, AfterArrivalThePlatformStaysWithinATenthOfAMetreForTenMinutes) {
  for (rig::SpeedControllerKind law : {rig::SpeedControllerKind::kArbfnnBsmc, rig::SpeedControllerKind::kPid}) {
    const config::Params p;
    rig::ClosedLoopOptions o;
    o.controller = law;
    o.initial_pose = {39.0, 0.0, 0.0};
    rig::ClosedLoop loop(p, o);
    loop.StartMission({40.0, 1.5});
    // 1 m at 1.5 m/min: arrived within two minutes.
    while (loop.Planner().phase != control::DivePhase::kArrived && loop.Time() < 300.0) ASSERT_TRUE(loop.Step());
    ASSERT_EQ(loop.Planner().phase, control::DivePhase::kArrived);
    const double arrived = loop.Time();
    double worst = 0.0;
    bool braked = false;
    while (loop.Time() < arrived + 600.0) {
      ASSERT_TRUE(loop.Step());
      worst = std::max(worst, std::abs(loop.Snapshot().plant.pose.depth_m - 40.0));
      braked = braked || loop.Snapshot().plant.braked[0];
    }
    EXPECT_LT(worst, 0.1) << "law " << static_cast<int>(law);
    std::printf("law %d: largest depth error over the ten minutes after arrival %.4f m\n", static_cast<int>(law),
                worst);
    EXPECT_TRUE(braked) << "the brakes held it at some time";
  }
}

// A hold command in the middle of a dive: the profile decelerates to rest, and the platform then
// stays within 0.1 m of the depth it came to rest at for ten minutes.
TEST(ClosedLoopHold, OnAHoldCommandThePlatformStaysWithinATenthOfAMetreForTenMinutes) {
  const config::Params p;
  rig::ClosedLoopOptions o;
  rig::ClosedLoop loop(p, o);
  loop.StartMission({40.0, 1.5});
  while (loop.Time() < 300.0) ASSERT_TRUE(loop.Step());
  loop.Hold();
  while (loop.Time() < 420.0) ASSERT_TRUE(loop.Step());  // the stop's deceleration is over
  const double held = loop.Snapshot().planner.planned_depth_m;
  EXPECT_EQ(loop.Snapshot().planner.planned_speed_m_per_min, 0.0);
  double worst = 0.0;
  while (loop.Time() < 420.0 + 600.0) {
    ASSERT_TRUE(loop.Step());
    worst = std::max(worst, std::abs(loop.Snapshot().plant.pose.depth_m - held));
  }
  EXPECT_LT(worst, 0.1);
  EXPECT_GT(held, 15.0) << "it dived before the hold";
  std::printf("held at %.3f m: largest depth error over ten minutes %.4f m\n", held, worst);
}

}  // namespace
}  // namespace hil
