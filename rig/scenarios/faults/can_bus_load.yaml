# Filler frames (the lowest-priority extended id) raise the bus load by 60 % for 60 s
# (hil-faultbox): the simulator's hil/bus_load shows it, the controllers drop the frames as
# foreign, the dive goes on.
name: fault-can_bus_load
tags: [fault, can]
description: filler frames raise the bus load by 60 % for 60 s
duration_s: 240
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: can_bus_load, target: bus, at_s: 30.0, duration_s: 60.0, percent: 60}
reactions:
  - {no_alarm: winch_fault_stop}
  - {no_critical_before: true}
