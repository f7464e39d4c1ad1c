#include "simulator/faults/fault_injector.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace hil::sim {
namespace {

using config::FaultKind;
using config::FaultSignal;

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

bool IsSensorFault(FaultKind k) { return k <= FaultKind::kSensorDropout; }

}  // namespace

FaultInjector::FaultInjector(const std::vector<config::FaultSpec>& plan, std::uint64_t seed,
                             const config::SensorParams& sensors)
    : plan_(plan),
      depth_max_m_(sensors.depth_range_max_m),
      incline_max_rad_(sensors.inclinometer_range_rad),
      active_(plan.size(), false),
      done_(plan.size(), false),
      frozen_(plan.size(), 0.0),
      stuck_valve_v_(plan.size(), 0.0),
      last_sample_t_(plan.size(), 0.0),
      frozen_taken_(plan.size(), false),
      // A stream of its own, apart from the sensors' and the world's (seeded from the same seed).
      rng_(seed ^ 0x9e3779b97f4a7c15ULL) {
  if (plan.size() > kMaxFaults) throw std::invalid_argument("a fault plan has at most 64 faults");
}

std::size_t FaultInjector::Advance(double t, model::Plant& plant, const model::PlantInput& last_input,
                                   std::array<FaultTransition, kMaxFaults>& out) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < plan_.size(); ++i) {
    const config::FaultSpec& f = plan_[i];
    if (config::IsNodeFault(f.kind)) continue;  // hil-rig acts on the node and says when
    const bool now = f.ActiveAt(t);
    if (now == active_[i] || (now && done_[i])) continue;
    active_[i] = now;
    if (!now) done_[i] = true;
    if (now) {
      frozen_taken_[i] = false;
      last_sample_t_[i] = t;
      if (f.kind == FaultKind::kValveStuck)
        stuck_valve_v_[i] = f.has_value ? f.value : last_input.valve_v.at(static_cast<std::size_t>(f.index));
    }
    out[n++] = {i, now, now ? f.start_s : f.end_s};
  }
  // A dragging anchor moves on with time: its lengthening so far, up to the fault's end (where
  // the anchor then stays).
  for (std::size_t i = 0; i < plan_.size(); ++i) {
    const config::FaultSpec& f = plan_[i];
    if (f.kind != FaultKind::kAnchorDrag || t < f.start_s) continue;
    const double moved_s = std::min(t, f.end_s) - f.start_s;
    plant.SetAnchorDrag(static_cast<std::size_t>(f.index), f.rate / 60.0 * moved_s);
  }
  if (n == 0) return 0;
  // The plant-side faults now acting, as a whole (faults on one thing never overlap).
  std::array<double, model::kCables> gain{}, leak{}, supply{};
  gain.fill(1.0);
  leak.fill(1.0);
  supply.fill(1.0);
  double buoyancy = 0.0, gust = 0.0, gust_dir = 0.0;
  for (std::size_t i = 0; i < plan_.size(); ++i) {
    const config::FaultSpec& f = plan_[i];
    const std::size_t w = static_cast<std::size_t>(std::max(f.index, 0));
    if (f.kind == FaultKind::kCableSnap && active_[i]) plant.SetCableSnapped(w, true);
    if (!active_[i]) continue;
    switch (f.kind) {
      case FaultKind::kValveGain:
        gain[w] = f.factor;
        break;
      case FaultKind::kLeakage:
        leak[w] = f.factor;
        break;
      case FaultKind::kSupplyPressure:
        supply[w] = f.factor;
        break;
      case FaultKind::kBuoyancyChange:
        buoyancy = f.value / 100.0;
        break;
      case FaultKind::kCurrentGust:
        gust = f.value;
        gust_dir = f.direction_deg * kRadPerDeg;
        break;
      default:
        break;
    }
  }
  for (std::size_t w = 0; w < model::kCables; ++w) plant.SetWinchFault(w, gain[w], leak[w], supply[w]);
  plant.SetBuoyancyChange(buoyancy);
  plant.SetCurrentGust(gust, gust_dir);
  return n;
}

void FaultInjector::ApplyToInput(model::PlantInput& in) const {
  for (std::size_t i = 0; i < plan_.size(); ++i) {
    if (!active_[i]) continue;
    const config::FaultSpec& f = plan_[i];
    const std::size_t w = static_cast<std::size_t>(std::max(f.index, 0));
    switch (f.kind) {
      case FaultKind::kValveStuck:
        in.valve_v[w] = stuck_valve_v_[i];
        break;
      case FaultKind::kValveInverted:
        in.valve_v[w] = -in.valve_v[w];
        break;
      case FaultKind::kBrakeStuckOn:
        in.brake[w] = true;
        break;
      case FaultKind::kBrakeFails:
        in.brake[w] = false;
        break;
      default:
        break;
    }
  }
}

bool FaultInjector::ApplyToSensors(model::SensorReadings& r, double t) {
  bool sample = true;
  for (std::size_t i = 0; i < plan_.size(); ++i) {
    if (!active_[i]) continue;
    const config::FaultSpec& f = plan_[i];
    if (!IsSensorFault(f.kind)) continue;
    const std::size_t k = static_cast<std::size_t>(std::max(f.index, 0));
    switch (f.signal) {
      case FaultSignal::kDepth:
        Apply(f, i, r.depth_m.at(k), t);
        break;
      case FaultSignal::kHeel:
        Apply(f, i, r.heel_rad, t);
        break;
      case FaultSignal::kTrim:
        Apply(f, i, r.trim_rad, t);
        break;
      case FaultSignal::kSpeed:
        Apply(f, i, r.speed_rad_s.at(k), t);
        break;
      case FaultSignal::kPressure:
        Apply(f, i, r.load_pressure_pa.at(k), t);
        break;
      case FaultSignal::kSensorReadings:
        sample = false;
        break;
      case FaultSignal::kNone:
        break;
    }
  }
  // A faulty sensor still gives a reading within its range (bits as model::Sensors sets them).
  for (std::size_t i = 0; i < r.depth_m.size(); ++i) {
    double& d = r.depth_m[i];
    if (d < 0.0 || d > depth_max_m_ || !std::isfinite(d)) {
      r.out_of_range |= 1u << i;
      d = std::isfinite(d) ? std::clamp(d, 0.0, depth_max_m_) : depth_max_m_;
    }
  }
  for (double* a : {&r.heel_rad, &r.trim_rad}) {
    if (std::abs(*a) > incline_max_rad_ || !std::isfinite(*a)) {
      r.out_of_range |= 1u << 4;
      *a = std::isfinite(*a) ? std::clamp(*a, -incline_max_rad_, incline_max_rad_) : incline_max_rad_;
    }
  }
  return sample;
}

void FaultInjector::Apply(const config::FaultSpec& f, std::size_t i, double& v, double t) {
  // The plan gives the inclinometer's faults in degrees.
  const double unit = (f.signal == FaultSignal::kHeel || f.signal == FaultSignal::kTrim) ? kRadPerDeg : 1.0;
  switch (f.kind) {
    case FaultKind::kSensorBias:
      v += f.value * unit;
      break;
    case FaultKind::kSensorDrift:
      v += f.rate * unit * (t - f.start_s);
      break;
    case FaultKind::kSensorGain:
      v *= f.factor;
      break;
    case FaultKind::kSensorNoise:
      v += f.std_dev * unit * normal_(rng_);
      break;
    case FaultKind::kSensorStuck:
      v = f.value * unit;
      break;
    case FaultKind::kSensorFrozen:
      if (!frozen_taken_[i]) {
        frozen_[i] = v;
        frozen_taken_[i] = true;
      }
      v = frozen_[i];
      break;
    case FaultKind::kSensorSpikes: {
      // A spike at each sample with the probability of one in the time since the last sample.
      const double p = std::min(1.0, f.rate_hz * std::max(0.0, t - last_sample_t_[i]));
      last_sample_t_[i] = t;
      if (uniform_(rng_) < p) v += f.amplitude * unit;
      break;
    }
    default:
      break;
  }
}

bool FaultInjector::AnyActive() const {
  return std::any_of(active_.begin(), active_.end(), [](bool a) { return a; });
}

}  // namespace hil::sim
