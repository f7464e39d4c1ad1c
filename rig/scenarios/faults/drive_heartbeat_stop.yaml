# M1's drive (node 5) stops its heartbeat at 70 s; it still answers SYNCs. After 250 ms without
# a heartbeat hil-speed-controller's CANopen master finds it lost (drive5_lost): its valve 0 V,
# disabled, braked; hil-master stops the mission (winch_fault_stop, emergency stop). The dive
# does not reach its target, so the depth criterion is left out.
name: fault-drive-heartbeat-stop
tags: [fault, drive]
description: M1's drive stops its heartbeat at 70 s; lost after 250 ms, the mission stops with the brakes on
duration_s: 90
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: drive_heartbeat_stop, target: M1, at_s: 70.0}
reactions:
  - {alarm: drive5_lost, within_s: 0.3}
  - {alarm: winch_fault_stop, within_s: 0.5}
  - {mission_state: emergency_stop, within_s: 0.8}
  - {no_alarm: attitude_beyond_limits}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, no_critical_alarms: false}
