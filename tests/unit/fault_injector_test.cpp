// Unit tests of sim::FaultInjector (simulator/faults): each fault kind does to the sensors, the
// drives' outputs and the plant what docs/scenarios.md says, begins and ends at its times, and
// the seeded ones repeat with the seed.
#include "simulator/faults/fault_injector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "config/params_loader.hpp"
#include "simulator/model/world.hpp"

namespace hil::sim {
namespace {

using config::FaultKind;
using config::FaultSignal;
using config::FaultSpec;

constexpr double kDeg = std::numbers::pi / 180.0;

FaultSpec Sensor(FaultKind k, FaultSignal sig, int index, double start, double end = config::kUntilTheEnd) {
  FaultSpec f;
  f.kind = k;
  f.signal = sig;
  f.index = index;
  f.target = "x";
  f.start_s = start;
  f.end_s = end;
  return f;
}

FaultSpec Winch(FaultKind k, int winch, double start, double end = config::kUntilTheEnd) {
  FaultSpec f;
  f.kind = k;
  f.index = winch;
  f.target = "T";
  f.start_s = start;
  f.end_s = end;
  return f;
}

model::SensorReadings Readings() {
  model::SensorReadings r;
  r.depth_m = {20.0, 20.1, 20.2, 20.3};
  r.heel_rad = 0.01;
  r.trim_rad = -0.01;
  for (std::size_t i = 0; i < 8; ++i) {
    r.speed_rad_s[i] = 10.0 + static_cast<double>(i);
    r.load_pressure_pa[i] = 1.1e7;
  }
  return r;
}

class FaultInjectorTest : public ::testing::Test {
 protected:
  config::Params p_ = config::DefaultParams();
  model::Plant plant_{p_};
  model::PlantInput input_{};
  std::array<FaultTransition, FaultInjector::kMaxFaults> tr_{};
};

TEST_F(FaultInjectorTest, FaultsBeginAndEndAtTheirTimesOnce) {
  FaultSpec f = Sensor(FaultKind::kSensorBias, FaultSignal::kDepth, 1, 10.0, 20.0);
  f.value = 0.5;
  FaultInjector inj({f}, 1);
  EXPECT_EQ(inj.Advance(9.995, plant_, input_, tr_), 0u);
  EXPECT_FALSE(inj.Active(0));
  ASSERT_EQ(inj.Advance(10.0, plant_, input_, tr_), 1u);
  EXPECT_TRUE(tr_[0].active);
  EXPECT_EQ(tr_[0].t_s, 10.0);
  EXPECT_EQ(inj.Advance(15.0, plant_, input_, tr_), 0u);
  ASSERT_EQ(inj.Advance(20.0, plant_, input_, tr_), 1u);
  EXPECT_FALSE(tr_[0].active);
  EXPECT_EQ(tr_[0].t_s, 20.0);
  EXPECT_EQ(inj.Advance(30.0, plant_, input_, tr_), 0u);
  EXPECT_FALSE(inj.AnyActive());
}

TEST_F(FaultInjectorTest, SensorFaultsFalsifyTheirSignalOnly) {
  FaultSpec bias = Sensor(FaultKind::kSensorBias, FaultSignal::kDepth, 1, 0.0);
  bias.value = 0.2;
  FaultSpec drift = Sensor(FaultKind::kSensorDrift, FaultSignal::kHeel, -1, 0.0);
  drift.rate = 0.5;  // deg/s in the plan
  FaultSpec gain = Sensor(FaultKind::kSensorGain, FaultSignal::kSpeed, 2, 0.0);
  gain.factor = 0.5;
  FaultSpec stuck = Sensor(FaultKind::kSensorStuck, FaultSignal::kPressure, 4, 0.0);
  stuck.value = 2e6;
  FaultSpec stuck_trim = Sensor(FaultKind::kSensorStuck, FaultSignal::kTrim, -1, 0.0);
  stuck_trim.value = 1.5;
  FaultInjector inj({bias, drift, gain, stuck, stuck_trim}, 1);
  inj.Advance(0.0, plant_, input_, tr_);
  model::SensorReadings r = Readings();
  EXPECT_TRUE(inj.ApplyToSensors(r, 2.0));
  const model::SensorReadings clean = Readings();
  EXPECT_DOUBLE_EQ(r.depth_m[1], 20.3);
  EXPECT_EQ(r.depth_m[0], clean.depth_m[0]);
  EXPECT_EQ(r.depth_m[2], clean.depth_m[2]);
  EXPECT_NEAR(r.heel_rad, 0.01 + 1.0 * kDeg, 1e-12);  // 0.5 deg/s for 2 s
  EXPECT_NEAR(r.trim_rad, 1.5 * kDeg, 1e-12);
  EXPECT_EQ(r.speed_rad_s[2], 6.0);
  EXPECT_EQ(r.speed_rad_s[1], clean.speed_rad_s[1]);
  EXPECT_EQ(r.load_pressure_pa[4], 2e6);
  EXPECT_EQ(r.load_pressure_pa[3], clean.load_pressure_pa[3]);
}

TEST_F(FaultInjectorTest, AFrozenSensorRepeatsItsReadingAtTheStart) {
  FaultInjector inj({Sensor(FaultKind::kSensorFrozen, FaultSignal::kDepth, 0, 5.0)}, 1);
  inj.Advance(5.0, plant_, input_, tr_);
  model::SensorReadings r = Readings();
  inj.ApplyToSensors(r, 5.0);
  EXPECT_EQ(r.depth_m[0], 20.0);
  r = Readings();
  r.depth_m[0] = 23.0;  // the platform moved on
  inj.ApplyToSensors(r, 9.0);
  EXPECT_EQ(r.depth_m[0], 20.0);
}

TEST_F(FaultInjectorTest, NoiseAndSpikesRepeatWithTheSeedAndDifferWithAnother) {
  FaultSpec noise = Sensor(FaultKind::kSensorNoise, FaultSignal::kDepth, 2, 0.0);
  noise.std_dev = 0.1;
  FaultSpec spikes = Sensor(FaultKind::kSensorSpikes, FaultSignal::kSpeed, 0, 0.0);
  spikes.amplitude = 5.0;
  spikes.rate_hz = 2.0;
  const auto run = [&](std::uint64_t seed) {
    FaultInjector inj({noise, spikes}, seed);
    inj.Advance(0.0, plant_, input_, tr_);
    std::vector<double> out;
    int n_spikes = 0;
    for (int k = 1; k <= 2000; ++k) {
      model::SensorReadings r = Readings();
      inj.ApplyToSensors(r, k * 0.005);
      out.push_back(r.depth_m[2]);
      if (r.speed_rad_s[0] != Readings().speed_rad_s[0]) ++n_spikes;
    }
    out.push_back(n_spikes);
    return out;
  };
  const std::vector<double> a = run(7), b = run(7), c = run(8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // 2 spikes/s over 10 s: about 20 (a Poisson count; 3 sigma is 13).
  EXPECT_GT(a.back(), 7);
  EXPECT_LT(a.back(), 33);
  double sum2 = 0.0;
  for (std::size_t i = 0; i + 1 < a.size(); ++i) sum2 += (a[i] - 20.2) * (a[i] - 20.2);
  EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(a.size() - 1)), 0.1, 0.01);
}

TEST_F(FaultInjectorTest, ADropoutGivesNoSampleWhileItLasts) {
  FaultInjector inj({Sensor(FaultKind::kSensorDropout, FaultSignal::kSensorReadings, -1, 1.0, 2.0)}, 1);
  model::SensorReadings r = Readings();
  inj.Advance(0.5, plant_, input_, tr_);
  EXPECT_TRUE(inj.ApplyToSensors(r, 0.5));
  inj.Advance(1.0, plant_, input_, tr_);
  EXPECT_FALSE(inj.ApplyToSensors(r, 1.0));
  inj.Advance(2.0, plant_, input_, tr_);
  EXPECT_TRUE(inj.ApplyToSensors(r, 2.0));
}

TEST_F(FaultInjectorTest, ValveAndBrakeFaultsOverrideTheDrivesOutputs) {
  FaultSpec stuck_at = Winch(FaultKind::kValveStuck, 1, 0.0);
  stuck_at.value = 4.0;
  stuck_at.has_value = true;
  FaultInjector inj({Winch(FaultKind::kValveStuck, 0, 0.0), stuck_at, Winch(FaultKind::kValveInverted, 2, 0.0),
                     Winch(FaultKind::kBrakeStuckOn, 3, 0.0), Winch(FaultKind::kBrakeFails, 4, 0.0)},
                    1);
  input_.valve_v = {1.5, 1.0, 2.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  inj.Advance(0.0, plant_, input_, tr_);  // winch 1's valve sticks where it is: 1.5 V
  model::PlantInput in{};
  in.valve_v = {-3.0, -3.0, 2.0, 0.5, 0.5, 0.5, 0.5, 0.5};
  in.brake[4] = true;
  inj.ApplyToInput(in);
  EXPECT_EQ(in.valve_v[0], 1.5);
  EXPECT_EQ(in.valve_v[1], 4.0);
  EXPECT_EQ(in.valve_v[2], -2.0);
  EXPECT_TRUE(in.brake[3]);
  EXPECT_FALSE(in.brake[4]);
  EXPECT_EQ(in.valve_v[5], 0.5);
  EXPECT_FALSE(in.brake[5]);
}

TEST_F(FaultInjectorTest, HydraulicFaultsChangeTheWinchAndEndWithTheFault) {
  FaultSpec gain = Winch(FaultKind::kValveGain, 2, 1.0, 2.0);
  gain.factor = 0.5;
  FaultSpec leak = Winch(FaultKind::kLeakage, 2, 1.0, 2.0);
  leak.factor = 4.0;
  FaultSpec supply = Winch(FaultKind::kSupplyPressure, 5, 1.0, 2.0);
  supply.factor = 0.8;
  const config::WinchParams before2 = plant_.Winch(2).Params(), before5 = plant_.Winch(5).Params();
  FaultInjector inj({gain, leak, supply}, 1);
  inj.Advance(1.0, plant_, input_, tr_);
  EXPECT_DOUBLE_EQ(plant_.Winch(2).Params().valve_gain_m_per_v, 0.5 * before2.valve_gain_m_per_v);
  EXPECT_DOUBLE_EQ(plant_.Winch(2).Params().leakage_m5_per_n_s, 4.0 * before2.leakage_m5_per_n_s);
  EXPECT_DOUBLE_EQ(plant_.Winch(5).Params().supply_pressure_pa, 0.8 * before5.supply_pressure_pa);
  EXPECT_EQ(plant_.Winch(3).Params().valve_gain_m_per_v, p_.winch.valve_gain_m_per_v);
  inj.Advance(2.0, plant_, input_, tr_);
  EXPECT_EQ(plant_.Winch(2).Params().valve_gain_m_per_v, before2.valve_gain_m_per_v);
  EXPECT_EQ(plant_.Winch(2).Params().leakage_m5_per_n_s, before2.leakage_m5_per_n_s);
  EXPECT_EQ(plant_.Winch(5).Params().supply_pressure_pa, before5.supply_pressure_pa);
}

TEST_F(FaultInjectorTest, ASnappedCableCarriesNoTension) {
  const model::PlantState x = plant_.Equilibrium({20.0, 0.0, 0.0});
  EXPECT_GT(plant_.Observe(x).tension_n[6], 1e4);
  FaultInjector inj({Winch(FaultKind::kCableSnap, 6, 3.0)}, 1);
  inj.Advance(3.0, plant_, input_, tr_);
  EXPECT_TRUE(plant_.CableSnapped(6));
  EXPECT_EQ(plant_.Observe(x).tension_n[6], 0.0);
  EXPECT_GT(plant_.Observe(x).tension_n[5], 1e4);
}

// A dragging anchor lengthens its cable at its rate while the fault acts, and stays where it
// dragged to: the cable slackens (less tension), the others keep theirs.
TEST_F(FaultInjectorTest, ADraggingAnchorLengthensItsCableAndStays) {
  const model::PlantState x = plant_.Equilibrium({20.0, 0.0, 0.0});
  const model::PlantTruth before = plant_.Observe(x);
  FaultSpec drag = Winch(FaultKind::kAnchorDrag, 5, 10.0);
  drag.end_s = 70.0;
  drag.rate = 0.5;  // m/min
  FaultInjector inj({drag}, 1);
  inj.Advance(40.0, plant_, input_, tr_);
  EXPECT_NEAR(plant_.Observe(x).paid_out_m[5] - before.paid_out_m[5], 0.25, 1e-9);
  inj.Advance(100.0, plant_, input_, tr_);
  const model::PlantTruth after = plant_.Observe(x);
  EXPECT_NEAR(after.paid_out_m[5] - before.paid_out_m[5], 0.5, 1e-9) << "60 s at 0.5 m/min, then it stays";
  EXPECT_LT(after.tension_n[5], before.tension_n[5]);
  EXPECT_EQ(after.tension_n[4], before.tension_n[4]);
}

TEST_F(FaultInjectorTest, ABuoyancyChangeMovesThePlatformAndAGustAddsCurrent) {
  model::PlantState x = plant_.Equilibrium({20.0, 0.0, 0.0});
  FaultSpec lighter;
  lighter.kind = FaultKind::kBuoyancyChange;
  lighter.value = 10.0;  // 10 % more net buoyancy: the platform rises (depth falls)
  lighter.start_s = 0.0;
  FaultSpec gust;
  gust.kind = FaultKind::kCurrentGust;
  gust.value = 0.5;
  gust.direction_deg = 90.0;
  gust.start_s = 0.0;
  gust.end_s = 1.0;
  FaultInjector inj({lighter, gust}, 1);
  EXPECT_EQ(plant_.Environment().Current(0.5).speed_m_s, 0.0);  // the ideal world: no current
  inj.Advance(0.0, plant_, input_, tr_);
  const model::CurrentSample c = plant_.Environment().Current(0.5);
  EXPECT_NEAR(c.speed_m_s, 0.5, 1e-12);
  EXPECT_NEAR(c.direction_rad, 90.0 * kDeg, 1e-12);
  // Against the same plant without the fault, the lighter platform stands higher (a step
  // response of the cables' spring never goes below its start).
  model::Plant nominal(p_);
  model::PlantState y = x;
  const model::PlantInput hold = plant_.HoldingInput(x);
  for (int k = 0; k < 500; ++k) {
    plant_.Step(hold, x, k * 1e-3, 1e-3);
    nominal.Step(hold, y, k * 1e-3, 1e-3);
  }
  EXPECT_LT(x.pose.depth_m, y.pose.depth_m - 1e-6);
  inj.Advance(1.0, plant_, input_, tr_);
  EXPECT_EQ(plant_.Environment().Current(1.5).speed_m_s, 0.0);
}

// A drifting or stuck sensor saturates at its range, as the device would, and says so.
TEST_F(FaultInjectorTest, AFaultySensorSaturatesAtItsRangeAndFlagsIt) {
  FaultSpec deep = Sensor(FaultKind::kSensorStuck, FaultSignal::kDepth, 3, 0.0);
  deep.value = 100.0;
  FaultSpec drift = Sensor(FaultKind::kSensorDrift, FaultSignal::kTrim, -1, 0.0);
  drift.rate = 1.0;  // deg/s: 20 deg after 20 s, past the inclinometer's 10
  FaultSpec shallow = Sensor(FaultKind::kSensorBias, FaultSignal::kDepth, 0, 0.0);
  shallow.value = -30.0;
  FaultInjector inj({deep, drift, shallow}, 1, p_.sensors);
  inj.Advance(0.0, plant_, input_, tr_);
  model::SensorReadings r = Readings();
  inj.ApplyToSensors(r, 20.0);
  EXPECT_EQ(r.depth_m[3], 100.0);  // at the range's end, not past it: not flagged
  EXPECT_EQ(r.depth_m[0], 0.0);
  EXPECT_NEAR(r.trim_rad, p_.sensors.inclinometer_range_rad, 1e-15);
  EXPECT_EQ(r.out_of_range, (1u << 0) | (1u << 4));
  EXPECT_EQ(r.depth_m[1], Readings().depth_m[1]);
}

TEST(FaultInjector, APlanOfMoreThanItsCapacityIsRefused) {
  EXPECT_THROW(FaultInjector(std::vector<FaultSpec>(FaultInjector::kMaxFaults + 1), 1), std::invalid_argument);
}

}  // namespace
}  // namespace hil::sim
