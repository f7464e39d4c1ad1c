# The speed controller's CAN node is bus-off for 0.5 s from 70 s (hil-faultbox drops its frames):
# the drives lose its heartbeat after 250 ms, close their valves, brake, send EMCY 0x8130 and fall
# back to pre-operational; back on the bus, the master starts them again, finds them faulted
# (drive_fault) and stops the mission. The dive does not reach its target, so the depth
# criterion is left out.
name: fault-can_bus_off
tags: [fault, can]
description: the speed controller bus-off for 0.5 s
duration_s: 90
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: can_bus_off, target: speed_controller, at_s: 70.0, duration_s: 0.5}
reactions:
  - {alarm: drive_fault, within_s: 0.6}
  - {mission_state: emergency_stop, within_s: 1.0}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, no_critical_alarms: false}
