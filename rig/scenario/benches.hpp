// The paper's simulations and dives as runnable experiments: Section IV.B (Tables 1-2),
// IV.C (Tables 3-4, Fig. 15), IV.D (Figs. 17-21) and Section V's two lake dives (Tables 6-7).
// Each returns the figures the paper tabulates and the time series its figures plot.
#pragma once

#include <array>
#include <string>

#include "config/params.hpp"
#include "config/reproduce_params.hpp"
#include "rig/report/time_series.hpp"
#include "rig/scenario/closed_loop.hpp"

namespace hil::rig {

/// The ideal speed trajectories of Section IV.B.
enum class Curve { kSinusoidal, kRamp, kDiving };
/// "sinusoidal", "ramp", "diving".
const char* CurveName(Curve c);
/// "arbfnn-bsmc" or "pid".
const char* ControllerName(SpeedControllerKind k);

/// The two readings of the units of Section IV's uncertainty forms (docs/reproduce.md).
enum class SectionIvUnits {
  kCable,  ///< x1 the cable speed v in m/min, lambda_1 = c cos(v^2) in m/min/s: the paper's figures
  kMotor,  ///< x1 the motor speed in rad/s, lambda_1 = c cos(x1^2) in rad/s^2
};
/// "cable_m_per_min" or "motor_rad_s".
const char* UnitsName(SectionIvUnits u);
/// The uncertainty forms of config/reproduce.yaml for a reading.
const config::UncertaintyForms& Forms(const config::ReproduceParams& r, SectionIvUnits u);

/// A speed reference and its derivatives, m/min, m/min/s, m/min/s^2.
struct CurvePoint {
  double v = 0, dv = 0, ddv = 0;
};
/// The curve at time t.
CurvePoint EvaluateCurve(const config::CurveParams& p, Curve c, double t);

/// Table 1's row and Table 2's row for one curve and controller.
struct SpeedMetrics {
  double avg_steady_error = 0, max_steady_error = 0, max_overshoot = 0;  ///< Table 1, m/min
  double max_abs_error = 0, adjustment_period_s = 0;                     ///< Table 2
  int oscillation_times = 0;
};

/// One single-winch simulation: the metrics and the series (t, reference, speed, error, valve).
struct SpeedBenchResult {
  SpeedMetrics metrics;
  report::TimeSeries series;
};

/// Section IV.B: one winch on the test stand (the linearised model (27), Table 9's load),
/// tracking a curve under the regular uncertainties, or with the sudden change if sudden, the
/// uncertainties read in units u.
SpeedBenchResult RunSpeedBench(const config::Params& p, const config::ReproduceParams& r, SectionIvUnits u, Curve c,
                               SpeedControllerKind k, bool sudden);

/// Which uncertainty case of Section IV.C.
enum class SyncCase { kLongTerm, kTransient };

/// Tables 3-4: average speeds and e_ij after the offsets start; Fig. 15: the largest |e_1i|.
struct SyncBenchResult {
  std::array<double, 4> speeds_m_per_min{};
  std::array<std::array<double, 4>, 4> e{};
  double max_abs_e1_m_per_min = 0;   ///< largest |e_1i| over the run (the transient case)
  double mean_abs_e1_m_per_min = 0;  ///< mean over the samples from the onset of max_i |e_1i|
  report::TimeSeries series;
};

/// Section IV.C: four tension winches at a constant instruction with different uncertainties
/// (read in units u), with or without layer 2.
SyncBenchResult RunSyncBench(const config::Params& p, const config::ReproduceParams& r, SectionIvUnits u, SyncCase c,
                             bool sync);

/// One run of Figs. 17-21.
struct AttitudeBenchResult {
  double heel0_deg = 0, trim0_deg = 0, epsilon = 0;
  double settle_time_s = 0;  ///< first time both inclinometer readings are inside the safety range; -1 never
  double overshoot_deg = 0;  ///< largest swing of either angle past zero
  report::TimeSeries series;
};

/// Section IV.D: the full plant and all three layers from an unsatisfactory attitude.
AttitudeBenchResult RunAttitudeBench(const config::Params& p, const config::ReproduceParams& r, double heel0_deg,
                                     double trim0_deg, double epsilon_m);

/// |x| statistics over a run.
struct AbsStats {
  double avg = 0, max = 0, min = 0;
};

/// Options of one dive.
struct DiveOptions {
  double from_m = 10, to_m = 40, speed_m_per_min = 1.5, heel0_deg = 0, trim0_deg = 0;
  SpeedControllerKind controller = SpeedControllerKind::kArbfnnBsmc;
  bool sync = true;
  std::uint64_t seed = 1;
  double settle_s = 120;    ///< simulated after the planned profile ends
  config::WorldSpec world;  ///< the plant's world (the lake by default)
};

/// Tables 6-7 and Section II.E's verdict for one dive.
struct DiveResult {
  DiveOptions options;
  AbsStats depth_error_m, velocity_error_m_per_min, velocity_error_pct, heel_deg, trim_deg;
  /// Signed heel and trim over the run: min, avg, max (AbsStats' fields hold them as they are).
  AbsStats heel_signed_deg, trim_signed_deg;
  double max_tension_kn = 0;                      ///< the largest cable tension over the run, any of the eight
  double final_heel_deg = 0, final_trim_deg = 0;  ///< the true attitude at the end
  bool ends_in_safety_range = false;              ///< the inclinometer reads inside layer 1's safety range at the end
  double final_depth_error_m = 0;
  bool req_depth = false, req_speed = false, req_attitude = false;
  double sim_time_s = 0;
  report::TimeSeries series{{"t_s"}, 0};
};

/// Section V: one closed-loop dive of the full plant with all three layers.
DiveResult RunDive(const config::Params& p, const DiveOptions& o);

}  // namespace hil::rig
