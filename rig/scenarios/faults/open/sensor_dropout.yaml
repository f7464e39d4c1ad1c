# Open defect (run by the ctest label open, not by CI): in lockstep hil-master and hil-monitor
# wait for each layer-1 period's hil/sensor_readings; a sample that never comes stops the rig on
# the lockstep watchdog at the first missing one (t = 60 s). The lockstep protocol needs to say
# which samples a step has (the simulator's tick could carry it), so that a node goes on without
# the sample as it does in real time (ALARM_SENSORS_MISSING after 0.5 s, layer 1 holding its
# plan).
# The depth meters' and inclinometer's samples stop for 2 s from 60 s on (their fieldbus
# gateway restarts). Layer 1 holds its last plan meanwhile; the dive ends on its target.
name: fault-sensor-dropout
description: no hil/sensor_readings for 2 s from 60 s during 20 m to 25 m at 1.5 m/min
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: sensor_dropout, target: sensor_readings, at_s: 60.0, duration_s: 2.0}
reactions:
  - {no_alarm: depth_lost}
  - {no_critical_before: true}
