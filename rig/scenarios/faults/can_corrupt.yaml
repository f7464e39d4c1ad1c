# One frame in a thousand from the cabinet has a data bit flipped from 70 s (hil-faultbox; the CRC
# of a real bus would catch it, a gateway does not): a flipped high bit of an RPDO1's valve
# voltage is out of the drive's range and refused with EMCY 0x8240, which faults the drive and
# stops the mission (drive_fault, winch_fault_stop). The dive does not reach its target, so the
# depth criterion is left out.
name: fault-can_corrupt
tags: [fault, can]
description: 0.1 % of the cabinet's frames with a bit flipped from 70 s
duration_s: 120
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: can_corrupt, target: from_cabinet, at_s: 70.0, duration_s: 40.0, share: 0.001}
reactions:
  - {alarm: drive_fault, within_s: 30}
  - {mission_state: emergency_stop, within_s: 30}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, no_critical_alarms: false}
