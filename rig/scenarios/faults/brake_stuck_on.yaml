# M1's spring-applied brake does not release from the start: the drive is enabled but its drum
# stays held. Once M1's reference passes 3 rad/s layer 3 faults it as stalled and hil-master
# stops the mission before the other winches tilt the platform.
name: fault-brake-stuck-on
tags: [fault, winch]
description: "M1's brake does not release, so M1 cannot pay out; layer 3 finds it stalled, the mission stops"
duration_s: 60
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: brake_stuck_on, target: M1, at_s: 0.0}
reactions:
  - {alarm: winch_stalled, within_s: 30.0}
  - {mission_state: emergency_stop, within_s: 30.0}
  - {no_alarm: attitude_beyond_limits}
criteria: {final_depth_error_m: 100.0, no_critical_alarms: false, require_cruise: false}
