// Step costs of the plant, the sensors and the three control layers, and the real-time factor
// of the in-process closed loop. Each benchmark steps the real library code on a state that
// evolves, so nothing is constant-folded away.
#include <benchmark/benchmark.h>

#include <array>
#include <cstddef>
#include <cstdint>

#include "config/params.hpp"
#include "controller/dive/dive_planner.hpp"
#include "controller/speed/arbfnn_bsmc.hpp"
#include "controller/speed/pid_speed.hpp"
#include "controller/speed/reference_filter.hpp"
#include "controller/sync/relative_coupling.hpp"
#include "rig/scenario/closed_loop.hpp"
#include "simulator/model/plant.hpp"
#include "simulator/model/sensors.hpp"

namespace {

using namespace hil;

// A short table of feedback perturbations, cycled so the inputs vary from call to call.
constexpr std::array<double, 8> kWobble{0.0, 0.013, -0.007, 0.021, -0.016, 0.004, -0.011, 0.009};

void BM_PlantStep(benchmark::State& state) {
  const config::Params p;
  const model::Plant plant(p);
  model::PlantState x = plant.Equilibrium({20.0, 0.5 * 3.14159265358979 / 180.0, 0.0});
  model::PlantInput in = plant.HoldingInput(x);
  for (double& u : in.valve_v) u += 1e-4;  // hauls in slowly: the state keeps changing
  const double dt = p.rates.plant_step_s;
  double t = 0.0;
  for (auto _ : state) {
    const model::PlantStatus st = plant.Step(in, x, t, dt);
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(x);
    t += dt;
  }
  state.counters["depth_m"] = x.pose.depth_m;
}
BENCHMARK(BM_PlantStep);

void BM_ArbfnnStep(benchmark::State& state) {
  const config::Params p;
  control::ArbfnnBsmc ctl(p.arbfnn, p.winch);
  control::ArbfnnState x = ctl.InitialState();
  const double h = p.rates.speed_period_s;
  std::size_t k = 0;
  double t = 0.0;
  for (auto _ : state) {
    const double w = kWobble[k++ % kWobble.size()];
    const control::ValveCommand c = ctl.Step({17.0, 0.1, 0.0}, {17.0 + w, 1.1e7 * (1.0 + w)}, x, t, h);
    benchmark::DoNotOptimize(c);
    t += h;
  }
}
BENCHMARK(BM_ArbfnnStep);

void BM_PidStep(benchmark::State& state) {
  const config::Params p;
  control::PidSpeed pid(p.pid, p.winch.valve_limit_v);
  control::PidState x;
  const double h = p.rates.speed_period_s;
  std::size_t k = 0;
  for (auto _ : state) {
    const double w = kWobble[k++ % kWobble.size()];
    const control::ValveCommand c = pid.Step({17.0, 0.0, 0.0}, {17.0 + w, 1.1e7}, x, h);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_PidStep);

void BM_ReferenceFilterStep(benchmark::State& state) {
  const config::Params p;
  control::ReferenceFilter f(p.speed_loop);
  control::ReferenceFilterState x;
  const double h = p.rates.speed_period_s;
  std::size_t k = 0;
  for (auto _ : state) {
    const control::SpeedReference r = f.Step(17.0 + kWobble[k++ % kWobble.size()], x, h);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_ReferenceFilterStep);

void BM_RelativeCouplingStep(benchmark::State& state) {
  const config::Params p;
  control::RelativeCoupling sync(p.sync.tension_gain, p.sync.min_speed_m_per_min);
  control::SyncInput in{{1.5, 1.5, 1.5, 1.5}, {1.5, 1.45, 1.52, 1.49}, 1.5};
  std::size_t k = 0;
  for (auto _ : state) {
    in.measured_m_per_min[k % 4] = 1.5 + kWobble[k % kWobble.size()];
    ++k;
    const control::SyncOutput o = sync.Step(in);
    benchmark::DoNotOptimize(o);
  }
}
BENCHMARK(BM_RelativeCouplingStep);

void BM_DivePlannerStep(benchmark::State& state) {
  const config::Params p;
  control::DivePlanner planner(p.planner, p.geometry);
  control::PlannerState x = planner.Start({40.0, 1.5}, 10.0, 0.0);
  // Heeled beyond the safety range, so that the attitude adjustment (31) runs too.
  control::PlannerInput in{{12.13, 11.87, 11.87, 12.13}, 0.03, 0.0};
  double t = 0.0;
  for (auto _ : state) {
    const control::PlannerOutput o = planner.Step(in, x, t);
    benchmark::DoNotOptimize(o);
    t += p.rates.planner_period_s;
    if (t > 1000.0) t = 0.0;
  }
}
BENCHMARK(BM_DivePlannerStep);

void BM_SensorsSample(benchmark::State& state) {
  config::Params p;
  p.sensors.depth_noise_std_m = 0.005;  // with noise: the generator's cost is included
  p.sensors.inclinometer_noise_std_rad = 1e-4;
  p.sensors.speed_noise_std_rad_s = 0.01;
  p.sensors.pressure_noise_std_pa = 1e3;
  const model::Plant plant(p);
  model::Sensors sensors(p.sensors, 1);
  const model::PlantState x = plant.Equilibrium({20.0, 0.01, -0.005});
  double t = 0.0;
  for (auto _ : state) {
    const model::SensorReadings r = sensors.Sample(plant, x, t);
    t += p.rates.speed_period_s;
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_SensorsSample);

// 1000 plant steps of 1 ms = 1 s simulated per iteration.
void BM_ClosedLoopSimSecond(benchmark::State& state) {
  const config::Params p;
  rig::ClosedLoop loop(p, rig::ClosedLoopOptions{});
  loop.StartMission({40.0, 1.5});
  for (int k = 0; k < 1000; ++k) loop.Step();  // past the start-up transient
  const int steps = static_cast<int>(1.0 / p.rates.plant_step_s + 0.5);
  bool ok = true;
  for (auto _ : state) {
    for (int k = 0; k < steps; ++k) ok = loop.Step() && ok;
    benchmark::DoNotOptimize(loop.Snapshot());
  }
  if (!ok) state.SkipWithError("the plant diverged");
  // Simulated seconds per wall second: 1 s per iteration, divided by the time per iteration.
  state.counters["real_time_factor"] = benchmark::Counter(static_cast<double>(steps) * p.rates.plant_step_s,
                                                          benchmark::Counter::kIsIterationInvariantRate);
  state.counters["sim_time_s"] = loop.Time();
}
BENCHMARK(BM_ClosedLoopSimSecond)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
