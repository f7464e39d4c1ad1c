# The platform's net buoyancy falls by 5 % at 60 s (a compartment floods): every cable's
# tension drops at once, and the step rings the platform's 14 s heave mode on its cables. Layer
# 1's heave damping (docs/controller.md) takes the ring out within about 40 s, so that the
# cruise speed stays within Section II.E's 5 % on average although the step itself swings the
# heave rate by 0.7 m/min.
name: fault-buoyancy-change
tags: [fault, plant]
description: the net buoyancy falls by 5 % at 60 s (a flooded compartment); the dive goes on
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: buoyancy_change, at_s: 60.0, value: -5.0}
reactions:
  - {no_alarm: attitude_unsafe}
  - {no_critical_before: true}
