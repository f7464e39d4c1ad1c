#include "rig/scenario/closed_loop.hpp"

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
      plant_(p, model::ValveModel::kNonlinear),
      sensors_(p.sensors, o.seed),
      planner_(p.planner, p.geometry),
      sync_tension_(p.sync.tension_gain, p.sync.min_speed_m_per_min),
      sync_mooring_(p.sync.mooring_gain, p.sync.min_speed_m_per_min),
      arbfnn_(p.arbfnn, p.winch),
      pid_(p.pid, p.winch.valve_limit_v),
      filter_(p.speed_loop),
      dt_(p.rates.plant_step_s),
      planner_every_(Every(p.rates.planner_period_s, p.rates.plant_step_s, "planner_period_s")),
      sync_every_(Every(p.rates.sync_period_s, p.rates.plant_step_s, "sync_period_s")),
      speed_every_(Every(p.rates.speed_period_s, p.rates.plant_step_s, "speed_period_s")) {
  snap_.plant = plant_.Equilibrium(o.initial_pose);
  input_ = plant_.HoldingInput(snap_.plant);
  for (auto& s : arbfnn_state_) s = arbfnn_.InitialState();
  snap_.sensors = sensors_.Sample(plant_, snap_.plant);
  planner_state_.start_depth_m = model::Sensors::PlatformDepth(snap_.sensors);
}

void ClosedLoop::StartMission(const control::DiveMission& m) {
  planner_state_ = planner_.Start(m, model::Sensors::PlatformDepth(snap_.sensors), Time());
  // Layer 1's view at the start, so a snapshot taken before the next step shows the plan.
  const model::SensorReadings& s = snap_.sensors;
  control::PlannerState probe = planner_state_;
  snap_.planner = planner_.Step({s.depth_m, s.heel_rad, s.trim_rad}, probe, Time());
}

bool ClosedLoop::Step() {
  const double t = Time();
  const auto& wp = p_.winch;
  const bool speed_due = speed_phase_ == 0;
  if (speed_due) snap_.sensors = sensors_.Sample(plant_, snap_.plant);
  const model::SensorReadings& s = snap_.sensors;
  if (planner_phase_ == 0) {
    const control::PlannerInput in{s.depth_m, s.heel_rad, s.trim_rad};
    snap_.planner = planner_.Step(in, planner_state_, t);
    for (int i = 0; i < 4; ++i) {
      snap_.instruction_m_per_min[i] = snap_.planner.tension_m_per_min[i];
      snap_.instruction_m_per_min[4 + i] = snap_.planner.mooring_m_per_min[i];
    }
  }
  if (o_.sync && sync_phase_ == 0) {
    control::SyncInput ti, mi;
    for (int i = 0; i < 4; ++i) {
      ti.instruction_m_per_min[i] = snap_.planner.tension_m_per_min[i];
      ti.measured_m_per_min[i] = model::RadPerSecToMPerMin(s.speed_rad_s[i], wp);
      mi.instruction_m_per_min[i] = snap_.planner.mooring_m_per_min[i];
      mi.measured_m_per_min[i] = model::RadPerSecToMPerMin(s.speed_rad_s[4 + i], wp);
    }
    ti.criterion_m_per_min = snap_.planner.ideal_speed_m_per_min;
    mi.criterion_m_per_min = snap_.planner.mooring_ideal_m_per_min;
    const control::SyncOutput to = sync_tension_.Step(ti);
    const control::SyncOutput mo = sync_mooring_.Step(mi);
    for (int i = 0; i < 4; ++i) {
      snap_.instruction_m_per_min[i] = to.instruction_m_per_min[i];
      snap_.instruction_m_per_min[4 + i] = mo.instruction_m_per_min[i];
    }
  }
  if (speed_due) {
    const double h = static_cast<double>(speed_every_) * dt_;
    for (std::size_t i = 0; i < 8; ++i) {
      const double r = model::MPerMinToRadPerSec(snap_.instruction_m_per_min[i], wp);
      const control::SpeedReference ref = filter_.Step(r, filter_state_[i], h);
      const control::WinchFeedback fb{s.speed_rad_s[i], s.load_pressure_pa[i]};
      const control::ValveCommand cmd = o_.controller == SpeedControllerKind::kArbfnnBsmc
                                            ? arbfnn_.Step(ref, fb, arbfnn_state_[i], t, h)
                                            : pid_.Step(ref, fb, pid_state_[i], h);
      input_.valve_v[i] = cmd.valve_v;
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
