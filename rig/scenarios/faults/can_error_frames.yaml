# Bus errors for 30 s: hil-faultbox reports 100 error frames a second (a stuff error, as a CAN
# controller reports one to its host) to both the cabinet and the drives (docs/scenarios.md, "CAN
# faults"). The nodes count them (the transport's errors, hil/can_bus_load's errors) and go on:
# an error frame carries no data and takes nothing a node needs, so the dive ends on its target.
name: fault-can-error-frames
tags: [fault, can]
description: 100 error frames a second to both sides for 30 s
duration_s: 240
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: can_error_frames, target: bus, at_s: 30.0, duration_s: 30.0, rate_hz: 100}
reactions:
  - {no_alarm: winch_fault_stop}
  - {no_critical_before: true}
