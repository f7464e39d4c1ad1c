# The rig: which executable plays each role and how the nodes meet (docs/operating.md).
# Swapping in another binary for a role is a change of its `exec` line; `external: true` marks
# a role that is already running elsewhere (the rig waits for its health to appear).
# `lockstep_cpus: [N, ...]` pins a role's process in lockstep runs (CPUs a host does not have are
# left out; with none left the role is not pinned). The pairs that hand each lockstep step to each
# other share a CPU, so a hand-off wakes a thread on the same core instead of the other one: the
# simulator with hil-master (tick, done) on CPU 0, hil-speed-controller with hil-monitor on CPU 1;
# about 20 % faster on these 2-core VMs. Real-time runs are not pinned: a simulator pinned to one
# core with its SCHED_FIFO threads answered SYNCs late (docs/operating.md, "Performance").
# `lockstep_sched: batch` starts a role under SCHED_BATCH in lockstep runs (default `normal`): a
# woken batch thread does not preempt the one running on its core, so each hand-off of a step
# is one context switch, not two or three; 10-25 % faster on these VMs (docs/operating.md).
# `realtime_args` are appended to `args` in real-time runs only: here each node's SCHED_FIFO
# priority (--rt-priority; a node the host refuses it warns and runs without), the plant's loop
# highest, then the wire (the fault box), the cabinet's layer 3 and layer 1-2, the monitor lowest.
# Without them a busy host (a build beside the run) starved a node for 250 ms at start: a drive's
# heartbeat or the speed instructions missed their timeout before any fault.
# `faultbox` (optional) is hil-faultbox, started only for a scenario with CAN or DDS faults:
# between the simulator's CAN link ({can_plant}) and the speed controller's ({can_cabinet}) for
# CAN faults (empty otherwise), and between the plant's DDS domain ({plant_domain}, the one after
# {domain}, which the simulator's {domain} then is) and the cabinet's for DDS faults; it takes no
# part in lockstep's steps (docs/operating.md, "The fault box").
# In `args`, {name} {mode} {domain} {plant_domain} {dds_profile} {can} {can_plant} {can_cabinet} {scenario}
# {participants} {out}, {truth_period}, {panel_port}, {foxglove_port}, {start_ns} (the run's wall-clock start,
# ns since 1970) and {time0_wall_ns} (the wall-clock time of rig time 0: the start in lockstep, the
# wall-clock time of CLOCK_MONOTONIC's 0 in real time) are replaced by the run's values; `hil-rig run --params FILE` appends
# `--params FILE` to every role it starts.
dds:
  profile: loopback          # loopback, multihost or a Cyclone XML file
  # security: pki/           # a PKI directory of `hil-rig pki init`: DDS Security on, each node
                             # with its own identity (docs/operating.md, "DDS Security")
can: udp                     # udp: a loopback UDP pair per run; or a URI both sides use
                             # (socketcan://vcan0); or {simulator: URI, controllers: URI}
truth_period_s: 0.1          # hil/ground_truth period: the rig and the monitor act on its samples, s
ready_timeout_s: 30          # every node must report its health within this, s
stop_timeout_s: 5            # SIGTERM, then SIGKILL after this, s
roles:
  simulator:
    lockstep_cpus: [0]
    lockstep_sched: batch
    exec: hil-simulator
    args: [--name, "{name}", --mode, "{mode}", --domain, "{domain}", --dds-profile, "{dds_profile}",
           --can, "{can}", --scenario, "{scenario}", --participants, "{participants}",
           --truth-period, "{truth_period}", --can-log, "{out}/can.log", --can-log-start, "{time0_wall_ns}"]
    realtime_args: [--rt-priority, "80"]
  master:
    lockstep_cpus: [0]
    lockstep_sched: batch
    exec: hil-master
    args: [--name, "{name}", --mode, "{mode}", --domain, "{domain}", --dds-profile, "{dds_profile}"]
    realtime_args: [--rt-priority, "60"]
  speed_controller:
    lockstep_cpus: [1]
    lockstep_sched: batch
    exec: hil-speed-controller
    args: [--name, "{name}", --mode, "{mode}", --domain, "{domain}", --dds-profile, "{dds_profile}",
           --can, "{can}"]
    realtime_args: [--rt-priority, "70"]
  monitor:
    lockstep_cpus: [1]
    lockstep_sched: batch
    exec: hil-monitor
    args: [--name, "{name}", --mode, "{mode}", --domain, "{domain}", --dds-profile, "{dds_profile}",
           --scenario, "{scenario}", --truth-period, "{truth_period}",
           --record, "{out}/recording.mcap", --series, "{out}/series.csv",
           --http-port, "{panel_port}", --panel-file, "{out}/panel.json", --foxglove-port, "{foxglove_port}"]
    realtime_args: [--rt-priority, "40"]
  faultbox:
    exec: hil-faultbox
    args: [--name, "{name}", --mode, "{mode}", --domain, "{domain}", --dds-profile, "{dds_profile}",
           --scenario, "{scenario}", --plant, "{can_plant}", --cabinet, "{can_cabinet}",
           --plant-domain, "{plant_domain}"]
    realtime_args: [--rt-priority, "75"]
