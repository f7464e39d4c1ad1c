# T2's servo valve acts with the opposite sign from 70 s on, as a coil wired the wrong way
# round would. The winch slows and turns the other way: layer 3 faults it as running away
# (drive disabled, braked) and hil-master stops the mission, for the winch or for the cable,
# whichever it finds first (T2's tension falls as it pays out against its instruction). The run passes when both happened in time; the dive does not
# reach its target, so the depth criterion is left out.
name: fault-valve-inverted
tags: [fault, winch]
description: T2's valve acts the wrong way from 70 s (a swapped coil); layer 3 finds it running away, the mission stops
duration_s: 120
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: valve_inverted, target: T2, at_s: 70.0}
reactions:
  - {alarm: winch_runaway, within_s: 8.0}
  - {mission_state: emergency_stop, within_s: 8.0}
  - {no_alarm: attitude_beyond_limits}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, no_critical_alarms: false}
