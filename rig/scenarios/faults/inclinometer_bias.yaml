# The inclinometer's heel reads 1 deg high from 60 s on. The four depth meters say the
# platform is level: the inclinometer is excluded and layer 1 takes the meters' attitude.
name: fault-inclinometer-bias
tags: [fault, sensor]
description: the inclinometer reads 1 deg more heel from 60 s during 20 m to 25 m; excluded, the depth meters give the attitude
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: sensor_bias, target: heel, at_s: 60.0, value: 1.0}
reactions:
  - {alarm: inclinometer_disagree, within_s: 2.0}
  - {no_alarm: attitude_unsafe}
  - {no_critical_before: true}
