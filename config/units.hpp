// Unit conversions every room uses (parameters are in SI units; people read degrees).
#pragma once

#include <numbers>

namespace hil {

/// Degrees per radian: an angle in rad times this is the angle in degrees.
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
/// Radians per degree.
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;

}  // namespace hil

namespace hil {

/// Standard gravity, m/s^2 (the weight of the platform's mass).
inline constexpr double kStandardGravity = 9.80665;

}  // namespace hil
