# A 100 m dive at 2.5 m/min (the rated range of Section II.E: depth up to 100 m, speed up to
# 2.5 m/min), from 10 m at zero attitude.
name: deep-dive-100m
tags: [dive]
description: 10 m to 100 m at 2.5 m/min
mode: lockstep
seed: 1
duration_s: 2340            # 2220 s profile + 120 s holding
initial: {depth_m: 10.0}
mission:
  - {at_s: 0.0, command: start, target_depth_m: 100.0, speed_m_per_min: 2.5}
