# An operator-panel dry run: the full rig in real time at 10 m, waiting for the operators. Nothing
# is commanded by the scenario; start, hold, resume, abort and the emergency stop come from the
# panel (docs/operating.md, "The panel"):
#   hil-rig run rig/dry_run.yaml --panel-port 8080     then open http://127.0.0.1:8080/
# The run ends after duration_s, or at Ctrl-C. Its verdict is judged by Section II.E's criteria
# on whatever dive the operators flew.
name: dry_run
description: operator-panel dry run, real time, commanded from the panel
mode: realtime
seed: 1
duration_s: 3600            # an hour at most, s
initial:
  depth_m: 10.0
  heel_deg: 0.0
  trim_deg: 0.0
mission: []
