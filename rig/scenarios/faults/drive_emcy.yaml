# T2's drive reports a fault of its own electronics at 70 s, in the cruise: it sends EMCY 0x5000
# (device hardware), sets the fault bit of its TPDO1, closes its valve and engages its brake.
# hil-speed-controller raises drive_fault and disables the drive; hil-master stops the mission
# (winch_fault_stop, emergency stop: every instruction 0, the other drives brake at rest). The
# dive does not reach its target, so the depth criterion is left out.
name: fault-drive-emcy
tags: [fault, drive]
description: T2's drive sends EMCY 0x5000 and goes to fault at 70 s; the mission stops with the brakes on
duration_s: 90
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: drive_emcy, target: T2, at_s: 70.0}
reactions:
  - {alarm: drive_fault, within_s: 0.05}
  - {alarm: winch_fault_stop, within_s: 0.2}
  - {mission_state: emergency_stop, within_s: 0.5}
  - {no_alarm: attitude_beyond_limits}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, no_critical_alarms: false}
