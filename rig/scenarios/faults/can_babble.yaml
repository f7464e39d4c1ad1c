# A babbling node floods the bus with id 0x001 at 5 kHz for 60 s (hil-faultbox): the drives and
# the master count the frames as from outside and drop them, the dive goes on. (On a real bus a
# flood of the highest priority would also starve the others of bus time, which the UDP link
# does not model.)
name: fault-can_babble
tags: [fault, can]
description: a babbling node floods id 0x001 at 5 kHz for 60 s
duration_s: 240
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: can_babble, target: bus, at_s: 30.0, duration_s: 60.0, can_id: 1, rate_hz: 5000}
reactions:
  - {no_alarm: winch_fault_stop}
  - {no_critical_before: true}
