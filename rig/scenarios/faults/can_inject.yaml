# A forged RPDO1 to T1's drive (valve 0 V, control word 0: disabled) at 50 Hz for 10 s from 70 s,
# injected by hil-faultbox: T1 brakes again and again while the speed controller asks it to
# turn, is found stalled and the mission stops. The dive does not reach its target, so the depth
# criterion is left out.
name: fault-can_inject
tags: [fault, can]
description: a forged RPDO1 of 0 V, disabled, to T1's drive at 50 Hz for 10 s
duration_s: 90
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: can_inject, target: to_plant, at_s: 70.0, duration_s: 10.0, can_id: 0x201, data: [0, 0, 0, 0, 0, 0], rate_hz: 50}
reactions:
  - {alarm: winch_stalled, within_s: 5}
  - {mission_state: emergency_stop, within_s: 5}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, no_critical_alarms: false}
