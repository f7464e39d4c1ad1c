# A short dive for the rig's failure tests (tests/system/rig.cmake): long enough to kill a node
# in the middle of it.
name: short-dive
description: 10 m towards 12 m at 1.5 m/min for 30 s (the kill and interrupt tests)
mode: realtime
seed: 1
duration_s: 30
initial: {depth_m: 10.0}
mission:
  - {at_s: 0.5, command: start, target_depth_m: 12.0, speed_m_per_min: 1.5}
criteria: {final_depth_error_m: 5.0, require_cruise: false}
