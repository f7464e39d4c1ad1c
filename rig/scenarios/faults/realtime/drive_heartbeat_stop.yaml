# Real time: the lockstep library's drive_heartbeat_stop (M1's drive silent), at 10 s.
name: fault-rt-drive-heartbeat-stop
tags: [fault, drive, realtime]
description: M1's drive stops its heartbeat at 10 s (real time); lost after 250 ms, the mission stops
mode: realtime
duration_s: 20
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: drive_heartbeat_stop, target: M1, at_s: 10.0}
reactions:
  - {alarm: drive5_lost, within_s: 0.4}
  - {mission_state: emergency_stop, within_s: 0.8}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, require_cruise: false, no_critical_alarms: false}
