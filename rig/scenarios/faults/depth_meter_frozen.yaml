# Depth meter 1 repeats its reading from 60 s on while the platform dives at 1.5 m/min. The
# voter sees it unchanged for 3 s while the others moved 0.03 m and excludes it as frozen.
name: fault-depth-meter-frozen
tags: [fault, sensor]
description: depth meter 1 freezes at 60 s during 20 m to 25 m at 1.5 m/min; excluded as frozen
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: sensor_frozen, target: depth1, at_s: 60.0}
reactions:
  - {alarm: depth_meter_frozen, within_s: 5.0}
  - {no_alarm: depth_lost}
  - {no_critical_before: true}
