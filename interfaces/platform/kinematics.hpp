// Kinematics of the cable-driven underwater parallel platform, eqs. (1)-(10).
//
// Frames: earth-fixed {O} at the water surface, X to the bow, Y to starboard, Z down, so the
// depth is the Z coordinate. Body frame {O1} at the centre of the top surface. The platform moves
// in heave z, heel alpha (roll about X1, starboard down positive) and trim beta (pitch about Y1,
// bow up positive); surge, sway and yaw are held at zero (Remark 1). R = Ry(beta) * Rx(alpha).
//
// Cables 0..3 are the tension cables T1..T4, 4..7 the mooring cables M1..M4. Corner i sits at
// body (sx_i * a'/2, sy_i * b'/2) with (sx, sy) = (-,+), (-,-), (+,-), (+,+) for i = 1..4, the
// signs of the moment arms in (11). Anchor k lies on the lake bed below tension fairlead k; the
// mooring cable of corner j runs to the anchor of the corner across the platform's length
// (T1 and M4 share anchor 1, as Fig. 4 draws), so it restrains the platform horizontally.
#pragma once

#include <array>
#include <cstddef>

#include "config/params.hpp"

namespace hil::model {

inline constexpr std::size_t kCorners = 4;
inline constexpr std::size_t kCables = 8;

/// A point or vector in {O} or {O1}, metres.
struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};

/// The dominant motion parameters eta = (z, alpha, beta) of (12).
struct Pose {
  double depth_m = 0.0;   ///< z of O1, positive down
  double heel_rad = 0.0;  ///< alpha
  double trim_rad = 0.0;  ///< beta
};

/// Rates of the pose.
struct PoseRate {
  double depth_m_s = 0.0;
  double heel_rad_s = 0.0;
  double trim_rad_s = 0.0;
};

/// Cable attachment points, fixed once from the parameters.
struct CableGeometry {
  std::array<Vec3, kCables> fairlead_body{};      ///< M_i / D_i in {O1}
  std::array<Vec3, kCables> anchor_world{};       ///< anchor point in {O}
  std::array<Vec3, kCorners> depth_meter_body{};  ///< depth meters near A_i, on the top surface
};

/// The cable's vector from fairlead to anchor, its length and the rate of that length.
struct CableState {
  Vec3 unit{};            ///< e_i, from the fairlead towards the anchor
  Vec3 fairlead_world{};  ///< fairlead position in {O}
  double length_m = 0.0;  ///< |L_i|
  double length_rate_m_s = 0.0;
};

/// Builds the attachment points from Table 8 and the anchor depth.
CableGeometry MakeCableGeometry(const config::GeometryParams& g);
/// The same with anchor k (0..3, below tension fairlead k) moved by anchor_offset_m[k] in {O}:
/// the tension cable and the mooring cable that share it both run to the moved point.
CableGeometry MakeCableGeometry(const config::GeometryParams& g, const std::array<Vec3, kCorners>& anchor_offset_m);

/// Sines and cosines of heel and trim, computed once per pose.
struct Attitude {
  double ca = 1.0, sa = 0.0, cb = 1.0, sb = 0.0;
  /// The attitude of a pose.
  static Attitude Of(const Pose& pose);
  /// The attitude of (heel + d_heel, trim + d_trim) from this one by the angle-addition
  /// formulas; exact to rounding for |d| < 1e-3 rad (a series of the small increments), else
  /// recomputed. The plant's RK4 stages move the angles by ~1e-6 rad.
  Attitude Advanced(const Pose& base, double d_heel, double d_trim) const;
};

/// Rotation of a body vector into {O}: R(alpha, beta) * v.
Vec3 RotateToWorld(const Pose& pose, const Vec3& body);
/// The same with the trigonometry already done.
Vec3 RotateToWorld(const Attitude& att, const Vec3& body);

/// Eq. (1): L_i = OO1 + R O1M_i - OA_i, with its length and length rate for the given pose rate.
CableState Cable(const CableGeometry& geo, std::size_t i, const Pose& pose, const PoseRate& rate);
/// The same with the attitude's trigonometry already done (the plant's inner loop).
CableState Cable(const CableGeometry& geo, std::size_t i, const Pose& pose, const Attitude& att, const PoseRate& rate);

/// All eight cable lengths at a pose (the inverse kinematics).
std::array<double, kCables> CableLengths(const CableGeometry& geo, const Pose& pose);

/// Depth of a body point at a pose.
double PointDepth(const Pose& pose, const Vec3& body);
/// The same with the attitude's trigonometry already done.
double PointDepth(const Pose& pose, const Attitude& att, const Vec3& body);

/// Eq. (8): mooring length from the vertical run (L_1 - C4D4) and the horizontal offsets
/// a_Delta, b_Delta to its anchor.
double MooringLengthEq8(double vertical_run_m, double a_delta_m, double b_delta_m);

/// Cosine of the mooring angle sigma (from the vertical) for the same triangle as (8).
double MooringCosSigma(double vertical_run_m, double a_delta_m, double b_delta_m);

/// Horizontal offsets (a_Delta, b_Delta) of mooring cable j (0..3) from its fairlead to its
/// anchor, at zero attitude.
std::array<double, 2> MooringOffsets(const CableGeometry& geo, std::size_t mooring_corner);

/// Eq. (9): length change between two positions of the same cable.
double CableLengthChange(double previous_length_m, double current_length_m);

/// Eq. (10): motor angle change theta_m = n * DeltaL / R for a cable length change.
double WinchAngleChange(double length_change_m, double drum_radius_m, double reduction_ratio);

}  // namespace hil::model
