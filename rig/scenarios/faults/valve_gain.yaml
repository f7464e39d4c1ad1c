# T3's servo valve gives half its flow from 60 s on (a clogged spool). ARBFNN-BSMC needs twice
# the voltage for the same speed and finds it; the step it takes to find it rings the heave mode,
# which layer 1's heave damping takes out; the dive ends on its target within Section II.E.
name: fault-valve-gain
tags: [fault, winch]
description: T3's valve gives half its flow from 60 s (a clogged spool); layer 3 adapts
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: valve_gain, target: T3, at_s: 60.0, factor: 0.5}
reactions:
  - {no_alarm: attitude_unsafe}
  - {no_critical_before: true}
