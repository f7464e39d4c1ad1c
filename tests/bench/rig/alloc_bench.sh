#!/usr/bin/env bash
# Heap allocations in the nodes' control cycles (docs/operating.md "Performance"): the
# full rig in real-time mode (a dive under way, SCHED_FIFO as in rt_bench.sh), and perf's uprobes
# on glibc's malloc, calloc and realloc counting every call per thread over a window of
# MEASURE_S seconds in steady state (from 10 s after the start).
#   - a node's control loop runs on its main thread (tid = pid): in steady state it must make
#     no allocation. The DDS writes, whose Cyclone path allocates, run on its "dds-writer"
#     thread (interfaces/dds/writer_thread.hpp), its takes on its "dds-reader" thread
#     (interfaces/dds/reader_thread.hpp); Cyclone's own threads (recvUC, tev, dq.*) allocate as
#     they receive.
#   - hil-monitor is listed but not judged: it has no control cycle; it encodes every sample it
#     records as JSON (rig/record), which allocates.
# Prints a table per thread and exits 1 if a control node's main thread allocated, with the call
# stack of each such allocation (perf record on the main threads; $OUT/loops.txt).
# Usage: bash tests/bench/rig/alloc_bench.sh BUILD_DIR [MEASURE_S] [OUT_DIR]   (root: uprobes, SCHED_FIFO)
set -euo pipefail
build=${1:-build}
measure=${2:-20}
out=${3:-out/alloc_bench}
here=$(cd "$(dirname "$0")/../../.." && pwd)
prio=80
warmup=10
command -v perf >/dev/null || { echo "perf (Debian package linux-perf) is needed" >&2; exit 2; }
rm -rf "$out" && mkdir -p "$out"
out=$(cd "$out" && pwd)

libc=$(ldd "$build/bin/hil-simulator" | awk '/libc\.so\.6/ {print $3}')
[[ -n $libc ]] || { echo "cannot find libc.so.6 of $build/bin/hil-simulator" >&2; exit 2; }
for f in malloc calloc realloc; do
  perf probe -l 2>/dev/null | grep -q "probe_libc:$f\b" || perf probe -q -x "$libc" "$f" >/dev/null 2>&1 ||
    { echo "perf probe -x $libc $f failed (root and uprobes needed)" >&2; exit 2; }
done

dur=$((warmup + measure + 5))
cat >"$out/scenario.yaml" <<YAML
name: alloc-bench
description: allocation benchmark - a dive under way for ${dur} s in real time
mode: realtime
duration_s: $dur
initial: {depth_m: 10.0}
mission:
  - {at_s: 0.5, command: start, target_depth_m: 40.0, speed_m_per_min: 1.5}
criteria: {final_depth_error_m: 100.0, require_cruise: false}
YAML
python3 - "$here/rig/rig.yaml" "$out/rig.yaml" "$prio" <<'PY'
import sys
src, dst, prio = sys.argv[1:]
# The built-in realtime_args left out: this benchmark sets every role's priority itself.
text = "".join(l for l in open(src).read().splitlines(True) if not l.lstrip().startswith("realtime_args:"))
def append_args(text, role, extra):
    """Appends `extra` to the end of a role's args list (the first ']' after its 'args:')."""
    at = text.index("args:", text.index(f"\n  {role}:"))
    close = text.index("]", at)
    return text[:close] + ", " + extra + text[close:]
for role, p in (("simulator", int(prio)), ("master", int(prio) - 2), ("speed_controller", int(prio) - 1)):
    text = append_args(text, role, f'--rt-priority, "{p}"')
open(dst, "w").write(text)
PY
"$build/rig/hil-rig" run "$out/scenario.yaml" --rig "$out/rig.yaml" --out "$out/run" \
  --no-progress --drain 0 >"$out/hil-rig.out" 2>&1 &
rig_pid=$!
sleep "$warmup"  # the benchmark's own warm-up: start-up allocates, steady state must not
pids=""
for n in hil-simulator hil-master hil-speed-controller hil-monitor; do
  p=$(pgrep -x -P "$rig_pid" "${n:0:15}" || true)
  [[ -n $p ]] || { echo "$n is not running (see $out/hil-rig.out)" >&2; kill "$rig_pid" 2>/dev/null; exit 1; }
  pids="$pids${pids:+,}$p"
  echo "$n $p" >>"$out/pids.txt"
  for t in /proc/"$p"/task/*; do echo "$n ${t##*/} $(cat "$t/comm")" >>"$out/threads.txt"; done
done
# The three control loops (main threads) and their reader threads are also recorded with their
# call stacks, so that an allocation there shows where it came from (few expected: the file
# stays small).
loops=$( (head -3 "$out/pids.txt" | awk '{print $2}'; awk '$3 == "dds-reader" {print $2}' "$out/threads.txt") | paste -sd,)
perf record -q -e probe_libc:malloc,probe_libc:calloc,probe_libc:realloc --call-graph dwarf,32768 \
  -t "$loops" -o "$out/loops.data" -- sleep "$measure" 2>/dev/null &
rec_pid=$!
perf stat -x, --per-thread -e probe_libc:malloc,probe_libc:calloc,probe_libc:realloc -p "$pids" \
  -o "$out/perf.csv" -- sleep "$measure"
wait "$rec_pid" || true
wait "$rig_pid" || true
perf script -i "$out/loops.data" -F comm,tid,time,ip,sym,dso 2>/dev/null >"$out/loops.txt" || true

python3 - "$out" "$measure" <<'PY'
import collections, sys
out, measure = sys.argv[1], float(sys.argv[2])
pids = dict(l.split() for l in open(f"{out}/pids.txt"))
node_of_tid = {}
for l in open(f"{out}/threads.txt"):
    name, tid, _ = l.split(maxsplit=2)
    node_of_tid[tid] = name
counts = collections.Counter()
for line in open(f"{out}/perf.csv"):
    f = line.strip().split(",")
    if len(f) < 4 or not f[0] or f[0].startswith("#"):
        continue
    comm_tid, value = f[0], f[1]
    comm, _, tid = comm_tid.rpartition("-")
    try:
        counts[(comm, tid)] += int(value)
    except ValueError:
        pass  # <not counted>: the thread did not run in the window
def node_of(tid):
    return node_of_tid.get(tid, "?")
print(f"C heap allocations (malloc+calloc+realloc) per thread over {measure:.0f} s of steady state, real time:")
print(f"{'node':<22} {'thread':<16} {'tid':>8} {'allocations':>12} {'per s':>9}")
for (comm, tid), n in sorted(counts.items(), key=lambda kv: -kv[1]):
    if n:
        print(f"{node_of(tid):<22} {comm:<16} {tid:>8} {n:>12} {n / measure:>9.1f}")
failed = []
print()
for name in ("hil-simulator", "hil-master", "hil-speed-controller"):
    pid = pids[name]
    main = sum(n for (comm, tid), n in counts.items() if tid == pid)
    writer = sum(n for (comm, tid), n in counts.items() if comm == "dds-writer" and node_of(tid) == name)
    reader = sum(n for (comm, tid), n in counts.items() if comm == "dds-reader" and node_of(tid) == name)
    print(f"{name:<22} control loop (main thread, tid {pid}): {main} allocations; "
          f"its dds-writer thread: {writer}, dds-reader thread: {reader}")
    if main:
        failed.append(name)
mon = sum(n for (comm, tid), n in counts.items() if tid == pids["hil-monitor"])
print(f"{'hil-monitor':<22} main thread (no control cycle; JSON recording): {mon} ({mon / measure:.0f}/s)")
if failed:
    stacks = open(f"{out}/loops.txt").read().strip()
    print("their stacks (perf script of the main and dds-reader threads):")
    print(stacks[:6000] if stacks else "(none recorded)")
    print("FAIL: a control loop allocated:", ", ".join(failed))
    sys.exit(1)
print("PASS: no allocation in a control loop")
PY
