# A tenth of the cabinet's frames arrive twice for 60 s (hil-faultbox): a repeated RPDO1 or
# heartbeat changes nothing, the dive goes on.
name: fault-can_duplicate
tags: [fault, can]
description: 10 % of the cabinet's frames twice for 60 s
duration_s: 240
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: can_duplicate, target: from_cabinet, at_s: 30.0, duration_s: 60.0, share: 0.1}
reactions:
  - {no_alarm: winch_fault_stop}
  - {no_critical_before: true}
