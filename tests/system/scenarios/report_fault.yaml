# The report's system test (tests/system/rig_report_test.cpp): a short lockstep dive, 20 m to
# 22 m at 1.5 m/min (60 s ramps at either end, 20 s of cruise), with the fault of
# rig/scenarios/faults/depth_meter_noise.yaml shortened to 30 s inside it, so that the report
# shows a command mark, a fault's onset and end, and every judged quantity.
name: report-fault
description: 20 m to 22 m at 1.5 m/min in lockstep, depth meter 2 noisy from 50 s to 80 s (the report's test)
mode: lockstep
seed: 1
duration_s: 150
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 22.0, speed_m_per_min: 1.5}
faults:
  - {kind: sensor_noise, target: depth2, at_s: 50.0, duration_s: 30.0, std: 0.2}
reactions:
  - {alarm: depth_meter_disagree, within_s: 3.0}
