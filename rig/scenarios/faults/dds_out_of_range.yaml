# Depth meter 2's field of hil/sensor_readings reads 150 m, past the meters' 100 m range, for
# 0.3 s from 60 s on, on the DDS bridge (docs/scenarios.md, "DDS faults"): hil-master's reader
# rejects the three samples (validation), raises sensor_implausible, and layer 1 goes on with the
# last good readings; 0.3 s is less than the 0.5 s that makes sensors_missing.
name: fault-dds-out-of-range
tags: [fault, dds]
description: depth meter 2 at 150 m (out of range) on the DDS bridge for 0.3 s
duration_s: 240
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: dds_out_of_range, target: hil/sensor_readings, field: depth2, value: 150.0, at_s: 60.0, duration_s: 0.3}
reactions:
  - {alarm: sensor_implausible, within_s: 0.5}
  - {no_alarm: sensors_missing}
  - {no_critical_before: true}
