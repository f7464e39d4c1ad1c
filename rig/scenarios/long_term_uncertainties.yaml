# Section IV.C (Tables 3-4): the long-term different uncertainties - from 7.5 s on, tension
# winch i gets a constant lambda_1 offset of i x (-0.1) rad/s^2 on top of the regular
# lambda_1 = 0.02 cos(x1^2) and lambda_2 = 20 cos(x2^2) of Section IV.B - during the first lake
# dive. Layer 2 must keep the winches together and the dive within Section II.E.
#
# The offsets are the paper's -2, -4, -6, -8 scaled by 1/20 to what the motors can give. An
# offset c asks J_m c more motor torque: the paper's -2 to -8 rad/s^2 are 304 to 1216 N m, and
# the loads pull the winches backwards. The motor makes at most D_m p_s = 358 N m, of which
# ARBFNN-BSMC asks at most 0.95 (arbfnn.max_torque_fraction), 340 N m, against a load of about
# 263 N m: 77 N m to spare. At -0.1 to -0.4 rad/s^2 (15 to 61 N m) every winch holds its cruise
# at 1.5 m/min, and T4, whose 61 N m leave 16 N m, runs at that limit in the acceleration ramp
# (0.29 rad/s^2, 44 N m more): there the other three must wait for it, which is layer 2's work.
# With layer 2, T4 falls at most 0.075 m/min behind T1 in the ramp and the largest trim is
# 0.025 deg (heel 0.060 deg); with sync.tension_gain 0 (hil-rig run --params) T4 falls
# 0.161 m/min behind and the trim reaches 0.095 deg (heel 0.060 deg). At half these offsets each
# speed loop rejects its own (c / k1 = 0.0011 m/min on T4) and layer 2 changes the attitude by
# less than 0.01 deg.
name: long-term-uncertainties
tags: [paper, uncertainty]
description: Section IV.C offsets scaled to the motors, -0.1, -0.2, -0.3, -0.4 rad/s^2 on T1..T4 from 7.5 s, during 10 m to 40 m at 1.5 m/min in the lake
mode: lockstep
seed: 1
duration_s: 1380
initial: {depth_m: 10.0}
world: lake                             # the lake of Section V: sensor noise, current, asymmetry, winch spread
mission:
  - {at_s: 0.0, command: start, target_depth_m: 40.0, speed_m_per_min: 1.5}
uncertainties:
  - {winch: T1, lambda1: {regular: 0.02, offset: -0.1}, lambda2: {regular: 20.0}, offset_start_s: 7.5}
  - {winch: T2, lambda1: {regular: 0.02, offset: -0.2}, lambda2: {regular: 20.0}, offset_start_s: 7.5}
  - {winch: T3, lambda1: {regular: 0.02, offset: -0.3}, lambda2: {regular: 20.0}, offset_start_s: 7.5}
  - {winch: T4, lambda1: {regular: 0.02, offset: -0.4}, lambda2: {regular: 20.0}, offset_start_s: 7.5}
