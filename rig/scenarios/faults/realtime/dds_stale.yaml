# Real time: for 3 s from 10 s on, hil-faultbox's bridge sends, in place of each new sample of
# hil/sensor_readings, the one of 2 s before (a gateway replaying its buffer; docs/scenarios.md,
# "DDS faults"). Each is older than the last reading hil-master used: stale, not used
# (sensors_stale); after 0.5 s without a fresh one sensors_missing, layer 1 holds its last plan,
# and sensors_back once fresh samples come again.
name: fault-rt-dds-stale
tags: [fault, dds, realtime]
description: hil/sensor_readings replayed from 2 s before for 3 s (real time)
mode: realtime
duration_s: 20
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: dds_stale, target: hil/sensor_readings, at_s: 10.0, duration_s: 3.0, age_s: 2.0}
reactions:
  - {alarm: sensors_stale, within_s: 0.3}
  - {alarm: sensors_missing, within_s: 1.0}
  - {alarm: sensors_back, within_s: 4.0}
  - {no_alarm: depth_lost}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, require_cruise: false, no_critical_alarms: false}
