#!/usr/bin/env bash
# The real-time benchmark (docs/operating.md, "Performance"): the full rig in real-time
# mode for DURATION seconds (a dive under way) with SCHED_FIFO, and cyclictest at the same policy
# and priority in the same run, on the same machine at the same time.
#   - the simulator's 1 kHz loop: wake-up latency distribution (exact, from every wake-up) and
#     overruns, against cyclictest's (-i 1000, 1 us histogram);
#   - the feedback-to-command latency: a drive's TPDO1 leaving the simulator (at the SYNC) to the
#     speed controller's next RPDO1 arriving back, measured in the simulator: to the RPDO1's
#     kernel receive stamp (arrival, the target's figure), and to when the simulator's receive
#     thread took it (taken: arrival plus that thread's wake-up and lock);
#   - each node's peak resident memory (VmHWM), from hil-rig's summary.
# Usage: bash tests/bench/rig/rt_bench.sh BUILD_DIR [DURATION_S] [OUT_DIR]   (root, for SCHED_FIFO)
# With HIL_BENCH_DDS_SECURITY=DIR (a PKI of hil-rig pki init) the rig runs with DDS Security.
set -euo pipefail
build=${1:-build}
dur=${2:-60}
out=${3:-out/rt_bench}
here=$(cd "$(dirname "$0")/../../.." && pwd)
prio=80
rm -rf "$out" && mkdir -p "$out"
out=$(cd "$out" && pwd)
command -v cyclictest >/dev/null || { echo "cyclictest (Debian package rt-tests) is needed" >&2; exit 2; }

# The scenario: a dive starting at once, a few seconds longer than the measurement.
cat >"$out/scenario.yaml" <<YAML
name: rt-bench
description: real-time benchmark - a dive under way for ${dur} s
mode: realtime
duration_s: $((dur + 5))
initial: {depth_m: 10.0}
mission:
  - {at_s: 0.5, command: start, target_depth_m: 40.0, speed_m_per_min: 1.5}
criteria: {final_depth_error_m: 100.0, require_cruise: false}
YAML
# The rig: the built-in one with SCHED_FIFO for the simulator and the speed controller at the
# priorities below (the built-in realtime_args, which give every node one, left out: this
# benchmark compares the simulator's loop with cyclictest at the same priority), and the
# simulator's latency record.
python3 - "$here/rig/rig.yaml" "$out/rig.yaml" "$prio" "$out/simulator_latency.json" "$dur" \
  "${HIL_BENCH_DDS_SECURITY:-}" <<'PY'
import sys
src, dst, prio, lat, dur, security = sys.argv[1:]
text = "".join(l for l in open(src).read().splitlines(True) if not l.lstrip().startswith("realtime_args:"))
if security:
    text = text.replace("\ndds:\n", f"\ndds:\n  security: {security}\n", 1)
def append_args(text, role, extra):
    """Appends `extra` to the end of a role's args list (the first ']' after its 'args:')."""
    at = text.index("args:", text.index(f"\n  {role}:"))
    close = text.index("]", at)
    return text[:close] + ", " + extra + text[close:]
text = append_args(text, "simulator", f'--rt-priority, "{prio}", --latency-out, "{lat}", --run-for, "{dur}"')
text = append_args(text, "speed_controller", f'--rt-priority, "{int(prio) - 1}"')
open(dst, "w").write(text)
PY
# --run-for stops the simulator's record after DURATION s; it then exits, which ends the run: the
# rig file gives it no drain. The verdict of this run does not matter, the latencies do.
"$build/rig/hil-rig" run "$out/scenario.yaml" --rig "$out/rig.yaml" --out "$out/run" \
  --no-progress --drain 0 >"$out/hil-rig.out" 2>&1 &
rig_pid=$!
cyclictest -m -p "$prio" -i 1000 -l $((dur * 1000)) -q -h 5000 >"$out/cyclictest.txt" 2>&1
wait "$rig_pid" || true

python3 - "$out" "$dur" <<'PY'
import json, sys
out, dur = sys.argv[1], int(sys.argv[2])
sim = json.load(open(f"{out}/simulator_latency.json"))
wake = sorted(int(l) for l in open(f"{out}/simulator_latency.json.wakeups.txt"))
# cyclictest histogram: lines "NNNNNN CCCCCC" (us, count), then "# Max Latencies", "# Histogram Overflows"
hist, overflow = [], 0
for line in open(f"{out}/cyclictest.txt"):
    p = line.split()
    if len(p) == 2 and p[0].isdigit():
        hist.append((int(p[0]), int(p[1])))
    elif line.startswith("# Histogram Overflows"):
        overflow = int(p[-1])
n = sum(c for _, c in hist) + overflow
def cq(q):
    k, acc = q * n, 0
    for us, c in hist:
        acc += c
        if acc >= k:
            return us * 1000.0
    return float("inf")
def sq(q):
    return float(wake[min(len(wake) - 1, int(q * len(wake)))]) if wake else float("nan")
rows = [("p50", 0.5), ("p90", 0.9), ("p99", 0.99), ("p99.9", 0.999)]
print(f"real-time benchmark, {dur} s, SCHED_FIFO {sim['sched_fifo']}, mlockall {sim['mlockall']}")
print(f"{'wake-up latency (us)':24} {'hil-simulator':>14} {'cyclictest':>12}")
for name, q in rows:
    print(f"{name:24} {sq(q)/1e3:14.1f} {cq(q)/1e3:12.1f}")
print(f"{'max':24} {wake[-1]/1e3 if wake else 0:14.1f} {max((u for u, c in hist if c), default=0):12.1f}")
print(f"{'samples':24} {len(wake):14d} {n:12d}")
ratio = sq(0.99) / cq(0.99) if cq(0.99) > 0 else float("inf")
print(f"p99 ratio simulator / cyclictest: {ratio:.2f} (target <= 1.5); simulator overruns: {sim['overruns']}")
if "work_ns" in sim:
    w = sim["work_ns"]
    print(f"the loop's own work per cycle (us): p50 {w['p50']/1e3:.1f}, p99 {w['p99']/1e3:.1f}, "
          f"p99.9 {w['p999']/1e3:.1f}, max {w['max']/1e3:.1f}; cycles whose work took longer than the "
          f"1 ms period: {sim['work_overruns']}")
# A wake-up a period (1 ms) or more late: the simulator skips the deadlines it missed (each one
# an overrun); cyclictest catches up instead, so a stall of n periods gives it about n samples
# >= 1 ms. Either way the count is how often the kernel kept the thread off for a period.
cyc_late = sum(c for us, c in hist if us >= 1000) + overflow
sim_late = sum(1 for w in wake if w >= 1_000_000)
print(f"wake-ups >= 1 ms late: hil-simulator {sim_late} (skipping {sim['overruns']} deadlines), "
      f"cyclictest {cyc_late} of {n} (same policy and priority, same run)")
fb = sim["feedback_to_command_ns"]
fa = sim.get("feedback_to_command_arrival_ns", {})
if fa:
    print(f"feedback to command, arrival (us): p50 {fa['p50']/1e3:.1f}, p90 {fa['p90']/1e3:.1f}, "
          f"p99 {fa['p99']/1e3:.1f}, max {fa['max']/1e3:.1f}, min {fa['min']/1e3:.1f} over {fa['count']} cycles "
          f"(target p99 <= 1000)")
print(f"feedback to command, taken by the simulator (us): p50 {fb['p50']/1e3:.1f}, p90 {fb['p90']/1e3:.1f}, "
      f"p99 {fb['p99']/1e3:.1f}, max {fb['max']/1e3:.1f} over {fb['count']} cycles")
# A command within 10 us of the SYNC's TPDO1s cannot have been computed from them (a loop
# turn takes longer): the speed controller sent it on older feedback, after a stall. A loop that
# stays a cycle behind after a stall shows here as a large share of such pairs.
try:
    raw = [int(x) for x in open(f"{out}/simulator_latency.json.feedback.txt")]
    early = sum(1 for x in raw if x < 10_000)
    print(f"commands within 10 us of the feedback (sent on older feedback): {early} of {len(raw)}")
except (OSError, ValueError):
    early = None
try:  # by the kernel stamps: a command that reached the host before its feedback left
    arrival = [int(x) for x in open(f"{out}/simulator_latency.json.feedback_arrival.txt")]
    before = sum(1 for x in arrival if x < 0)
    print(f"commands that arrived before the feedback left (kernel stamps): {before} of {len(arrival)}")
except (OSError, ValueError):
    pass
try:
    s = json.load(open(f"{out}/run/summary.json"))
    for name, node in s["wall"]["nodes"].items():
        print(f"peak resident memory {name}: {node['peak_rss_bytes']/2**20:.1f} MiB (target <= 30)")
except (OSError, KeyError, ValueError):
    print("no hil-rig summary")
json.dump({"simulator_p99_ns": sq(0.99), "cyclictest_p99_ns": cq(0.99), "ratio_p99": ratio,
           "overruns": sim["overruns"], "work_overruns": sim.get("work_overruns"),
           "work_ns": sim.get("work_ns"), "simulator_late_1ms": sim_late, "cyclictest_late_1ms": cyc_late,
           "feedback_to_command_ns": fb, "feedback_to_command_arrival_ns": fa,
           "commands_on_older_feedback": early}, open(f"{out}/rt_bench.json", "w"), indent=2)
PY
