# T1's servo valve sticks where it is at 60 s, as the acceleration ramp to 1.5 m/min ends. The
# valve keeps the ramp's voltage, T1 goes on past its cruise reference, and layer 3 faults it as
# running away (drive disabled, braked); hil-master stops the mission. A valve that sticks in a
# steady cruise is found only when the reference changes (layer 2's corrections, or the
# deceleration).
name: fault-valve-stuck
description: T1's valve sticks where it is at 60 s, as the ramp ends; found running away, the mission stops
duration_s: 300
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: valve_stuck, target: T1, at_s: 60.0}
reactions:
  - {alarm: winch_runaway, within_s: 30.0}
  - {mission_state: emergency_stop, within_s: 30.0}
  - {no_alarm: attitude_beyond_limits}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, no_critical_alarms: false}
