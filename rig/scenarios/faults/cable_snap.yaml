# Mooring cable M2 snaps at 100 s, during a 20 m -> 25 m dive at 1.5 m/min. M2's load pressure
# falls to nothing: hil-master finds the cable slack (below 50 kN, low-passed over 2 s) and stops the
# mission (emergency stop: every drive brakes). The run passes when it did so in time and the
# attitude stayed within Section II.E; the dive does not reach its target and its heave is
# disturbed until the stop, so neither the depth nor the cruise speed is judged. (A braked winch's pressure does not show a snap: its brake, not its
# motor, holds the drum; docs/controller.md, "Fault reactions".)
name: fault-cable-snap
tags: [fault, plant]
description: mooring cable M2 snaps at 100 s during 20 m to 25 m; found slack, the mission stops
duration_s: 130
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: cable_snap, target: M2, at_s: 100.0}
reactions:
  - {alarm: cable_slack, within_s: 6.0}
  - {mission_state: emergency_stop, within_s: 6.0}
  - {no_alarm: attitude_beyond_limits}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 100.0, speed_error_avg_pct: 100.0, no_critical_alarms: false}
