# T4's supply pressure falls to 90 % (13.5 MPa) from 60 s on. Against its 11 MPa load the valve
# has less pressure drop to work with; the dive ends on its target within Section II.E.
name: fault-supply-pressure
tags: [fault, winch]
description: T4's supply pressure falls to 90 % from 60 s (a failing pump); the dive goes on
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: supply_pressure, target: T4, at_s: 60.0, factor: 0.9}
reactions:
  - {no_alarm: attitude_unsafe}
  - {no_critical_before: true}
