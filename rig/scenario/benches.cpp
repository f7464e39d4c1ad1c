#include "rig/scenario/benches.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "config/units.hpp"
#include "controller/speed/arbfnn_bsmc.hpp"
#include "controller/speed/pid_speed.hpp"
#include "controller/sync/relative_coupling.hpp"
#include "interfaces/platform/winch_units.hpp"
#include "simulator/model/hydraulic_winch.hpp"

namespace hil::rig {
namespace {

std::int64_t StepsPer(double period, double dt) { return std::max<std::int64_t>(1, std::llround(period / dt)); }

// Table 9's p_L with D_m, n and R fixes the nominal cable tension F = D_m p_L n / R.
double NominalTension(const config::WinchParams& w) {
  return w.displacement_m3_per_rev / (2.0 * std::numbers::pi) * w.nominal_load_pressure_pa * w.reduction_ratio /
         w.drum_radius_m;
}

// A speed controller of either kind behind one interface, for the benches.
class AnySpeedController {
 public:
  AnySpeedController(const config::Params& p, SpeedControllerKind k)
      : kind_(k),
        arbfnn_(p.arbfnn, p.winch, control::NominalWinchModel::B3::kNominalPressure),  // model (27)
        pid_(p.pid, p.winch.valve_limit_v),
        arbfnn_state_(arbfnn_.InitialState()) {}
  double Step(const control::SpeedReference& ref, const control::WinchFeedback& fb, double t, double h) {
    return kind_ == SpeedControllerKind::kArbfnnBsmc ? arbfnn_.Step(ref, fb, arbfnn_state_, t, h).valve_v
                                                     : pid_.Step(ref, fb, pid_state_, h).valve_v;
  }

 private:
  SpeedControllerKind kind_;
  control::ArbfnnBsmc arbfnn_;
  control::PidSpeed pid_;
  control::ArbfnnState arbfnn_state_;
  control::PidState pid_state_;
};

// The test stand of Section IV.B-C: one winch on the linearised model (27) hauling against a
// constant tension, integrated by RK4 with the voltage held, as model::WinchTestStand does, but
// with lambda_1 of (27) read in either unit of SectionIvUnits. With k the motor speed per cable
// speed (n / (60 R) rad/s per m/min) in the cable reading and 1 in the motor reading,
// lambda_1 = k c cos((x1 / k)^2) + k offset: c cos(v^2) in m/min/s at the cable, turned into
// rad/s^2 at the motor. lambda_2 acts on the motor torque x2 (N m/s) in both.
class SectionIvStand {
 public:
  SectionIvStand(const config::WinchParams& w, SectionIvUnits units, const model::CompoundUncertainty& un)
      : winch_(w, model::ValveModel::kLinearized),
        tension_(NominalTension(w)),
        un_(un),
        k_(units == SectionIvUnits::kCable ? model::MPerMinToRadPerSec(1.0, w) : 1.0) {}

  // The state at motor speed w holding the load (T_s = T_L).
  model::WinchState Balanced(double speed_rad_s) const { return {0.0, speed_rad_s, winch_.LoadTorque(tension_)}; }

  // One RK4 step of dt from t with valve voltage u, clamped to the valve limit (a non-finite u
  // is taken as 0).
  void Step(double u, model::WinchState& x, double t, double dt) const {
    const double lim = winch_.ValveLimit();
    u = std::isfinite(u) ? std::clamp(u, -lim, lim) : 0.0;
    auto add = [](const model::WinchState& a, const model::WinchState& d, double h) {
      return model::WinchState{a.angle_rad + h * d.angle_rad, a.speed_rad_s + h * d.speed_rad_s,
                               a.torque_n_m + h * d.torque_n_m};
    };
    const model::WinchState k1 = Derivative(x, u, t);
    const model::WinchState k2 = Derivative(add(x, k1, 0.5 * dt), u, t + 0.5 * dt);
    const model::WinchState k3 = Derivative(add(x, k2, 0.5 * dt), u, t + 0.5 * dt);
    const model::WinchState k4 = Derivative(add(x, k3, dt), u, t + dt);
    x.angle_rad += dt / 6.0 * (k1.angle_rad + 2 * k2.angle_rad + 2 * k3.angle_rad + k4.angle_rad);
    x.speed_rad_s += dt / 6.0 * (k1.speed_rad_s + 2 * k2.speed_rad_s + 2 * k3.speed_rad_s + k4.speed_rad_s);
    x.torque_n_m += dt / 6.0 * (k1.torque_n_m + 2 * k2.torque_n_m + 2 * k3.torque_n_m + k4.torque_n_m);
  }

  // D_m in m^3/rad.
  double Displacement() const { return winch_.Displacement(); }

 private:
  // (27) with the uncertainties of Section IV.
  model::WinchState Derivative(const model::WinchState& x, double u, double t) const {
    return winch_.Derivative(x, u, tension_, k_ * un_.Lambda1(t, x.speed_rad_s / k_), un_.Lambda2(t, x.torque_n_m));
  }

  model::HydraulicWinch winch_;
  double tension_;
  model::CompoundUncertainty un_;
  double k_;  // rad/s of x1 per unit of the speed the uncertainty is read in
};

control::SpeedReference ToReference(const CurvePoint& c, const config::WinchParams& w) {
  const double k = model::MPerMinToRadPerSec(1.0, w);
  return {c.v * k, c.dv * k, c.ddv * k};
}

// Average, maximum and minimum of |x| over the samples added.
// min, mean and max of a signal (signed, or of its magnitude).
template <bool kMagnitude>
class StatsAccumulator {
 public:
  void Add(double v) {
    if constexpr (kMagnitude) v = std::abs(v);
    max_ = n_ == 0 ? v : std::max(max_, v);
    min_ = n_ == 0 ? v : std::min(min_, v);
    sum_ += v;
    ++n_;
  }
  std::size_t Count() const { return n_; }
  AbsStats Stats() const { return {n_ > 0 ? sum_ / static_cast<double>(n_) : 0.0, max_, min_}; }

 private:
  double sum_ = 0, max_ = 0, min_ = 0;
  std::size_t n_ = 0;
};
using AbsAccumulator = StatsAccumulator<true>;
using SignedAccumulator = StatsAccumulator<false>;

}  // namespace

const char* CurveName(Curve c) {
  switch (c) {
    case Curve::kSinusoidal:
      return "sinusoidal";
    case Curve::kRamp:
      return "ramp";
    case Curve::kDiving:
      return "diving";
  }
  return "?";
}

const char* UnitsName(SectionIvUnits u) { return u == SectionIvUnits::kCable ? "cable_m_per_min" : "motor_rad_s"; }

const config::UncertaintyForms& Forms(const config::ReproduceParams& r, SectionIvUnits u) {
  return u == SectionIvUnits::kCable ? r.cable_units : r.motor_units;
}

const char* ControllerName(SpeedControllerKind k) {
  return k == SpeedControllerKind::kArbfnnBsmc ? "arbfnn-bsmc" : "pid";
}

CurvePoint EvaluateCurve(const config::CurveParams& p, Curve c, double t) {
  switch (c) {
    case Curve::kSinusoidal: {
      const double w = 2.0 * std::numbers::pi / p.sine_period_s;
      const double a = p.sine_amplitude_m_per_min;
      return {p.sine_base_m_per_min + a * std::sin(w * t), a * w * std::cos(w * t), -a * w * w * std::sin(w * t)};
    }
    case Curve::kRamp:
      return {p.ramp_start_m_per_min + p.ramp_slope_m_per_min_per_s * t, p.ramp_slope_m_per_min_per_s, 0.0};
    case Curve::kDiving: {
      // Cosine blend from the start speed to the dive speed over the rise time, then constant.
      const double T = p.dive_rise_time_s, dv = p.dive_speed_m_per_min - p.dive_start_m_per_min;
      if (t >= T) return {p.dive_speed_m_per_min, 0.0, 0.0};
      const double w = std::numbers::pi / T;
      const double tt = std::max(0.0, t);
      return {p.dive_start_m_per_min + 0.5 * dv * (1 - std::cos(w * tt)), 0.5 * dv * w * std::sin(w * tt),
              0.5 * dv * w * w * std::cos(w * tt)};
    }
  }
  return {};
}

SpeedBenchResult RunSpeedBench(const config::Params& p, const config::ReproduceParams& r, SectionIvUnits units, Curve c,
                               SpeedControllerKind k, bool sudden) {
  const auto& sp = r.speed;
  const config::UncertaintyForms& f = Forms(r, units);
  model::CompoundUncertainty un;
  un.lambda1 = {f.lambda1_regular, sudden ? f.lambda1_sudden : f.lambda1_regular, 0.0};
  un.lambda2 = {f.lambda2_regular, sudden ? f.lambda2_sudden : f.lambda2_regular, 0.0};
  un.sudden_start_s = sp.sudden_start_s;
  un.sudden_duration_s = f.sudden_duration_s;
  const SectionIvStand stand(p.winch, units, un);
  AnySpeedController ctrl(p, k);
  const double dt = p.rates.plant_step_s;
  const std::int64_t every = StepsPer(p.rates.speed_period_s, dt);
  const double h = static_cast<double>(every) * dt;
  const auto n = static_cast<std::int64_t>(std::llround(sp.duration_s / dt));
  const auto ref0 = ToReference(EvaluateCurve(r.curves, c, 0.0), p.winch);
  model::WinchState x = stand.Balanced(ref0.speed_rad_s);
  SpeedBenchResult out{
      {},
      report::TimeSeries({"t_s", "reference_m_per_min", "speed_m_per_min", "error_m_per_min", "valve_v"},
                         static_cast<std::size_t>(n / every + 2))};
  double u = 0.0;
  const double dm = stand.Displacement();
  SpeedMetrics& m = out.metrics;
  std::size_t steady_n = 0;
  double pre_max = 0.0;
  for (std::int64_t i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) * dt;
    if (i % every == 0) {
      const CurvePoint cp = EvaluateCurve(r.curves, c, t);
      const double v = model::RadPerSecToMPerMin(x.speed_rad_s, p.winch);
      const double e = v - cp.v;
      const double ae = std::abs(e);
      if (t < sp.adjusting_period_s) {
        m.max_overshoot = std::max(m.max_overshoot, ae);
      } else {
        m.avg_steady_error += ae;
        m.max_steady_error = std::max(m.max_steady_error, ae);
        ++steady_n;
      }
      if (t >= sp.sudden_start_s - 2.0 && t < sp.sudden_start_s) pre_max = std::max(pre_max, ae);
      if (t >= sp.sudden_start_s) m.max_abs_error = std::max(m.max_abs_error, ae);
      u = ctrl.Step(ToReference(cp, p.winch), {x.speed_rad_s, x.torque_n_m / dm}, t, h);
      const double row[] = {t, cp.v, v, e, u};
      out.series.Append(row);
    }
    if (i < n) stand.Step(u, x, t, dt);
  }
  m.avg_steady_error /= static_cast<double>(std::max<std::size_t>(1, steady_n));
  // Table 2: from the onset until |e| stays inside the band: a fraction of the controller's own
  // peak error, or twice its own largest error in the 2 s before the onset if that is larger.
  const double band = std::max(sp.settle_band_fraction * m.max_abs_error, 2.0 * pre_max);
  const auto ts = out.series.Column("t_s");
  const auto es = out.series.Column("error_m_per_min");
  double last_out = -1.0;
  bool outside = false;
  int excursions = 0;
  for (std::size_t j = 0; j < ts.size(); ++j) {
    if (ts[j] < sp.sudden_start_s) continue;
    const bool o = std::abs(es[j]) > band;
    if (o) last_out = ts[j];
    if (o && !outside) ++excursions;
    outside = o;
  }
  m.adjustment_period_s = last_out < 0 ? 0.0 : last_out - sp.sudden_start_s;
  m.oscillation_times = excursions;
  return out;
}

SyncBenchResult RunSyncBench(const config::Params& p, const config::ReproduceParams& r, SectionIvUnits units,
                             SyncCase sc, bool sync) {
  const auto& sb = r.sync;
  const config::UncertaintyForms& f = Forms(r, units);
  std::array<model::CompoundUncertainty, 4> un{};
  for (std::size_t i = 0; i < 4; ++i) {
    const double n = static_cast<double>(i);
    if (sc == SyncCase::kLongTerm) {
      un[i].lambda1 = {f.lambda1_regular, f.lambda1_regular, f.offset_step * (n + 1)};
      un[i].offset_start_s = sb.offset_start_s;
    } else {
      un[i].lambda1 = {f.lambda1_regular, f.transient_base + f.transient_step * n, 0.0};
      un[i].sudden_start_s = sb.transient_start_s;
      un[i].sudden_duration_s = f.transient_duration_s;
    }
    un[i].lambda2 = {f.lambda2_regular, f.lambda2_regular, 0.0};
  }
  const std::array<SectionIvStand, 4> stands{
      SectionIvStand(p.winch, units, un[0]), SectionIvStand(p.winch, units, un[1]),
      SectionIvStand(p.winch, units, un[2]), SectionIvStand(p.winch, units, un[3])};
  std::array<AnySpeedController, 4> ctrl{
      AnySpeedController(p, SpeedControllerKind::kArbfnnBsmc), AnySpeedController(p, SpeedControllerKind::kArbfnnBsmc),
      AnySpeedController(p, SpeedControllerKind::kArbfnnBsmc), AnySpeedController(p, SpeedControllerKind::kArbfnnBsmc)};
  control::RelativeCoupling coupling(p.sync.tension_gain, p.sync.min_speed_m_per_min);
  const double dt = p.rates.plant_step_s;
  const std::int64_t every = StepsPer(p.rates.speed_period_s, dt);
  const std::int64_t sync_every = StepsPer(p.rates.sync_period_s, dt);
  const double h = static_cast<double>(every) * dt;
  const auto n = static_cast<std::int64_t>(std::llround(sb.duration_s / dt));
  // Every winch's instruction is the constant speed, and so is the criterion V_s of (32).
  const CurvePoint cp{sb.speed_m_per_min, 0.0, 0.0};
  const double onset_s = sc == SyncCase::kLongTerm ? sb.offset_start_s : sb.transient_start_s;
  std::array<model::WinchState, 4> x{};
  for (std::size_t i = 0; i < 4; ++i) x[i] = stands[i].Balanced(ToReference(cp, p.winch).speed_rad_s);
  SyncBenchResult out{
      {},
      {},
      0.0,
      0.0,
      report::TimeSeries({"t_s", "reference_m_per_min", "v1_m_per_min", "v2_m_per_min", "v3_m_per_min", "v4_m_per_min"},
                         static_cast<std::size_t>(n / every + 2))};
  std::array<double, 4> u{}, instruction{};
  const double dm = stands[0].Displacement();
  std::size_t avg_n = 0, onset_n = 0;
  for (std::int64_t k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt;
    std::array<double, 4> v{};
    for (std::size_t i = 0; i < 4; ++i) v[i] = model::RadPerSecToMPerMin(x[i].speed_rad_s, p.winch);
    if (k % sync_every == 0) {
      control::SyncInput in;
      in.instruction_m_per_min = {cp.v, cp.v, cp.v, cp.v};
      in.measured_m_per_min = v;
      in.criterion_m_per_min = cp.v;
      instruction = sync ? coupling.Step(in).instruction_m_per_min : in.instruction_m_per_min;
    }
    if (k % every == 0) {
      for (std::size_t i = 0; i < 4; ++i) {
        CurvePoint ci = cp;
        ci.v = instruction[i];
        u[i] = ctrl[i].Step(ToReference(ci, p.winch), {x[i].speed_rad_s, x[i].torque_n_m / dm}, t, h);
      }
      const double row[] = {t, cp.v, v[0], v[1], v[2], v[3]};
      out.series.Append(row);
      double e1 = 0.0;  // the largest |e_1j| of (33) at this sample
      for (std::size_t j = 1; j < 4; ++j) e1 = std::max(e1, std::abs(v[0] - v[j]));
      out.max_abs_e1_m_per_min = std::max(out.max_abs_e1_m_per_min, e1);
      if (t >= onset_s) {
        out.mean_abs_e1_m_per_min += e1;
        ++onset_n;
      }
      if (t >= sb.offset_start_s) {
        for (std::size_t i = 0; i < 4; ++i) {
          out.speeds_m_per_min[i] += v[i];
          for (std::size_t j = 0; j < 4; ++j) out.e[i][j] += v[i] - v[j];  // (33) with lambda_si = 1
        }
        ++avg_n;
      }
    }
    if (k < n)
      for (std::size_t i = 0; i < 4; ++i) stands[i].Step(u[i], x[i], t, dt);
  }
  out.mean_abs_e1_m_per_min /= static_cast<double>(std::max<std::size_t>(1, onset_n));
  const double inv = 1.0 / static_cast<double>(std::max<std::size_t>(1, avg_n));
  for (std::size_t i = 0; i < 4; ++i) {
    out.speeds_m_per_min[i] *= inv;
    for (std::size_t j = 0; j < 4; ++j) out.e[i][j] *= inv;
  }
  return out;
}

AttitudeBenchResult RunAttitudeBench(const config::Params& base, const config::ReproduceParams& r, double heel0_deg,
                                     double trim0_deg, double epsilon_m) {
  config::Params p = base;
  p.planner.epsilon_m = epsilon_m;
  const auto& ab = r.attitude;
  ClosedLoopOptions o;
  o.world = config::WorldSpec::Ideal();  // Section IV: the paper's perfect plant
  o.initial_pose = {ab.start_depth_m, heel0_deg / kDegPerRad, trim0_deg / kDegPerRad};
  ClosedLoop loop(p, o);
  loop.StartMission({ab.target_depth_m, ab.speed_m_per_min});
  AttitudeBenchResult out{heel0_deg,
                          trim0_deg,
                          epsilon_m,
                          -1.0,
                          0.0,
                          report::TimeSeries({"t_s", "depth_m", "heel_deg", "trim_deg", "adjusting"},
                                             static_cast<std::size_t>(ab.max_time_s * 10 + 2))};
  const double sh = heel0_deg >= 0 ? 1.0 : -1.0, st = trim0_deg >= 0 ? 1.0 : -1.0;
  const std::int64_t every = loop.PlannerEvery();
  for (std::int64_t k = 0;; ++k) {
    const LoopSnapshot& s = loop.Snapshot();
    const double a = s.plant.pose.heel_rad, b = s.plant.pose.trim_rad;
    if (k % every == 0) {
      const double row[] = {s.t_s, s.plant.pose.depth_m, a * kDegPerRad, b * kDegPerRad,
                            s.planner.adjusting_attitude ? 1.0 : 0.0};
      out.series.Append(row);
    }
    out.overshoot_deg = std::max({out.overshoot_deg, -sh * a * kDegPerRad, -st * b * kDegPerRad});
    // Inside the safety range as layer 1 sees it: the inclinometer's (0.01 deg) readings.
    if (out.settle_time_s < 0 && std::abs(s.sensors.heel_rad) < p.planner.safe_heel_rad &&
        std::abs(s.sensors.trim_rad) < p.planner.safe_trim_rad)
      out.settle_time_s = s.t_s;
    if (s.t_s >= ab.max_time_s || (out.settle_time_s >= 0 && s.t_s >= out.settle_time_s + ab.hold_after_settle_s))
      break;
    if (!loop.Step()) break;
  }
  return out;
}

DiveResult RunDive(const config::Params& p, const DiveOptions& o) {
  ClosedLoopOptions lo;
  lo.controller = o.controller;
  lo.sync = o.sync;
  lo.seed = o.seed;
  lo.world = o.world;
  lo.initial_pose = {o.from_m, o.heel0_deg / kDegPerRad, o.trim0_deg / kDegPerRad};
  ClosedLoop loop(p, lo);
  loop.StartMission({o.to_m, o.speed_m_per_min});
  const auto profile_end = [&] {
    // Time at which the planned profile reaches the target (zero speed at the target).
    const double d = std::abs(o.to_m - o.from_m), v = o.speed_m_per_min / 60.0, ta = p.planner.accel_time_s;
    return v * ta > d ? 2.0 * std::sqrt(d * ta / v) : 2.0 * ta + (d - v * ta) / v;
  }();
  const double end = profile_end + o.settle_s;
  DiveResult out;
  out.options = o;
  out.series = report::TimeSeries(
      {"t_s", "planned_depth_m", "depth_m", "true_depth_m", "planned_speed_m_per_min", "speed_m_per_min", "heel_deg",
       "trim_deg", "winch1_m_per_min", "winch2_m_per_min", "winch3_m_per_min", "winch4_m_per_min", "tension1_kn",
       "mooring1_kn", "load_pressure1_mpa", "valve1_v"},
      static_cast<std::size_t>(end * 10 + 2));
  AbsAccumulator depth_err, vel_err, vel_pct, heel, trim;
  SignedAccumulator heel_signed, trim_signed;
  const std::int64_t every = loop.PlannerEvery();
  const double vabs = std::abs(o.speed_m_per_min);
  for (std::int64_t k = 0;; ++k) {
    const LoopSnapshot& s = loop.Snapshot();
    if (k % every == 0) {
      const double t = s.t_s;
      const double speed = s.plant.rate.depth_m_s * 60.0 * (o.to_m >= o.from_m ? 1.0 : -1.0);
      const auto tr = loop.PlantModel().Observe(s.plant);
      const double a = s.plant.pose.heel_rad * kDegPerRad, b = s.plant.pose.trim_rad * kDegPerRad;
      const double d0 = model::Sensors::PlatformDepth(s.sensors);
      const double row[] = {t,
                            s.planner.planned_depth_m,
                            d0,
                            s.plant.pose.depth_m,
                            std::abs(s.planner.planned_speed_m_per_min),
                            speed,
                            a,
                            b,
                            model::RadPerSecToMPerMin(s.plant.winch[0].speed_rad_s, p.winch),
                            model::RadPerSecToMPerMin(s.plant.winch[1].speed_rad_s, p.winch),
                            model::RadPerSecToMPerMin(s.plant.winch[2].speed_rad_s, p.winch),
                            model::RadPerSecToMPerMin(s.plant.winch[3].speed_rad_s, p.winch),
                            tr.tension_n[0] / 1e3,
                            tr.tension_n[4] / 1e3,
                            tr.load_pressure_pa[0] / 1e6,
                            s.valve_v[0]};
      out.series.Append(row);
      if (t > 0.0 && t <= profile_end) {
        depth_err.Add(d0 - s.planner.planned_depth_m);
        if (s.planner.phase == control::DivePhase::kCruising) {
          vel_err.Add(speed - vabs);
          vel_pct.Add(100.0 * (speed - vabs) / vabs);
        }
      }
      heel.Add(a);
      trim.Add(b);
      heel_signed.Add(a);
      trim_signed.Add(b);
      for (double f : tr.tension_n) out.max_tension_kn = std::max(out.max_tension_kn, f / 1e3);
      out.final_depth_error_m = std::abs(d0 - o.to_m);
      out.final_heel_deg = a;
      out.final_trim_deg = b;
      out.ends_in_safety_range = std::abs(s.sensors.heel_rad) < p.planner.safe_heel_rad &&
                                 std::abs(s.sensors.trim_rad) < p.planner.safe_trim_rad;
    }
    if (s.t_s >= end) break;
    if (!loop.Step()) break;
  }
  out.depth_error_m = depth_err.Stats();
  out.velocity_error_m_per_min = vel_err.Stats();
  out.velocity_error_pct = vel_pct.Stats();
  out.heel_deg = heel.Stats();
  out.trim_deg = trim.Stats();
  out.heel_signed_deg = heel_signed.Stats();
  out.trim_signed_deg = trim_signed.Stats();
  out.sim_time_s = loop.Time();
  // Section II.E.
  out.req_depth = out.final_depth_error_m < p.planner.limit_depth_error_m;
  out.req_speed = vel_pct.Count() > 0 && out.velocity_error_pct.avg < p.planner.limit_speed_error_pct;
  // A dive that starts at or past a limit (Section IV.D's unsatisfactory attitudes) meets it
  // if the attitude never grows past where it started (to within the inclinometer's
  // resolution) and ends inside layer 1's safety range.
  const double res_deg = p.sensors.inclinometer_resolution_rad * kDegPerRad;
  const double heel_lim = p.planner.limit_heel_rad * kDegPerRad, trim_lim = p.planner.limit_trim_rad * kDegPerRad;
  const bool starts_beyond = std::abs(o.heel0_deg) >= heel_lim - res_deg || std::abs(o.trim0_deg) >= trim_lim - res_deg;
  out.req_attitude = starts_beyond ? out.heel_deg.max <= std::max(heel_lim, std::abs(o.heel0_deg)) + res_deg &&
                                         out.trim_deg.max <= std::max(trim_lim, std::abs(o.trim0_deg)) + res_deg &&
                                         out.ends_in_safety_range
                                   : out.heel_deg.max <= heel_lim + 1e-9 && out.trim_deg.max <= trim_lim + 1e-9;
  return out;
}

}  // namespace hil::rig
