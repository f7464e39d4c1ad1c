# Drive 2's load pressure transducer reads 5 MPa from 60 s on (about half the true load).
# ARBFNN-BSMC's torque state x2 is then wrong for T2; its sliding surface and adaptation carry
# the dive to its target within Section II.E.
name: fault-pressure-signal-stuck
tags: [fault, sensor]
description: T2's load pressure signal sticks at 5 MPa from 60 s; the dive goes on
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: sensor_stuck, target: pressure_T2, at_s: 60.0, value: 5.0e6}
reactions:
  - {no_alarm: attitude_unsafe}
  - {no_critical_before: true}
