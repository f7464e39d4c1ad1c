#include "config/world.hpp"

namespace hil::config {

WorldSpec WorldSpec::Ideal() {
  WorldSpec w;
  w.ideal = true;
  w.noise_scale = 0.0;
  w.current = w.asymmetry = w.winch_spread = w.sample_and_hold = w.sensor_resolution = false;
  return w;
}

Params PlantParams(const Params& p, const WorldSpec& w) {
  Params out = p;
  SensorParams& s = out.sensors;
  const double k = w.ideal ? 0.0 : w.noise_scale;
  s.depth_noise_std_m *= k;
  s.inclinometer_noise_std_rad *= k;
  s.speed_noise_std_rad_s *= k;
  s.pressure_noise_std_pa *= k;
  if (w.ideal || !w.sample_and_hold) s.depth_sample_period_s = s.inclinometer_sample_period_s = 0.0;
  if (w.ideal || !w.sensor_resolution) s.speed_resolution_rad_s = s.pressure_resolution_pa = 0.0;
  WorldParams& wp = out.world;
  if (w.ideal || !w.current) wp.current_speed_m_s = 0.0;
  if (w.ideal || !w.asymmetry) wp.cog_offset_x_m = wp.cog_offset_y_m = 0.0;
  if (w.ideal || !w.winch_spread) wp.winch_spread_pct = 0.0;
  return out;
}

}  // namespace hil::config
