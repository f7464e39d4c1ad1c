# Three depth meters fail at once at 70 s (0 m, 50 m and 80 m: no two agree). With one meter
# left there is no depth to control on: hil-master raises depth_lost and stops the mission
# (emergency stop: every instruction 0, the drives brake). The run passes when it did so in
# time; the dive does not reach its target, so the depth criterion is left out.
name: fault-depth-lost
tags: [fault, sensor]
description: three depth meters fail at 70 s during 20 m to 25 m; depth lost, emergency stop
duration_s: 240
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: sensor_stuck, target: depth1, at_s: 70.0, value: 0.0}
  - {kind: sensor_stuck, target: depth2, at_s: 70.0, value: 50.0}
  - {kind: sensor_stuck, target: depth3, at_s: 70.0, value: 80.0}
reactions:
  - {alarm: depth_lost, within_s: 2.0}
  - {mission_state: emergency_stop, within_s: 2.0}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, no_critical_alarms: false}
