# A tenth of the frames on the bus are held back behind the next frame of their side for 60 s
# (hil-faultbox): within a step the order of the RPDO1s and TPDO1s does not matter, the dive
# goes on.
name: fault-can_reorder
tags: [fault, can]
description: 10 % of the frames behind the next for 60 s
duration_s: 240
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: can_reorder, target: bus, at_s: 30.0, duration_s: 60.0, share: 0.1}
reactions:
  - {no_alarm: winch_fault_stop}
  - {no_critical_before: true}
