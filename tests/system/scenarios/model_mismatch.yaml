# The controllers' model of the platform (params.yaml) against a plant that differs from it:
# anchor 1 lies 0.5 m further aft than the geometry puts it and the net buoyancy is 5 % above
# the parameter. A dive of 5 m in lockstep must still meet Section II.E's criteria. The world is
# ideal (no noise, current, offset or spread), so that the mismatch is the only difference.
name: model-mismatch
description: 10 m to 15 m at 1.5 m/min on a plant with anchor 1 0.5 m off and 5 % more net buoyancy
mode: lockstep
seed: 1
duration_s: 330
initial: {depth_m: 10.0}
world: ideal
mission:
  - {at_s: 0, command: start, target_depth_m: 15.0, speed_m_per_min: 1.5}
plant:
  net_buoyancy_error_pct: 5
  anchor_offsets:
    - {anchor: 1, x_m: -0.5}
