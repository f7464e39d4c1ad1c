# Every second sample of hil/sensor_readings is lost between the plant's DDS domain and the
# cabinet's for 60 s, through hil-faultbox's bridge (docs/scenarios.md, "DDS faults"): layer 1
# plans at 5 Hz instead of 10 Hz, never 0.5 s without a reading, so no sensors_missing, and the
# dive ends on its target. (In lockstep the bridge tells the tick of a lost sample's step that it
# has none, so hil-master goes on without it, as in real time.)
name: fault-dds-loss
tags: [fault, dds]
description: every 2nd hil/sensor_readings sample lost for 60 s on the DDS bridge
duration_s: 240
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: dds_loss, target: hil/sensor_readings, at_s: 30.0, duration_s: 60.0, every_nth: 2}
reactions:
  - {no_alarm: sensors_missing}
  - {no_critical_before: true}
