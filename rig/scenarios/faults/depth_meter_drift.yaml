# Depth meter 3 drifts 0.01 m/s from 60 s on. It is excluded once it is 0.05 m off the others
# for 0.5 s (about 5.5 s after the onset); the dive goes on on the other three.
name: fault-depth-meter-drift
tags: [fault, sensor]
description: depth meter 3 drifts 0.01 m/s from 60 s during 20 m to 25 m at 1.5 m/min; excluded when 0.05 m off
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: sensor_drift, target: depth3, at_s: 60.0, rate: 0.01}
reactions:
  - {alarm: depth_meter_disagree, within_s: 8.0}
  - {no_alarm: depth_lost}
  - {no_critical_before: true}
