# Depth meter 3 reads 2 % short from 60 s on (a drifted calibration): 0.4 m at 20 m. Excluded
# 0.5 s after it disagrees; the dive ends on its target on the other three.
name: fault-depth-meter-gain
tags: [fault, sensor]
description: depth meter 3 reads 2 % short from 60 s during 20 m to 25 m at 1.5 m/min; excluded
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: sensor_gain, target: depth3, at_s: 60.0, factor: 0.98}
reactions:
  - {alarm: depth_meter_disagree, within_s: 2.0}
  - {no_alarm: depth_lost}
  - {no_critical_before: true}
