# Table 7, the second lake experiment of Section V: 20 m to 50 m at 2.0 m/min in the lake world
# (noise, current, asymmetry, winch spread: docs/model.md), starting level: the heel and trim the
# dive shows are the rig's results, not inputs. Judged by Section II.E.
name: lake-dive-2
tags: [paper, lake_dive]
description: Table 7 - 20 m to 50 m at 2.0 m/min in the lake, from level
mode: lockstep
seed: 1
duration_s: 1080            # 960 s profile + 120 s holding
initial: {depth_m: 20.0}
world: lake
mission:
  - {at_s: 0.0, command: start, target_depth_m: 50.0, speed_m_per_min: 2.0}
