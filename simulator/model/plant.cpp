#include "simulator/model/plant.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace hil::model {
namespace {

struct Generalized {
  double heave, heel, trim;
};

// Generalised force of a unit tension along cable c on (z, alpha, beta): the heave component of
// e_i and the moment r x e projected on the axes that alpha_dot and beta_dot turn about.
Generalized UnitForce(const CableState& c, const Pose& pose, const Attitude& att) {
  const Vec3 r{c.fairlead_world.x, c.fairlead_world.y, c.fairlead_world.z - pose.depth_m};
  const Vec3& e = c.unit;
  const Vec3 tau{r.y * e.z - r.z * e.y, r.z * e.x - r.x * e.z, r.x * e.y - r.y * e.x};
  return {e.z, tau.x * att.cb - tau.z * att.sb, tau.y};
}

Generalized UnitForce(const CableState& c, const Pose& pose) { return UnitForce(c, pose, Attitude::Of(pose)); }

bool AllFinite(const auto& v) {
  for (double d : v)
    if (!std::isfinite(d)) return false;
  return true;
}

}  // namespace

namespace {
// The plant's parameters: the model's, with its net buoyancy off by the deviation.
config::Params Deviated(config::Params p, const config::PlantDeviation& d) {
  if (d.net_buoyancy_error_pct != 0.0) p.platform.net_buoyancy_n *= 1.0 + d.net_buoyancy_error_pct / 100.0;
  return p;
}
std::array<Vec3, kCorners> AnchorOffsets(const config::PlantDeviation& d) {
  std::array<Vec3, kCorners> out{};
  for (std::size_t k = 0; k < kCorners; ++k)
    out[k] = {d.anchor_offset_m[k][0], d.anchor_offset_m[k][1], d.anchor_offset_m[k][2]};
  return out;
}
}  // namespace

std::array<HydraulicWinch, kCables> Plant::MakeWinches(const config::WinchParams& nominal, ValveModel valve,
                                                       const model::World& world) {
  return [&]<std::size_t... I>(std::index_sequence<I...>) {
    return std::array<HydraulicWinch, kCables>{HydraulicWinch(world.WinchParams(nominal, I), valve)...};
  }
  (std::make_index_sequence<kCables>{});
}

Plant::Plant(const config::Params& p, ValveModel valve, const config::PlantDeviation& deviation,
             const model::World& world)
    : p_(Deviated(p, deviation)),
      valve_(valve),
      winch_(p.winch, valve),
      world_(world),
      winches_(MakeWinches(p.winch, valve, world)),
      geo_(MakeCableGeometry(p.geometry, AnchorOffsets(deviation))) {
  for (std::size_t i = 0; i < kCables; ++i) {
    fair_x_[i] = geo_.fairlead_body[i].x;
    fair_y_[i] = geo_.fairlead_body[i].y;
    fair_z_[i] = geo_.fairlead_body[i].z;
    anchor_x_[i] = geo_.anchor_world[i].x;
    anchor_y_[i] = geo_.anchor_world[i].y;
    anchor_z_[i] = geo_.anchor_world[i].z;
  }
  const auto& pl = p.platform;
  heave_mass_ = pl.mass_kg + pl.added_mass_kg;
  roll_inertia_ = pl.roll_inertia_kg_m2 + pl.added_roll_inertia_kg_m2;
  pitch_inertia_ = pl.pitch_inertia_kg_m2 + pl.added_pitch_inertia_kg_m2;
  if (!(heave_mass_ > 0 && roll_inertia_ > 0 && pitch_inertia_ > 0))
    throw std::invalid_argument("platform mass and inertias must be > 0");
  if (!(p.cable.axial_stiffness_n > 0)) throw std::invalid_argument("cable EA must be > 0");
  if (!(p.geometry.anchor_depth_m > p.geometry.fairlead_depth_m))
    throw std::invalid_argument("anchors must lie below the fairleads");
}

void Plant::SetWinchFault(std::size_t i, double valve_gain, double leakage, double supply_pressure) {
  config::WinchParams w = world_.WinchParams(winch_.Params(), i);
  w.valve_gain_m_per_v *= valve_gain;
  w.leakage_m5_per_n_s *= leakage;
  w.supply_pressure_pa *= supply_pressure;
  winches_.at(i) = HydraulicWinch(w, valve_);
}

void Plant::ComputeCables(const Pose& pose, const Attitude& att, const PoseRate& rate, const CableArray& angle,
                          const CableArray& speed, const CableArray& rest0, CableForces& out) const {
  const double ratio = p_.winch.drum_radius_m / p_.winch.reduction_ratio;
  const double ea = p_.cable.axial_stiffness_n, tau = p_.cable.damping_time_s;
  // Angular velocity of R = Ry(beta) Rx(alpha): beta_dot * Y + alpha_dot * Ry(beta) X.
  const double wx = rate.heel_rad_s * att.cb, wy = rate.trim_rad_s, wz = -rate.heel_rad_s * att.sb;
  // (1): the lever arm R O1M_i and the cable vector from the fairlead to the anchor, for all
  // eight cables at once (Eigen vectorises the fixed-size arrays).
  const CableArray y1 = att.ca * fair_y_ - att.sa * fair_z_;
  const CableArray z1 = att.sa * fair_y_ + att.ca * fair_z_;
  const CableArray rx = att.cb * fair_x_ + att.sb * z1;
  const CableArray& ry = y1;
  const CableArray rz = -att.sb * fair_x_ + att.cb * z1;
  const CableArray dx = anchor_x_ - rx, dy = anchor_y_ - ry, dz = anchor_z_ - (rz + pose.depth_m);
  const CableArray len = (dx.square() + dy.square() + dz.square()).sqrt();
  // Paid out: hauling in shortens it; an anchor that drags lengthens it.
  const CableArray rest = rest0 + anchor_drag_m_ - ratio * angle;
  // One division per cable gives both 1/L and 1/L0 (rest <= 0 is slack below).
  const CableArray q = (len * rest.max(1e-9)).inverse();
  const CableArray ex = dx * rest * q, ey = dy * rest * q, ez = dz * rest * q;
  // The fairlead's velocity along +e shortens the cable.
  const CableArray vx = wy * rz - wz * ry, vy = wz * rx - wx * rz;
  const CableArray vz = wx * ry - wy * rx + rate.depth_m_s;
  const CableArray len_rate = -(vx * ex + vy * ey + vz * ez);
  const CableArray k = ea * len * q;  // EA / L0
  const CableArray stretch = len - rest;
  const CableArray f = k * stretch + tau * k * (len_rate + ratio * speed);
  // A cable carries tension only when taut (and not snapped).
  out.tension = (stretch > 0.0 && rest > 0.0 && f > 0.0).select(f * intact_, 0.0);
  out.length = len;
  // Generalised force of a unit tension: heave component and (r x e) on the heel/trim axes.
  out.heave = ez;
  out.heel = (ry * ez - rz * ey) * att.cb - (rx * ey - ry * ex) * att.sb;
  out.trim = rz * ex - rx * ez;
}

void Plant::Pack(const PlantState& x, Vector& v) const {
  v[0] = x.pose.depth_m;
  v[1] = x.pose.heel_rad;
  v[2] = x.pose.trim_rad;
  v[3] = x.rate.depth_m_s;
  v[4] = x.rate.heel_rad_s;
  v[5] = x.rate.trim_rad_s;
  for (std::size_t i = 0; i < kCables; ++i) {
    v[6 + 3 * i] = x.winch[i].angle_rad;
    v[7 + 3 * i] = x.winch[i].speed_rad_s;
    v[8 + 3 * i] = x.winch[i].torque_n_m;
  }
}

void Plant::Unpack(const Vector& v, PlantState& x) const {
  x.pose = {v[0], v[1], v[2]};
  x.rate = {v[3], v[4], v[5]};
  for (std::size_t i = 0; i < kCables; ++i) x.winch[i] = {v[6 + 3 * i], v[7 + 3 * i], v[8 + 3 * i]};
}

void Plant::Derivative(const Vector& v, const Attitude& att, const PlantState& fixed, const PlantInput& in, double t,
                       Vector& dv) const {
  const Pose pose{v[0], v[1], v[2]};
  const PoseRate rate{v[3], v[4], v[5]};
  const auto& pl = p_.platform;
  // (11): G - F_b at rest is -net_buoyancy; F_d = 0.5 C_d rho v^2 A opposes the heave.
  double qz =
      -pl.net_buoyancy_n * (1.0 + buoyancy_change_) -
      0.5 * pl.drag_coefficient * pl.water_density_kg_m3 * pl.drag_area_m2 * rate.depth_m_s * std::abs(rate.depth_m_s) -
      pl.heave_damping_n_s_per_m * rate.depth_m_s;
  double qa = -pl.roll_damping_n_m_s_per_rad * rate.heel_rad_s;
  double qb = -pl.pitch_damping_n_m_s_per_rad * rate.trim_rad_s;
  CableArray angle, speed;
  for (std::size_t i = 0; i < kCables; ++i) {
    angle[i] = v[6 + 3 * i];
    speed[i] = v[7 + 3 * i];
  }
  CableForces cf;
  ComputeCables(pose, att, rate, angle, speed, CableArray::Map(fixed.rest_length0_m.data()), cf);
  qz += (cf.tension * cf.heave).sum();
  qa += (cf.tension * cf.heel).sum();
  qb += (cf.tension * cf.trim).sum();
  const WorldLoad wl = world_.Load(t, pose, att);
  qz += wl.heave_n;
  qa += wl.heel_n_m;
  qb += wl.trim_n_m;
  for (std::size_t i = 0; i < kCables; ++i) {
    const WinchState w{v[6 + 3 * i], v[7 + 3 * i], v[8 + 3 * i]};
    const double f = cf.tension[i];
    const CompoundUncertainty& un = uncertainty_[i];
    const HydraulicWinch& winch = winches_[i];
    const WinchState d =
        uncertain_[i] ? winch.Derivative(w, in.valve_v[i], f, un.Lambda1(t, w.speed_rad_s), un.Lambda2(t, w.torque_n_m))
                      : winch.Derivative(w, in.valve_v[i], f, 0.0, 0.0);
    // A braked drum stands: the brake takes whatever the motor and the cable do not balance.
    const bool held = fixed.braked[i];
    dv[6 + 3 * i] = held ? 0.0 : d.angle_rad;
    dv[7 + 3 * i] = held ? 0.0 : d.speed_rad_s;
    dv[8 + 3 * i] = d.torque_n_m;
  }
  dv[0] = rate.depth_m_s;
  dv[1] = rate.heel_rad_s;
  dv[2] = rate.trim_rad_s;
  dv[3] = qz / heave_mass_;
  dv[4] = qa / roll_inertia_;
  dv[5] = qb / pitch_inertia_;
}

PlantStatus Plant::Step(const PlantInput& in_raw, PlantState& x, double t, double dt) const {
  PlantInput in = in_raw;
  PlantStatus status = PlantStatus::kOk;
  const double lim = winch_.ValveLimit();
  for (double& u : in.valve_v) {
    if (!std::isfinite(u)) {
      u = 0.0;
      status = PlantStatus::kRejectedInput;
    }
    u = u > lim ? lim : (u < -lim ? -lim : u);
  }
  // The brakes: one coming on holds the winch's present valve voltage and stops its drum.
  PlantState start = x;
  for (std::size_t i = 0; i < kCables; ++i) {
    if (in.brake[i] && !start.braked[i]) {
      start.brake_valve_v[i] = HoldingVoltage(start, i);
      start.winch[i].speed_rad_s = 0.0;
    }
    start.braked[i] = in.brake[i];
    if (in.brake[i]) in.valve_v[i] = start.brake_valve_v[i];
  }
  Vector y, k1, k2, k3, k4, tmp;
  Pack(start, y);
  // The trigonometry of the attitude once per step; the stages advance it by angle addition.
  const Attitude att = Attitude::Of(x.pose);
  auto stage_att = [&](const Vector& s) { return att.Advanced(x.pose, s[1] - y[1], s[2] - y[2]); };
  Derivative(y, att, start, in, t, k1);
  for (std::size_t j = 0; j < kN; ++j) tmp[j] = y[j] + 0.5 * dt * k1[j];
  Derivative(tmp, stage_att(tmp), start, in, t + 0.5 * dt, k2);
  for (std::size_t j = 0; j < kN; ++j) tmp[j] = y[j] + 0.5 * dt * k2[j];
  Derivative(tmp, stage_att(tmp), start, in, t + 0.5 * dt, k3);
  for (std::size_t j = 0; j < kN; ++j) tmp[j] = y[j] + dt * k3[j];
  Derivative(tmp, stage_att(tmp), start, in, t + dt, k4);
  for (std::size_t j = 0; j < kN; ++j) tmp[j] = y[j] + dt / 6.0 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  if (!AllFinite(tmp)) return PlantStatus::kDiverged;
  x = start;
  Unpack(tmp, x);
  return status;
}

PlantTruth Plant::Observe(const PlantState& x) const {
  PlantTruth o;
  const double ratio = p_.winch.drum_radius_m / p_.winch.reduction_ratio;
  const Attitude att = Attitude::Of(x.pose);
  CableArray angle, speed;
  for (std::size_t i = 0; i < kCables; ++i) {
    angle[i] = x.winch[i].angle_rad;
    speed[i] = x.winch[i].speed_rad_s;
  }
  CableForces cf;
  ComputeCables(x.pose, att, x.rate, angle, speed, CableArray::Map(x.rest_length0_m.data()), cf);
  for (std::size_t i = 0; i < kCables; ++i) {
    o.tension_n[i] = cf.tension[i];
    o.length_m[i] = cf.length[i];
    o.paid_out_m[i] = x.rest_length0_m[i] + anchor_drag_m_[static_cast<Eigen::Index>(i)] - ratio * x.winch[i].angle_rad;
    o.load_pressure_pa[i] = x.winch[i].torque_n_m / winch_.Displacement();
  }
  for (std::size_t j = 0; j < kCorners; ++j) {
    o.mooring_sigma_rad[j] = std::acos(std::min(1.0, std::abs(cf.heave[kCorners + j])));
    o.corner_depth_m[j] = PointDepth(x.pose, att, geo_.depth_meter_body[j]);
  }
  return o;
}

double Plant::HoldingVoltage(const PlantState& x, std::size_t i) const {
  const HydraulicWinch& w = winches_[i];
  const double p_load = x.winch[i].torque_n_m / w.Displacement();
  const double leak = w.Params().leakage_m5_per_n_s * p_load;
  const double per_volt = w.ValveFlow(1.0, p_load);
  return per_volt != 0.0 ? leak / per_volt : 0.0;
}

PlantInput Plant::HoldingInput(const PlantState& x) const {
  PlantInput in;
  for (std::size_t i = 0; i < kCables; ++i) in.valve_v[i] = HoldingVoltage(x, i);
  return in;
}

PlantState Plant::Equilibrium(const Pose& pose) const {
  PlantState x;
  x.pose = pose;
  // Tensions F_i = T (1 + sy_i c_heel + sx_i c_trim) * r_i, r_i = 1 (tension) or the mooring
  // ratio: three unknowns (T, T c_heel, T c_trim) that zero the three generalised forces.
  std::array<Generalized, kCables> g{};
  for (std::size_t i = 0; i < kCables; ++i) g[i] = UnitForce(Cable(geo_, i, pose, {}), pose);
  double a[3][3] = {};
  for (std::size_t i = 0; i < kCables; ++i) {
    const Vec3& b = geo_.fairlead_body[i];
    const double r = i < kCorners ? 1.0 : p_.cable.mooring_tension_ratio;
    const double basis[3] = {r, r * (b.y > 0 ? 1.0 : -1.0), r * (b.x > 0 ? 1.0 : -1.0)};
    const double row[3] = {g[i].heave, g[i].heel, g[i].trim};
    for (int m = 0; m < 3; ++m)
      for (int n = 0; n < 3; ++n) a[m][n] += row[m] * basis[n];
  }
  // The cables balance the net buoyancy and the world's load at t = 0 (weight offset, current).
  const WorldLoad wl = world_.Load(0.0, pose, Attitude::Of(pose));
  const double rhs[3] = {p_.platform.net_buoyancy_n - wl.heave_n, -wl.heel_n_m, -wl.trim_n_m};
  // Cramer's rule on the 3x3 system.
  auto det3 = [](const double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double d = det3(a);
  double sol[3];
  for (int n = 0; n < 3; ++n) {
    double m[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) m[r][c] = c == n ? rhs[r] : a[r][c];
    sol[n] = det3(m) / d;
  }
  const double ea = p_.cable.axial_stiffness_n;
  for (std::size_t i = 0; i < kCables; ++i) {
    const Vec3& b = geo_.fairlead_body[i];
    const double r = i < kCorners ? 1.0 : p_.cable.mooring_tension_ratio;
    const double f = r * (sol[0] + (b.y > 0 ? 1.0 : -1.0) * sol[1] + (b.x > 0 ? 1.0 : -1.0) * sol[2]);
    const double len = Cable(geo_, i, pose, {}).length_m;
    // F = EA / L0 (L - L0)  =>  L0 = L EA / (EA + F).
    x.rest_length0_m[i] = len * ea / (ea + f);
    x.winch[i] = {0.0, 0.0, winch_.LoadTorque(f)};
  }
  return x;
}

}  // namespace hil::model
