# Drive 1's speed signal reads 1 rad/s (0.086 m/min of cable) high from 60 s on. Layer 3 makes
# T1 run that much slower than instructed; the depth meters see the corner lag and layer 1
# corrects it: the dive ends on its target within Section II.E.
name: fault-speed-signal-bias
tags: [fault, sensor]
description: T1's motor speed signal reads 1 rad/s high from 60 s; layers 1 and 2 hold the platform level
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: sensor_bias, target: speed_T1, at_s: 60.0, value: 1.0}
reactions:
  - {no_alarm: attitude_unsafe}
  - {no_critical_before: true}
