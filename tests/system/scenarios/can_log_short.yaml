# The CAN log's system test (tests/system/rig_report_test.cpp, CanLog.*): 3 s of lockstep, enough
# frames for log2asc (about 3200 a second).
name: can-log-short
description: 3 s of a 10 m to 12 m dive in lockstep (the CAN log's test)
mode: lockstep
seed: 1
duration_s: 3
initial: {depth_m: 10.0}
mission:
  - {at_s: 0.5, command: start, target_depth_m: 12.0, speed_m_per_min: 1.5}
criteria: {final_depth_error_m: 5.0, require_cruise: false}
