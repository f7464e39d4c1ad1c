# T1's servo valve sticks where it is at 60 s, in the middle of the cruise at 1.5 m/min. While
# the instruction stays the same the winch still follows; when layer 1 decelerates (from about
# 200 s) it does not, layer 3 faults it as running away and hil-master stops the mission.
name: fault-valve-stuck
description: T1's valve sticks where it is at 60 s, mid-cruise; found when the dive slows down, the mission stops
duration_s: 300
initial: {depth_m: 20.0}
mission:
  - {at_s: 0.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: valve_stuck, target: T1, at_s: 60.0}
reactions:
  - {alarm: winch_runaway, within_s: 200.0}
  - {mission_state: emergency_stop, within_s: 200.0}
  - {no_alarm: attitude_beyond_limits}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, no_critical_alarms: false}
