# The default dive (rig/scenarios/default.yaml) in the ideal world: noiseless sensors sampled
# fresh, no current, no weight offset, identical winches. RigDefaultScenario compares it with
# `hil-rig dive --world ideal`, where only the rig's CAN resolution and its one-period lag differ.
name: default-ideal
description: 10 m to 40 m at 1.5 m/min from rest at zero attitude in the ideal world, then 120 s of holding
mode: lockstep
seed: 1
duration_s: 1380
world: ideal
initial: {depth_m: 10.0}
mission:
  - {at_s: 0.0, command: start, target_depth_m: 40.0, speed_m_per_min: 1.5}
