#!/usr/bin/env bash
# The fault library (rig/scenarios/faults, docs/scenarios.md "Faults"): every scenario passes
# in lockstep with its expected reactions (can_hold_brief: with T3's last command held while its
# feedback is late), and a faulty scenario run twice gives byte-identical
# outputs (series, CAN log, the summary apart from its wall-clock fields and the UDP ports), with
# a sensor fault, with a CAN fault acted out by hil-faultbox and with a DDS fault on its bridge.
# Usage: rig_faults.sh HIL_RIG FAULT_DIR OUT DOMAIN (the first of the two leased domains the
# repeated runs take)
set -u
rig=$1 dir=$2 out=$3 base=$4
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; exit 1; }

# Each scenario leases a free DDS domain of its own (no --domain-base).
"$rig" test "$dir" --out "$out/library" --jobs 2 >"$out/test.out" 2>&1
rc=$?
cat "$out/test.out"
[[ $rc -eq 0 ]] || fail "hil-rig test $dir exit code $rc: a fault scenario failed (above)"
# T3's feedback 60 ms late: the speed controller held T3's last command (and passed, above).
held=$(sed -n 's/.*stopped; \([0-9]*\) drive-cycles held.*/\1/p' "$out/library/can_hold_brief/logs/hil-speed-controller.log")
echo "can_hold_brief: ${held:-no} drive-cycles held their last command"
[[ "${held:-0}" -ge 5 ]] || fail "can_hold_brief: ${held:-no} drive-cycles held on late feedback, expected at least 5"

# Seeded noise on a depth meter, excluded and used again, and seeded bit flips on the CAN wire
# (through hil-faultbox), and every other sensor reading lost on the fault box's DDS bridge (the
# plant on DOMAIN + 1): each twice, the same run.
for scn in depth_meter_noise can_corrupt dds_loss; do
  for k in 1 2; do
    "$rig" run "$dir/$scn.yaml" --out "$out/$scn-$k" --domain "$base" --no-progress \
      >"$out/$scn-$k.out" 2>&1 || { cat "$out/$scn-$k.out"; fail "$scn run $k failed"; }
  done
  cmp "$out/$scn-1/series.csv" "$out/$scn-2/series.csv" || fail "two runs of $scn: series.csv differ"
  # can.log: the run's wall-clock start (summary.json) plus simulated time; less the start, the same
  # from the first step on. The frames stamped 0 are the start-up before it (boot-up, NMT start,
  # the first SYNC): in one of two runs of dds_loss the speed controller's three were logged
  # twice, as the processes came up in another order; the run itself is not in them.
  python3 - "$out/$scn-1" "$out/$scn-2" <<'PY' || fail "two runs of $scn: can.log differ (above)"
import json, sys
def frames(run):
    start_us = json.load(open(run + "/summary.json"))["wall"]["start_unix_ns"] // 1000
    for line in open(run + "/can.log"):
        stamp, rest = line.split(")", 1)
        sec, usec = stamp[1:].split(".")
        t = int(sec) * 1_000_000 + int(usec) - start_us
        if t > 0:
            yield t, rest
a, b = list(frames(sys.argv[1])), list(frames(sys.argv[2]))
if a != b:
    first = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
    sys.exit(f"{len(a)} and {len(b)} frames; the first difference at line {first + 1}")
PY
  python3 - "$out/$scn-1/summary.json" "$out/$scn-2/summary.json" "$scn" <<'PY' || fail "the summaries of $scn differ (above)"
import json, sys
def load(p):
    j = json.load(open(p))
    for k in ("wall_time_s", "wall"):
        j.pop(k, None)
    for node, ports in j.get("inputs", {}).items():
        for port in ports:
            if port.get("port", "").startswith("can udp://"):
                port["port"] = "can udp"
                # The copies of the start-up frames (above) are counted here, as of no step.
                port.pop("extra", None)
    return j
a, b = load(sys.argv[1]), load(sys.argv[2])
assert a == b, "summary.json differs between the two runs"
f = a["faults"]
assert len(f) == 1, f
if sys.argv[3] == "depth_meter_noise":
    assert f[0]["kind"] == "sensor_noise" and f[0]["target"] == "depth2", f
    assert abs(f[0]["began_s"] - 60.0) < 1e-6 and abs(f[0]["ended_s"] - 180.0) < 1e-6, f
elif sys.argv[3] == "dds_loss":
    assert f[0]["kind"] == "dds_loss" and f[0]["target"] == "hil/sensor_readings", f
else:
    assert f[0]["kind"] == "can_corrupt" and f[0]["target"] == "from_cabinet", f
assert all(r["passed"] for r in f[0]["reactions"]), f[0]["reactions"]
print("two runs of", sys.argv[3] + ": identical; fault began", f[0]["began_s"], "ended", f[0]["ended_s"])
PY
done
echo "PASS"
