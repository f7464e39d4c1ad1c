# The drives' frames reach the cabinet 5 to 10 ms late for 60 s (hil-faultbox; in lockstep a
# delay is rounded up to whole 5 ms steps): within the 15 ms after which a TPDO1 is stale, so
# layer 3 runs on one- or two-cycle-old feedback and the dive goes on.
name: fault-can_delay
tags: [fault, can]
description: the drives' frames 5-10 ms late for 60 s
duration_s: 240
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: can_delay, target: from_plant, at_s: 30.0, duration_s: 60.0, delay_s: 0.005, jitter_s: 0.005}
reactions:
  - {no_alarm: winch_fault_stop}
  - {no_critical_before: true}
