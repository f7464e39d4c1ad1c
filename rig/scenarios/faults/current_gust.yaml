# A gust of 1 m/s from starboard (90 deg) for 60 s from 60 s on, about four times the lake's
# current: drag and lift on the hull heel the platform; layer 1 keeps it inside the safety range.
name: fault-current-gust
tags: [fault, plant]
description: a 1 m/s gust from starboard for 60 s from 60 s; the platform stays level
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: current_gust, at_s: 60.0, duration_s: 60.0, value: 1.0, direction_deg: 90.0}
reactions:
  - {no_alarm: attitude_unsafe}
  - {no_critical_before: true}
