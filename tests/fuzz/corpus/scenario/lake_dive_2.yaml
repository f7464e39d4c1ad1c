# Table 7, the second lake experiment of Section V: 20 m to 50 m at 2.0 m/min from the lake
# platform's average attitude (heel 0.476 deg, trim 0.119 deg), judged by Section II.E.
name: lake-dive-2
description: Table 7 - 20 m to 50 m at 2.0 m/min from heel 0.476 deg, trim 0.119 deg
mode: lockstep
seed: 1
duration_s: 1080            # 960 s profile + 120 s holding
initial: {depth_m: 20.0, heel_deg: 0.476, trim_deg: 0.119}
mission:
  - {at_s: 0.0, command: start, target_depth_m: 50.0, speed_m_per_min: 2.0}
