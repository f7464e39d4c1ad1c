// Parameters of the plant and the three control layers, in SI units.
//
// Every field has a default that reproduces Xia et al. (IEEE Access 2018), Tables 8 and 9, or,
// where the paper is silent, the value justified in docs/model.md. The same values live in
// config/params.yaml, which is the user-facing source; the loader (params_loader.hpp) fills
// these structs from it and rejects missing, unknown, negative or non-numeric keys.
#pragma once

#include <array>
#include <cstdint>

namespace hil::config {

/// The eight cables and their winches by index: tension cables T1..T4, then mooring cables M1..M4
/// (docs/icd.md; the CANopen node ids are the index plus one).
inline constexpr std::array<const char*, 8> kCableNames{"T1", "T2", "T3", "T4", "M1", "M2", "M3", "M4"};

/// Platform body and hydrodynamics (Table 8; eq. (11)).
struct PlatformParams {
  double length_m = 50.4;                    ///< a_0
  double width_m = 18.0;                     ///< b_0
  double height_m = 2.0;                     ///< c_0
  double mass_kg = 2.32886e6;                ///< m_1
  double added_mass_kg = 1.32e7;             ///< Delta m
  double roll_inertia_kg_m2 = 6.29e7;        ///< about X1 (heel); Table 8 prints it as I_y
  double pitch_inertia_kg_m2 = 4.93e8;       ///< about Y1 (trim); Table 8 prints it as I_x
  double added_roll_inertia_kg_m2 = 2.05e8;  ///< Delta I_x
  double added_pitch_inertia_kg_m2 = 2.0e9;  ///< Delta I_y
  double net_buoyancy_n = 1.40e6;            ///< F_b - G at rest (upwards positive)
  double water_density_kg_m3 = 1000.0;       ///< rho_0 of the lake
  double drag_coefficient = 1.21;            ///< C_d of F_d = 0.5 C_d rho v^2 A (343.1 N at 1.5 m/min)
  double drag_area_m2 = 907.2;               ///< A = a_0 * b_0
  double heave_damping_n_s_per_m = 0.0;      ///< extra linear heave damping
  double roll_damping_n_m_s_per_rad = 0.0;   ///< extra linear roll damping
  double pitch_damping_n_m_s_per_rad = 0.0;  ///< extra linear pitch damping
};

/// Where the cables act on the platform and where they are anchored (Table 8; eqs. (1)-(8)).
struct GeometryParams {
  double tension_arm_x_m = 23.7;  ///< a'/2: longitudinal arm of the tension cables
  double tension_arm_y_m = 7.5;   ///< b'/2: lateral arm of the tension cables
  double mooring_arm_x_m = 25.2;  ///< a''/2: longitudinal arm of the mooring cables
  double mooring_arm_y_m = 7.5;   ///< b''/2: lateral arm of the mooring cables
  double fairlead_depth_m = 2.0;  ///< h_i: depth of every fairlead below the top surface (keel)
  double anchor_depth_m = 150.0;  ///< depth of the four gravity anchors (lake bed)
};

/// Elastic steel cables: taut-only spring-dampers.
struct CableParams {
  double axial_stiffness_n = 4.66e7;   ///< EA of one cable
  double damping_time_s = 0.05;        ///< internal (material) damping: c = damping_time * EA / L0
  double mooring_tension_ratio = 1.0;  ///< mooring / tension cable pretension at rest
};

/// One valve-controlled hydraulic motor with reducer and drum (Table 9; eqs. (13)-(16), (22)-(27)).
struct WinchParams {
  double drum_radius_m = 0.768;             ///< R (Table 9 calls it r)
  double reduction_ratio = 536.0;           ///< n
  double valve_gain_m_per_v = 1.25e-3;      ///< K
  double flow_coefficient = 0.61;           ///< C_d of the valve port
  double area_gradient_m = 0.785;           ///< omega
  double supply_pressure_pa = 1.5e7;        ///< P_s
  double oil_density_kg_m3 = 850.0;         ///< rho
  double displacement_m3_per_rev = 150e-6;  ///< D_m (150 ml/r)
  double volume_m3 = 1.47e-3;               ///< V_m
  double bulk_modulus_pa = 7.0e8;           ///< beta_e
  double leakage_m5_per_n_s = 1.9e-11;      ///< C_lm
  double inertia_kg_m2 = 152.06;            ///< J_m, referred to the motor shaft
  double damping_n_s_per_m = 800.0;         ///< B_m as printed: linear, at the cable
  double nominal_load_pressure_pa = 1.1e7;  ///< p_L of Table 9: linearisation point of b3
  double valve_limit_v = 10.0;              ///< |u| saturation of the valve amplifier
};

/// Sensors as installed in Section V.
struct SensorParams {
  double depth_range_max_m = 100.0;
  double depth_resolution_m = 0.01;
  double depth_noise_std_m = 0.005;                 ///< Table 5's +-0.01 m as 2 sigma
  double depth_sample_period_s = 0.1;               ///< each depth meter updates at 10 Hz, held between
  double inclinometer_range_rad = 0.174533;         ///< +-10 deg
  double inclinometer_resolution_rad = 1.74533e-4;  ///< 0.01 deg
  double inclinometer_noise_std_rad = 8.72665e-5;   ///< Table 5's +-0.01 deg as 2 sigma
  double inclinometer_sample_period_s = 0.05;       ///< 20 Hz, held between
  double speed_noise_std_rad_s = 0.02;              ///< sin/cos encoder, differenced over a speed period
  double speed_resolution_rad_s = 3.0e-4;           ///< 2^22 counts/rev over 5 ms
  double pressure_noise_std_pa = 3.0e4;             ///< two 400 bar transducers, 0.05 % FS each
  double pressure_resolution_pa = 1.0e4;            ///< 12-bit on 400 bar
};

/// What the lake adds to the model and the controllers do not know (docs/model.md, "The
/// world"). Every part is seeded by the scenario's seed; a scenario's `world: ideal` zeroes it.
struct WorldParams {
  double current_speed_m_s = 0.257;                ///< mean lake current, 0.5 kn (Section V)
  double current_speed_variation = 0.3;            ///< slow variation of the speed, fraction of the mean
  double current_direction_rad = 0.5236;           ///< mean direction, from X1 towards Y1
  double current_direction_variation_rad = 0.349;  ///< slow swing of the direction, amplitude
  double current_period_s = 900.0;                 ///< time scale of the slow variation
  double current_drag_coefficient = 1.2;           ///< C_d of the hull's side and end faces
  double current_lift_slope_per_rad = 0.57;        ///< dC_L/d(angle of attack) of the flat hull
  double current_centre_height_m = 1.0;            ///< centre of pressure above the fairleads' plane
  double cog_offset_x_m = 0.02;                    ///< centre of gravity off the centre of buoyancy, X1
  double cog_offset_y_m = 0.01;                    ///< the same along Y1
  double winch_spread_pct = 3.0;                   ///< std of each winch's valve gain, leakage, friction
};

/// Layer 1: dive planning and general monitoring (Section III.B; eqs. (28)-(31)).
struct DivePlannerParams {
  double safe_heel_rad = 0.0261799;          ///< |alpha| < 1.5 deg
  double safe_trim_rad = 0.0174533;          ///< |beta| < 1 deg
  double limit_heel_rad = 0.0523599;         ///< Section II.E requirement |alpha| <= 3 deg
  double limit_trim_rad = 0.0349066;         ///< Section II.E requirement |beta| <= 2 deg
  double limit_depth_error_m = 0.5;          ///< Section II.E: final depth error < 0.5 m
  double limit_speed_error_pct = 5.0;        ///< Section II.E: steady speed error < 5 %
  double epsilon_m = 80.0;                   ///< epsilon_i of (30), a length (docs/controller.md)
  double accel_time_s = 60.0;                ///< ramp of the ideal speed from rest to the dive speed
  double max_accel_m_per_min_per_s = 0.025;  ///< the ramp is longer than accel_time_s where it would exceed this
  double depth_gain_per_s = 0.01;            ///< feedback of the depth error onto the ideal speed
  double heave_damping_gain_per_s =
      0.15;                              ///< feedback of the depth error's swing about its recent mean (heave damping)
  double heave_damping_washout_s = 3.0;  ///< the depth error's recent mean: low-passed over this
  double heave_damping_filter_s =
      1.0;                            ///< the depth error low-passed over this before the heave damping (meters' noise)
  double max_speed_m_per_min = 3.5;   ///< clamp of every instruction (MRH750: 400 rpm = 3.6 m/min)
  double min_speed_m_per_min = 0.5;   ///< slowest dive speed layer 1 accepts (docs/controller.md)
  double arrival_tolerance_m = 0.05;  ///< mission complete when within this of the target
  double hold_deadband_m = 0.05;      ///< at rest (arrived, held): corrects a depth error beyond this
  double hold_settle_m = 0.02;        ///< ... until it is within this (then 0: the brakes hold)
  double hold_speed_m_per_min = 0.1;  ///< the depth-hold correction's speed
  double attitude_gain_per_s = 0.002;      ///< added to V_ii / epsilon in (30): corrects at rest too
  double attitude_release_fraction = 0.5;  ///< adjusting stops inside this fraction of the safety range
  double tension_alarm_fraction = 0.9;     ///< alarm when a cable's tension passes this of its winch's hold
  double slack_tension_n = 5.0e4;          ///< a cable whose tension (from its load pressure) ...
  double slack_time_s = 2.0;               ///< ... low-passed over this falls below slack_tension_n is broken
  double slack_follow_m_per_min = 0.1;     ///< ... judged only while its winch runs within this of its instruction
  double alarm_persistence_s = 1.0;        ///< an attitude excursion is an alarm once it lasts this long
  double sensor_max_age_s = 0.25;          ///< real time: sensor readings older than this are stale
};

/// Layer 1's plausibility checks and voting over the four depth meters and the inclinometer
/// (controller/dive/sensor_voter.hpp; docs/controller.md, "Sensor voting"). Not in the paper.
struct SensorVotingParams {
  double disagree_threshold_m = 0.05;         ///< a meter's depth of O1 this far off the others' median disagrees
  double disagree_time_s = 0.5;               ///< a meter that has disagreed this long is excluded (0: at once)
  double frozen_time_s = 3.0;                 ///< a reading bit-identical this long ...
  double frozen_motion_m = 0.03;              ///< ... while the others' depth at its corner moved this far: frozen
  double agree_time_s = 5.0;                  ///< an excluded sensor is used again once it has agreed this long
  double inclinometer_threshold_rad = 0.005;  ///< heel or trim this far off the meters' attitude disagrees
  double inclinometer_time_s = 1.0;           ///< an inclinometer that has disagreed this long is excluded
};

/// Layer 2: improved relative coupling synchronous control (Section III.C; eqs. (32)-(35)).
struct SyncParams {
  double load_sharing_gain_m_per_min_per_kn = 0.002;  ///< mooring correction per kN of load imbalance
  double load_sharing_time_s = 5.0;                   ///< low-pass of the imbalance the load sharing acts on
  double tension_gain = 1.0;                          ///< K_ij for the tension synchronizer
  double mooring_gain = 1.0;                          ///< K_ij for the mooring synchronizer
  double min_speed_m_per_min = 0.05;                  ///< below this |V_s| the quantisation (32) is not defined: off
};

/// Layer 3: ARBFNN-BSMC (Section III.D; eqs. (37)-(55), (69)), defaults of Section IV.B.
struct ArbfnnParams {
  double k1 = 15.0;
  double k2 = 1.5;
  double lambda_s = 16.1;
  double eta_s = 0.01;
  double r1 = 0.2;
  double r2 = 0.1;
  double tau1 = 1.0;
  double a = 0.01;
  double mu11 = 0.05;
  double mu12 = 0.05;
  double mu21 = 0.1;
  double mu22 = 0.1;
  double rbf_width_1_rad_s = 1.0;     ///< b_phi of (42) for network 1 (input z1, rad/s)
  double rbf_spacing_1_rad_s = 1.0;   ///< network 1's initial centres at -s, 0, +s
  double rbf_width_2_n_m = 50.0;      ///< b_phi for network 2 (input z2, N m)
  double rbf_spacing_2_n_m = 50.0;    ///< network 2's initial centres at -s, 0, +s
  double adaptation_limit = 1e3;      ///< projection bound on |W|, |xi|, delta_hat, phi_hat
  double tau1_floor = 0.1;            ///< lower bound of tau1 e^(-a t) in (44): a boundary layer
  double leakage_per_s = 0.001;       ///< sigma-modification of (43), (45), (53), (69), 1/s
  double command_filter_hz = 10.0;    ///< natural frequency of the critically damped command filter
                                      ///< that gives x2d and dx2d/dt to step 2 (0: backward difference)
  double dead_zone_z1_rad_s = 0.05;   ///< |z1| below this does not adapt (43), (45): the noise band
  double dead_zone_s_n_m = 5.0;       ///< |s| below this does not adapt (53), (69): the noise band
  double max_torque_fraction = 0.95;  ///< x2d is clamped to this fraction of D_m p_s (a reachable torque)
};

/// What every speed controller (ARBFNN-BSMC or PID) shares.
struct SpeedLoopParams {
  double reference_filter_hz = 1.0;    ///< 2nd-order prefilter that turns stepwise instructions
                                       ///< into x1d and its two derivatives
  double max_accel_rad_s2 = 0.6;       ///< bound on x1d', the motor's acceleration the reference
                                       ///< asks for (0: none); docs/controller.md
  double brake_delay_s = 2.0;          ///< an instruction of 0 with x1d at rest this long: the drive
                                       ///< is disabled and its spring-applied brake holds the drum
  double brake_speed_rad_s = 0.05;     ///< |x1d| below this is at rest, for brake_delay_s
  double supervise_error_rad_s = 3.0;  ///< a winch off its reference x1d by more than this ...
  double supervise_time_s = 1.0;       ///< ... for this long is faulted: runaway or stalled
  double stall_speed_rad_s = 0.5;      ///< ... stalled if it moves slower than this, else runaway
  double feedback_timeout_s = 0.1;     ///< a drive's TPDO1 older than this is lost (law reset, drive
                                       ///< disabled); a later one within it holds the last command
};

/// PID speed controller, the paper's baseline (docs/controller.md: tuning).
struct PidParams {
  double kp_v_per_rad_s = 0.0476;
  double ki_v_per_rad = 0.143;
  double kd_v_s_per_rad = 0.0;
  double derivative_filter_s = 0.01;
};

/// Loop periods. The plant integrates at plant_step_s; the layers run at their own periods,
/// each an integer multiple of the plant step.
struct RateParams {
  double plant_step_s = 0.001;
  double speed_period_s = 0.005;  ///< layer 3 (the CAN SYNC period)
  double sync_period_s = 0.005;   ///< layer 2
  double planner_period_s = 0.1;  ///< layer 1
};

/// The CAN drive network the simulated drives sit on (docs/icd.md (part 2, CAN)).
struct CanParams {
  /// Bit rates of classic CAN (CiA 301's bit-timing table: 10 kbit/s .. 1 Mbit/s), bit/s.
  static constexpr double kMinBitRate_bps = 10'000.0;
  static constexpr double kMaxBitRate_bps = 1'000'000.0;  ///< see kMinBitRate_bps
  double bitrate_bps = 1e6;                               ///< bit rate, bit/s: the base of hil/can_bus_load's load_pct
};

/// What an operator may start from the web panel (rig/web/panel_protocol.hpp); hil-master keeps
/// its own, wider limits (DivePlannerParams, MissionManager).
struct PanelParams {
  double min_target_depth_m = 40.0;   ///< Section II.E 1): "ultimate diving depth ranges from 40 m to 100 m"
  double max_target_depth_m = 100.0;  ///< Section II.E 1); also the depth meters' full scale
  double min_speed_m_per_min = 1.5;   ///< Section II.E 2): "ideal diving speed ranges from 1.5 m/min to 2.5 m/min"
  double max_speed_m_per_min = 2.5;   ///< Section II.E 2)
};

/// Everything a closed-loop run needs.
struct Params {
  PlatformParams platform;
  GeometryParams geometry;
  CableParams cable;
  WinchParams winch;
  SensorParams sensors;
  WorldParams world;
  DivePlannerParams planner;
  SensorVotingParams sensor_voting;
  SyncParams sync;
  ArbfnnParams arbfnn;
  PidParams pid;
  SpeedLoopParams speed_loop;
  RateParams rates;
  CanParams can;
  PanelParams panel;
};

}  // namespace hil::config
