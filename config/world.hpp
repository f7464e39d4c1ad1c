// The world a plant lives in: the lake of Section V by default (sensor noise and sampling,
// current, asymmetry, spread between the winches: params.yaml's `sensors` and `world`), or the
// ideal world of the paper's Section IV benches. A scenario's `world` section chooses
// (docs/scenarios.md); the controllers never see it.
#pragma once

#include "config/params.hpp"

namespace hil::config {

/// Which parts of the world a plant has.
struct WorldSpec {
  bool ideal = false;             ///< the perfect plant: all of the below off, noise scale 0
  double noise_scale = 1.0;       ///< multiplies every sensor's noise standard deviation (0: noiseless)
  bool current = true;            ///< the lake current's load on the platform
  bool asymmetry = true;          ///< the centre of gravity off the centre of buoyancy
  bool winch_spread = true;       ///< the eight winches' parameters spread around the nominal
  bool sample_and_hold = true;    ///< depth meters and inclinometer held between their samples
  bool sensor_resolution = true;  ///< the speed and pressure signals quantised

  /// `world: ideal`.
  static WorldSpec Ideal();
  /// `world: lake` (the default).
  static WorldSpec Lake() { return {}; }
};

/// The parameters of the plant the simulator builds: `p` with the parts `w` leaves out zeroed
/// (noise scaled by noise_scale). Depth and inclinometer resolutions stay: they are Table 5's
/// devices in every world.
Params PlantParams(const Params& p, const WorldSpec& w);

}  // namespace hil::config
