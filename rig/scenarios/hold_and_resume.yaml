# A mission with a hold: dive from 10 m towards 40 m at 1.5 m/min, hold at 400 s (at about 19 m)
# for two minutes, resume, arrive and hold at the target.
name: hold-and-resume
tags: [mission]
description: 10 m to 40 m at 1.5 m/min, held from 400 s to 520 s
mode: lockstep
seed: 1
duration_s: 1620            # 1260 s profile + 120 s hold + a new 60 s ramp + 180 s at the target
initial: {depth_m: 10.0}
mission:
  - {at_s: 0.0, command: start, target_depth_m: 40.0, speed_m_per_min: 1.5}
  - {at_s: 400.0, command: hold}
  - {at_s: 520.0, command: resume}
