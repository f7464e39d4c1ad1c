# T1's servo valve jams open at 0.05 V at 60 s, as the acceleration ramp to 1.5 m/min ends (the
# cruise needs about 0.02 V). T1 goes on past its cruise reference, and layer 3 faults it as
# running away (drive disabled, braked); hil-master stops the mission. The voltage is given: a
# valve that sticks where the drive had it lands anywhere in the command's chatter
# (0.01-0.03 V), and one that sticks low is a lagging winch, which layer 2 holds the others back
# for and the supervisor does not fault (docs/controller.md, "Winch supervision"). A valve that
# sticks at its cruise opening is found only when the reference changes (the deceleration).
name: fault-valve-stuck
tags: [fault, winch]
description: T1's valve jams open at 0.05 V at 60 s, as the ramp ends; found running away, the mission stops
duration_s: 300
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: valve_stuck, target: T1, at_s: 60.0, value: 0.05}
reactions:
  - {alarm: winch_runaway, within_s: 30.0}
  - {mission_state: emergency_stop, within_s: 30.0}
  - {no_alarm: attitude_beyond_limits}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, no_critical_alarms: false}
