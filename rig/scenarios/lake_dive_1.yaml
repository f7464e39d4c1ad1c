# Table 6, the first lake experiment of Section V: 10 m to 40 m at 1.5 m/min in the lake world
# (noise, current, asymmetry, winch spread: docs/model.md), starting level: the heel and trim the
# dive shows are the rig's results, not inputs. Judged by Section II.E.
name: lake-dive-1
tags: [paper, lake_dive]
description: Table 6 - 10 m to 40 m at 1.5 m/min in the lake, from level
mode: lockstep
seed: 1
duration_s: 1380            # 1260 s profile (60 s ramps) + 120 s holding at the target
initial: {depth_m: 10.0}
world: lake
mission:
  - {at_s: 0.0, command: start, target_depth_m: 40.0, speed_m_per_min: 1.5}
