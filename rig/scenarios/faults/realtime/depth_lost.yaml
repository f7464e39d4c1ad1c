# Real time: the lockstep library's depth_lost (three depth meters fail at once), at 10 s.
name: fault-rt-depth-lost
tags: [fault, sensor, realtime]
description: depth1..3 fail at 10 s (real time); no depth to control on, the mission stops
mode: realtime
duration_s: 20
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: sensor_stuck, target: depth1, at_s: 10.0, value: 0.0}
  - {kind: sensor_stuck, target: depth2, at_s: 10.0, value: 50.0}
  - {kind: sensor_stuck, target: depth3, at_s: 10.0, value: 80.0}
reactions:
  - {alarm: depth_lost, within_s: 2.0}
  - {mission_state: emergency_stop, within_s: 2.0}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, require_cruise: false, no_critical_alarms: false}
