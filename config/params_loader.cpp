#include "config/params_loader.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <span>
#include <sstream>
#include <system_error>
#include <utility>

namespace hil::config {
namespace {

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) {
    if (!out.empty()) out += ", ";
    out += s;
  }
  return out;
}

std::string_view Trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// The text a node shows in a message: a scalar as written, a collection in flow style.
std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined()) return std::string(kMissingValue);
  if (node.IsNull()) return "";
  if (node.IsScalar()) return node.Scalar();
  YAML::Node flow = YAML::Clone(node);  // parsed nodes remember block style: override it
  flow.SetStyle(YAML::EmitterStyle::Flow);
  YAML::Emitter out;
  out << flow;
  std::string text = out.good() ? out.c_str() : (node.IsSequence() ? "<sequence>" : "<mapping>");
  if (text.size() > kMaxValueChars) text = text.substr(0, kMaxValueChars) + "...";
  return text;
}

std::string KeyText(const YAML::Node& key) { return key.IsScalar() ? key.Scalar() : Describe(key); }

enum class NumberStatus { kOk, kNotNumber, kNotFinite };

// A YAML 1.2 core-schema float or int as written in a plain scalar; .nan/.inf (any case and
// sign) and anything that overflows a double are "not finite".
NumberStatus ParseNumber(std::string_view text, double& out) {
  std::string_view t = text;
  if (!t.empty() && t.front() == '+') {
    t.remove_prefix(1);
    if (!t.empty() && (t.front() == '+' || t.front() == '-')) return NumberStatus::kNotNumber;
  }
  std::string_view unsigned_part = t;
  if (!unsigned_part.empty() && unsigned_part.front() == '-') unsigned_part.remove_prefix(1);
  std::string lower(unsigned_part);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == ".nan" || lower == ".inf" || lower == "nan" || lower == "inf" || lower == "infinity") {
    return NumberStatus::kNotFinite;
  }
  // from_chars would accept "nan(...)" and friends: insist on the decimal-number alphabet.
  if (t.empty() || t.find_first_not_of("0123456789+-.eE") != std::string_view::npos) {
    return NumberStatus::kNotNumber;
  }
  const char* end = t.data() + t.size();
  const auto [ptr, ec] = std::from_chars(t.data(), end, out, std::chars_format::general);
  if (ptr != end) return NumberStatus::kNotNumber;
  if (ec == std::errc::result_out_of_range) return NumberStatus::kNotFinite;
  if (ec != std::errc()) return NumberStatus::kNotNumber;
  return std::isfinite(out) ? NumberStatus::kOk : NumberStatus::kNotFinite;
}

bool IsNumericTag(const std::string& tag) {
  return tag.empty() || tag == "?" || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
}

// ---------------------------------------------------------------------------------------------
// The binding table: every member of every sub-struct of Params, its range, in file order.

constexpr Range kPos = Range::Positive();
constexpr Range kNonNeg = Range::NonNegative();
constexpr Range kFraction = Range::OpenClosed(0.0, 1.0);                     // (0, 1]
constexpr Range kRightAngle = Range::OpenClosed(0.0, 1.5707963267948966);    // (0, 90 deg]
constexpr Range kSafeAngle = Range::OpenClosed(0.0, 0.5235987755982988);     // (0, 30 deg]
constexpr Range kResolutionAngle = Range::Closed(0.0, 0.17453292519943295);  // [0, 10 deg]
constexpr Range kMooringRatio = Range::Closed(0.0, 10.0);
constexpr Range kSamplePeriod = Range::Closed(0.0, 1.0);  // s, 0: every sample
constexpr Range kCurrentSpeed = Range::Closed(0.0, 2.0);  // m/s (4 kn)
constexpr Range kUnitFraction = Range::Closed(0.0, 1.0);
constexpr Range kDirection = Range::Closed(-3.141592653589793, 3.141592653589793);
constexpr Range kDirectionSwing = Range::Closed(0.0, 3.141592653589793);
constexpr Range kLiftSlope = Range::Closed(0.0, 6.283185307179586);  // at most a 2-D plate's 2 pi
constexpr Range kOffset = Range::Closed(-5.0, 5.0);                  // m, within the hull
constexpr Range kSpread = Range::Closed(0.0, 30.0);                  // percent; 3 sigma stays > 0
constexpr Range kPlantStep = Range::OpenClosed(0.0, 0.001);          // the plant step: at most 1 ms
// Classic CAN's bit rates, 10 kbit/s..1 Mbit/s (CiA 301).
constexpr Range kCanBitRate = Range::Closed(CanParams::kMinBitRate_bps, CanParams::kMaxBitRate_bps);

template <class S>
struct Field {
  std::string_view key;
  double S::*member;
  Range range;
};

// The key is the member's own name, so the YAML key cannot drift from the C++ name.
#define HIL_FIELD(S, member, range) \
  Field<S> { #member, &S::member, range }

constexpr Field<PlatformParams> kPlatform[] = {
    HIL_FIELD(PlatformParams, length_m, kPos),
    HIL_FIELD(PlatformParams, width_m, kPos),
    HIL_FIELD(PlatformParams, height_m, kPos),
    HIL_FIELD(PlatformParams, mass_kg, kPos),
    HIL_FIELD(PlatformParams, added_mass_kg, kNonNeg),
    HIL_FIELD(PlatformParams, roll_inertia_kg_m2, kPos),
    HIL_FIELD(PlatformParams, pitch_inertia_kg_m2, kPos),
    HIL_FIELD(PlatformParams, added_roll_inertia_kg_m2, kNonNeg),
    HIL_FIELD(PlatformParams, added_pitch_inertia_kg_m2, kNonNeg),
    HIL_FIELD(PlatformParams, net_buoyancy_n, kPos),  // the cables must be taut at rest
    HIL_FIELD(PlatformParams, water_density_kg_m3, kPos),
    HIL_FIELD(PlatformParams, drag_coefficient, kNonNeg),
    HIL_FIELD(PlatformParams, drag_area_m2, kPos),
    HIL_FIELD(PlatformParams, heave_damping_n_s_per_m, kNonNeg),
    HIL_FIELD(PlatformParams, roll_damping_n_m_s_per_rad, kNonNeg),
    HIL_FIELD(PlatformParams, pitch_damping_n_m_s_per_rad, kNonNeg),
};

constexpr Field<GeometryParams> kGeometry[] = {
    HIL_FIELD(GeometryParams, tension_arm_x_m, kPos),     HIL_FIELD(GeometryParams, tension_arm_y_m, kPos),
    HIL_FIELD(GeometryParams, mooring_arm_x_m, kPos),     HIL_FIELD(GeometryParams, mooring_arm_y_m, kPos),
    HIL_FIELD(GeometryParams, fairlead_depth_m, kNonNeg), HIL_FIELD(GeometryParams, anchor_depth_m, kPos),
};

constexpr Field<CableParams> kCable[] = {
    HIL_FIELD(CableParams, axial_stiffness_n, kPos),
    HIL_FIELD(CableParams, damping_time_s, kNonNeg),
    HIL_FIELD(CableParams, mooring_tension_ratio, kMooringRatio),
};

constexpr Field<WinchParams> kWinch[] = {
    HIL_FIELD(WinchParams, drum_radius_m, kPos),
    HIL_FIELD(WinchParams, reduction_ratio, kPos),
    HIL_FIELD(WinchParams, valve_gain_m_per_v, kPos),
    HIL_FIELD(WinchParams, flow_coefficient, kFraction),
    HIL_FIELD(WinchParams, area_gradient_m, kPos),
    HIL_FIELD(WinchParams, supply_pressure_pa, kPos),
    HIL_FIELD(WinchParams, oil_density_kg_m3, kPos),
    HIL_FIELD(WinchParams, displacement_m3_per_rev, kPos),
    HIL_FIELD(WinchParams, volume_m3, kPos),
    HIL_FIELD(WinchParams, bulk_modulus_pa, kPos),
    HIL_FIELD(WinchParams, leakage_m5_per_n_s, kNonNeg),
    HIL_FIELD(WinchParams, inertia_kg_m2, kPos),
    HIL_FIELD(WinchParams, damping_n_s_per_m, kNonNeg),
    HIL_FIELD(WinchParams, nominal_load_pressure_pa, kNonNeg),  // and < supply: cross-check
    HIL_FIELD(WinchParams, valve_limit_v, kPos),
};

constexpr Field<SensorParams> kSensors[] = {
    HIL_FIELD(SensorParams, depth_range_max_m, kPos),
    HIL_FIELD(SensorParams, depth_resolution_m, kNonNeg),  // 0: no quantisation
    HIL_FIELD(SensorParams, depth_noise_std_m, kNonNeg),
    HIL_FIELD(SensorParams, depth_sample_period_s, kSamplePeriod),  // 0: every sample
    HIL_FIELD(SensorParams, inclinometer_range_rad, kRightAngle),
    HIL_FIELD(SensorParams, inclinometer_resolution_rad, kResolutionAngle),
    HIL_FIELD(SensorParams, inclinometer_noise_std_rad, kNonNeg),
    HIL_FIELD(SensorParams, inclinometer_sample_period_s, kSamplePeriod),
    HIL_FIELD(SensorParams, speed_noise_std_rad_s, kNonNeg),
    HIL_FIELD(SensorParams, speed_resolution_rad_s, kNonNeg),
    HIL_FIELD(SensorParams, pressure_noise_std_pa, kNonNeg),
    HIL_FIELD(SensorParams, pressure_resolution_pa, kNonNeg),
};

constexpr Field<WorldParams> kWorld[] = {
    HIL_FIELD(WorldParams, current_speed_m_s, kCurrentSpeed),
    HIL_FIELD(WorldParams, current_speed_variation, kUnitFraction),
    HIL_FIELD(WorldParams, current_direction_rad, kDirection),
    HIL_FIELD(WorldParams, current_direction_variation_rad, kDirectionSwing),
    HIL_FIELD(WorldParams, current_period_s, kPos),
    HIL_FIELD(WorldParams, current_drag_coefficient, kNonNeg),
    HIL_FIELD(WorldParams, current_lift_slope_per_rad, kLiftSlope),
    HIL_FIELD(WorldParams, current_centre_height_m, kOffset),
    HIL_FIELD(WorldParams, cog_offset_x_m, kOffset),
    HIL_FIELD(WorldParams, cog_offset_y_m, kOffset),
    HIL_FIELD(WorldParams, winch_spread_pct, kSpread),
};

constexpr Field<DivePlannerParams> kPlanner[] = {
    HIL_FIELD(DivePlannerParams, safe_heel_rad, kSafeAngle),
    HIL_FIELD(DivePlannerParams, safe_trim_rad, kSafeAngle),
    HIL_FIELD(DivePlannerParams, limit_heel_rad, kSafeAngle),
    HIL_FIELD(DivePlannerParams, limit_trim_rad, kSafeAngle),
    HIL_FIELD(DivePlannerParams, limit_depth_error_m, kPos),
    HIL_FIELD(DivePlannerParams, limit_speed_error_pct, kPos),
    HIL_FIELD(DivePlannerParams, epsilon_m, kPos),
    HIL_FIELD(DivePlannerParams, accel_time_s, kPos),
    HIL_FIELD(DivePlannerParams, max_accel_m_per_min_per_s, kPos),
    HIL_FIELD(DivePlannerParams, depth_gain_per_s, kNonNeg),
    HIL_FIELD(DivePlannerParams, heave_damping_gain_per_s, kNonNeg),  // 0: off
    HIL_FIELD(DivePlannerParams, heave_damping_washout_s, kPos),
    HIL_FIELD(DivePlannerParams, heave_damping_filter_s, kNonNeg),  // 0: unfiltered
    HIL_FIELD(DivePlannerParams, max_speed_m_per_min, kPos),
    HIL_FIELD(DivePlannerParams, min_speed_m_per_min, kPos),
    HIL_FIELD(DivePlannerParams, arrival_tolerance_m, kPos),
    HIL_FIELD(DivePlannerParams, hold_deadband_m, kPos),
    HIL_FIELD(DivePlannerParams, hold_settle_m, kPos),
    HIL_FIELD(DivePlannerParams, hold_speed_m_per_min, kPos),
    HIL_FIELD(DivePlannerParams, attitude_gain_per_s, kNonNeg),
    HIL_FIELD(DivePlannerParams, attitude_release_fraction, kFraction),
    HIL_FIELD(DivePlannerParams, tension_alarm_fraction, kFraction),
    HIL_FIELD(DivePlannerParams, slack_tension_n, kPos),
    HIL_FIELD(DivePlannerParams, slack_time_s, kPos),
    HIL_FIELD(DivePlannerParams, slack_follow_m_per_min, kPos),
    HIL_FIELD(DivePlannerParams, alarm_persistence_s, kNonNeg),
    HIL_FIELD(DivePlannerParams, sensor_max_age_s, kPos),
};

constexpr Field<SensorVotingParams> kSensorVoting[] = {
    HIL_FIELD(SensorVotingParams, disagree_threshold_m, kPos),  // 0 would exclude every meter at its noise
    HIL_FIELD(SensorVotingParams, disagree_time_s, kNonNeg),    // 0: at once
    HIL_FIELD(SensorVotingParams, frozen_time_s, kPos),         // > 0: a held reading repeats between samples
    HIL_FIELD(SensorVotingParams, frozen_motion_m, kPos),       // > 0: a still platform is not a frozen meter
    HIL_FIELD(SensorVotingParams, agree_time_s, kNonNeg),       // 0: back at the first agreeing sample
    HIL_FIELD(SensorVotingParams, inclinometer_threshold_rad, kSafeAngle),
    HIL_FIELD(SensorVotingParams, inclinometer_time_s, kNonNeg),
};

constexpr Field<SyncParams> kSync[] = {
    HIL_FIELD(SyncParams, load_sharing_gain_m_per_min_per_kn, kNonNeg),
    HIL_FIELD(SyncParams, load_sharing_time_s, kPos),
    HIL_FIELD(SyncParams, tension_gain, kNonNeg),
    HIL_FIELD(SyncParams, mooring_gain, kNonNeg),
    HIL_FIELD(SyncParams, min_speed_m_per_min, kPos),
};

constexpr Field<ArbfnnParams> kArbfnn[] = {
    HIL_FIELD(ArbfnnParams, k1, kPos),
    HIL_FIELD(ArbfnnParams, k2, kPos),
    HIL_FIELD(ArbfnnParams, lambda_s, kPos),
    HIL_FIELD(ArbfnnParams, eta_s, kNonNeg),
    HIL_FIELD(ArbfnnParams, r1, kPos),
    HIL_FIELD(ArbfnnParams, r2, kPos),
    HIL_FIELD(ArbfnnParams, tau1, kPos),
    HIL_FIELD(ArbfnnParams, a, kNonNeg),
    HIL_FIELD(ArbfnnParams, mu11, kPos),
    HIL_FIELD(ArbfnnParams, mu12, kPos),
    HIL_FIELD(ArbfnnParams, mu21, kPos),
    HIL_FIELD(ArbfnnParams, mu22, kPos),
    HIL_FIELD(ArbfnnParams, rbf_width_1_rad_s, kPos),
    HIL_FIELD(ArbfnnParams, rbf_spacing_1_rad_s, kPos),
    HIL_FIELD(ArbfnnParams, rbf_width_2_n_m, kPos),
    HIL_FIELD(ArbfnnParams, rbf_spacing_2_n_m, kPos),
    HIL_FIELD(ArbfnnParams, adaptation_limit, kPos),
    HIL_FIELD(ArbfnnParams, tau1_floor, kNonNeg),
    HIL_FIELD(ArbfnnParams, leakage_per_s, kNonNeg),
    HIL_FIELD(ArbfnnParams, command_filter_hz, kNonNeg),
    HIL_FIELD(ArbfnnParams, dead_zone_z1_rad_s, kNonNeg),
    HIL_FIELD(ArbfnnParams, dead_zone_s_n_m, kNonNeg),
    HIL_FIELD(ArbfnnParams, max_torque_fraction, kFraction),
};

constexpr Field<PidParams> kPid[] = {
    HIL_FIELD(PidParams, kp_v_per_rad_s, kNonNeg), HIL_FIELD(PidParams, ki_v_per_rad, kNonNeg),
    HIL_FIELD(PidParams, kd_v_s_per_rad, kNonNeg), HIL_FIELD(PidParams, derivative_filter_s, kNonNeg),  // 0: unfiltered
};

constexpr Field<SpeedLoopParams> kSpeedLoop[] = {
    HIL_FIELD(SpeedLoopParams, reference_filter_hz, kPos),
    HIL_FIELD(SpeedLoopParams, max_accel_rad_s2, kNonNeg),  // 0: unbounded
    HIL_FIELD(SpeedLoopParams, brake_delay_s, kPos),
    HIL_FIELD(SpeedLoopParams, brake_speed_rad_s, kNonNeg),
    HIL_FIELD(SpeedLoopParams, supervise_error_rad_s, kPos),
    HIL_FIELD(SpeedLoopParams, supervise_time_s, kPos),
    HIL_FIELD(SpeedLoopParams, stall_speed_rad_s, kPos),
    HIL_FIELD(SpeedLoopParams, feedback_timeout_s, kPos),  // and 2..50 layer-3 periods: cross-check
};

constexpr Field<RateParams> kRates[] = {
    HIL_FIELD(RateParams, plant_step_s, kPlantStep),
    HIL_FIELD(RateParams, speed_period_s, kPos),    // and a multiple of the step: cross-check
    HIL_FIELD(RateParams, sync_period_s, kPos),     // "
    HIL_FIELD(RateParams, planner_period_s, kPos),  // "
};

constexpr Field<CanParams> kCan[] = {
    HIL_FIELD(CanParams, bitrate_bps, kCanBitRate),
};

constexpr Range kPanelDepth = Range::Closed(1.0, 100.0);  // what hil-master accepts, m
constexpr Range kPanelSpeed = Range::Closed(0.1, 3.5);    // m/min
constexpr Field<PanelParams> kPanel[] = {
    HIL_FIELD(PanelParams, min_target_depth_m, kPanelDepth),
    HIL_FIELD(PanelParams, max_target_depth_m, kPanelDepth),
    HIL_FIELD(PanelParams, min_speed_m_per_min, kPanelSpeed),
    HIL_FIELD(PanelParams, max_speed_m_per_min, kPanelSpeed),
};

#undef HIL_FIELD

// Compile-time guard: a table covers its struct (all members are doubles, so the count must
// match the size) and binds each member and each key once.
template <class S, std::size_t N>
constexpr bool CoversEachMemberOnce(const Field<S> (&table)[N]) {
  if (sizeof(S) != N * sizeof(double)) return false;
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = i + 1; j < N; ++j) {
      if (table[i].member == table[j].member || table[i].key == table[j].key) return false;
    }
  }
  return true;
}
static_assert(CoversEachMemberOnce(kPlatform), "kPlatform must bind every PlatformParams member");
static_assert(CoversEachMemberOnce(kGeometry), "kGeometry must bind every GeometryParams member");
static_assert(CoversEachMemberOnce(kCable), "kCable must bind every CableParams member");
static_assert(CoversEachMemberOnce(kWinch), "kWinch must bind every WinchParams member");
static_assert(CoversEachMemberOnce(kSensors), "kSensors must bind every SensorParams member");
static_assert(CoversEachMemberOnce(kWorld), "kWorld must bind every WorldParams member");
static_assert(CoversEachMemberOnce(kPlanner), "kPlanner must bind every DivePlannerParams member");
static_assert(CoversEachMemberOnce(kSensorVoting), "kSensorVoting must bind every SensorVotingParams member");
static_assert(CoversEachMemberOnce(kSync), "kSync must bind every SyncParams member");
static_assert(CoversEachMemberOnce(kArbfnn), "kArbfnn must bind every ArbfnnParams member");
static_assert(CoversEachMemberOnce(kPid), "kPid must bind every PidParams member");
static_assert(CoversEachMemberOnce(kSpeedLoop), "kSpeedLoop must bind every SpeedLoopParams member");
static_assert(CoversEachMemberOnce(kRates), "kRates must bind every RateParams member");
static_assert(CoversEachMemberOnce(kCan), "kCan must bind every CanParams member");
static_assert(CoversEachMemberOnce(kPanel), "kPanel must bind every PanelParams member");

// Calls f(section name, member pointer into Params, that section's table) for every section,
// in params.yaml order; the name is again the member's own name.
template <class F>
constexpr void ForEachSection(F&& f) {
#define HIL_SECTION(member, table) f(#member, &Params::member, std::span(table))
  HIL_SECTION(platform, kPlatform);
  HIL_SECTION(geometry, kGeometry);
  HIL_SECTION(cable, kCable);
  HIL_SECTION(winch, kWinch);
  HIL_SECTION(sensors, kSensors);
  HIL_SECTION(world, kWorld);
  HIL_SECTION(planner, kPlanner);
  HIL_SECTION(sensor_voting, kSensorVoting);
  HIL_SECTION(sync, kSync);
  HIL_SECTION(arbfnn, kArbfnn);
  HIL_SECTION(pid, kPid);
  HIL_SECTION(speed_loop, kSpeedLoop);
  HIL_SECTION(rates, kRates);
  HIL_SECTION(can, kCan);
  HIL_SECTION(panel, kPanel);
#undef HIL_SECTION
}

constexpr std::size_t CountBoundMembers() {
  std::size_t n = 0;
  ForEachSection([&n](std::string_view, auto, auto table) { n += table.size(); });
  return n;
}
static_assert(CountBoundMembers() * sizeof(double) == sizeof(Params),
              "ForEachSection must list every sub-struct of Params");

// ---------------------------------------------------------------------------------------------
// Cross-key checks that a per-key range cannot express.

void RequireMultipleOfStep(double period, const char* key, double step, std::string_view source) {
  const double ratio = period / step;
  const double n = std::round(ratio);
  if (n >= 1.0 && std::abs(ratio - n) <= 1e-9 * n) return;
  const double below = std::floor(ratio) * step;
  const double above = (std::floor(ratio) + 1.0) * step;
  std::string hint = FormatNumber(step) + " such as ";
  if (below > 0.0) hint += FormatNumber(below) + " or ";
  hint += FormatNumber(above);
  throw ConfigError(std::string(source), std::string("rates.") + key, FormatNumber(period),
                    "is not an integer multiple of rates.plant_step_s = " + FormatNumber(step),
                    "a multiple of " + hint);
}

void CheckCrossKeys(const Params& p, std::string_view source) {
  const RateParams& r = p.rates;
  RequireMultipleOfStep(r.speed_period_s, "speed_period_s", r.plant_step_s, source);
  RequireMultipleOfStep(r.sync_period_s, "sync_period_s", r.plant_step_s, source);
  RequireMultipleOfStep(r.planner_period_s, "planner_period_s", r.plant_step_s, source);
  // The command filter of ARBFNN-BSMC is a semi-implicit Euler at the layer-3 period. With
  // a = 2 pi f T its poles are the roots of z^2 - (2 - 2a - a^2) z + (1 - 2a); Jury's test puts
  // both inside the unit circle only for a < 2 (sqrt 2 - 1) = 0.828 (at a = 0.94, 30 Hz at 5 ms,
  // one pole is at -1.39 and the filter diverges).
  const double w_dt = 2.0 * std::numbers::pi * p.arbfnn.command_filter_hz * r.speed_period_s;
  const double w_dt_max = 2.0 * (std::numbers::sqrt2 - 1.0);
  if (!(w_dt < w_dt_max))
    throw ConfigError(
        std::string(source), "arbfnn.command_filter_hz", FormatNumber(p.arbfnn.command_filter_hz),
        "is too fast for rates.speed_period_s = " + FormatNumber(r.speed_period_s) +
            " (the filter is stable only for 2 pi f T < 2 (sqrt 2 - 1) = 0.828)",
        "a frequency in [0, " +
            FormatNumber(std::floor(10.0 * w_dt_max / (2.0 * std::numbers::pi * r.speed_period_s)) / 10.0) + "] Hz");
  // A drive's feedback may be one period late on a healthy link; it is lost well before the
  // drive's heartbeat timeout (0.25 s) would say so.
  const double fb = p.speed_loop.feedback_timeout_s, fb_max = std::min(0.25, 50.0 * r.speed_period_s);
  if (!(fb >= 2.0 * r.speed_period_s - 1e-12 && fb <= fb_max + 1e-12))
    throw ConfigError(std::string(source), "speed_loop.feedback_timeout_s", FormatNumber(fb),
                      "is not 2..50 layer-3 periods (rates.speed_period_s = " + FormatNumber(r.speed_period_s) +
                          ") below the drives' heartbeat timeout (0.25 s)",
                      "a time in [" + FormatNumber(2.0 * r.speed_period_s) + ", " + FormatNumber(fb_max) + "] s");
  const PanelParams& pn = p.panel;
  if (!(pn.min_target_depth_m <= pn.max_target_depth_m))
    throw ConfigError(std::string(source), "panel.min_target_depth_m", FormatNumber(pn.min_target_depth_m),
                      "is above panel.max_target_depth_m = " + FormatNumber(pn.max_target_depth_m),
                      "a depth in [1, " + FormatNumber(pn.max_target_depth_m) + "] m");
  if (!(pn.min_speed_m_per_min <= pn.max_speed_m_per_min))
    throw ConfigError(std::string(source), "panel.min_speed_m_per_min", FormatNumber(pn.min_speed_m_per_min),
                      "is above panel.max_speed_m_per_min = " + FormatNumber(pn.max_speed_m_per_min),
                      "a speed in [0.1, " + FormatNumber(pn.max_speed_m_per_min) + "] m/min");
  const WinchParams& w = p.winch;
  if (!(w.nominal_load_pressure_pa < w.supply_pressure_pa)) {
    throw ConfigError(std::string(source), "winch.nominal_load_pressure_pa", FormatNumber(w.nominal_load_pressure_pa),
                      "is not below winch.supply_pressure_pa = " + FormatNumber(w.supply_pressure_pa),
                      "a number in [0, " + FormatNumber(w.supply_pressure_pa) + ")");
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------

bool Range::Contains(double v) const {
  if (!std::isfinite(v)) return false;
  const bool above_lo = lo_closed ? v >= lo : v > lo;
  const bool below_hi = hi_closed ? v <= hi : v < hi;
  return above_lo && below_hi;
}

std::string Range::Describe() const {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return std::string("a number in ") + (lo_closed ? "[" : "(") + FormatNumber(lo) + ", " + FormatNumber(hi) +
           (hi_closed ? "]" : ")");
  }
  if (has_lo) return std::string("a number ") + (lo_closed ? ">= " : "> ") + FormatNumber(lo);
  if (has_hi) return std::string("a number ") + (hi_closed ? "<= " : "< ") + FormatNumber(hi);
  return "a finite number";
}

std::string FormatNumber(double v) {
  // Shortest round-trip text: fixed notation if that is short ("0.0005", "15000000"), else
  // scientific with a bare exponent ("1.9e-11", "1e300" rather than to_chars's "1e+300").
  char buf[64];
  std::to_chars_result r = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::fixed);
  if (r.ec == std::errc() && r.ptr - buf <= 10) return std::string(buf, r.ptr);
  r = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::scientific);
  if (r.ec != std::errc()) return "?";
  std::string text(buf, r.ptr);
  const std::size_t e = text.find('e');
  if (e != std::string::npos) {
    std::string exponent = text.substr(e + 1);
    const bool negative = !exponent.empty() && exponent.front() == '-';
    if (!exponent.empty() && (exponent.front() == '-' || exponent.front() == '+')) exponent.erase(0, 1);
    exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
    text = text.substr(0, e + 1) + (negative ? "-" : "") + exponent;
  }
  return text;
}

// ---------------------------------------------------------------------------------------------

StrictSection::StrictSection(std::string name) : name_(std::move(name)) {}

StrictSection& StrictSection::Bind(std::string key, double* target, Range range) {
  fields_.push_back({std::move(key), target, range});
  return *this;
}

std::vector<std::string> StrictSection::Keys() const {
  std::vector<std::string> keys;
  keys.reserve(fields_.size());
  for (const auto& f : fields_) keys.push_back(f.key);
  return keys;
}

std::string StrictSection::DottedKey(std::string_view key) const {
  return name_.empty() ? std::string(key) : name_ + "." + std::string(key);
}

void StrictSection::Read(const YAML::Node& node, std::string_view source_name) const {
  const std::string file(source_name);
  const std::string list = "one of: " + Join(Keys());
  if (!node.IsDefined()) {
    throw ConfigError(file, name_, std::string(kMissingValue), "is missing", "a mapping with keys " + Join(Keys()));
  }
  if (!node.IsNull() && !node.IsMap()) {
    throw ConfigError(file, name_, Describe(node), "is not a mapping", "a mapping with keys " + Join(Keys()));
  }
  std::vector<bool> seen(fields_.size(), false);
  if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = KeyText(it->first);
      const YAML::Node value = it->second;
      const auto f = std::find_if(fields_.begin(), fields_.end(), [&](const Field& fd) { return fd.key == key; });
      if (f == fields_.end()) {
        throw ConfigError(file, DottedKey(key), Describe(value), "is not a known parameter", list);
      }
      const std::size_t index = static_cast<std::size_t>(f - fields_.begin());
      const std::string dotted = DottedKey(key);
      const std::string expected = f->range.Describe();
      if (seen[index]) {
        throw ConfigError(file, dotted, Describe(value), "is a second value for this key", "each key once");
      }
      seen[index] = true;
      if (value.IsNull()) throw ConfigError(file, dotted, "", "is empty", expected);
      if (!value.IsScalar()) throw ConfigError(file, dotted, Describe(value), "is not a number", expected);
      if (value.Tag() == "!") {
        throw ConfigError(file, dotted, value.Scalar(), "is quoted text, not a number", expected);
      }
      if (!IsNumericTag(value.Tag())) {
        throw ConfigError(file, dotted, value.Scalar(), "is tagged '" + value.Tag() + "', not a number", expected);
      }
      double v = 0.0;
      switch (ParseNumber(value.Scalar(), v)) {
        case NumberStatus::kNotNumber:
          throw ConfigError(file, dotted, value.Scalar(), "is not a number", expected);
        case NumberStatus::kNotFinite:
          throw ConfigError(file, dotted, value.Scalar(), "is not finite", expected);
        case NumberStatus::kOk:
          break;
      }
      if (!f->range.Contains(v)) {
        throw ConfigError(file, dotted, value.Scalar(), "is out of range", expected);
      }
      *f->target = v;
    }
  }
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    if (!seen[i]) {
      throw ConfigError(file, DottedKey(fields_[i].key), std::string(kMissingValue), "is missing",
                        fields_[i].range.Describe());
    }
  }
}

// ---------------------------------------------------------------------------------------------

StrictSection& StrictDocument::AddSection(std::string name) { return sections_.emplace_back(std::move(name)); }

std::vector<std::string> StrictDocument::SectionNames() const {
  std::vector<std::string> names;
  names.reserve(sections_.size());
  for (const auto& s : sections_) names.push_back(s.name());
  return names;
}

void StrictDocument::Read(std::string_view yaml_text, std::string_view source_name) const {
  Read(ParseYamlDocument(yaml_text, source_name), source_name);
}

void StrictDocument::Read(const YAML::Node& root, std::string_view source_name) const {
  const std::string file(source_name);
  const std::string names = Join(SectionNames());
  if (!root.IsNull() && !root.IsMap()) {
    throw ConfigError(file, "", Describe(root), "is not a mapping of sections", "a mapping with sections " + names);
  }
  std::vector<bool> seen(sections_.size(), false);
  if (root.IsMap()) {
    for (auto it = root.begin(); it != root.end(); ++it) {
      const std::string key = KeyText(it->first);
      const auto s =
          std::find_if(sections_.begin(), sections_.end(), [&](const StrictSection& sec) { return sec.name() == key; });
      if (s == sections_.end()) {
        throw ConfigError(file, key, Describe(it->second), "is not a known section", "one of: " + names);
      }
      const std::size_t index = static_cast<std::size_t>(s - sections_.begin());
      if (seen[index]) {
        throw ConfigError(file, key, Describe(it->second), "is a second copy of this section", "each section once");
      }
      seen[index] = true;
      s->Read(it->second, source_name);
    }
  }
  for (std::size_t i = 0; i < sections_.size(); ++i) {
    if (!seen[i]) {
      throw ConfigError(file, sections_[i].name(), std::string(kMissingValue), "is missing",
                        "a mapping with keys " + Join(sections_[i].Keys()));
    }
  }
}

namespace {

// Takes yaml-cpp's parse events and keeps none: for counting documents.
class IgnoreEvents : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// The number of documents in `text`, counting up to `cap`. Not YAML::LoadAll: for some inputs
// (e.g. "! ,\x02") yaml-cpp 0.7 parses an endless series of empty documents, and LoadAll never
// returns (found by fuzzing).
std::size_t CountDocuments(const std::string& text, std::size_t cap) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  IgnoreEvents events;
  std::size_t n = 0;
  while (n < cap && parser.HandleNextDocument(events)) ++n;
  return n;
}

}  // namespace

YAML::Node ParseYamlDocument(std::string_view yaml_text, std::string_view source_name) {
  const std::string text(yaml_text);
  constexpr std::size_t kMaxDocuments = 100;  // a count for the message, not a limit of the format
  std::size_t documents = 0;
  YAML::Node first;
  try {
    documents = CountDocuments(text, kMaxDocuments);
    if (documents == 1) first = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::string line;
    if (!e.mark.is_null()) {
      std::istringstream in(text);
      for (int i = 0; i <= e.mark.line && std::getline(in, line); ++i) {
      }
      if (in.fail()) line.clear();             // the mark is past the last line
      line = line.substr(0, line.find(" #"));  // drop a trailing comment
    }
    throw ConfigError(std::string(source_name), "", std::string(Trim(line)),
                      std::string("is not valid YAML (") + e.what() + ")", "a YAML mapping of sections");
  }
  if (documents > 1) {
    throw ConfigError(std::string(source_name), "", "---",
                      "starts a second YAML document (" + std::to_string(documents) +
                          (documents == kMaxDocuments ? " or more" : "") + " in all)",
                      "exactly one document");
  }
  return documents == 0 ? YAML::Node(YAML::NodeType::Null) : first;
}

bool IsPrintableText(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7F) return false;
    if (c < 0x80) {
      ++i;
      continue;
    }
    // A multi-byte sequence: its length from the lead byte, the shortest form, no surrogates,
    // nothing above U+10FFFF (RFC 3629).
    std::size_t n = 0;
    std::uint32_t cp = 0;
    if (c >= 0xC2 && c <= 0xDF) n = 1, cp = c & 0x1Fu;
    else if (c >= 0xE0 && c <= 0xEF) n = 2, cp = c & 0x0Fu;
    else if (c >= 0xF0 && c <= 0xF4) n = 3, cp = c & 0x07u;
    else return false;
    if (s.size() - i <= n) return false;  // truncated
    for (std::size_t j = 1; j <= n; ++j) {
      const auto b = static_cast<unsigned char>(s[i + j]);
      if ((b & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (b & 0x3Fu);
    }
    if ((n == 2 && cp < 0x800) || (n == 3 && (cp < 0x10000 || cp > 0x10FFFF)) || (cp >= 0xD800 && cp <= 0xDFFF))
      return false;
    if (cp >= 0x80 && cp <= 0x9F) return false;  // C1 control characters
    i += n + 1;
  }
  return true;
}

std::string ReadTextFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw ConfigError(path, "", "",
                      std::filesystem::is_directory(path, ec) ? "is a directory" : "is not a regular file",
                      "a readable YAML file");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ConfigError(
        path, "", "",
        "cannot be opened" + (err != 0 ? " (" + std::generic_category().message(err) + ")" : std::string()),
        "a readable YAML file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad() || text.bad()) {
    throw ConfigError(path, "", "", "cannot be read", "a readable YAML file");
  }
  return text.str();
}

// ---------------------------------------------------------------------------------------------

std::vector<ParamEntry> ListParams(const Params& p) {
  std::vector<ParamEntry> out;
  ForEachSection([&](std::string_view section, auto sub, auto table) {
    for (const auto& f : table) {
      out.push_back({std::string(section) + "." + std::string(f.key), (p.*sub).*(f.member), f.range});
    }
  });
  return out;
}

Params ParseParams(std::string_view yaml_text, std::string_view source_name) {
  Params p;
  StrictDocument doc;
  ForEachSection([&](std::string_view section, auto sub, auto table) {
    StrictSection& s = doc.AddSection(std::string(section));
    for (const auto& f : table) s.Bind(std::string(f.key), &((p.*sub).*(f.member)), f.range);
  });
  doc.Read(yaml_text, source_name);
  CheckCrossKeys(p, source_name);
  return p;
}

Params LoadParams(const std::string& path) { return ParseParams(ReadTextFile(path), path); }

Params DefaultParams() { return ParseParams(DefaultParamsYaml(), "built-in params.yaml"); }

std::string YamlText(const YAML::Node& v) {
  if (!v || v.IsNull()) return std::string(kMissingValue);
  if (v.IsScalar()) return v.Scalar();
  YAML::Node c = YAML::Clone(v);  // a parsed node keeps its block style: show it in one line
  c.SetStyle(YAML::EmitterStyle::Flow);
  YAML::Emitter e;
  e << c;
  return e.c_str();
}

}  // namespace hil::config
