# Depth meter 4 reads 0 m from 60 s on, as a dead 4-20 mA transmitter would. Excluded at once
# it has disagreed for 0.5 s; the dive ends on its target.
name: fault-depth-meter-stuck
tags: [fault, sensor]
description: depth meter 4 reads 0 m from 60 s (a dead transmitter) during 20 m to 25 m; excluded
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: sensor_stuck, target: depth4, at_s: 60.0, value: 0.0}
reactions:
  - {alarm: depth_meter_disagree, within_s: 2.0}
  - {no_alarm: depth_lost}
  - {no_critical_before: true}
