# The rig's default run: the first lake dive of Table 6 (10 m to 40 m at 1.5 m/min) on the full
# rig, every node its own process, in deterministic lockstep. docs/scenarios.md explains each key.
name: default
tags: [paper, lake_dive]
description: 10 m to 40 m at 1.5 m/min from rest at zero attitude, then 120 s of holding
mode: lockstep
seed: 1
duration_s: 1380            # the 1260 s profile (60 s ramps) plus 120 s of holding, s
world: lake                 # the lake of Section V: sensor noise, current, asymmetry, winch spread
initial:
  depth_m: 10.0
  heel_deg: 0.0
  trim_deg: 0.0
mission:
  - {at_s: 0.0, command: start, target_depth_m: 40.0, speed_m_per_min: 1.5}
# criteria: Section II.E's (final depth error < 0.5 m, mean cruise speed error < 5 %,
# |alpha| <= 3 deg, |beta| <= 2 deg) unless overridden here.
