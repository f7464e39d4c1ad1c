# Open defect (run by the ctest label open, not by CI): after the 5 % step the platform's heave
# falls into a limit cycle of about 14 s period, +-0.6 m/min about the dive speed and +-0.04 m
# about the plan, which does not decay; the cruise speed error averages 26.9 % (Section II.E:
# 5 %) although every winch's speed stays within 0.01 m/min of its instruction. The depth at the
# end is on target. To be found: which loop (layer 1's depth tracking with the meters'
# sample-and-hold, or the platform's heave on the cables) carries the cycle.
# The platform's net buoyancy falls by 5 % at 60 s (a compartment floods): every cable's
# tension drops at once and the platform sinks until the winches take it back.
name: fault-buoyancy-change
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
