# T3's brake does not engage from 150 s on, after the 20 m -> 22 m dive has arrived and the
# drives have braked. Unbraked, the loaded winch creeps at 0 V while its drive reports the brake
# on: hil-speed-controller finds the brake failed after 1 s (brake_failed) and holds T3 at rest
# on its valve from then on; the platform stays within 0.1 m of its depth.
name: fault-brake-fails
tags: [fault, winch]
description: T3's brake does not engage in the hold after a 20 m to 22 m dive; found, T3 held on its valve
duration_s: 420
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 22.0, speed_m_per_min: 1.5}
faults:
  - {kind: brake_fails, target: T3, at_s: 150.0}
reactions:
  - {alarm: brake_failed, within_s: 2.0}
  - {no_alarm: cable_slack}
  - {no_alarm: winch_runaway}
  - {no_alarm: attitude_unsafe}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 0.1}
