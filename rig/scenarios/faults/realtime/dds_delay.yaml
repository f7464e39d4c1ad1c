# Real time: hil/sensor_readings reach the cabinet 0.5 s late for 3 s from 10 s on, through
# hil-faultbox's bridge (docs/scenarios.md, "DDS faults"; delays need real time). Every sample is
# older than planner.sensor_max_age_s (0.25 s) when it arrives: hil-master does not use it
# (sensors_stale), has no fresh reading for 0.5 s (sensors_missing, layer 1 holds its last plan)
# and uses them again once they come on time (sensors_back).
name: fault-rt-dds-delay
tags: [fault, dds, realtime]
description: hil/sensor_readings 0.5 s late for 3 s (real time)
mode: realtime
duration_s: 20
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: dds_delay, target: hil/sensor_readings, at_s: 10.0, duration_s: 3.0, delay_s: 0.5}
reactions:
  - {alarm: sensors_stale, within_s: 0.8}
  - {alarm: sensors_missing, within_s: 1.2}
  - {alarm: sensors_back, within_s: 4.0}
  - {no_alarm: depth_lost}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, require_cruise: false, no_critical_alarms: false}
