# Real time: hil-master hangs for 1 s at 10 s (SIGSTOP, then SIGCONT): its instructions stop.
# After --instruction-timeout (0.1 s) hil-speed-controller takes them as lost (every winch asked
# to rest: ramped down, braked once at rest) and picks them up again when they come back; the
# dive goes on.
name: fault-node-stop
tags: [fault, node, realtime]
description: hil-master stopped for 1 s at 10 s; the winches ramp down, then the dive goes on
mode: realtime
duration_s: 25
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: node_stop, target: master, at_s: 10.0, duration_s: 1.0}
reactions:
  - {alarm: instructions_lost, within_s: 0.3}
  - {alarm: instructions_back, within_s: 1.5}
  - {no_alarm: attitude_beyond_limits}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, require_cruise: false, no_critical_alarms: false}
