#include "rig/scenario/closed_loop.hpp"

#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

#include "interfaces/platform/winch_units.hpp"

namespace hil::rig {
namespace {
std::int64_t Every(double period, double dt, const char* name) {
  const double r = period / dt;
  const auto n = static_cast<std::int64_t>(std::llround(r));
  if (n < 1 || std::abs(r - static_cast<double>(n)) > 1e-9 * r)
    throw std::invalid_argument(std::string("rates.") + name + " must be a multiple of rates.plant_step_s");
  return n;
}
}  // namespace

ClosedLoop::ClosedLoop(const config::Params& p, const ClosedLoopOptions& o)
    : p_(p),
      o_(o),
      plant_p_(config::PlantParams(p, o.world)),
      plant_(plant_p_, model::ValveModel::kNonlinear, o.plant, model::World(plant_p_.world, p.platform, o.seed)),
      sensors_(plant_p_.sensors, o.seed),
      diving_(p.planner, p.geometry, p.sync, p.winch),
      speed_(p, o.controller),
      dt_(p.rates.plant_step_s),
      planner_every_(Every(p.rates.planner_period_s, p.rates.plant_step_s, "planner_period_s")),
      sync_every_(Every(p.rates.sync_period_s, p.rates.plant_step_s, "sync_period_s")),
      speed_every_(Every(p.rates.speed_period_s, p.rates.plant_step_s, "speed_period_s")) {
  snap_.plant = plant_.Equilibrium(o.initial_pose);
  input_ = plant_.HoldingInput(snap_.plant);
  for (auto& s : speed_state_) s = speed_.InitialState();
  snap_.sensors = sensors_.Sample(plant_, snap_.plant, 0.0);
  planner_state_.start_depth_m = model::Sensors::PlatformDepth(snap_.sensors);
}

void ClosedLoop::StartMission(const control::DiveMission& m) {
  control::DivePlanner& planner = diving_.planner();
  planner_state_ = planner.Start(m, model::Sensors::PlatformDepth(snap_.sensors), Time());
  // Layer 1's view at the start, so a snapshot taken before the next step shows the plan.
  const model::SensorReadings& s = snap_.sensors;
  control::PlannerState probe = planner_state_;
  snap_.planner = planner.Step({s.depth_m, s.heel_rad, s.trim_rad}, probe, Time());
  diving_.SetPlan(snap_.planner);
}

bool ClosedLoop::Step() {
  const double t = Time();
  const auto& wp = p_.winch;
  const bool speed_due = speed_phase_ == 0;
  if (speed_due) snap_.sensors = sensors_.Sample(plant_, snap_.plant, t);
  const model::SensorReadings& s = snap_.sensors;
  if (planner_phase_ == 0) {
    const control::AttitudeEvents ev = diving_.StepPlanner({s.depth_m, s.heel_rad, s.trim_rad}, planner_state_, t);
    attitude_alarms_ += static_cast<std::uint64_t>(ev.entered_unsafe) + static_cast<std::uint64_t>(ev.entered_beyond);
    snap_.planner = diving_.plan();
    if (!o_.sync) snap_.instruction_m_per_min = diving_.PlanInstructions();
  }
  if (sync_phase_ == 0) {
    const control::TensionEvents te =
        diving_.StepLoads(s.load_pressure_pa, p_.cable.mooring_tension_ratio, static_cast<double>(sync_every_) * dt_);
    tension_alarms_ += static_cast<std::uint64_t>(std::popcount(te.entered_high));
    if (!o_.sync) snap_.instruction_m_per_min = diving_.PlanInstructions();
  }
  if (o_.sync && sync_phase_ == 0) {
    control::WinchInstructions measured;
    for (std::size_t i = 0; i < 8; ++i) measured[i] = model::RadPerSecToMPerMin(s.speed_rad_s[i], wp);
    snap_.instruction_m_per_min = diving_.StepSync(measured);
  }
  if (speed_due) {
    const double h = static_cast<double>(speed_every_) * dt_;
    for (std::size_t i = 0; i < 8; ++i) {
      const control::WinchSpeedInput in{
          snap_.instruction_m_per_min[i], {s.speed_rad_s[i], s.load_pressure_pa[i]}, true};
      const control::WinchSpeedOutput out = speed_.Step(in, speed_state_[i], t, h);
      input_.valve_v[i] = out.valve_v;
      input_.brake[i] = !out.enabled;  // a drive that is not enabled brakes its winch
    }
    snap_.valve_v = input_.valve_v;
  }
  const model::PlantStatus st = plant_.Step(input_, snap_.plant, t, dt_);
  ++k_;
  // The layers' phases, counted rather than taken modulo (a 64-bit division each step).
  if (++planner_phase_ == planner_every_) planner_phase_ = 0;
  if (++sync_phase_ == sync_every_) sync_phase_ = 0;
  if (++speed_phase_ == speed_every_) speed_phase_ = 0;
  snap_.t_s = Time();
  return st != model::PlantStatus::kDiverged;
}

}  // namespace hil::rig
