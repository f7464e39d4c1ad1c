# Section IV.C (Tables 3-4): the long-term different uncertainties - from 7.5 s on, tension
# winch i gets a constant lambda_1 offset of i x (-0.05) rad/s^2 on top of the regular
# lambda_1 = 0.02 cos(x1^2) and lambda_2 = 20 cos(x2^2) of Section IV.B - during the first lake
# dive. Layer 2 must keep the winches together and the dive within Section II.E.
#
# The offsets are the paper's -2, -4, -6, -8 scaled by 1/40 to what the motors can give. An
# offset c asks J_m c more motor torque: the paper's -2 to -8 rad/s^2 are 304 to 1216 N m, but at
# 1.5 m/min the motor has D_m p_s - T_L = 358 - 263 = 95 N m above its load, of which the 60 s
# acceleration ramp takes J_m x 0.29 rad/s^2 = 44 N m. With -0.05 to -0.2 rad/s^2 (7.6 to 30 N m)
# the most loaded winch, T4, needs 74 N m in the ramp, inside the margin, so every winch follows
# its instruction and the run tests the synchronization of the four speed loops, not the motors'
# stall. Twice as much (-0.4 rad/s^2 on T4, 105 N m in the ramp) is beyond the margin: T4 falls
# 0.12 m/min behind in the ramp and, after arrival, pays out at 0.6 m/min (the run ends 0.35 m
# short). At this scale each speed loop rejects most of its offset itself (its error is
# c / k1 = 0.0011 m/min on T4); layer 2 halves the largest heel and quarters the largest trim:
# 0.00008 deg and 0.0005 deg, against 0.00015 deg and 0.0019 deg with sync.tension_gain 0.
name: long-term-uncertainties
description: Section IV.C offsets scaled to the motors, -0.05, -0.1, -0.15, -0.2 rad/s^2 on T1..T4 from 7.5 s, during 10 m to 40 m at 1.5 m/min
mode: lockstep
seed: 1
duration_s: 1380
initial: {depth_m: 10.0}
mission:
  - {at_s: 0.0, command: start, target_depth_m: 40.0, speed_m_per_min: 1.5}
uncertainties:
  - {winch: T1, lambda1: {regular: 0.02, offset: -0.05}, lambda2: {regular: 20.0}, offset_start_s: 7.5}
  - {winch: T2, lambda1: {regular: 0.02, offset: -0.1}, lambda2: {regular: 20.0}, offset_start_s: 7.5}
  - {winch: T3, lambda1: {regular: 0.02, offset: -0.15}, lambda2: {regular: 20.0}, offset_start_s: 7.5}
  - {winch: T4, lambda1: {regular: 0.02, offset: -0.2}, lambda2: {regular: 20.0}, offset_start_s: 7.5}
