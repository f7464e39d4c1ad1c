# M2's anchor drags towards the platform at 0.5 m/min for 60 s from 60 s on (its cable 0.5 m
# longer at the end): M2's tension falls, the platform heels and trims towards M2's corner until
# layer 1's attitude correction and layer 2 take it back.
name: fault-anchor-drag
tags: [fault, plant]
description: M2's anchor drags 0.5 m over 60 s during a 20 m to 25 m dive
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: anchor_drag, target: M2, at_s: 60.0, duration_s: 60.0, rate: 0.5}
reactions:
  - {no_alarm: attitude_beyond_limits}
  - {no_critical_before: true}
