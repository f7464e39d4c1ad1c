# M2's hydraulic motor leaks five times its internal leakage from 60 s on (a worn motor). The
# valve must make up 4 C_lm p_L more flow; the dive ends on its target within Section II.E.
name: fault-leakage
tags: [fault, winch]
description: M2's motor leaks five times as much from 60 s (a worn motor); layer 3 makes it up
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: leakage, target: M2, at_s: 60.0, factor: 5.0}
reactions:
  - {no_alarm: attitude_unsafe}
  - {no_critical_before: true}
