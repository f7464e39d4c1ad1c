#include "simulator/node/simulated_plant.hpp"

#include <cstdio>

#include "config/units.hpp"
#include "interfaces/platform/winch_units.hpp"
#include "interfaces/time/clock.hpp"

namespace hil::sim {
namespace {}  // namespace

SimulatedPlant::SimulatedPlant(const config::Params& p, const config::Scenario& sc)
    : winch_(p.winch),
      plant_p_(config::PlantParams(p, sc.world)),
      plant_(plant_p_, model::ValveModel::kNonlinear, sc.plant, model::World(plant_p_.world, p.platform, sc.seed)),
      sensors_(plant_p_.sensors, sc.seed),
      faults_(sc.faults, sc.seed, plant_p_.sensors) {
  x_ = plant_.Equilibrium({sc.initial_depth_m, sc.initial_heel_deg / kDegPerRad, sc.initial_trim_deg / kDegPerRad});
  for (const config::WinchUncertainty& u : sc.uncertainties) {
    model::CompoundUncertainty cu;
    cu.lambda1 = {u.lambda1.regular, u.lambda1.sudden, u.lambda1.offset};
    cu.lambda2 = {u.lambda2.regular, u.lambda2.sudden, u.lambda2.offset};
    cu.sudden_start_s = u.sudden_start_s;
    cu.sudden_duration_s = u.sudden_duration_s;
    cu.offset_start_s = u.offset_start_s;
    plant_.SetUncertainty(static_cast<std::size_t>(u.winch), cu);
  }
  sample_ = sensors_.Sample(plant_, x_, 0.0);
}

std::optional<AlarmEvent> SimulatedPlant::Step(const DriveOutputs& drives, std::chrono::nanoseconds t,
                                               std::chrono::nanoseconds dt) {
  const double t_s = time::ToSeconds(t);
  model::PlantInput in;
  in.valve_v = drives.valve_v;
  in.brake = drives.brake;
  faults_.ApplyToInput(in);
  last_input_ = in;
  const model::PlantStatus st = plant_.Step(in, x_, t_s, time::ToSeconds(dt));
  if (st != model::PlantStatus::kDiverged) return std::nullopt;
  char text[96];
  std::snprintf(text, sizeof(text), "the plant diverged at t = %.3f s", t_s);
  return AlarmEvent{hil_SEVERITY_CRITICAL, kAlarmPlantDiverged, std::chrono::nanoseconds(0), text};
}

std::size_t SimulatedPlant::AdvanceFaults(std::chrono::nanoseconds t) {
  return faults_.Advance(time::ToSeconds(t), plant_, last_input_, transitions_);
}

const model::SensorReadings& SimulatedPlant::SampleSensors(std::chrono::nanoseconds t) {
  sample_ = sensors_.Sample(plant_, x_, time::ToSeconds(t));
  sensors_dropped_ = !faults_.ApplyToSensors(sample_, time::ToSeconds(t));
  return sample_;
}

hil_SensorReadings SimulatedPlant::SensorMessage(std::chrono::nanoseconds sample_time) const {
  hil_SensorReadings s{};
  s.sample_time_ns = sample_time.count();
  for (int i = 0; i < 4; ++i) s.depth_m[i] = sample_.depth_m[static_cast<std::size_t>(i)];
  s.heel_rad = sample_.heel_rad;
  s.trim_rad = sample_.trim_rad;
  s.out_of_range_flags = sample_.out_of_range;
  return s;
}

hil_GroundTruth SimulatedPlant::TruthMessage(std::chrono::nanoseconds sample_time) const {
  const model::PlantTruth tr = plant_.Observe(x_);
  hil_GroundTruth g{};
  g.sample_time_ns = sample_time.count();
  g.depth_m = x_.pose.depth_m;
  g.heel_rad = x_.pose.heel_rad;
  g.trim_rad = x_.pose.trim_rad;
  g.depth_rate_m_per_s = x_.rate.depth_m_s;
  g.heel_rate_rad_per_s = x_.rate.heel_rad_s;
  g.trim_rate_rad_per_s = x_.rate.trim_rad_s;
  for (std::size_t i = 0; i < 8; ++i) {
    g.cable_tension_n[i] = tr.tension_n[i];
    g.cable_length_m[i] = tr.length_m[i];
    g.winch_speed_m_per_min[i] = model::RadPerSecToMPerMin(x_.winch[i].speed_rad_s, winch_);
    g.load_pressure_pa[i] = tr.load_pressure_pa[i];
  }
  return g;
}

}  // namespace hil::sim
