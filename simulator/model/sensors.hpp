// The plant's sensors as Section V installs them: four depth meters near the tension cables'
// action points A_i (range 0-100 m, resolution 0.01 m), an inclinometer at the centre of the
// top surface (range +-10 deg, resolution 0.01 deg), and each winch's motor speed and load
// pressure. Each has the noise (seeded), resolution and sample rate of params.yaml's `sensors`:
// the depth meters and the inclinometer update at their own rates and hold their last reading
// in between; the speed and pressure signals are fresh at every sample (the drives sample them
// at each SYNC).
#pragma once

#include <array>
#include <cstdint>
#include <random>

#include "config/params.hpp"
#include "interfaces/platform/kinematics.hpp"
#include "simulator/model/plant.hpp"

namespace hil::model {

/// One sample of every sensor, in SI units; what the controllers see of the plant.
struct SensorReadings {
  std::array<double, kCorners> depth_m{};          ///< depth meters 1..4
  double heel_rad = 0.0;                           ///< inclinometer alpha
  double trim_rad = 0.0;                           ///< inclinometer beta
  std::array<double, kCables> speed_rad_s{};       ///< motor speed, positive hauling in
  std::array<double, kCables> load_pressure_pa{};  ///< p_L
  std::uint32_t out_of_range = 0;                  ///< bit i: depth meter i clipped; bit 4: inclinometer clipped
};

/// Samples the sensors from the plant's state. Not thread-safe (owns its noise generator).
class Sensors {
 public:
  /// seed fixes the noise sequence; noise is drawn only where a std is > 0.
  Sensors(const config::SensorParams& p, std::uint64_t seed);

  /// Samples every sensor at time t (s): a sensor whose sample period has not elapsed since its
  /// last update repeats that reading. Does not allocate.
  SensorReadings Sample(const Plant& plant, const PlantState& x, double t);

  /// Mean of the four depth meters: the platform depth d_0 of Section III.B.
  static double PlatformDepth(const SensorReadings& r);

 private:
  double Quantize(double v, double resolution) const;
  double Noise(double std_dev);

  config::SensorParams p_;
  std::mt19937_64 rng_;
  SensorReadings held_{};  ///< the last readings, for sample-and-hold
  double next_depth_s_ = 0.0, next_incline_s_ = 0.0;
  bool sampled_ = false;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace hil::model
