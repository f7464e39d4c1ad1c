# Depth meter 1 spikes by +1 m at random samples, 0.5 a second on average, from 60 s on. A
# spike lasts one sample, shorter than the voter's 0.5 s of disagreement: it is not excluded,
# and the dive ends on its target within Section II.E.
name: fault-depth-meter-spikes
tags: [fault, sensor]
description: depth meter 1 spikes by 1 m, 0.5 times a second on average, from 60 s; the dive rides through
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: sensor_spikes, target: depth1, at_s: 60.0, amplitude: 1.0, rate_hz: 0.5}
reactions:
  - {no_alarm: depth_lost}
  - {no_critical_before: true}
