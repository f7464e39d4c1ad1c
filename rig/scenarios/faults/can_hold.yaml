# T3's frames (its RPDO1, TPDO1, heartbeat and EMCY) are held back by hil-faultbox for 1 s from
# 70 s, then sent in order: after 250 ms without its heartbeat the drive is lost and the mission
# stops. The dive does not reach its target, so the depth criterion is left out.
name: fault-can_hold
tags: [fault, can]
description: T3's frames held back for 1 s
duration_s: 90
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: can_hold, target: T3, at_s: 70.0, duration_s: 1.0}
reactions:
  - {alarm: drive3_lost, within_s: 0.3}
  - {mission_state: emergency_stop, within_s: 0.6}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, no_critical_alarms: false}
