# Real time: the lockstep library's can_hold (T3's frames held back by hil-faultbox for 1 s), at
# 10 s.
name: fault-rt-can-hold
tags: [fault, can, realtime]
description: T3's frames held back for 1 s at 10 s (real time, hil-faultbox); lost, the mission stops
mode: realtime
duration_s: 20
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: can_hold, target: T3, at_s: 10.0, duration_s: 1.0}
reactions:
  - {alarm: drive3_lost, within_s: 0.4}
  - {mission_state: emergency_stop, within_s: 0.8}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, require_cruise: false, no_critical_alarms: false}
