#!/usr/bin/env bash
# The speed controller's valve commands answer the feedback of their own SYNC in real time.
# A command that reaches the simulator within 10 us of the TPDO1s it should answer cannot have
# been computed from them: it was sent on older feedback. After a stall the controller used to
# stay a cycle behind for the rest of the run (44 % of the cycles of a 20 s run); now only the
# cycles of a stall itself are. Runs the real-time benchmark for 10 s (SCHED_FIFO as root).
# Usage: rt_commands_follow_feedback.sh BUILD_DIR OUT_DIR
set -euo pipefail
build=$1
out=$2
here=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$(dirname "$out")"
bash "$here/tests/bench/rig/rt_bench.sh" "$build" 10 "$out" >"$out.log" 2>&1 || { cat "$out.log"; exit 1; }
cat "$out.log"
python3 - "$out/rt_bench.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
n, early = j["feedback_to_command_ns"]["count"], j["commands_on_older_feedback"]
assert early is not None, "no raw feedback-to-command record"
# 10 s at 200 Hz: 2000 cycles; a run that lost most of them says nothing.
assert n >= 1500, f"only {n} feedback-to-command pairs in 10 s"
assert early <= 0.1 * n, f"{early} of {n} commands were sent on older feedback (at most 10 % expected)"
print(f"ok: {early} of {n} commands on older feedback")
PY
