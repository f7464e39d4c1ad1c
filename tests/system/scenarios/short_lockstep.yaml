# A short lockstep dive for the rig's robustness tests (tests/system/robustness.cmake): 10 m towards
# 12 m at 1.5 m/min for 60 s of simulated time, long enough to disturb the rig in the middle.
name: short-lockstep
description: 10 m towards 12 m at 1.5 m/min, 60 s in lockstep (the robustness tests)
mode: lockstep
seed: 1
duration_s: 60
initial: {depth_m: 10.0}
mission:
  - {at_s: 0.5, command: start, target_depth_m: 12.0, speed_m_per_min: 1.5}
criteria: {final_depth_error_m: 5.0, require_cruise: false}
