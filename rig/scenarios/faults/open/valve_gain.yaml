# Open defect (run by the ctest label open, not by CI): with T3's valve at half its gain the
# platform's heave rate swings +-0.24 m/min about the dive speed (a standard deviation of
# 0.144 m/min against 0.027 without the fault) while every winch's speed stays within
# 0.005 m/min of its instruction; the cruise speed error averages 8.5 % (Section II.E: 5 %).
# The same slow heave cycle as buoyancy_change.yaml.
# T3's servo valve gives half its flow from 60 s on (a clogged spool). ARBFNN-BSMC needs twice
# the voltage for the same speed and finds it; the dive ends on its target within Section II.E.
name: fault-valve-gain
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
