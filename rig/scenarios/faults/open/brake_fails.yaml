# Open defect (run by the ctest label open, not by CI): unbraked, T3 creeps at 0 V; the depth
# hold takes it back, and hil-master then stops the mission on T3's low load pressure (alarm
# cable_slack, a critical alarm the scenario does not expect), with T3's brake still failed.
# The reaction a cabinet needs: the drive's brake-engaged bit (TPDO1 status bit 5) checked
# against the brake asked for, and a drive whose brake failed kept enabled, holding its winch on
# the valve.
# T3's brake does not engage from 150 s on, after the 20 m -> 22 m dive has arrived and the
# drives have braked. Unbraked, the loaded winch creeps at 0 V; the depth-hold loop commands it
# back when the platform leaves its depth by 0.05 m, and the platform stays within 0.1 m.
name: fault-brake-fails
description: T3's brake does not engage in the hold after a 20 m to 22 m dive; the depth hold keeps the platform within 0.1 m
duration_s: 420
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 22.0, speed_m_per_min: 1.5}
faults:
  - {kind: brake_fails, target: T3, at_s: 150.0}
reactions:
  - {no_alarm: attitude_unsafe}
  - {no_critical_before: true}
criteria: {final_depth_error_m: 0.1}
