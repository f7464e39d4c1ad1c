# Table 6, the first lake experiment of Section V: 10 m to 40 m at 1.5 m/min, starting at the lake
# platform's average attitude (heel 0.569 deg, trim 0.314 deg), judged by Section II.E.
name: lake-dive-1
description: Table 6 - 10 m to 40 m at 1.5 m/min from heel 0.569 deg, trim 0.314 deg
mode: lockstep
seed: 1
duration_s: 1380            # 1260 s profile (60 s ramps) + 120 s holding at the target
initial: {depth_m: 10.0, heel_deg: 0.569, trim_deg: 0.314}
mission:
  - {at_s: 0.0, command: start, target_depth_m: 40.0, speed_m_per_min: 1.5}
