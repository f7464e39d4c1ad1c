# T4's drive loses power for 0.1 s at 70 s (shorter than the 250 ms heartbeat timeout, so it is
# never found lost) and boots: a boot-up message, pre-operational. The CANopen master starts it
# again (NMT start), but hil-speed-controller holds it disabled and braked (drive_restarted)
# until its winch is asked to rest; hil-master stops the mission for the restarted drive
# (winch_fault_stop, emergency stop), after which the drive is released at rest. The dive does
# not reach its target, so the depth criterion is left out.
name: fault-drive-reboot
tags: [fault, drive]
description: T4's drive is off for 0.1 s at 70 s and boots again; held braked, the mission stops
duration_s: 90
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: drive_reboot, target: T4, at_s: 70.0, duration_s: 0.1}
reactions:
  - {alarm: drive_restarted, within_s: 0.2}
  - {no_alarm: drive4_lost}
  - {alarm: winch_fault_stop, within_s: 0.4}
  - {mission_state: emergency_stop, within_s: 0.6}
  - {no_alarm: attitude_beyond_limits}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, no_critical_alarms: false}
