#include "simulator/model/sensors.hpp"

#include <algorithm>
#include <cmath>

namespace hil::model {

Sensors::Sensors(const config::SensorParams& p, std::uint64_t seed) : p_(p), rng_(seed) {}

double Sensors::Quantize(double v, double resolution) const {
  return resolution > 0.0 ? std::round(v / resolution) * resolution : v;
}

double Sensors::Noise(double std_dev) { return std_dev > 0.0 ? std_dev * normal_(rng_) : 0.0; }

SensorReadings Sensors::Sample(const Plant& plant, const PlantState& x, double t) {
  SensorReadings& r = held_;
  const CableGeometry& geo = plant.Geometry();
  const Attitude att = Attitude::Of(x.pose);
  // A small tolerance so that a period that is a multiple of the caller's step is not missed by
  // rounding (0.1 s as 20 steps of 5 ms).
  const auto due = [&](double next) { return !sampled_ || t >= next - 1e-9; };
  if (due(next_depth_s_)) {
    r.out_of_range &= ~0xFu;
    for (std::size_t i = 0; i < kCorners; ++i) {
      double d = PointDepth(x.pose, att, geo.depth_meter_body[i]) + Noise(p_.depth_noise_std_m);
      if (d < 0.0 || d > p_.depth_range_max_m) {
        r.out_of_range |= 1u << i;
        d = std::clamp(d, 0.0, p_.depth_range_max_m);
      }
      r.depth_m[i] = Quantize(d, p_.depth_resolution_m);
    }
    next_depth_s_ = (sampled_ ? next_depth_s_ : t) + p_.depth_sample_period_s;
    if (next_depth_s_ <= t) next_depth_s_ = t + p_.depth_sample_period_s;
  }
  if (due(next_incline_s_)) {
    r.out_of_range &= ~(1u << 4);
    auto incline = [&](double angle) {
      double a = angle + Noise(p_.inclinometer_noise_std_rad);
      if (std::abs(a) > p_.inclinometer_range_rad) {
        r.out_of_range |= 1u << 4;
        a = std::clamp(a, -p_.inclinometer_range_rad, p_.inclinometer_range_rad);
      }
      return Quantize(a, p_.inclinometer_resolution_rad);
    };
    r.heel_rad = incline(x.pose.heel_rad);
    r.trim_rad = incline(x.pose.trim_rad);
    next_incline_s_ = (sampled_ ? next_incline_s_ : t) + p_.inclinometer_sample_period_s;
    if (next_incline_s_ <= t) next_incline_s_ = t + p_.inclinometer_sample_period_s;
  }
  for (std::size_t i = 0; i < kCables; ++i) {
    const double dm = plant.Winch(i).Displacement();
    r.speed_rad_s[i] = Quantize(x.winch[i].speed_rad_s + Noise(p_.speed_noise_std_rad_s), p_.speed_resolution_rad_s);
    r.load_pressure_pa[i] =
        Quantize(x.winch[i].torque_n_m / dm + Noise(p_.pressure_noise_std_pa), p_.pressure_resolution_pa);
  }
  sampled_ = true;
  return r;
}

double Sensors::PlatformDepth(const SensorReadings& r) {
  return 0.25 * (r.depth_m[0] + r.depth_m[1] + r.depth_m[2] + r.depth_m[3]);
}

}  // namespace hil::model
