# The depth meters' and inclinometer's samples stop for 2 s from 60 s on (their fieldbus gateway
# restarts). hil-master raises sensors_missing after 0.5 s without them, layer 1 holds its last
# plan meanwhile, and sensors_back when they return; the dive ends on its target. (In lockstep
# the simulator's tick says that the step has no sample, so hil-master goes on without one, as
# in real time.)
name: fault-sensor-dropout
tags: [fault, sensor]
description: no hil/sensor_readings for 2 s from 60 s during 20 m to 25 m at 1.5 m/min
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: sensor_dropout, target: sensor_readings, at_s: 60.0, duration_s: 2.0}
reactions:
  - {alarm: sensors_missing, within_s: 0.7}
  - {alarm: sensors_back, within_s: 2.2}
  - {no_alarm: depth_lost}
  - {no_critical_before: true}
criteria: {no_critical_alarms: false}
