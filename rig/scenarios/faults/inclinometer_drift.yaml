# The inclinometer's trim drifts 0.1 deg/s from 60 s on; it is excluded once 0.29 deg off the
# depth meters' attitude for 1 s (about 4 s after the onset).
name: fault-inclinometer-drift
tags: [fault, sensor]
description: the inclinometer's trim drifts 0.1 deg/s from 60 s; excluded once 0.29 deg off
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: sensor_drift, target: trim, at_s: 60.0, rate: 0.1}
reactions:
  - {alarm: inclinometer_disagree, within_s: 6.0}
  - {no_alarm: attitude_unsafe}
  - {no_critical_before: true}
