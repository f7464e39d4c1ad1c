#!/usr/bin/env bash
# Kills hil-speed-controller in the middle of a run and checks:
#   - hil-rig fails the run (exit 1) naming the node and how it died;
#   - (real time) every drive closes its valve and brakes within its 250 ms heartbeat timeout;
#   - no process of the run is left.
# Usage: rig_kill.sh HIL_RIG SCENARIO OUT MODE DOMAIN
set -u
source "$(dirname "$0")/rig_lib.sh"
rig=$1 scenario=$2 out=$3 mode=$4 domain=$5
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; echo "--- hil-rig stdout"; cat "$out/rig.out"; echo "--- hil-rig stderr"; cat "$out/rig.err"; exit 1; }
left() { pgrep -f -- "--domain $domain( |\$)" | grep -v "^$$\$" || true; }

"$rig" run "$scenario" --mode "$mode" --out "$out/run" --domain "$domain" --no-progress --drain 1.5 \
  >"$out/rig.out" 2>"$out/rig.err" &
rig_pid=$!
# Wait (with a deadline) until the dive is under way, then kill the speed controller.
wait_for_dive "$rig_pid" "$out/rig.out" 90
sc_pid=$(pgrep -f -- "hil-speed-controller .*--domain $domain( |\$)" | head -1)
[[ -n "$sc_pid" ]] || fail "no hil-speed-controller process of domain $domain"
kill -9 "$sc_pid"
echo "killed hil-speed-controller (pid $sc_pid)"
wait "$rig_pid"
rc=$?
echo "hil-rig exit code $rc"
[[ $rc -eq 1 ]] || fail "hil-rig exit code $rc, expected 1"
grep -q "node hil-speed-controller (role speed_controller) died: killed by signal 9" "$out/rig.err" ||
  fail "hil-rig did not name the dead node and its signal"
grep -q '"passed": false' "$out/run/summary.json" || fail "summary.json does not say passed: false"
if [[ "$mode" == realtime ]]; then
  sim_log="$out/run/logs/hil-simulator.log"
  n=$(grep -c "master heartbeat lost" "$sim_log" || true)
  [[ $n -eq 8 ]] || fail "$n of 8 drives reported the lost master (see $sim_log)"
  # "lost at t = T s, D s after it was last heard: valve V V, brake on": D within 250 ms + one
  # plant step, V = 0.
  while read -r d v; do
    awk -v d="$d" 'BEGIN { exit !(d <= 0.2515) }' || fail "a drive needed $d s to notice (timeout 0.25 s)"
    [[ "$v" == 0.000 ]] || fail "a drive left its valve at $v V"
  done < <(sed -n 's/.*master heartbeat lost at t = [0-9.]* s, \([0-9.]*\) s after it was last heard: valve \(-\?[0-9.]*\) V.*/\1 \2/p' "$sim_log")
  grep "master heartbeat lost" "$sim_log"
fi
procs=$(left)
[[ -z "$procs" ]] || fail "processes left behind: $procs"
echo "PASS: the run failed naming hil-speed-controller, and no process is left"
