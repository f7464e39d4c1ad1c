# Section IV.D (Figs. 17-21): a dive from 10 m to 100 m at 2 m/min from the unsatisfactory
# attitude heel 3.0 deg, trim -2.0 deg; layer 1's correction (28)-(31) must bring it inside the safety
# range (1.5 deg, 1 deg) while the dive goes on. The start is at the hard limits of Section II.E,
# so their criteria get a small margin for the first transient.
name: attitude-pn
tags: [paper, attitude]
description: Section IV.D - 10 m to 100 m at 2 m/min from heel 3.0 deg, trim -2.0 deg
mode: lockstep
seed: 1
duration_s: 2880            # 2760 s profile + 120 s holding
initial: {depth_m: 10.0, heel_deg: 3.0, trim_deg: -2.0}
mission:
  - {at_s: 0.0, command: start, target_depth_m: 100.0, speed_m_per_min: 2.0}
criteria: {heel_max_deg: 3.1, trim_max_deg: 2.1}
