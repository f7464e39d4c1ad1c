# Every 20th frame the drives send is lost between the plant and the cabinet for 60 s, through
# hil-faultbox (docs/scenarios.md, "CAN faults"): a TPDO1 missing now and then is a stale cycle
# at most, and never two heartbeats of one drive in a row, so the controllers ride through. (A
# random 1 % loss does lose two heartbeats of a drive in a row within a minute or so: 250 ms
# without one and the drive is lost, the mission stopped.)
name: fault-can_loss
tags: [fault, can]
description: every 20th frame of the drives lost for 60 s
duration_s: 240
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: can_loss, target: from_plant, at_s: 30.0, duration_s: 60.0, every_nth: 20}
reactions:
  - {no_alarm: winch_fault_stop}
  - {no_critical_before: true}
