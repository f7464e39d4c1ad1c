# Real time: hil-rig kills hil-speed-controller (SIGKILL) at 10 s, during the ramp. The drives
# lose its heartbeat after 250 ms, close their valves and brake: the winches stop where they
# are. hil-master hears no winch states for 250 ms (speed_controller_lost) and stops the mission.
# The dive does not reach its target: depth and cruise are not judged.
name: fault-node-kill
tags: [fault, node, realtime]
description: hil-speed-controller killed at 10 s; the drives brake on their own, the mission stops
mode: realtime
duration_s: 20
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: node_kill, target: speed_controller, at_s: 10.0}
reactions:
  - {alarm: speed_controller_lost, within_s: 0.5}
  - {mission_state: emergency_stop, within_s: 0.6}
  - {winches_held: true, within_s: 1.0}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, require_cruise: false, no_critical_alarms: false}
