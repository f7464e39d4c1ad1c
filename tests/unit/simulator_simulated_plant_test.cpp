// simulator/node/simulated_plant: the plant with its sensors and brakes, stepped in simulated
// time with hand-made drive outputs.
#include "simulator/node/simulated_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "config/params_loader.hpp"
#include "config/scenario.hpp"

namespace hil::sim {
namespace {

using std::chrono::milliseconds;
using std::chrono::nanoseconds;

struct Inputs {
  config::Params p = config::DefaultParams();
  config::Scenario sc = config::LoadScenarioOrDefault("", config::DefaultCriteria(p));
};

DriveOutputs AllBraked() {
  DriveOutputs o;
  o.brake.fill(true);
  return o;
}

TEST(SimulatedPlant, StartsAtRestAtTheScenariosInitialDepth) {
  Inputs s;
  SimulatedPlant plant(s.p, s.sc);
  EXPECT_NEAR(plant.state().pose.depth_m, s.sc.initial_depth_m, 1e-9);
  const hil_GroundTruth g = plant.TruthMessage(milliseconds(0));
  EXPECT_NEAR(g.depth_m, s.sc.initial_depth_m, 1e-9);
  for (double v : g.winch_speed_m_per_min) EXPECT_EQ(v, 0.0);
  for (double tension : g.cable_tension_n) EXPECT_GT(tension, 0.0);
}

TEST(SimulatedPlant, BrakedWinchesHoldTheirDrums) {
  Inputs s;
  SimulatedPlant plant(s.p, s.sc);
  const nanoseconds dt = milliseconds(1);
  for (int k = 0; k < 500; ++k) ASSERT_FALSE(plant.Step(AllBraked(), k * dt, dt).has_value());
  for (const auto& w : plant.state().winch) EXPECT_EQ(w.speed_rad_s, 0.0);
  const hil_GroundTruth g = plant.TruthMessage(milliseconds(500));
  EXPECT_EQ(g.sample_time_ns, 500'000'000);
  for (double v : g.winch_speed_m_per_min) EXPECT_EQ(v, 0.0);
  EXPECT_NEAR(g.depth_m, s.sc.initial_depth_m, 0.05);
}

TEST(SimulatedPlant, AnOpenValveMovesItsWinch) {
  Inputs s;
  SimulatedPlant plant(s.p, s.sc);
  DriveOutputs o = AllBraked();
  o.brake[0] = false;
  o.valve_v[0] = 2.0;
  const nanoseconds dt = milliseconds(1);
  for (int k = 0; k < 200; ++k) ASSERT_FALSE(plant.Step(o, k * dt, dt).has_value());
  EXPECT_NE(plant.state().winch[0].speed_rad_s, 0.0);
  for (std::size_t i = 1; i < 8; ++i) EXPECT_EQ(plant.state().winch[i].speed_rad_s, 0.0) << "winch " << i + 1;
}

TEST(SimulatedPlant, SensorMessageCarriesTheLastSampleAtItsTime) {
  Inputs s;
  SimulatedPlant plant(s.p, s.sc);
  const model::SensorReadings& r = plant.SampleSensors(milliseconds(300));
  const hil_SensorReadings m = plant.SensorMessage(milliseconds(300));
  EXPECT_EQ(m.sample_time_ns, 300'000'000);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(m.depth_m[i], r.depth_m[i]);
  EXPECT_EQ(m.heel_rad, r.heel_rad);
  EXPECT_EQ(m.trim_rad, r.trim_rad);
  EXPECT_EQ(m.out_of_range_flags, r.out_of_range);
}

TEST(SimulatedPlant, TheSameScenarioGivesTheSameSamples) {
  Inputs s;
  SimulatedPlant a(s.p, s.sc), b(s.p, s.sc);
  for (int k = 0; k < 20; ++k) {
    const model::SensorReadings& ra = a.SampleSensors(k * milliseconds(5));
    const model::SensorReadings& rb = b.SampleSensors(k * milliseconds(5));
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(ra.depth_m[i], rb.depth_m[i]);
  }
}

TEST(SimulatedPlant, ADivergedStateIsACriticalAlarm) {
  Inputs s;
  SimulatedPlant plant(s.p, s.sc);
  DriveOutputs o;
  o.valve_v.fill(10.0);  // full valves over steps of 1000 s each: the integration overflows
  std::optional<AlarmEvent> a;
  for (int k = 0; k < 100 && !a; ++k) a = plant.Step(o, milliseconds(1500), std::chrono::seconds(1000));
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a->code, kAlarmPlantDiverged);
  EXPECT_EQ(a->severity, hil_SEVERITY_CRITICAL);
  EXPECT_EQ(a->text, "the plant diverged at t = 1.500 s");
}

}  // namespace
}  // namespace hil::sim
