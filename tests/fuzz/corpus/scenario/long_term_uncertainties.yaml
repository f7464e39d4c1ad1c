# Section IV.C (Tables 3-4): the long-term different uncertainties - from 7.5 s on, tension
# winch i gets a constant lambda_1 offset of i x (-2) rad/s^2 on top of the regular
# lambda_1 = 0.02 cos(x1^2) and lambda_2 = 20 cos(x2^2) of Section IV.B - during the first lake
# dive. Layer 2 must keep the winches together and the dive within Section II.E.
name: long-term-uncertainties
description: Section IV.C offsets -2, -4, -6, -8 rad/s^2 on T1..T4 from 7.5 s, during 10 m to 40 m at 1.5 m/min
mode: lockstep
seed: 1
duration_s: 1380
initial: {depth_m: 10.0}
mission:
  - {at_s: 0.0, command: start, target_depth_m: 40.0, speed_m_per_min: 1.5}
uncertainties:
  - {winch: T1, lambda1: {regular: 0.02, offset: -2.0}, lambda2: {regular: 20.0}, offset_start_s: 7.5}
  - {winch: T2, lambda1: {regular: 0.02, offset: -4.0}, lambda2: {regular: 20.0}, offset_start_s: 7.5}
  - {winch: T3, lambda1: {regular: 0.02, offset: -6.0}, lambda2: {regular: 20.0}, offset_start_s: 7.5}
  - {winch: T4, lambda1: {regular: 0.02, offset: -8.0}, lambda2: {regular: 20.0}, offset_start_s: 7.5}
