// The Section IV simulations and Section V dives that `hil-rig reproduce` runs: speed curves,
// uncertainty forms, windows and missions. The paper draws the curves (Figs. 13-14) but gives
// no formulas; the values here are the choices of docs/reproduce.md. The user-facing source is
// config/reproduce.yaml (loaded by reproduce_loader.hpp, which rejects missing, unknown and
// out-of-range keys); a test checks that it equals these defaults.
#pragma once

namespace hil::config {

/// The three ideal speed trajectories of Section IV.B, in m/min.
struct CurveParams {
  double sine_base_m_per_min = 1.5;
  double sine_amplitude_m_per_min = 0.1;
  double sine_period_s = 20.0;
  double ramp_start_m_per_min = 1.0;
  double ramp_slope_m_per_min_per_s = 0.03;
  double dive_start_m_per_min = 1.0;  ///< diving curve: cosine rise from this speed ...
  double dive_speed_m_per_min = 1.5;  ///< ... to the dive speed, then constant
  double dive_rise_time_s = 18.0;

  bool operator==(const CurveParams&) const = default;
};

/// Layer-3 simulations (Tables 1 and 2): what both readings of the units share.
struct SpeedBenchParams {
  double duration_s = 20.0;
  double adjusting_period_s = 2.0;    ///< Table 1: before this, overshoot; after, steady state
  double sudden_start_s = 12.0;       ///< the sudden change of Table 2 ("t = 12 s")
  double settle_band_fraction = 0.1;  ///< Table 2: band = this fraction of the own peak error

  bool operator==(const SpeedBenchParams&) const = default;
};

/// Layer-2 simulations (Tables 3-4, Fig. 15), four tension winches: what both readings share.
struct SyncBenchParams {
  double duration_s = 20.0;
  double speed_m_per_min = 2.0;     ///< the four instructions, constant (Table 3's V_i at zero offset)
  double offset_start_s = 7.5;      ///< long-term different uncertainties after 7.5 s
  double transient_start_s = 10.0;  ///< Fig. 15: transient different uncertainties at 10 s

  bool operator==(const SyncBenchParams&) const = default;
};

/// The compound uncertainties of Section IV.B-C in one reading of their units
/// (docs/reproduce.md, "Units of Section IV"): lambda_1's amplitudes and offsets are
/// accelerations of x1 (m/min/s of the cable speed, or rad/s^2 of the motor speed), lambda_2's
/// are N m/s of the motor torque x2 = T_s in both readings.
struct UncertaintyForms {
  double lambda1_regular = 0.02;      ///< Section IV.B: lambda_1 = c cos(x1^2)
  double lambda2_regular = 20.0;      ///< Section IV.B: lambda_2 = c cos(x2^2), N m/s
  double lambda1_sudden = 20.0;       ///< lambda_1's amplitude at t = 12 s
  double lambda2_sudden = 20000.0;    ///< lambda_2's amplitude at t = 12 s, N m/s
  double sudden_duration_s = 0.1;     ///< "t = 12 s" read as a window this long
  double offset_step = -2.0;          ///< Section IV.C: winch i gets the offset i * step
  double transient_base = 10.0;       ///< Fig. 15: winch i gets base + (i-1) * step ...
  double transient_step = 20.0;       ///< ... = 10, 30, 50, 70
  double transient_duration_s = 0.1;  ///< "at 10 s" read as a window this long

  bool operator==(const UncertaintyForms&) const = default;
};

/// Layer-1 simulations (Figs. 17-21).
struct AttitudeBenchParams {
  double start_depth_m = 10.0;
  double target_depth_m = 100.0;
  double speed_m_per_min = 2.0;  ///< V_t1..V_t4 = 2 m/min
  double heel0_deg = 3.0;        ///< the four initial attitudes are (+-heel0, +-trim0)
  double trim0_deg = 2.0;
  double max_time_s = 3000.0;
  double hold_after_settle_s = 60.0;  ///< keep simulating this long after the safety range

  bool operator==(const AttitudeBenchParams&) const = default;
};

/// The two lake dives (Tables 6-7), from and to depths at speeds, and the initial attitude
/// (level: in the lake world the attitude over the dive is the rig's result).
struct LakeDiveParams {
  double from_m = 10.0;
  double to_m = 40.0;
  double speed_m_per_min = 1.5;
  double heel0_deg = 0.0;
  double trim0_deg = 0.0;

  bool operator==(const LakeDiveParams&) const = default;
};

/// Everything `reproduce` needs beyond the plant and controller parameters.
struct ReproduceParams {
  CurveParams curves;
  SpeedBenchParams speed;
  SyncBenchParams sync;
  UncertaintyForms cable_units;  ///< x1 the cable speed in m/min: the units of the paper's figures
  UncertaintyForms motor_units;  ///< x1 the motor speed in rad/s
  AttitudeBenchParams attitude;
  LakeDiveParams dive1;
  LakeDiveParams dive2{20.0, 50.0, 2.0, 0.0, 0.0};
  double dive_settle_s = 120.0;  ///< simulated after the profile ends, for the final error

  bool operator==(const ReproduceParams&) const = default;
};

}  // namespace hil::config
