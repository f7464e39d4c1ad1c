#include "interfaces/platform/kinematics.hpp"

#include <cmath>

namespace hil::model {
namespace {
// Corner signs (sx, sy) for T1..T4 / M1..M4, the signs of the arms in (11).
constexpr std::array<double, kCorners> kSx{-1.0, -1.0, 1.0, 1.0};
constexpr std::array<double, kCorners> kSy{1.0, -1.0, -1.0, 1.0};
// The anchor that the mooring cable of corner j runs to: across the length (1<->4, 2<->3).
constexpr std::array<std::size_t, kCorners> kMooringAnchor{3, 2, 1, 0};
}  // namespace

CableGeometry MakeCableGeometry(const config::GeometryParams& g) { return MakeCableGeometry(g, {}); }

CableGeometry MakeCableGeometry(const config::GeometryParams& g, const std::array<Vec3, kCorners>& anchor_offset_m) {
  CableGeometry geo;
  for (std::size_t i = 0; i < kCorners; ++i) {
    geo.fairlead_body[i] = {kSx[i] * g.tension_arm_x_m, kSy[i] * g.tension_arm_y_m, g.fairlead_depth_m};
    geo.fairlead_body[kCorners + i] = {kSx[i] * g.mooring_arm_x_m, kSy[i] * g.mooring_arm_y_m, g.fairlead_depth_m};
    geo.depth_meter_body[i] = {kSx[i] * g.tension_arm_x_m, kSy[i] * g.tension_arm_y_m, 0.0};
  }
  for (std::size_t k = 0; k < kCorners; ++k) {
    const Vec3& d = anchor_offset_m[k];
    geo.anchor_world[k] = {geo.fairlead_body[k].x + d.x, geo.fairlead_body[k].y + d.y, g.anchor_depth_m + d.z};
  }
  for (std::size_t j = 0; j < kCorners; ++j) {
    geo.anchor_world[kCorners + j] = geo.anchor_world[kMooringAnchor[j]];
  }
  return geo;
}

Attitude Attitude::Of(const Pose& pose) {
  return {std::cos(pose.heel_rad), std::sin(pose.heel_rad), std::cos(pose.trim_rad), std::sin(pose.trim_rad)};
}

namespace {
// sin and cos of a small angle by their series; |d| < 1e-3 keeps the truncation below 1e-22.
void SmallSinCos(double d, double& s, double& c) {
  const double d2 = d * d;
  s = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0));
  c = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0));
}
}  // namespace

Attitude Attitude::Advanced(const Pose& base, double da, double db) const {
  constexpr double kSmall = 1e-3;
  if (!(std::abs(da) < kSmall && std::abs(db) < kSmall))
    return Of({base.depth_m, base.heel_rad + da, base.trim_rad + db});
  double sda, cda, sdb, cdb;
  SmallSinCos(da, sda, cda);
  SmallSinCos(db, sdb, cdb);
  return {ca * cda - sa * sda, sa * cda + ca * sda, cb * cdb - sb * sdb, sb * cdb + cb * sdb};
}

Vec3 RotateToWorld(const Attitude& r, const Vec3& v) {
  // Rx(alpha) first, then Ry(beta).
  const double y1 = r.ca * v.y - r.sa * v.z;
  const double z1 = r.sa * v.y + r.ca * v.z;
  return {r.cb * v.x + r.sb * z1, y1, -r.sb * v.x + r.cb * z1};
}

Vec3 RotateToWorld(const Pose& pose, const Vec3& v) { return RotateToWorld(Attitude::Of(pose), v); }

double PointDepth(const Pose& pose, const Vec3& body) { return pose.depth_m + RotateToWorld(pose, body).z; }

double PointDepth(const Pose& pose, const Attitude& att, const Vec3& body) {
  return pose.depth_m + RotateToWorld(att, body).z;
}

CableState Cable(const CableGeometry& geo, std::size_t i, const Pose& pose, const PoseRate& rate) {
  return Cable(geo, i, pose, Attitude::Of(pose), rate);
}

CableState Cable(const CableGeometry& geo, std::size_t i, const Pose& pose, const Attitude& att, const PoseRate& rate) {
  const Vec3 r = RotateToWorld(att, geo.fairlead_body[i]);
  CableState c;
  c.fairlead_world = {r.x, r.y, pose.depth_m + r.z};
  const Vec3& a = geo.anchor_world[i];
  const Vec3 d{a.x - c.fairlead_world.x, a.y - c.fairlead_world.y, a.z - c.fairlead_world.z};
  c.length_m = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  const double inv = 1.0 / c.length_m;
  c.unit = {d.x * inv, d.y * inv, d.z * inv};
  // Angular velocity of R = Ry(beta) Rx(alpha): beta_dot * Y + alpha_dot * Ry(beta) X.
  const Vec3 w{rate.heel_rad_s * att.cb, rate.trim_rad_s, -rate.heel_rad_s * att.sb};
  const Vec3 v{w.y * r.z - w.z * r.y, w.z * r.x - w.x * r.z, w.x * r.y - w.y * r.x + rate.depth_m_s};
  // The fairlead moving along +e shortens the cable.
  c.length_rate_m_s = -(v.x * c.unit.x + v.y * c.unit.y + v.z * c.unit.z);
  return c;
}

std::array<double, kCables> CableLengths(const CableGeometry& geo, const Pose& pose) {
  std::array<double, kCables> out{};
  for (std::size_t i = 0; i < kCables; ++i) out[i] = Cable(geo, i, pose, {}).length_m;
  return out;
}

double MooringLengthEq8(double vertical_run_m, double a_delta_m, double b_delta_m) {
  return std::sqrt(vertical_run_m * vertical_run_m + a_delta_m * a_delta_m + b_delta_m * b_delta_m);
}

double MooringCosSigma(double vertical_run_m, double a_delta_m, double b_delta_m) {
  return vertical_run_m / MooringLengthEq8(vertical_run_m, a_delta_m, b_delta_m);
}

std::array<double, 2> MooringOffsets(const CableGeometry& geo, std::size_t j) {
  const Vec3& f = geo.fairlead_body[kCorners + j];
  const Vec3& a = geo.anchor_world[kCorners + j];
  return {std::abs(a.x - f.x), std::abs(a.y - f.y)};
}

double CableLengthChange(double previous_length_m, double current_length_m) {
  return current_length_m - previous_length_m;
}

double WinchAngleChange(double length_change_m, double drum_radius_m, double reduction_ratio) {
  return reduction_ratio * length_change_m / drum_radius_m;
}

}  // namespace hil::model
