# Parameters of the plant and the three control layers, in SI units.
#
# Defaults reproduce Xia et al. (IEEE Access 2018), Tables 8 and 9 and Section IV.B, or, where
# the paper is silent, the values justified in docs/model.md and docs/controller.md.
#
# This file mirrors config/params.hpp (hil::config::Params): one mapping per sub-struct, each
# key exactly the C++ member name (the suffix is the unit). The loader is strict: every key is
# required, unknown keys are rejected, and every value must be a plain finite number inside its
# range (see config/params_loader.cpp). The file is also compiled into the binaries as the
# built-in default, and a unit test checks that it equals the struct defaults.

# Platform body and hydrodynamics (Table 8; eq. (11)).
platform:
  length_m: 50.4                        # a_0: length along X1, m (Table 8)
  width_m: 18.0                         # b_0: width along Y1, m (Table 8)
  height_m: 2.0                         # c_0: height, m (Table 8)
  mass_kg: 2.32886e6                    # m_1: mass, kg (Table 8)
  added_mass_kg: 1.32e7                 # Delta m: added mass in heave, kg (Table 8)
  roll_inertia_kg_m2: 6.29e7            # inertia about X1 (heel), kg m^2 (Table 8, printed there as I_y)
  pitch_inertia_kg_m2: 4.93e8           # inertia about Y1 (trim), kg m^2 (Table 8, printed there as I_x)
  added_roll_inertia_kg_m2: 2.05e8      # Delta I_x: added inertia about X1, kg m^2 (Table 8)
  added_pitch_inertia_kg_m2: 2.0e9      # Delta I_y: added inertia about Y1, kg m^2 (Table 8)
  net_buoyancy_n: 1.40e6                # F_b - G at rest, upwards positive, N (not in the paper: see docs/model.md)
  water_density_kg_m3: 1000.0           # rho_0: density of the lake water, kg/m^3 (not in the paper: fresh water)
  drag_coefficient: 1.21                # C_d of F_d = 0.5 C_d rho v^2 A, 1 (eq. (11): 343.1 N at 1.5 m/min)
  drag_area_m2: 907.2                   # A = a_0 b_0: heave drag area, m^2 (Table 8)
  heave_damping_n_s_per_m: 0.0          # extra linear heave damping, N s/m (not in the paper: see docs/model.md)
  roll_damping_n_m_s_per_rad: 0.0       # extra linear roll damping, N m s/rad (not in the paper: see docs/model.md)
  pitch_damping_n_m_s_per_rad: 0.0      # extra linear pitch damping, N m s/rad (not in the paper: see docs/model.md)

# Where the cables act on the platform and where they are anchored (Table 8; eqs. (1)-(8)).
geometry:
  tension_arm_x_m: 23.7                 # a'/2: longitudinal arm of the tension cables, m (Table 8)
  tension_arm_y_m: 7.5                  # b'/2: lateral arm of the tension cables, m (Table 8)
  mooring_arm_x_m: 25.2                 # a''/2: longitudinal arm of the mooring cables, m (Table 8)
  mooring_arm_y_m: 7.5                  # b''/2: lateral arm of the mooring cables, m (Table 8)
  fairlead_depth_m: 2.0                 # h_i: depth of every fairlead below the top surface (keel), m (not in the paper: see docs/model.md)
  anchor_depth_m: 150.0                 # depth of the four gravity anchors (lake bed), m (Section V: the lake is ~150 m deep)

# Elastic steel cables: taut-only spring-dampers.
cable:
  axial_stiffness_n: 4.66e7             # EA of one cable, N (not in the paper: see docs/model.md)
  damping_time_s: 0.05                  # material damping c = damping_time * EA / L0, s (not in the paper: see docs/model.md)
  mooring_tension_ratio: 1.0            # mooring / tension cable pretension at rest, 1 (not in the paper: see docs/model.md)

# One valve-controlled hydraulic motor with reducer and drum (Table 9; eqs. (13)-(16), (22)-(27)).
winch:
  drum_radius_m: 0.768                  # R: drum radius, m (Table 9, called r there)
  reduction_ratio: 536.0                # n: reducer ratio, 1 (Table 9)
  valve_gain_m_per_v: 1.25e-3           # K: valve spool gain, m/V (Table 9)
  flow_coefficient: 0.61                # C_d: discharge coefficient of the valve port, 1 (Table 9)
  area_gradient_m: 0.785                # omega: area gradient of the valve port, m (Table 9)
  supply_pressure_pa: 1.5e7             # P_s: supply pressure, Pa (Table 9)
  oil_density_kg_m3: 850.0              # rho: oil density, kg/m^3 (Table 9)
  displacement_m3_per_rev: 150e-6       # D_m: motor displacement (150 ml/r), m^3/rev (Table 9)
  volume_m3: 1.47e-3                    # V_m: total oil volume of the motor chambers, m^3 (Table 9)
  bulk_modulus_pa: 7.0e8                # beta_e: effective bulk modulus of the oil, Pa (Table 9)
  leakage_m5_per_n_s: 1.9e-11           # C_lm: total leakage coefficient, m^5/(N s) (Table 9)
  inertia_kg_m2: 152.06                 # J_m: inertia referred to the motor shaft, kg m^2 (Table 9)
  damping_n_s_per_m: 800.0              # B_m as printed: linear damping at the cable, N s/m (Table 9)
  nominal_load_pressure_pa: 1.1e7       # p_L: linearisation point of b3, Pa (Table 9)
  valve_limit_v: 10.0                   # |u| saturation of the valve amplifier, V (not in the paper: see docs/model.md)

# Sensors as installed in Section V, with the noise and sampling of real devices (the paper's
# Table 5 gives the precisions; docs/model.md, "Sensors", names the devices). A scenario's
# `world: ideal` zeroes every noise, the speed and pressure resolutions and the sample periods.
sensors:
  depth_range_max_m: 100.0              # full scale of the depth gauges, m (Section V)
  depth_resolution_m: 0.01              # depth gauge resolution (0: none), m (Section V)
  depth_noise_std_m: 0.005              # depth noise standard deviation: Table 5's +-0.01 m as 2 sigma, m (see docs/model.md)
  depth_sample_period_s: 0.1            # each depth meter updates at 10 Hz and holds between (0: every sample), s (see docs/model.md)
  inclinometer_range_rad: 0.174533      # inclinometer range +-10 deg, rad (Section V)
  inclinometer_resolution_rad: 1.74533e-4  # inclinometer resolution 0.01 deg (0: none), rad (Section V)
  inclinometer_noise_std_rad: 8.72665e-5   # inclinometer noise standard deviation: Table 5's +-0.01 deg as 2 sigma, rad (see docs/model.md)
  inclinometer_sample_period_s: 0.05    # the inclinometer updates at 20 Hz and holds between (0: every sample), s (see docs/model.md)
  speed_noise_std_rad_s: 0.02           # motor speed noise: a sin/cos encoder's interpolation error differenced over 5 ms, rad/s (see docs/model.md)
  speed_resolution_rad_s: 3.0e-4        # motor speed resolution: 2^22 counts per revolution over 5 ms (0: none), rad/s (see docs/model.md)
  pressure_noise_std_pa: 3.0e4          # load pressure noise: two 400 bar transducers at 0.05 % FS each, Pa (see docs/model.md)
  pressure_resolution_pa: 1.0e4         # load pressure resolution: 12 bits on 400 bar (0: none), Pa (see docs/model.md)

# The lake of Section V as the plant meets it and the controllers do not model it (docs/model.md,
# "The world"). Seeded by the scenario's seed; a scenario's `world: ideal` zeroes all of it.
world:
  current_speed_m_s: 0.257              # mean lake current, 0.5 kn, m/s (Section V; see docs/model.md)
  current_speed_variation: 0.3          # slow variation of the current's speed, fraction of the mean, 1 (see docs/model.md)
  current_direction_rad: 0.5236         # mean direction of the current, from X1 towards Y1, rad (30 deg; see docs/model.md)
  current_direction_variation_rad: 0.349  # amplitude of the direction's slow swing, rad (20 deg; see docs/model.md)
  current_period_s: 900.0               # time scale of the slow variation, s (see docs/model.md)
  current_drag_coefficient: 1.2         # C_d of the hull's side and end faces, 1 (see docs/model.md)
  current_lift_slope_per_rad: 0.57      # dC_L/d(angle of attack) of the flat hull, pi AR / 2 at AR = 0.36, 1/rad (see docs/model.md)
  current_centre_height_m: 1.0          # centre of pressure above the fairleads' plane (mid-height of the hull), m (see docs/model.md)
  cog_offset_x_m: 0.02                  # centre of gravity off the centre of buoyancy along X1, m (see docs/model.md)
  cog_offset_y_m: 0.01                  # the same along Y1, m (see docs/model.md)
  winch_spread_pct: 3.0                 # standard deviation of each winch's valve gain, leakage and friction, percent (see docs/model.md)

# Layer 1: dive planning and general monitoring (Section III.B; eqs. (28)-(31)).
planner:
  safe_heel_rad: 0.0261799              # safe heel |alpha| < 1.5 deg, rad (Section III.B)
  safe_trim_rad: 0.0174533              # safe trim |beta| < 1 deg, rad (Section III.B)
  limit_heel_rad: 0.0523599             # required |alpha| <= 3 deg, rad (Section II.E)
  limit_trim_rad: 0.0349066             # required |beta| <= 2 deg, rad (Section II.E)
  limit_depth_error_m: 0.5              # required final depth error < 0.5 m (Section II.E)
  limit_speed_error_pct: 5.0            # required steady speed error < 5 %, percent (Section II.E)
  epsilon_m: 80.0                       # epsilon_i of eq. (30), a length, m (Section III.B; value: docs/controller.md)
  accel_time_s: 60.0                    # ramp of the ideal speed from rest to the dive speed, s (not in the paper: see docs/controller.md)
  max_accel_m_per_min_per_s: 0.025      # the ramp takes longer than accel_time_s where it would ask more of the platform than this (1.5 m/min in 60 s), m/min/s (not in the paper: see docs/controller.md)
  depth_gain_per_s: 0.01                # feedback of the depth error onto the ideal speed, 1/s (not in the paper: see docs/controller.md)
  heave_damping_gain_per_s: 0.15        # feedback of the depth error's swing about its recent mean, which damps the platform's heave on its cables (0: off), 1/s (not in the paper: see docs/controller.md)
  heave_damping_washout_s: 3.0          # ... that mean: the depth error low-passed over this, s (not in the paper: see docs/controller.md)
  heave_damping_filter_s: 1.0           # ... the depth error first low-passed over this, so that the meters' noise and 10 Hz steps do not reach the winches as steps (0: unfiltered), s (not in the paper: see docs/controller.md)
  max_speed_m_per_min: 3.5              # clamp of every speed instruction (rated speed), m/min (not in the paper: see docs/controller.md)
  min_speed_m_per_min: 0.5              # slowest dive speed a mission may ask: below it the platform's heave oscillation alone exceeds Section II.E's 5 % of the speed, m/min (not in the paper: see docs/controller.md)
  arrival_tolerance_m: 0.05             # mission complete within this of the target depth, m (not in the paper: see docs/controller.md)
  hold_deadband_m: 0.05                 # at rest (arrived or held), a depth error beyond this is corrected, m (not in the paper: see docs/controller.md)
  hold_settle_m: 0.02                   # ... until it is within this; then every instruction is 0 and the brakes hold, m (not in the paper: see docs/controller.md)
  hold_speed_m_per_min: 0.1             # speed of the depth-hold correction, m/min (not in the paper: see docs/controller.md)
  attitude_gain_per_s: 0.002            # added to V_ii / epsilon in (30), so that (31) corrects at rest and faster than the dive's V / epsilon, 1/s (not in the paper: see docs/controller.md)
  attitude_release_fraction: 0.5        # once adjusting, (31) goes on until both angles are inside this fraction of the safety range, 1 (not in the paper: see docs/controller.md)
  tension_alarm_fraction: 0.9           # alarm when a cable's tension (from its load pressure) passes this fraction of what its winch holds at p_s, 1 (not in the paper: see docs/controller.md)
  slack_tension_n: 5.0e4                # a cable whose tension (from its load pressure, while its drive reports) ..., N (not in the paper: see docs/controller.md)
  slack_time_s: 2.0                     # ... low-passed over this falls below slack_tension_n is slack or broken: critical alarm, emergency stop, s (not in the paper: see docs/controller.md)
  slack_follow_m_per_min: 0.1           # ... judged only while its drive runs and its winch is within this of its instruction, m/min (not in the paper: see docs/controller.md)
  alarm_persistence_s: 1.0              # an attitude outside the safety range or past Section II.E's limits is an alarm once the readings have stayed out this long (0: at once), s (not in the paper: see docs/controller.md)
  sensor_max_age_s: 0.25                # real time: sensor readings older than this (now - sample_time_ns) are stale, not used: alarm sensors_stale, s (not in the paper: see docs/controller.md)

# Layer 1's plausibility checks and voting over the four depth meters and the inclinometer
# (controller/dive/sensor_voter.hpp; thresholds against the sensors' noise: docs/controller.md,
# "Sensor voting").
sensor_voting:
  disagree_threshold_m: 0.05            # a depth meter whose depth of O1 is this far off the other meters' median disagrees, m (not in the paper: see docs/controller.md)
  disagree_time_s: 0.5                  # a meter that has disagreed this long is excluded and replaced by the others' depth at its corner (0: at once), s (not in the paper: see docs/controller.md)
  frozen_time_s: 3.0                    # a meter whose reading stayed bit-identical this long ..., s (not in the paper: see docs/controller.md)
  frozen_motion_m: 0.03                 # ... while the others' depth at its corner moved this far is frozen: excluded, m (not in the paper: see docs/controller.md)
  agree_time_s: 5.0                     # an excluded meter or inclinometer is used again once it has agreed this long (0: at once), s (not in the paper: see docs/controller.md)
  inclinometer_threshold_rad: 0.005     # the inclinometer disagrees when its heel or trim is this far off the meters' attitude (0.29 deg), rad (not in the paper: see docs/controller.md)
  inclinometer_time_s: 1.0              # an inclinometer that has disagreed this long is excluded and the meters' attitude used (0: at once), s (not in the paper: see docs/controller.md)

# Layer 2: improved relative coupling synchronous control (Section III.C; eqs. (32)-(35)).
sync:
  load_sharing_gain_m_per_min_per_kn: 0.002  # each mooring winch hauls in this much faster per kN its tension winch carries above the mooring ratio, m/min/kN (not in the paper: see docs/controller.md)
  load_sharing_time_s: 5.0              # the load sharing acts on the imbalance low-passed over this (the load pressure also carries the motors' acceleration torque), s (not in the paper: see docs/controller.md)
  tension_gain: 1.0                     # K_ij of the tension-cable synchronizer, 1 (Section III.C)
  mooring_gain: 1.0                     # K_ij of the mooring-cable synchronizer, 1 (Section III.C)
  min_speed_m_per_min: 0.05             # below this |V_s| the quantisation (32) is undefined: off, m/min (not in the paper: see docs/controller.md)

# Layer 3: ARBFNN-BSMC (Section III.D; eqs. (37)-(55), (69)), defaults of Section IV.B.
arbfnn:
  k1: 15.0                              # k_1: gain on the speed error z1 in the virtual control (40), 1/s (Section IV.B)
  k2: 1.5                               # k_2: proportional reaching-law gain on s in (54), 1/s (Section IV.B)
  lambda_s: 16.1                        # lambda_s: integral weight of the sliding surface (47), 1/s (Section IV.B)
  eta_s: 0.01                           # eta_s: switching gain of the reaching law (55), N m/s (Section IV.B)
  r1: 0.2                               # r_1: adaptation rate of delta_hat_1 (robust term of layer 1), unit as in eqs. (43)-(45) (Section IV.B)
  r2: 0.1                               # r_2: adaptation rate of phi_hat_2 (switching bound of layer 2), unit as in eq. (55) (Section IV.B)
  tau1: 1.0                             # tau_1: initial smoothing term tau_1 e^(-a t) of the robust term (44), unit as in (44) (Section IV.B)
  a: 0.01                               # a: decay rate of tau_1 e^(-a t) in (44), 1/s (Section IV.B)
  mu11: 0.05                            # mu_11: adaptation rate of network 1's weights W1, unit as in eqs. (37)-(55) (Section IV.B)
  mu12: 0.05                            # mu_12: adaptation rate of network 1's centres xi1, unit as in eqs. (37)-(55) (Section IV.B)
  mu21: 0.1                             # mu_21: adaptation rate of network 2's weights W2, unit as in eqs. (37)-(55) (Section IV.B)
  mu22: 0.1                             # mu_22: adaptation rate of network 2's centres xi2, unit as in eqs. (37)-(55) (Section IV.B)
  rbf_width_1_rad_s: 1.0                # b_phi of eq. (42) for network 1 (input z1), rad/s (not in the paper: see docs/controller.md)
  rbf_spacing_1_rad_s: 1.0              # network 1's initial centres at -s, 0, +s, rad/s (not in the paper: see docs/controller.md)
  rbf_width_2_n_m: 50.0                 # b_phi of eq. (42) for network 2 (input z2), N m (not in the paper: see docs/controller.md)
  rbf_spacing_2_n_m: 50.0               # network 2's initial centres at -s, 0, +s, N m (not in the paper: see docs/controller.md)
  adaptation_limit: 1e3                 # projection bound on |W|, |xi|, delta_hat, phi_hat, 1 (not in the paper: see docs/controller.md)
  tau1_floor: 0.1                       # lower bound of tau_1 e^(-a t) in (44), a boundary layer, unit as tau_1 (not in the paper: see docs/controller.md)
  leakage_per_s: 0.001                  # sigma-modification: every adaptive state of (43), (45), (53), (69) forgets at this rate, 1/s (not in the paper: see docs/controller.md)
  command_filter_hz: 10.0               # command filter of x2d: step 2 takes x2d and dx2d/dt from a critically damped 2nd-order filter, not a backward difference (0), Hz (not in the paper: see docs/controller.md)
  dead_zone_z1_rad_s: 0.05              # adaptation dead zone: (43), (45) learn only from |z1| above this, rad/s (not in the paper: see docs/controller.md)
  max_torque_fraction: 0.95             # x2d is clamped to this fraction of D_m p_s: near p_s the valve has no pressure drop left to make flow, 1 (not in the paper: see docs/controller.md)
  dead_zone_s_n_m: 5.0                  # adaptation dead zone: (53), (69) learn only from |s| above this, N m (not in the paper: see docs/controller.md)

# PID speed controller, the paper's baseline (tuning: docs/controller.md).
pid:
  kp_v_per_rad_s: 0.0476                # proportional gain on the speed error, V/(rad/s) (not in the paper: see docs/controller.md)
  ki_v_per_rad: 0.143                  # integral gain, V/rad (not in the paper: see docs/controller.md)
  kd_v_s_per_rad: 0.0                   # derivative gain, V s^2/rad despite the name (not in the paper: see docs/controller.md)
  derivative_filter_s: 0.01             # time constant of the derivative filter (0: none), s (not in the paper: see docs/controller.md)

# What every speed controller (ARBFNN-BSMC or PID) shares.
speed_loop:
  reference_filter_hz: 1.0              # 2nd-order prefilter turning stepwise instructions into x1d and its derivatives, Hz (not in the paper: see docs/controller.md)
  max_accel_rad_s2: 0.6                 # bound on the filtered reference's acceleration x1d' at the motor (0: none), rad/s^2 (not in the paper: see docs/controller.md)
  brake_delay_s: 2.0                    # not commanded: an instruction of 0 with x1d at rest this long disables the drive, whose spring-applied brake then holds the drum, s (see docs/controller.md)
  brake_speed_rad_s: 0.05               # |x1d| below this counts as at rest for brake_delay_s, rad/s (see docs/controller.md)
  supervise_error_rad_s: 3.0            # a winch off its reference x1d by more than this (0.26 m/min of cable) ..., rad/s (see docs/controller.md)
  supervise_time_s: 1.0                 # ... for this long is faulted, its drive disabled and braked, s (see docs/controller.md)
  stall_speed_rad_s: 0.5                # ... as stalled if it turns slower than this, else as running away, rad/s (see docs/controller.md)
  feedback_timeout_s: 0.1               # a drive's TPDO1 older than this is lost: law reset, drive disabled; a late one within it holds the last command, s (see docs/controller.md)

# Loop periods: the plant integrates at plant_step_s (at most 1 ms); every layer period must be
# an integer multiple of it.
rates:
  plant_step_s: 0.001                   # integration step of the plant, s (not in the paper: see docs/model.md)
  speed_period_s: 0.005                 # layer 3 period, the CAN SYNC period, s (not in the paper: see docs/model.md)
  sync_period_s: 0.005                  # layer 2 period, s (not in the paper: see docs/model.md)
  planner_period_s: 0.1                 # layer 1 period, s (not in the paper: see docs/model.md)

# The CAN drive network (docs/icd.md, part 2): classic CAN, 11-bit identifiers.
can:
  bitrate_bps: 1000000                  # bit rate of the drive network, the base of hil/can_bus_load's load_pct, bit/s (docs/icd.md, part 2; classic CAN: 10 kbit/s..1 Mbit/s)

# The web panel's limits on a start (hil-monitor; hil-master checks its own again).
panel:
  min_target_depth_m: 40.0              # shallowest target an operator may start, m (Section II.E 1): 40 m to 100 m)
  max_target_depth_m: 100.0             # deepest, m (Section II.E 1); the depth meters' full scale)
  min_speed_m_per_min: 1.5              # slowest dive speed, m/min (Section II.E 2): 1.5 to 2.5 m/min)
  max_speed_m_per_min: 2.5              # fastest, m/min (Section II.E 2))
