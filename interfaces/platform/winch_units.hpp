// Cable speed of a winch in the paper's units (m/min) and motor speed (rad/s), both ways:
// v = omega * r / i (the drum radius r and the reduction ratio i of config::WinchParams).
// Shared by the controller and the plant: the controller's speed instructions are in m/min,
// the drives and the plant turn in rad/s.
#pragma once

#include "config/params.hpp"

namespace hil::model {

/// Cable speed in m/min of a motor speed in rad/s.
double RadPerSecToMPerMin(double speed_rad_s, const config::WinchParams& p);
/// Motor speed in rad/s of a cable speed in m/min.
double MPerMinToRadPerSec(double speed_m_per_min, const config::WinchParams& p);

}  // namespace hil::model
