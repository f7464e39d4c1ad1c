# Real time: hil-speed-controller is killed at 10 s and started again 2 s later. The drives
# brake when its heartbeat stops (EMCY 0x8130); hil-master stops the mission
# (speed_controller_lost). The restarted speed controller boots the network again (NMT start)
# and the drives clear their fault on its heartbeat, but with every instruction 0 they stay
# disabled and braked: the winches stay held to the end, no jerk when it comes back.
name: fault-node-restart
tags: [fault, node, realtime]
description: hil-speed-controller down for 2 s at 10 s and started again; the winches stay held
mode: realtime
duration_s: 20
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: node_restart, target: speed_controller, at_s: 10.0, duration_s: 2.0}
reactions:
  - {alarm: speed_controller_lost, within_s: 0.5}
  - {mission_state: emergency_stop, within_s: 0.6}
  - {winches_held: true, within_s: 1.0}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, require_cruise: false, no_critical_alarms: false}
