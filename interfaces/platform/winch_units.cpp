#include "interfaces/platform/winch_units.hpp"

namespace hil::model {

double RadPerSecToMPerMin(double w, const config::WinchParams& p) {
  return w * p.drum_radius_m / p.reduction_ratio * 60.0;
}
double MPerMinToRadPerSec(double v, const config::WinchParams& p) {
  return v / 60.0 * p.reduction_ratio / p.drum_radius_m;
}

}  // namespace hil::model
