#!/usr/bin/env bash
# Traffic from outside the rig during a lockstep run: the run goes on and passes, and what came
# in is counted on the port it came to, in the nodes' health and in summary.json's "inputs".
#   unknown-ids  1400 well-formed frames of ids the network does not use, to each CAN port
#   flood        100000 datagrams to each CAN port (more than the kernel's buffer: some dropped)
#   random       1000 datagrams of random bytes to each CAN port
#   nmt-stop     an NMT "stop all nodes" to each CAN port
#   rpdo-zero    400 RPDO1s of 0 V, disabled, to drive 1 (T1) over 2 s, to each CAN port
# Every CAN mode's datagrams come from another sender than the link's peer: both nodes drop them
# and raise ALARM_CAN_FOREIGN_SOURCE.
#   sensors      hil/sensor_readings (in range) from another participant, off the step grid
#   command      three STARTs to 100 m at 3.5 m/min from an issuer hil-master does not take: refused,
#                logged and alarmed, and listed among the commands the master acted on
# Usage: rig_outside_traffic.sh MODE HIL_RIG FORGE INJECT_PY SCENARIO OUT DOMAIN
set -u
source "$(dirname "$0")/rig_lib.sh"
mode=$1 rig=$2 forge=$3 inject=$4 scenario=$5 out=$6 domain=$7
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; for f in "$out"/*.out "$out"/*.err; do echo "--- $f"; tail -40 "$f"; done; exit 1; }
py=/usr/bin/python3
[[ -x $py ]] || py=python3
# Long enough (200 s simulated, a few seconds of wall time) for the traffic to arrive while it runs.
sed "s/^duration_s: .*/duration_s: 200/" "$scenario" >"$out/scenario.yaml"
base=$((20000 + 4 * domain))  # hil-rig's CAN UDP pair for the domain: simulator, speed controller
"$rig" run "$out/scenario.yaml" --out "$out/run" --domain "$domain" --no-progress >"$out/rig.out" 2>"$out/rig.err" &
rig_pid=$!
wait_for_dive "$rig_pid" "$out/rig.out" 120
case "$mode" in
  unknown-ids) "$py" "$inject" "$base,$((base + 1))" unknown-ids --count 1400 >"$out/inject.out" 2>&1 ;;
  flood) "$py" "$inject" "$base,$((base + 1))" flood --count 100000 >"$out/inject.out" 2>&1 ;;
  random) "$py" "$inject" "$base,$((base + 1))" random --count 1000 --seed 4 >"$out/inject.out" 2>&1 ;;
  nmt-stop) "$py" "$inject" "$base,$((base + 1))" nmt-stop >"$out/inject.out" 2>&1 ;;
  rpdo-zero) "$py" "$inject" "$base,$((base + 1))" rpdo-zero --count 400 >"$out/inject.out" 2>&1 ;;
  sensors) "$forge" --domain "$domain" --topic sensor_readings --count 200 --period-ms 2 --time-ns 1 \
             --time-step-ns 7000001 --wait-readers-s 5 >"$out/inject.out" 2>&1 ;;
  command) "$forge" --domain "$domain" --topic mission_command --count 3 --period-ms 200 --time-ns 0 \
             --readers 2 --wait-readers-s 5 >"$out/inject.out" 2>&1 ;;
  *) fail "unknown mode $mode" ;;
esac || fail "the injection failed: $(cat "$out/inject.out")"
cat "$out/inject.out"
wait "$rig_pid"
rc=$?
echo "hil-rig exit code $rc"
[[ $rc -eq 0 ]] || fail "exit code $rc, expected 0: the run did not go on"
counts=$("$py" - "$out/run/summary.json" "$mode" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
mode = sys.argv[2]
def port(node, prefix):
    for p in j["inputs"].get(node, []):
        if p["port"].startswith(prefix):
            return p
    return None
def total(p):
    return p["foreign"] + p["malformed"] + p["extra"] + p["lost"] if p else 0
if mode == "command":
    acted = [c for c in j["commands_acted_on"] if c["issuer"] == "intruder"]
    print(f"the master's answers to 'intruder': {acted}")
    sys.exit(0 if acted and not any(c["accepted"] for c in acted) else 1)
want = {"sensors": [("hil-master", "hil/sensor_readings")]}.get(
    mode, [("hil-simulator", "can "), ("hil-speed-controller", "can ")])
out = []
for node, prefix in want:
    p = port(node, prefix)
    out.append(f"{node} {prefix.strip()}: {p}")
    if total(p) == 0:
        print("\n".join(out))
        print(f"NOT COUNTED at {node} {prefix.strip()}")
        sys.exit(1)
print("\n".join(out))
PY
) || fail "the traffic was not counted: $counts"
echo "$counts"
if [[ $mode == command ]]; then
  grep -q "alarm \[error\] hil-master: mission command from 'intruder' refused" "$out/rig.err" ||
    fail "no alarm named the refused issuer"
  grep -q "command .* from 'intruder' .*refused" "$out/run/logs/hil-master.log" || fail "hil-master did not log it"
fi
case "$mode" in
  unknown-ids | flood | random | nmt-stop | rpdo-zero)
    for node in hil-simulator hil-speed-controller; do
      grep -q "alarm \[error\] $node: [0-9]* CAN datagrams from another sender than the link's peer" "$out/rig.err" ||
        fail "$node raised no alarm for the datagrams from outside"
    done ;;
esac
echo "PASS: $mode from outside: the run went on and passed, the traffic was counted"
