#include "simulator/model/world.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "config/units.hpp"

namespace hil::model {
namespace {
// The slow variation is a sum of sinusoids at the period T, T / phi and T / phi^2 (phi the
// golden ratio, so that the sum never repeats within a run) with these weights (sum 1: the
// amplitude never exceeds the configured one).
constexpr std::array<double, 3> kModeWeight{0.5, 0.3, 0.2};
constexpr double kGolden = std::numbers::phi;
// A spread factor is drawn from a normal distribution clipped at this many standard deviations.
constexpr double kSpreadClip = 3.0;
// Seeds the world's generator apart from the sensors' (same scenario seed, other stream).
constexpr std::uint64_t kWorldStream = 0x9E3779B97F4A7C15ull;

double Mode(const std::array<double, 3>& phase, double t, double period) {
  double v = 0.0, T = period;
  for (std::size_t k = 0; k < phase.size(); ++k) {
    v += kModeWeight[k] * std::sin(2.0 * std::numbers::pi * t / T + phase[k]);
    T /= kGolden;
  }
  return v;
}
}  // namespace

World::World(const config::WorldParams& p, const config::PlatformParams& platform, std::uint64_t seed)
    : p_(p),
      weight_n_(platform.mass_kg * kStandardGravity),
      side_area_m2_(platform.length_m * platform.height_m),
      end_area_m2_(platform.width_m * platform.height_m),
      plan_area_m2_(platform.length_m * platform.width_m),
      water_density_(platform.water_density_kg_m3),
      current_(p.current_speed_m_s > 0.0) {
  std::mt19937_64 rng(seed ^ kWorldStream);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * std::numbers::pi);
  const double sd = p.winch_spread_pct / 100.0;
  auto factor = [&] { return 1.0 + sd * std::clamp(normal(rng), -kSpreadClip, kSpreadClip); };
  for (WinchDeviation& w : winch_) {
    // Drawn in a fixed order whatever the spread, so that a spread of 0 gives factors of 1 and
    // the current's phases below stay those of the seed.
    w.valve_gain = factor();
    w.leakage = factor();
    w.friction = factor();
  }
  for (double& ph : speed_phase_) ph = phase(rng);
  for (double& ph : direction_phase_) ph = phase(rng);
}

CurrentSample World::Current(double t) const {
  CurrentSample c;
  if (current_) {
    const double v =
        p_.current_speed_m_s * (1.0 + p_.current_speed_variation * Mode(speed_phase_, t, p_.current_period_s));
    c = {std::max(0.0, v), p_.current_direction_rad +
                               p_.current_direction_variation_rad * Mode(direction_phase_, t, p_.current_period_s)};
  }
  if (gust_speed_m_s_ == 0.0) return c;
  // The vector sum of the slow current and the gust.
  const double x = c.speed_m_s * std::cos(c.direction_rad) + gust_speed_m_s_ * std::cos(gust_direction_rad_);
  const double y = c.speed_m_s * std::sin(c.direction_rad) + gust_speed_m_s_ * std::sin(gust_direction_rad_);
  return {std::hypot(x, y), std::atan2(y, x)};
}

WorldLoad World::Load(double t, const Pose& pose, const Attitude& att) const {
  WorldLoad out;
  const double ca = att.ca, sa = att.sa, cb = att.cb, sb = att.sb;
  // The weight at the centre of gravity (z positive down), the buoyancy at the centre: the
  // moment r x (0, 0, m g) of the rotated offset r = R (x_g, y_g, 0), on the heel and trim
  // axes as the cables' moments are taken (plant.cpp).
  const double rx = cb * p_.cog_offset_x_m + sb * sa * p_.cog_offset_y_m;
  const double ry = ca * p_.cog_offset_y_m;
  out.heel_n_m += ry * weight_n_ * cb;
  out.trim_n_m += -rx * weight_n_;
  if (current_ || gust_speed_m_s_ != 0.0) {
    const CurrentSample c = Current(t);
    const double q = 0.5 * water_density_ * c.speed_m_s * c.speed_m_s;
    const double cd = std::cos(c.direction_rad), sd = std::sin(c.direction_rad);
    // Drag on the projected side and end faces, along the current; the cables hold the
    // platform in place, so the drag acts as a couple of arm h about the fairleads' plane.
    const double drag = q * p_.current_drag_coefficient * (end_area_m2_ * std::abs(cd) + side_area_m2_ * std::abs(sd));
    const double h = p_.current_centre_height_m;
    out.heel_n_m += h * drag * sd * cb;
    out.trim_n_m += -h * drag * cd;
    // Lift of the flow on the hull tilted against it, upwards for a bow-up angle of attack.
    const double aoa = pose.trim_rad * cd + pose.heel_rad * sd;
    out.heave_n += -q * plan_area_m2_ * p_.current_lift_slope_per_rad * aoa;
  }
  return out;
}

config::WinchParams World::WinchParams(const config::WinchParams& nominal, std::size_t i) const {
  config::WinchParams w = nominal;
  const WinchDeviation& d = winch_.at(i);
  w.valve_gain_m_per_v *= d.valve_gain;
  w.leakage_m5_per_n_s *= d.leakage;
  w.damping_n_s_per_m *= d.friction;
  return w;
}

}  // namespace hil::model
