# T3's frames (its RPDO1, TPDO1, heartbeat and EMCY) are held back by hil-faultbox for 60 ms from
# 60 s, then sent in order: a late TPDO1, as a stalled host or a busy bus gives it. Within
# speed_loop.feedback_timeout_s (0.1 s) the speed controller sends T3's last command again and
# does not step its law on the old measurement (docs/controller.md, "Late feedback"): no drive is
# lost, no winch faulted, and the dive ends on its target within Section II.E.
name: fault-can_hold_brief
tags: [fault, can]
description: T3's frames held back for 60 ms from 60 s; the speed controller holds T3's last command and the dive rides through
duration_s: 360
initial: {depth_m: 20.0}
mission:
  - {at_s: 1.0, command: start, target_depth_m: 25.0, speed_m_per_min: 1.5}
faults:
  - {kind: can_hold, target: T3, at_s: 60.0, duration_s: 0.06}
reactions:
  - {no_alarm: drive3_lost}
  - {no_alarm: winch_fault_stop}
  - {no_alarm: cable_slack}
  - {no_critical_before: true}
