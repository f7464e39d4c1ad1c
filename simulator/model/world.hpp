// One draw of the lake's world for a plant (config::WorldParams with a seed): how each winch
// deviates from the nominal one, and the slowly varying current. Pure: the current is a
// function of time, nothing here reads a clock or keeps state that a step changes.
#pragma once

#include <array>
#include <cstdint>

#include "config/params.hpp"
#include "interfaces/platform/kinematics.hpp"

namespace hil::model {

/// Factors on one winch's nominal parameters (1: nominal).
struct WinchDeviation {
  double valve_gain = 1.0;  ///< on valve_gain_m_per_v
  double leakage = 1.0;     ///< on leakage_m5_per_n_s
  double friction = 1.0;    ///< on damping_n_s_per_m
};

/// The current at one time: speed and direction (from X1 towards Y1).
struct CurrentSample {
  double speed_m_s = 0.0;
  double direction_rad = 0.0;
};

/// Generalised force of the world on (heave, heel, trim), N and N m.
struct WorldLoad {
  double heave_n = 0.0, heel_n_m = 0.0, trim_n_m = 0.0;
};

/// The world of one run.
class World {
 public:
  /// The ideal world: nominal winches, no current, no offset.
  World() = default;
  /// A draw of `p` by `seed` for a platform of `platform`'s size and mass.
  World(const config::WorldParams& p, const config::PlatformParams& platform, std::uint64_t seed);

  /// Winch i's deviation (0..7).
  const WinchDeviation& Winch(std::size_t i) const { return winch_.at(i); }
  /// The current at time t.
  CurrentSample Current(double t) const;
  /// The load of the current and of the weight's offset on the platform at time t in `pose`:
  /// the weight m g at (cog_offset_x, cog_offset_y) in the body frame, the current's drag on
  /// the hull's side and end faces as a couple about the fairleads' plane (the cables take the
  /// horizontal force), and its lift on the tilted hull.
  /// `att` is the trigonometry of `pose` (the plant has it at hand in every stage).
  WorldLoad Load(double t, const Pose& pose, const Attitude& att) const;
  /// A gust on top of the slow current: `speed_m_s` more from `direction_rad` (0: none), the
  /// vector sum of the two acting in Current and Load.
  void SetGust(double speed_m_s, double direction_rad) {
    gust_speed_m_s_ = speed_m_s;
    gust_direction_rad_ = direction_rad;
  }
  /// The winches' nominal parameters with deviation i applied.
  config::WinchParams WinchParams(const config::WinchParams& nominal, std::size_t i) const;

 private:
  static constexpr int kModes = 3;  ///< sinusoids of the slow variation
  config::WorldParams p_{};
  double weight_n_ = 0.0;
  double side_area_m2_ = 0.0, end_area_m2_ = 0.0, plan_area_m2_ = 0.0, water_density_ = 0.0;
  std::array<WinchDeviation, kCables> winch_{};
  std::array<double, kModes> speed_phase_{}, direction_phase_{};
  bool current_ = false;
  double gust_speed_m_s_ = 0.0, gust_direction_rad_ = 0.0;
};

}  // namespace hil::model
