# A depth meter reads 0.2 m deep from 60 s on, during a 20 m -> 25 m dive at 1.5 m/min in the
# lake. hil-master must see that meter 2 disagrees with the other three and the attitude,
# exclude it, and go on diving on the others: the dive ends on its target, level.
name: fault-depth-meter-bias
tags: [fault, sensor]
description: depth meter 2 biased by +0.2 m from 60 s during 20 m to 25 m at 1.5 m/min; excluded within 2 s
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: sensor_bias, target: depth2, at_s: 60.0, value: 0.2}
reactions:
  - {alarm: depth_meter_disagree, within_s: 2.0}
  - {no_alarm: depth_lost}
  - {no_critical_before: true}
