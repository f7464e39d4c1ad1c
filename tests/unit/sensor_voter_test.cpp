// Unit tests of layer 1's sensor voting (controller/dive/sensor_voter.*): the four depth meters
// and the inclinometer of params.yaml's `sensors` (noise, resolution, sample-and-hold, seeded)
// on a platform that dives and heels, with one fault at a time injected into the readings.
#include "controller/dive/sensor_voter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "config/params.hpp"
#include "interfaces/platform/kinematics.hpp"
#include "tests/unit/alloc_counter.hpp"

namespace hil::control {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kStep = 0.1;  // layer 1's period (rates.planner_period_s)

bool Same(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

// The platform's true pose as a function of time.
using Motion = std::function<model::Pose(double)>;

// A dive at `speed_m_per_min` from `start_m`, heeling and trimming by up to `amplitude_rad` in
// slow sines (periods 600 s and 900 s, as the attitude correction of Section III.B moves them).
Motion Dive(double start_m, double speed_m_per_min, double amplitude_rad) {
  return [=](double t) {
    return model::Pose{start_m + speed_m_per_min / 60.0 * t,
                       amplitude_rad * std::sin(2.0 * std::numbers::pi * t / 600.0),
                       amplitude_rad * std::sin(2.0 * std::numbers::pi * t / 900.0 + 1.0)};
  };
}

// The lake's depth meters and inclinometer as simulator/model/sensors.cpp makes them: Gaussian
// noise, the resolution, and each device's own sample period with its reading held between
// samples. The samples fall at their own phase against layer 1's steps.
class LakeSensors {
 public:
  LakeSensors(const config::SensorParams& s, const config::GeometryParams& g, std::uint64_t seed)
      : s_(s), geo_(model::MakeCableGeometry(g)), rng_(seed) {}

  VoterInput Sample(const Motion& motion, double t) {
    const double depth_at = Latest(t, s_.depth_sample_period_s, kDepthPhase);
    if (depth_at != depth_sampled_at_) {
      depth_sampled_at_ = depth_at;
      const model::Pose pose = motion(depth_at);
      for (std::size_t i = 0; i < 4; ++i)
        held_.depth_m[i] = Quantize(model::PointDepth(pose, geo_.depth_meter_body[i]) + Noise(s_.depth_noise_std_m),
                                    s_.depth_resolution_m);
    }
    const double incl_at = Latest(t, s_.inclinometer_sample_period_s, kInclPhase);
    if (incl_at != incl_sampled_at_) {
      incl_sampled_at_ = incl_at;
      const model::Pose pose = motion(incl_at);
      held_.heel_rad = Quantize(pose.heel_rad + Noise(s_.inclinometer_noise_std_rad), s_.inclinometer_resolution_rad);
      held_.trim_rad = Quantize(pose.trim_rad + Noise(s_.inclinometer_noise_std_rad), s_.inclinometer_resolution_rad);
    }
    return held_;
  }

  /// When the depth meters' held readings were taken.
  double DepthSampledAt() const { return depth_sampled_at_; }

 private:
  static constexpr double kDepthPhase = 0.03, kInclPhase = 0.01;  // s, against layer 1's steps
  static double Latest(double t, double period, double phase) {
    return period > 0.0 ? std::floor((t - phase) / period + 1e-9) * period + phase : t;
  }
  static double Quantize(double v, double r) { return r > 0.0 ? std::round(v / r) * r : v; }
  double Noise(double std_dev) { return std_dev > 0.0 ? std_dev * normal_(rng_) : 0.0; }

  config::SensorParams s_;
  model::CableGeometry geo_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  VoterInput held_{};
  double depth_sampled_at_ = -1e9, incl_sampled_at_ = -1e9;
};

// The readings a noiseless world gives: exact depths quantised to the resolution.
config::SensorParams Noiseless(config::SensorParams s) {
  s.depth_noise_std_m = 0.0;
  s.inclinometer_noise_std_rad = 0.0;
  return s;
}

// A fault: what the readings become at time t.
using Fault = std::function<void(VoterInput&, double)>;

// What a run saw: every step's input and output.
struct Trace {
  std::vector<double> t;
  std::vector<model::Pose> truth;  ///< the pose when the held depth readings were taken
  std::vector<VoterInput> in;
  std::vector<VoterOutput> out;
  // The first step with each event, and how often it happened.
  int ExcludedCount(std::size_t meter) const {
    int n = 0;
    for (const auto& o : out) n += (o.meters_excluded >> meter) & 1u;
    return n;
  }
  int BackCount(std::size_t meter) const {
    int n = 0;
    for (const auto& o : out) n += (o.meters_back >> meter) & 1u;
    return n;
  }
  double FirstTime(const std::function<bool(const VoterOutput&)>& pred) const {
    for (std::size_t k = 0; k < out.size(); ++k)
      if (pred(out[k])) return t[k];
    return kNaN;
  }
};

class SensorVoterTest : public ::testing::Test {
 protected:
  config::Params params_;
  SensorVoter voter_{params_.sensor_voting, params_.geometry};

  Trace Simulate(const Motion& motion, double duration_s, const Fault& fault = {}, std::uint64_t seed = 1,
                 const config::SensorParams* sensors = nullptr) {
    LakeSensors lake(sensors ? *sensors : params_.sensors, params_.geometry, seed);
    VoterState x = voter_.InitialState();
    Trace r;
    const auto steps = static_cast<std::size_t>(std::llround(duration_s / kStep));
    for (std::size_t k = 0; k <= steps; ++k) {
      const double t = static_cast<double>(k) * kStep;
      VoterInput in = lake.Sample(motion, t);
      if (fault) fault(in, t);
      r.t.push_back(t);
      r.truth.push_back(motion(lake.DepthSampledAt()));
      r.in.push_back(in);
      r.out.push_back(voter_.Step(in, x, t));
    }
    return r;
  }

  double TrueDepth(const model::Pose& pose, std::size_t i) const {
    return model::PointDepth(pose, model::MakeCableGeometry(params_.geometry).depth_meter_body[i]);
  }
};

// Each meter's depth of O1 with the inclinometer's attitude against the median of the other
// three: the disagreement a vote with the inclinometer's attitude would see.
double InclinometerDisagreement(const VoterInput& in, const model::CableGeometry& geo) {
  std::array<double, 4> pred{};
  for (std::size_t i = 0; i < 4; ++i)
    pred[i] =
        in.depth_m[i] - model::RotateToWorld(model::Pose{0.0, in.heel_rad, in.trim_rad}, geo.depth_meter_body[i]).z;
  double worst = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    std::array<double, 3> o{};
    std::size_t n = 0;
    for (std::size_t j = 0; j < 4; ++j)
      if (j != i) o[n++] = pred[j];
    std::sort(o.begin(), o.end());
    worst = std::max(worst, std::abs(pred[i] - o[1]));
  }
  return worst;
}

// ---- no fault ----------------------------------------------------------------------------------

// The default lake's noise, resolution and sampling over a 40 min dive at 1.5 m/min with heel
// and trim swinging to 3 deg: nothing is ever excluded and the output is the input, for several
// seeds. The largest figures are the margins docs/controller.md quotes.
TEST_F(SensorVoterTest, FourMetersAgreeUnderTheLakeNoiseForALongDive) {
  const config::SensorVotingParams& v = params_.sensor_voting;
  const model::CableGeometry geo = model::MakeCableGeometry(params_.geometry);
  double worst_gap = 0.0, worst_twist = 0.0, worst_heel = 0.0, worst_trim = 0.0, worst_incl_gap = 0.0;
  std::size_t steps = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Trace r = Simulate(Dive(10.0, 1.5, 3.0 * kDeg), 2400.0, {}, seed);
    for (std::size_t k = 0; k < r.out.size(); ++k) {
      const VoterOutput& o = r.out[k];
      ASSERT_EQ(o.meters_used, 4) << "seed " << seed << " t " << r.t[k];
      ASSERT_TRUE(o.inclinometer_ok) << "seed " << seed << " t " << r.t[k];
      ASSERT_EQ(o.meters_excluded, 0u);
      ASSERT_FALSE(o.depth_lost);
      for (std::size_t i = 0; i < 4; ++i) {
        ASSERT_TRUE(Same(o.depth_m[i], r.in[k].depth_m[i])) << "meter " << i << " t " << r.t[k];
        worst_gap = std::max(worst_gap, o.disagreement_m[i]);
      }
      ASSERT_TRUE(Same(o.heel_rad, r.in[k].heel_rad));
      ASSERT_TRUE(Same(o.trim_rad, r.in[k].trim_rad));
      worst_twist = std::max(worst_twist, std::abs(o.twist_m));
      worst_heel = std::max(worst_heel, std::abs(o.heel_error_rad));
      worst_trim = std::max(worst_trim, std::abs(o.trim_error_rad));
      worst_incl_gap = std::max(worst_incl_gap, InclinometerDisagreement(r.in[k], geo));
      ++steps;
    }
  }
  std::cout << "no fault, " << steps << " steps: largest disagreement " << worst_gap << " m, with the inclinometer's "
            << "attitude " << worst_incl_gap << " m, twist " << worst_twist << " m, heel error " << worst_heel
            << " rad, trim error " << worst_trim << " rad\n";
  // Margins that hold the thresholds clear of the noise: not one sample disagrees, even with the
  // inclinometer's attitude (which the vote uses when the four are off one plane).
  EXPECT_LT(worst_gap, 0.6 * v.disagree_threshold_m);
  EXPECT_LT(worst_incl_gap, 0.9 * v.disagree_threshold_m);
  EXPECT_LT(worst_heel, 0.5 * v.inclinometer_threshold_rad);
  EXPECT_LT(worst_trim, 0.2 * v.inclinometer_threshold_rad);
  EXPECT_GT(worst_heel, 0.0);  // the check ran
}

// A still platform in a noiseless world: every reading is constant for ten minutes, and the
// others did not move, so nothing is frozen.
TEST_F(SensorVoterTest, AStillPlatformWithConstantReadingsIsNeverFrozen) {
  const config::SensorParams ideal = Noiseless(params_.sensors);
  const Motion still = [](double) { return model::Pose{42.0, 1.0 * kDeg, -0.5 * kDeg}; };
  const Trace r = Simulate(still, 600.0, {}, 1, &ideal);
  for (std::size_t k = 0; k < r.out.size(); ++k) {
    ASSERT_EQ(r.out[k].meters_used, 4) << r.t[k];
    ASSERT_TRUE(r.out[k].inclinometer_ok);
    for (std::size_t i = 0; i < 4; ++i) ASSERT_TRUE(Same(r.out[k].depth_m[i], r.in[k].depth_m[i]));
  }
  EXPECT_TRUE(Same(r.in.front().depth_m[0], r.in.back().depth_m[0]));  // the readings did not change
}

// A noiseless slow drift (the depth hold's 0.1 m/min) with a slow heel change: a reading holds
// for 6 s between resolution steps, longer than frozen_time_s, and still nothing is frozen,
// because the others' depth at its corner moves by less than frozen_motion_m meanwhile.
TEST_F(SensorVoterTest, ANoiselessSlowDriftIsNotFrozen) {
  const config::SensorParams ideal = Noiseless(params_.sensors);
  const Trace r = Simulate(Dive(42.0, 0.1, 1.0 * kDeg), 1800.0, {}, 1, &ideal);
  for (std::size_t k = 0; k < r.out.size(); ++k) {
    ASSERT_EQ(r.out[k].meters_used, 4) << r.t[k];
    ASSERT_TRUE(r.out[k].inclinometer_ok) << r.t[k];
  }
}

// ---- one meter biased --------------------------------------------------------------------------

TEST_F(SensorVoterTest, ABiasedMeterIsExcludedReplacedAndComesBack) {
  const config::SensorVotingParams& v = params_.sensor_voting;
  constexpr std::size_t kBad = 1;
  constexpr double kOn = 100.0, kOff = 200.0;
  const Trace r = Simulate(Dive(10.0, 1.5, 3.0 * kDeg), 300.0, [](VoterInput& in, double t) {
    if (t >= kOn - 1e-9 && t < kOff - 1e-9) in.depth_m[kBad] += 0.2;
  });
  const double excluded_at = r.FirstTime([](const VoterOutput& o) { return (o.meters_excluded >> kBad) & 1u; });
  ASSERT_FALSE(std::isnan(excluded_at));
  EXPECT_GE(excluded_at, kOn + v.disagree_time_s - 1e-9);
  EXPECT_LE(excluded_at, kOn + v.disagree_time_s + kStep + 1e-9);
  EXPECT_EQ(r.ExcludedCount(kBad), 1);
  double worst = 0.0;
  for (std::size_t k = 0; k < r.out.size(); ++k) {
    const VoterOutput& o = r.out[k];
    ASSERT_EQ(o.meters_excluded & ~(1u << kBad), 0u) << "another meter excluded at " << r.t[k];
    ASSERT_TRUE(o.inclinometer_ok) << "the inclinometer blamed at " << r.t[k];
    if (o.meter[kBad] != MeterStatus::kOk) {
      EXPECT_EQ(o.meter[kBad], MeterStatus::kDisagrees);
      EXPECT_EQ(o.meters_used, 3);
      worst = std::max(worst, std::abs(o.depth_m[kBad] - TrueDepth(r.truth[k], kBad)));
      for (std::size_t i = 0; i < 4; ++i)
        if (i != kBad) {
          ASSERT_TRUE(Same(o.depth_m[i], r.in[k].depth_m[i]));
        }
    }
  }
  std::cout << "biased meter: replaced depth within " << worst << " m of the truth\n";
  EXPECT_LT(worst, 0.02);
  const double back_at = r.FirstTime([](const VoterOutput& o) { return (o.meters_back >> kBad) & 1u; });
  ASSERT_FALSE(std::isnan(back_at));
  EXPECT_GE(back_at, kOff + v.agree_time_s - 1e-9);
  EXPECT_LE(back_at, kOff + v.agree_time_s + kStep + 1e-9);
  EXPECT_EQ(r.BackCount(kBad), 1);
  EXPECT_EQ(r.out.back().meters_used, 4);
}

// A bias under the threshold (0.04 m): not excluded, and the inclinometer, which the meters'
// plane then disagrees with by 0.04 m / 30 m, not either.
TEST_F(SensorVoterTest, ABiasUnderTheThresholdExcludesNothing) {
  const Trace r = Simulate(Dive(10.0, 1.5, 3.0 * kDeg), 300.0, [](VoterInput& in, double) { in.depth_m[3] += 0.04; });
  for (const auto& o : r.out) {
    ASSERT_EQ(o.meters_used, 4);
    ASSERT_TRUE(o.inclinometer_ok);
  }
}

// ---- frozen --------------------------------------------------------------------------------

// At 1.5 m/min (heel and trim swinging) a frozen reading is 0.05 m behind in 2 s: it disagrees
// first, and is reported frozen because its reading had not changed since before; at 0.5 m/min
// (level) the frozen check itself catches it (0.03 m in 3.6 s). Both within frozen_time_s, or
// the time to move frozen_motion_m, plus a margin for the noise. Once it reads again, it is used
// again after agree_time_s.
TEST_F(SensorVoterTest, AFrozenMeterDuringADiveIsExcludedAsFrozen) {
  const config::SensorVotingParams& v = params_.sensor_voting;
  for (const double speed : {1.5, 0.5}) {
    SCOPED_TRACE(speed);
    constexpr std::size_t kBad = 2;
    constexpr double kOn = 100.0, kOff = 200.0;
    double stuck = kNaN;
    const Trace r = Simulate(Dive(10.0, speed, speed > 1.0 ? 2.0 * kDeg : 0.0), 300.0, [&](VoterInput& in, double t) {
      if (t < kOn - 1e-9 || t >= kOff - 1e-9) return;
      if (std::isnan(stuck)) stuck = in.depth_m[kBad];
      in.depth_m[kBad] = stuck;
    });
    const double excluded_at = r.FirstTime([](const VoterOutput& o) { return (o.meters_excluded >> kBad) & 1u; });
    ASSERT_FALSE(std::isnan(excluded_at));
    // The others' depth at its corner moves frozen_motion_m in motion_time, give or take their
    // noise (about 0.006 m, 0.7 s at 0.5 m/min).
    const double motion_time = v.frozen_motion_m / (speed / 60.0);
    EXPECT_LE(excluded_at - kOn, std::max(v.frozen_time_s, motion_time) + 1.5);
    EXPECT_EQ(r.ExcludedCount(kBad), 1);
    double worst = 0.0;
    for (std::size_t k = 0; k < r.out.size(); ++k) {
      const VoterOutput& o = r.out[k];
      ASSERT_EQ(o.meters_excluded & ~(1u << kBad), 0u) << r.t[k];
      ASSERT_TRUE(o.inclinometer_ok) << r.t[k];
      if (r.t[k] >= excluded_at && r.t[k] < kOff) {
        ASSERT_EQ(o.meter[kBad], MeterStatus::kFrozen) << r.t[k];
        worst = std::max(worst, std::abs(o.depth_m[kBad] - TrueDepth(r.truth[k], kBad)));
      }
    }
    std::cout << speed << " m/min: frozen meter excluded " << excluded_at - kOn << " s after it froze\n";
    EXPECT_LT(worst, 0.02);
    const double back_at = r.FirstTime([](const VoterOutput& o) { return (o.meters_back >> kBad) & 1u; });
    EXPECT_GE(back_at, kOff + v.agree_time_s - 1e-9);
    EXPECT_LE(back_at, kOff + v.agree_time_s + kStep + 1e-9);
  }
}

// A meter frozen while the platform is still is not told from a good one (nothing moved): not
// excluded. Once the platform dives, it is.
TEST_F(SensorVoterTest, AFrozenMeterIsSeenOnlyOnceThePlatformMoves) {
  const Motion hold_then_dive = [](double t) {
    return model::Pose{40.0 + (t > 100.0 ? 1.5 / 60.0 * (t - 100.0) : 0.0), 0.5 * kDeg, 0.2 * kDeg};
  };
  const config::SensorParams ideal = Noiseless(params_.sensors);
  double stuck = kNaN;
  const Trace r = Simulate(
      hold_then_dive, 130.0,
      [&](VoterInput& in, double t) {
        if (t < 10.0) return;
        if (std::isnan(stuck)) stuck = in.depth_m[0];
        in.depth_m[0] = stuck;
      },
      1, &ideal);
  const double excluded_at = r.FirstTime([](const VoterOutput& o) { return o.meters_excluded & 1u; });
  EXPECT_GT(excluded_at, 100.0);
  EXPECT_LE(excluded_at, 100.0 + params_.sensor_voting.frozen_time_s + 2.0 * kStep);
  EXPECT_EQ(r.out.back().meter[0], MeterStatus::kFrozen);
}

// ---- non-finite --------------------------------------------------------------------------------

TEST_F(SensorVoterTest, ANonFiniteMeterIsExcludedAtOnce) {
  constexpr double kOn = 50.0, kOff = 60.0;
  const Trace r = Simulate(Dive(10.0, 1.5, 3.0 * kDeg), 100.0, [](VoterInput& in, double t) {
    if (t >= kOn - 1e-9 && t < kOff - 1e-9) in.depth_m[3] = kNaN;
  });
  const double excluded_at = r.FirstTime([](const VoterOutput& o) { return (o.meters_excluded >> 3) & 1u; });
  EXPECT_NEAR(excluded_at, kOn, 1e-9);
  EXPECT_EQ(r.ExcludedCount(3), 1);
  for (std::size_t k = 0; k < r.out.size(); ++k) {
    const VoterOutput& o = r.out[k];
    for (const double d : o.depth_m) ASSERT_TRUE(std::isfinite(d)) << r.t[k];
    if (r.t[k] >= kOn && r.t[k] < kOff) {
      ASSERT_EQ(o.meter[3], MeterStatus::kDisagrees);
      ASSERT_NEAR(o.depth_m[3], TrueDepth(r.truth[k], 3), 0.02);
    }
  }
  EXPECT_NEAR(r.FirstTime([](const VoterOutput& o) { return (o.meters_back >> 3) & 1u; }),
              kOff + params_.sensor_voting.agree_time_s, 1e-9);
}

// ---- inclinometer ------------------------------------------------------------------------------

// A 1 deg bias on the heel (then on the trim): excluded after inclinometer_time_s, the output
// attitude is then the meters' within 0.1 deg of the truth, no meter is blamed, and without the
// bias it is used again after agree_time_s.
TEST_F(SensorVoterTest, ABiasedInclinometerIsExcludedAndTheMetersAttitudeUsed) {
  const config::SensorVotingParams& v = params_.sensor_voting;
  for (const bool heel : {true, false}) {
    SCOPED_TRACE(heel ? "heel" : "trim");
    constexpr double kOn = 100.0, kOff = 200.0;
    const Trace r = Simulate(Dive(10.0, 1.5, 3.0 * kDeg), 300.0, [heel](VoterInput& in, double t) {
      if (t >= kOn - 1e-9 && t < kOff - 1e-9) (heel ? in.heel_rad : in.trim_rad) += 1.0 * kDeg;
    });
    const double excluded_at = r.FirstTime([](const VoterOutput& o) { return o.inclinometer_excluded; });
    EXPECT_GE(excluded_at, kOn + v.inclinometer_time_s - 1e-9);
    EXPECT_LE(excluded_at, kOn + v.inclinometer_time_s + kStep + 1e-9);
    double worst = 0.0;
    int excluded = 0, back = 0;
    for (std::size_t k = 0; k < r.out.size(); ++k) {
      const VoterOutput& o = r.out[k];
      excluded += o.inclinometer_excluded, back += o.inclinometer_back;
      ASSERT_EQ(o.meters_used, 4) << r.t[k];
      for (std::size_t i = 0; i < 4; ++i) ASSERT_TRUE(Same(o.depth_m[i], r.in[k].depth_m[i]));
      if (!o.inclinometer_ok) {
        worst =
            std::max({worst, std::abs(o.heel_rad - r.truth[k].heel_rad), std::abs(o.trim_rad - r.truth[k].trim_rad)});
      }
    }
    std::cout << (heel ? "heel" : "trim") << " bias: the meters' attitude within " << worst / kDeg
              << " deg of the truth\n";
    EXPECT_LT(worst, 0.1 * kDeg);
    EXPECT_EQ(excluded, 1);
    EXPECT_EQ(back, 1);
    EXPECT_NEAR(r.FirstTime([](const VoterOutput& o) { return o.inclinometer_back; }), kOff + v.agree_time_s,
                kStep + 1e-9);
  }
}

// An inclinometer stuck while the heel ramps by 2 deg in 2 min: excluded about 1 s after the
// heel has moved inclinometer_threshold_rad away, then the meters' attitude within 0.1 deg.
TEST_F(SensorVoterTest, AStuckInclinometerDuringAHeelChangeIsExcluded) {
  const config::SensorVotingParams& v = params_.sensor_voting;
  static constexpr double kStart = 100.0, kRamp = 120.0, kRate = 2.0 * kDeg / kRamp;
  const Motion heel_change = [](double t) {
    const double tau = std::clamp(t - kStart, 0.0, kRamp);
    return model::Pose{20.0 + 1.5 / 60.0 * t, -0.5 * kDeg + kRate * tau, 0.3 * kDeg};
  };
  std::array<double, 2> stuck{kNaN, kNaN};
  const Trace r = Simulate(heel_change, 300.0, [&](VoterInput& in, double t) {
    if (t < kStart - 1e-9) return;
    if (std::isnan(stuck[0])) stuck = {in.heel_rad, in.trim_rad};
    in.heel_rad = stuck[0], in.trim_rad = stuck[1];
  });
  const double excluded_at = r.FirstTime([](const VoterOutput& o) { return o.inclinometer_excluded; });
  const double expected = kStart + v.inclinometer_threshold_rad / kRate + v.inclinometer_time_s;
  std::cout << "stuck inclinometer excluded at " << excluded_at << " s (threshold crossed + 1 s: " << expected
            << " s)\n";
  // Near the threshold the meters' heel noise (0.022 deg, 1.3 s of the ramp) restarts the 1 s.
  EXPECT_GE(excluded_at, expected - 2.0);
  EXPECT_LE(excluded_at, expected + 4.0);
  double worst = 0.0;
  for (std::size_t k = 0; k < r.out.size(); ++k) {
    const VoterOutput& o = r.out[k];
    ASSERT_EQ(o.meters_used, 4) << r.t[k];
    if (!o.inclinometer_ok)
      worst = std::max({worst, std::abs(o.heel_rad - r.truth[k].heel_rad), std::abs(o.trim_rad - r.truth[k].trim_rad)});
  }
  EXPECT_FALSE(r.out.back().inclinometer_ok);  // still stuck: never back
  EXPECT_LT(worst, 0.1 * kDeg);
}

TEST_F(SensorVoterTest, ANonFiniteInclinometerIsExcludedAtOnce) {
  const Trace r = Simulate(Dive(10.0, 1.5, 3.0 * kDeg), 60.0, [](VoterInput& in, double t) {
    if (t >= 30.0 - 1e-9) in.trim_rad = kNaN;
  });
  EXPECT_NEAR(r.FirstTime([](const VoterOutput& o) { return o.inclinometer_excluded; }), 30.0, 1e-9);
  for (std::size_t k = 0; k < r.out.size(); ++k) {
    ASSERT_TRUE(std::isfinite(r.out[k].heel_rad) && std::isfinite(r.out[k].trim_rad));
    if (r.t[k] >= 30.0) {
      ASSERT_NEAR(r.out[k].trim_rad, r.truth[k].trim_rad, 0.1 * kDeg);
    }
  }
}

// The meters' attitude is the plane's: exact from four exact readings (the rectangle's closed
// form) and from three.
TEST_F(SensorVoterTest, TheMetersAttitudeIsExactForFourAndThreeMeters) {
  config::SensorParams exact = Noiseless(params_.sensors);
  exact.depth_resolution_m = 0.0;
  const Motion pose = [](double) { return model::Pose{55.0, 2.0 * kDeg, -1.5 * kDeg}; };
  for (const bool three : {false, true}) {
    const Trace r = Simulate(
        pose, 2.0,
        [three](VoterInput& in, double) {
          in.heel_rad = kNaN;
          if (three) in.depth_m[2] = kNaN;
        },
        1, &exact);
    const VoterOutput& o = r.out.back();
    EXPECT_FALSE(o.inclinometer_ok);
    EXPECT_EQ(o.meters_used, three ? 3 : 4);
    EXPECT_NEAR(o.heel_rad, 2.0 * kDeg, 1e-12);
    EXPECT_NEAR(o.trim_rad, -1.5 * kDeg, 1e-12);
    EXPECT_NEAR(o.depth_m[2], TrueDepth(r.truth.back(), 2), 1e-9);  // a plane through the corners
  }
}

// Without the inclinometer, a biased meter is still found: the four are off one plane, and the
// vote uses the last attitude until the three good ones give it again.
TEST_F(SensorVoterTest, WithoutTheInclinometerABiasedMeterIsStillFound) {
  const Trace r = Simulate(Dive(10.0, 1.5, 3.0 * kDeg), 200.0, [](VoterInput& in, double t) {
    in.heel_rad = kNaN;
    if (t >= 100.0 - 1e-9) in.depth_m[0] -= 0.2;
  });
  const double excluded_at = r.FirstTime([](const VoterOutput& o) { return o.meters_excluded & 1u; });
  EXPECT_NEAR(excluded_at, 100.0 + params_.sensor_voting.disagree_time_s, kStep + 1e-9);
  for (std::size_t k = 0; k < r.out.size(); ++k) {
    ASSERT_EQ(r.out[k].meters_excluded & ~1u, 0u) << r.t[k];
    ASSERT_FALSE(r.out[k].depth_lost);
  }
  const VoterOutput& o = r.out.back();
  EXPECT_EQ(o.meter[0], MeterStatus::kDisagrees);
  // The plane through three meters at the fourth corner, d2 + d4 - d3: sqrt(3) times a meter's
  // noise, 0.01 m.
  EXPECT_NEAR(o.depth_m[0], TrueDepth(r.truth.back(), 0), 0.04);
  EXPECT_NEAR(o.heel_rad, r.truth.back().heel_rad, 0.1 * kDeg);
}

// ---- depth lost --------------------------------------------------------------------------------

// Three meters non-finite: depth lost once, the depths held at the last good values; back with
// the meters after agree_time_s. All four non-finite (a lost message) recovers as well.
TEST_F(SensorVoterTest, ThreeMetersExcludedLoseTheDepthOnce) {
  for (const int bad : {3, 4}) {
    SCOPED_TRACE(bad);
    constexpr double kOn = 50.0, kOff = 70.0;
    const Trace r = Simulate(Dive(10.0, 1.5, 3.0 * kDeg), 100.0, [bad](VoterInput& in, double t) {
      if (t < kOn - 1e-9 || t >= kOff - 1e-9) return;
      for (int i = 0; i < bad; ++i) in.depth_m[static_cast<std::size_t>(i)] = kNaN;
    });
    int entered = 0;
    std::size_t first_lost = 0;
    for (std::size_t k = 0; k < r.out.size(); ++k) {
      const VoterOutput& o = r.out[k];
      entered += o.depth_lost_entered;
      if (o.depth_lost_entered) first_lost = k;
      const bool during = r.t[k] >= kOn && r.t[k] < kOff + params_.sensor_voting.agree_time_s - 1e-9;
      ASSERT_EQ(o.depth_lost, during) << r.t[k];
      if (o.depth_lost) {
        ASSERT_EQ(o.meters_used, 4 - bad);
        for (std::size_t i = 0; i < 4; ++i) ASSERT_TRUE(Same(o.depth_m[i], r.out[first_lost - 1].depth_m[i]));
      }
    }
    EXPECT_EQ(entered, 1);
    EXPECT_NEAR(r.t[first_lost], kOn, 1e-9);
    EXPECT_EQ(r.out.back().meters_used, 4);
  }
}

// Meters biased one after another: the first two are outvoted; the last two disagree with each
// other, neither can be told from the other, both go and the depth is lost.
TEST_F(SensorVoterTest, TwoMetersThatDisagreeAreBothExcluded) {
  const Trace r = Simulate(Dive(10.0, 1.5, 3.0 * kDeg), 100.0, [](VoterInput& in, double t) {
    if (t >= 20.0 - 1e-9) in.depth_m[0] += 0.3;
    if (t >= 40.0 - 1e-9) in.depth_m[1] -= 0.3;
    if (t >= 60.0 - 1e-9) in.depth_m[2] += 0.3;
  });
  EXPECT_NEAR(r.FirstTime([](const VoterOutput& o) { return o.meters_excluded & 1u; }), 20.5, 1e-6);
  EXPECT_NEAR(r.FirstTime([](const VoterOutput& o) { return (o.meters_excluded >> 1) & 1u; }), 40.5, 1e-6);
  EXPECT_NEAR(r.FirstTime([](const VoterOutput& o) { return o.depth_lost_entered; }), 60.5, 1e-6);
  int entered = 0;
  for (const auto& o : r.out) entered += o.depth_lost_entered;
  EXPECT_EQ(entered, 1);
  EXPECT_TRUE(r.out.back().depth_lost);
}

// ---- the step itself ---------------------------------------------------------------------------

TEST_F(SensorVoterTest, StepDoesNotAllocate) {
  LakeSensors lake(params_.sensors, params_.geometry, 7);
  const Motion dive = Dive(10.0, 1.5, 3.0 * kDeg);
  std::vector<VoterInput> inputs;
  for (int k = 0; k < 20000; ++k) {
    VoterInput in = lake.Sample(dive, k * kStep);
    const int phase = (k / 500) % 5;  // no fault, a bias, a NaN, a frozen meter, an inclinometer bias
    if (phase == 1) in.depth_m[1] += 0.2;
    if (phase == 2) in.depth_m[0] = in.depth_m[2] = in.depth_m[3] = kNaN;
    if (phase == 3) in.depth_m[2] = 12.34;
    if (phase == 4) in.heel_rad += 1.0 * kDeg;
    inputs.push_back(in);
  }
  VoterState x = voter_.InitialState();
  int events = 0;
  std::uint64_t count = 0;
  {
    test::AllocationCounter c;
    for (std::size_t k = 0; k < inputs.size(); ++k) {
      const VoterOutput o = voter_.Step(inputs[k], x, static_cast<double>(k) * kStep);
      events += o.meters_excluded != 0 || o.inclinometer_excluded || o.depth_lost_entered;
    }
    count = c.Stop();
  }
  EXPECT_EQ(count, 0u);
  EXPECT_GT(events, 4);  // the faults were seen
}

// A state the node default-constructs behaves as InitialState()'s: no timer is running, so a
// meter biased from the first sample, at a time far from 0, is still given disagree_time_s.
TEST_F(SensorVoterTest, ADefaultStateIsTheInitialState) {
  LakeSensors lake(params_.sensors, params_.geometry, 3);
  const Motion dive = Dive(10.0, 1.5, 1.0 * kDeg);
  VoterState a = voter_.InitialState(), b{};
  constexpr double kT0 = 1000.0;
  for (int k = 0; k < 100; ++k) {
    const double t = kT0 + k * kStep;
    VoterInput in = lake.Sample(dive, t);
    in.depth_m[0] += 0.2;
    const VoterOutput oa = voter_.Step(in, a, t), ob = voter_.Step(in, b, t);
    ASSERT_EQ(oa.meters_excluded, ob.meters_excluded) << k;
    ASSERT_EQ(oa.meter, ob.meter) << k;
    if (k < 5) {
      ASSERT_EQ(ob.meter[0], MeterStatus::kOk) << k;
    }
  }
  EXPECT_EQ(b.meter[0], MeterStatus::kDisagrees);
}

TEST(SensorVoter, StatusNames) {
  EXPECT_STREQ(MeterStatusName(MeterStatus::kOk), "ok");
  EXPECT_STREQ(MeterStatusName(MeterStatus::kDisagrees), "disagrees");
  EXPECT_STREQ(MeterStatusName(MeterStatus::kFrozen), "frozen");
}

}  // namespace
}  // namespace hil::control
