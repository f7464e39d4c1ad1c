# Someone else on the cabinet's side of the bus sends RPDO1s to T1's drive (valve 0 V, control
# word 0), as a second master would, injected by hil-faultbox towards the speed controller at
# 50 Hz for 10 s from 60 s. The frames carry ids only the speed controller sends: it ignores
# them and raises ALARM_CAN_IMPOSTOR; the drives never see them and the dive goes on.
name: fault-can_impostor
tags: [fault, can]
description: RPDO1s of another sender reach the speed controller at 50 Hz for 10 s
duration_s: 90
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 21.5, speed_m_per_min: 1.5}
faults:
  - {kind: can_inject, target: to_cabinet, at_s: 60.0, duration_s: 10.0, can_id: 0x201, data: [0, 0, 0, 0, 0, 0], rate_hz: 50}
reactions:
  - {alarm: can_impostor, within_s: 2}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 0.5}
