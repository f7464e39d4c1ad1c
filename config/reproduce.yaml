# The experiments of `hil-rig reproduce` (docs/reproduce.md): Section IV's simulations and
# Section V's two lake dives. The paper draws the speed curves but gives no formulas: these
# are the rig's choices, kept within the winch's 0.054 m/min-per-second acceleration bound.
curves:
  sine_base_m_per_min: 1.5              # sinusoidal curve: base, m/min
  sine_amplitude_m_per_min: 0.1         # sinusoidal curve: amplitude, m/min
  sine_period_s: 20.0                   # sinusoidal curve: period, s
  ramp_start_m_per_min: 1.0             # ramp curve: speed at t = 0, m/min
  ramp_slope_m_per_min_per_s: 0.03      # ramp curve: slope, m/min per s
  dive_start_m_per_min: 1.0             # diving curve: cosine rise from this speed, m/min ...
  dive_speed_m_per_min: 1.5             # ... to this one, then constant, m/min
  dive_rise_time_s: 18.0                # ... over this time, s
speed:                                  # Tables 1-2 (Section IV.B)
  duration_s: 20.0                      # length of each run, s
  adjusting_period_s: 2.0               # Table 1: overshoot before, steady state after, s
  sudden_start_s: 12.0                  # the sudden change of Table 2, s
  settle_band_fraction: 0.1             # Table 2 band: this fraction of the own peak error
sync:                                   # Tables 3-4 and Fig. 15 (Section IV.C)
  duration_s: 20.0                      # length of each run, s
  speed_m_per_min: 2.0                  # the four winches' instruction, constant, m/min (Table 3: V_i = 2.0 + 0.097 c_i)
  offset_start_s: 7.5                   # long-term different uncertainties after 7.5 s
  transient_start_s: 10.0               # Fig. 15: transient uncertainties at 10 s
# The uncertainty forms of Section IV.B-C in the two readings of their units (docs/reproduce.md,
# "Units of Section IV"). cable_units: x1 is the cable speed v in m/min, lambda_1 = c cos(v^2) an
# acceleration of v in m/min/s (the units of the paper's figures and tables); motor_units: x1 is
# the motor speed in rad/s, lambda_1 in rad/s^2. In both, x2 is the motor torque T_s in N m and
# lambda_2 is in N m/s.
cable_units:
  lambda1_regular: 0.02                 # lambda_1 = c cos(v^2), m/min/s (Section IV.B)
  lambda2_regular: 20.0                 # lambda_2 = c cos(x2^2), N m/s (Section IV.B)
  lambda1_sudden: 20.0                  # lambda_1 amplitude at t = 12 s, m/min/s
  lambda2_sudden: 20000.0               # lambda_2 amplitude at t = 12 s, N m/s
  sudden_duration_s: 0.1                # "t = 12 s" read as a window this long, s
  offset_step: -2.0                     # winch i gets i * step: -2, -4, -6, -8 m/min/s (Section IV.C)
  transient_base: 10.0                  # Fig. 15: winch i gets base + (i-1) step = 10, 30, 50, 70 m/min/s
  transient_step: 20.0                  # m/min/s
  transient_duration_s: 0.1             # "at 10 s" read as a window this long, s
motor_units:
  lambda1_regular: 0.02                 # lambda_1 = c cos(x1^2), rad/s^2 (Section IV.B)
  lambda2_regular: 20.0                 # lambda_2 = c cos(x2^2), N m/s (Section IV.B)
  lambda1_sudden: 20.0                  # lambda_1 amplitude at t = 12 s, rad/s^2
  lambda2_sudden: 20000.0               # lambda_2 amplitude at t = 12 s, N m/s
  sudden_duration_s: 0.1                # "t = 12 s" read as a window this long, s
  offset_step: -2.0                     # winch i gets i * step: -2, -4, -6, -8 rad/s^2 (Section IV.C)
  transient_base: 10.0                  # Fig. 15: winch i gets base + (i-1) step = 10, 30, 50, 70 rad/s^2
  transient_step: 20.0                  # rad/s^2
  transient_duration_s: 0.1             # "at 10 s" read as a window this long, s
attitude:                               # Figs. 17-21 (Section IV.D)
  start_depth_m: 10.0                   # dive start, m
  target_depth_m: 100.0                 # dive target, m
  speed_m_per_min: 2.0                  # V_t1..V_t4 = 2 m/min
  heel0_deg: 3.0                        # initial attitudes (+-heel0, +-trim0), deg
  trim0_deg: 2.0                        # deg
  max_time_s: 3000.0                    # give up after, s
  hold_after_settle_s: 60.0             # keep simulating after the safety range, s
dive1:                                  # Table 6: first lake experiment
  from_m: 10.0
  to_m: 40.0
  speed_m_per_min: 1.5
  heel0_deg: 0.0                        # level: in the lake world the attitude is the rig's result (Table 6 reports 0.569 deg average), deg
  trim0_deg: 0.0                        # level (Table 6 reports 0.314 deg average), deg
dive2:                                  # Table 7: second lake experiment
  from_m: 20.0
  to_m: 50.0
  speed_m_per_min: 2.0
  heel0_deg: 0.0                        # level (Table 7 reports 0.476 deg average), deg
  trim0_deg: 0.0                        # level (Table 7 reports 0.119 deg average), deg
dives:
  settle_s: 120.0                       # simulated after each dive's profile ends, s
