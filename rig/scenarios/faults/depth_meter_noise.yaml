# Depth meter 2 gets 0.2 m (sigma) of noise from 60 s to 180 s, a burst of interference. The
# voter excludes it within a few samples and uses it again 5 s after the burst ends.
name: fault-depth-meter-noise
tags: [fault, sensor]
description: depth meter 2 gets 0.2 m of noise from 60 s for 120 s; excluded, then used again
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: sensor_noise, target: depth2, at_s: 60.0, duration_s: 120.0, std: 0.2}
reactions:
  - {alarm: depth_meter_disagree, within_s: 3.0}
  - {alarm: depth_meter_back, within_s: 130.0}
  - {no_alarm: depth_lost}
  - {no_critical_before: true}
