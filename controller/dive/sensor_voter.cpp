#include "controller/dive/sensor_voter.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <limits>

namespace hil::control {
namespace {

constexpr std::size_t kMeters = 4;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Slack on elapsed times, so that 0.5 s is 5 steps of 0.1 s despite the rounding of t.
constexpr double kTimeSlack = 1e-9;

using Mask = std::array<bool, kMeters>;
using Values = std::array<double, kMeters>;

bool SameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

bool Elapsed(double since_s, double t, double duration_s) {
  return since_s >= 0.0 && t - since_s >= duration_s - kTimeSlack;
}

int Count(const Mask& m) { return static_cast<int>(std::count(m.begin(), m.end(), true)); }

// The Z component of R(alpha, beta) b: a body point's depth below O1 (kinematics, eq. (1)).
Values CornerOffsets(const std::array<model::Vec3, kMeters>& body, double heel_rad, double trim_rad) {
  const model::Attitude att = model::Attitude::Of({0.0, heel_rad, trim_rad});
  Values off{};
  for (std::size_t i = 0; i < kMeters; ++i) off[i] = model::RotateToWorld(att, body[i]).z;
  return off;
}

// The attitude of the plane through the meters in `use`. With the meters on the top surface
// (body z = h, the same for all), d_i = z + (R b_i).z = z + cos(beta) cos(alpha) h
// - sin(beta) x_i + cos(beta) sin(alpha) y_i: a plane d = c + p x + q y with p = -sin(beta),
// q = cos(beta) sin(alpha), exactly. Least squares in coordinates centred on the used meters;
// for the rectangle of the four corners Sxy = 0 and this is p = sum(x d) / sum(x^2),
// q = sum(y d) / sum(y^2); for three corners the plane is exact.
struct PlaneFit {
  bool valid = false;  ///< three or more meters, not on one line
  int meters = 0;
  double heel_rad = 0.0, trim_rad = 0.0;
  double twist_m = 0.0;  ///< four meters: d1 - d2 + d3 - d4, the error of the plane through any
                         ///< three at the fourth (the rectangle's one redundancy); else 0
};

PlaneFit FitPlane(const Values& d, const Mask& use, const std::array<model::Vec3, kMeters>& body) {
  PlaneFit f;
  f.meters = Count(use);
  if (f.meters < 3) return f;
  double xm = 0.0, ym = 0.0, dm = 0.0;
  for (std::size_t i = 0; i < kMeters; ++i) {
    if (!use[i]) continue;
    xm += body[i].x, ym += body[i].y, dm += d[i];
  }
  xm /= f.meters, ym /= f.meters, dm /= f.meters;
  double sxx = 0.0, sxy = 0.0, syy = 0.0, sxd = 0.0, syd = 0.0;
  for (std::size_t i = 0; i < kMeters; ++i) {
    if (!use[i]) continue;
    const double x = body[i].x - xm, y = body[i].y - ym, e = d[i] - dm;
    sxx += x * x, sxy += x * y, syy += y * y, sxd += x * e, syd += y * e;
  }
  const double det = sxx * syy - sxy * sxy;
  if (!(det > 1e-9 * (sxx * syy))) return f;  // collinear corners: no plane
  const double p = (syy * sxd - sxy * syd) / det;
  const double q = (sxx * syd - sxy * sxd) / det;
  f.trim_rad = -std::asin(std::clamp(p, -1.0, 1.0));
  f.heel_rad = std::asin(std::clamp(q / std::cos(f.trim_rad), -1.0, 1.0));
  // Corners 1..4 at (-,+), (-,-), (+,-), (+,+) (MakeCableGeometry): a plane has d1 + d3 = d2 + d4.
  if (f.meters == 4) f.twist_m = d[0] - d[1] + d[2] - d[3];
  f.valid = true;
  return f;
}

// The meters' plane is one to check against: three meters (exact), or four on one plane within
// the disagreement threshold (a single meter off by more would be off the plane by as much). The
// twist of quantised readings is a multiple of the resolution: the slack makes a twist of exactly
// the threshold (0.05 m as 5 steps of 0.01 m) count as within it whatever the rounding.
bool SelfConsistent(const PlaneFit& f, double threshold_m) {
  constexpr double kSlack_m = 1e-9;
  return f.valid && (f.meters == 3 || std::abs(f.twist_m) <= threshold_m + kSlack_m);
}

// The reference for meter i: the median of the candidates' predictions other than i (three:
// the median; two: the one nearer to i's, i.e. the median of the three with i's own; one: that
// one). False when there is none.
bool Reference(const Values& pred, const Mask& candidates, std::size_t i, double& ref) {
  std::array<double, kMeters> v{};
  std::size_t n = 0;
  for (std::size_t j = 0; j < kMeters; ++j)
    if (j != i && candidates[j]) v[n++] = pred[j];
  if (n == 0) return false;
  if (n == 1) {
    ref = v[0];
  } else if (n == 2) {
    ref = std::abs(v[0] - pred[i]) <= std::abs(v[1] - pred[i]) ? v[0] : v[1];
  } else {
    std::sort(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n));
    ref = v[n / 2];  // n is 3 (four meters)
  }
  return true;
}

}  // namespace

SensorVoter::SensorVoter(const config::SensorVotingParams& p, const config::GeometryParams& g) : p_(p) {
  const model::CableGeometry geo = model::MakeCableGeometry(g);
  for (std::size_t i = 0; i < kMeters; ++i) meter_body_[i] = geo.depth_meter_body[i];
}

VoterState SensorVoter::InitialState() const {
  VoterState x;  // every meter kOk, no timer running; the first step records the readings
  x.others_at_change_m.fill(kNaN);
  return x;
}

VoterOutput SensorVoter::Step(const VoterInput& in, VoterState& x, double t) const {
  VoterOutput out;
  const Values& d = in.depth_m;
  const double thr = p_.disagree_threshold_m;
  const bool incl_finite = std::isfinite(in.heel_rad) && std::isfinite(in.trim_rad);

  Mask finite{}, changed{}, used{};
  for (std::size_t i = 0; i < kMeters; ++i) {
    finite[i] = std::isfinite(d[i]);
    changed[i] = !x.primed || !SameBits(d[i], x.last_reading_m[i]);
    used[i] = x.meter[i] == MeterStatus::kOk && finite[i];
  }
  if (!x.primed) {
    for (std::size_t i = 0; i < kMeters; ++i) x.held_depth_m[i] = finite[i] ? d[i] : 0.0;
    x.held_heel_rad = incl_finite ? in.heel_rad : 0.0;
    x.held_trim_rad = incl_finite ? in.trim_rad : 0.0;
  }

  // 1. The attitude to vote with (class comment). The four meters on one plane agree with each
  // other whatever the inclinometer says; off it, the inclinometer's attitude tells which one is.
  const PlaneFit before = FitPlane(d, used, meter_body_);
  double heel = x.held_heel_rad, trim = x.held_trim_rad;
  if (before.meters == 4 && SelfConsistent(before, thr)) {
    heel = before.heel_rad, trim = before.trim_rad;
  } else if (x.inclinometer_ok && incl_finite) {
    heel = in.heel_rad, trim = in.trim_rad;
  } else if (SelfConsistent(before, thr)) {
    heel = before.heel_rad, trim = before.trim_rad;
  }
  const Values off = CornerOffsets(meter_body_, heel, trim);

  // 2. Each meter's depth of O1 against the others' median.
  Values pred{};
  for (std::size_t i = 0; i < kMeters; ++i) pred[i] = finite[i] ? d[i] - off[i] : kNaN;
  const Mask candidates = Count(used) >= 2 ? used : finite;
  Mask has_ref{};
  Values gap{};
  for (std::size_t i = 0; i < kMeters; ++i) {
    double ref = 0.0;
    has_ref[i] = Reference(pred, candidates, i, ref);
    gap[i] = has_ref[i] && finite[i] ? std::abs(pred[i] - ref) : 0.0;
    out.disagreement_m[i] = gap[i];
  }
  // The others' depth at each corner, for the frozen check: their median depth of O1 plus the
  // corner's offset, with the inclinometer's attitude while it is used. The plane of four meters
  // would carry a frozen one's own reading into it (its corner would move half as fast), and a
  // constant error of the attitude cancels in the motion since the last change.
  Values expected{};
  {
    const bool incl = x.inclinometer_ok && incl_finite;
    const Values off_f = incl ? CornerOffsets(meter_body_, in.heel_rad, in.trim_rad) : off;
    Values pred_f{};
    for (std::size_t i = 0; i < kMeters; ++i) pred_f[i] = finite[i] ? d[i] - off_f[i] : kNaN;
    for (std::size_t i = 0; i < kMeters; ++i) {
      double ref = 0.0;
      expected[i] = Reference(pred_f, candidates, i, ref) ? ref + off_f[i] : kNaN;
    }
  }

  // 3. Frozen readings, then each meter's status.
  Mask frozen{}, moved{};
  for (std::size_t i = 0; i < kMeters; ++i) {
    if (changed[i]) {
      x.unchanged_since_s[i] = t;
      x.others_at_change_m[i] = expected[i];
    } else if (std::isnan(x.others_at_change_m[i])) {
      x.others_at_change_m[i] = expected[i];  // the first reference since the change
    }
    moved[i] = std::abs(expected[i] - x.others_at_change_m[i]) >= p_.frozen_motion_m;  // false with a NaN
    frozen[i] = finite[i] && !changed[i] && moved[i] && Elapsed(x.unchanged_since_s[i], t, p_.frozen_time_s);
  }
  const auto exclude = [&](std::size_t i, MeterStatus why) {
    x.meter[i] = why;
    x.disagree_since_s[i] = -1.0;
    x.agree_since_s[i] = -1.0;
    out.meters_excluded |= static_cast<std::uint8_t>(1u << i);
  };
  for (std::size_t i = 0; i < kMeters; ++i) {
    const bool disagrees = has_ref[i] && gap[i] > thr;
    if (x.meter[i] == MeterStatus::kOk) {
      if (!finite[i]) {
        exclude(i, MeterStatus::kDisagrees);
      } else if (frozen[i]) {
        exclude(i, MeterStatus::kFrozen);
      } else if (disagrees) {
        if (x.disagree_since_s[i] < 0.0) x.disagree_since_s[i] = t;
        if (Elapsed(x.disagree_since_s[i], t, p_.disagree_time_s)) {
          // A reading that has not changed since before it began to disagree, while the others
          // moved: the failure is a frozen meter, seen first as a disagreement.
          const bool still = !changed[i] && x.unchanged_since_s[i] <= x.disagree_since_s[i] && moved[i];
          exclude(i, still ? MeterStatus::kFrozen : MeterStatus::kDisagrees);
        }
      } else {
        x.disagree_since_s[i] = -1.0;
      }
    } else {
      const bool agrees = finite[i] && has_ref[i] && !disagrees && !frozen[i];
      if (!agrees) {
        x.agree_since_s[i] = -1.0;
      } else {
        // A frozen meter's agreement counts from a change of its reading on.
        if (x.agree_since_s[i] < 0.0 && (x.meter[i] != MeterStatus::kFrozen || changed[i])) x.agree_since_s[i] = t;
        if (Elapsed(x.agree_since_s[i], t, p_.agree_time_s)) {
          x.meter[i] = MeterStatus::kOk;
          x.agree_since_s[i] = -1.0;
          x.disagree_since_s[i] = -1.0;
          out.meters_back |= static_cast<std::uint8_t>(1u << i);
        }
      }
    }
    used[i] = x.meter[i] == MeterStatus::kOk;  // finite: a non-finite one was excluded above
  }
  const int n_used = Count(used);

  // 4. The used meters' attitude against the inclinometer.
  const PlaneFit after = FitPlane(d, used, meter_body_);
  out.twist_m = after.twist_m;
  const bool meters_attitude = SelfConsistent(after, thr);
  bool incl_disagrees = false;
  if (meters_attitude && incl_finite) {
    out.heel_error_rad = in.heel_rad - after.heel_rad;
    out.trim_error_rad = in.trim_rad - after.trim_rad;
    incl_disagrees = std::abs(out.heel_error_rad) > p_.inclinometer_threshold_rad ||
                     std::abs(out.trim_error_rad) > p_.inclinometer_threshold_rad;
  }
  if (x.inclinometer_ok) {
    if (!incl_finite) {
      x.inclinometer_ok = false;
    } else if (incl_disagrees) {
      if (x.incl_disagree_since_s < 0.0) x.incl_disagree_since_s = t;
      if (Elapsed(x.incl_disagree_since_s, t, p_.inclinometer_time_s)) x.inclinometer_ok = false;
    } else {
      x.incl_disagree_since_s = -1.0;  // agrees, or the meters cannot tell
    }
    if (!x.inclinometer_ok) {
      out.inclinometer_excluded = true;
      x.incl_disagree_since_s = -1.0;
      x.incl_agree_since_s = -1.0;
    }
  } else if (meters_attitude && incl_finite && !incl_disagrees) {
    if (x.incl_agree_since_s < 0.0) x.incl_agree_since_s = t;
    if (Elapsed(x.incl_agree_since_s, t, p_.agree_time_s)) {
      x.inclinometer_ok = true;
      x.incl_agree_since_s = -1.0;
      out.inclinometer_back = true;
    }
  } else {
    x.incl_agree_since_s = -1.0;
  }

  // Outputs: the inclinometer's attitude, else the meters', else the last one.
  if (x.inclinometer_ok) {
    out.heel_rad = in.heel_rad, out.trim_rad = in.trim_rad;
  } else if (meters_attitude) {
    out.heel_rad = after.heel_rad, out.trim_rad = after.trim_rad;
  } else {
    out.heel_rad = x.held_heel_rad, out.trim_rad = x.held_trim_rad;
  }
  x.held_heel_rad = out.heel_rad, x.held_trim_rad = out.trim_rad;

  // A used meter's own reading; an excluded one's from the used meters' mean depth of O1 and its
  // corner's offset at the output attitude, so that layer 1's Delta d_li of (30) stays that of a
  // plane.
  const bool lost = n_used < 2;
  if (lost) {
    out.depth_m = x.held_depth_m;
  } else {
    const Values off_out = CornerOffsets(meter_body_, out.heel_rad, out.trim_rad);
    double o1 = 0.0;
    for (std::size_t i = 0; i < kMeters; ++i)
      if (used[i]) o1 += d[i] - off_out[i];
    o1 /= n_used;
    for (std::size_t i = 0; i < kMeters; ++i) out.depth_m[i] = used[i] ? d[i] : o1 + off_out[i];
    x.held_depth_m = out.depth_m;
  }
  out.depth_lost_entered = lost && !x.depth_lost;
  x.depth_lost = lost;

  x.last_reading_m = d;
  x.primed = true;
  out.meter = x.meter;
  out.inclinometer_ok = x.inclinometer_ok;
  out.meters_used = n_used;
  out.depth_lost = lost;
  return out;
}

const char* MeterStatusName(MeterStatus s) {
  switch (s) {
    case MeterStatus::kOk:
      return "ok";
    case MeterStatus::kDisagrees:
      return "disagrees";
    case MeterStatus::kFrozen:
      return "frozen";
  }
  return "?";
}

}  // namespace hil::control
