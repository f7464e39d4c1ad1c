#!/usr/bin/env bash
# A node paused during a lockstep run: in lockstep liveness is judged on simulated
# time, so a pause shorter than the watchdog (SIGSTOP for 5 s, then SIGCONT) costs the run only
# the wall time: it passes, with no "node stopped" alarm. A pause longer than the watchdog
# (10 s) ends the run through the time master's watchdog, which names the paused node, and no
# other node's watchdog blames anyone else.
# Usage: rig_node_paused.sh HIL_RIG SCENARIO OUT DOMAIN
set -u
source "$(dirname "$0")/rig_lib.sh"
rig=$1 scenario=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; for f in "$out"/*.out "$out"/*.err; do echo "--- $f"; tail -30 "$f"; done; exit 1; }
sed 's/^duration_s: .*/duration_s: 300/' "$scenario" >"$out/scenario.yaml"

# start_and_pause NAME NODE SECONDS: starts a run, pauses NODE for SECONDS once the dive is under
# way, and waits for the run; sets rc.
start_and_pause() {
  "$rig" run "$out/scenario.yaml" --out "$out/$1" --domain "$domain" --no-progress >"$out/$1.out" 2>"$out/$1.err" &
  local rig_pid=$!
  wait_for_dive "$rig_pid" "$out/$1.out" 120
  local pid
  pid=$(pgrep -f -- "$2 .*--domain $domain( |\$)" | head -1)
  [[ -n "$pid" ]] || fail "$1: no $2 process of domain $domain"
  kill -STOP "$pid"
  echo "$1: paused $2 (pid $pid) for $3 s"
  timeout "$3" tail --pid="$rig_pid" -f /dev/null  # the pause: hil-rig must not end meanwhile
  kill -0 "$rig_pid" 2>/dev/null || { kill -CONT "$pid"; fail "$1: hil-rig ended while $2 was paused"; }
  kill -CONT "$pid"
  wait "$rig_pid"
  rc=$?
  echo "$1: hil-rig exit code $rc"
}

start_and_pause short hil-master 5
[[ $rc -eq 0 ]] || fail "a 5 s pause of hil-master failed the run (exit $rc)"
grep -q "stopped: no health" "$out/short.err" "$out/short/logs/hil-monitor.log" &&
  fail "a node was reported stopped during the pause"

start_and_pause long hil-speed-controller 15
[[ $rc -eq 1 ]] || fail "a 15 s pause of hil-speed-controller: exit $rc, expected 1"
grep -q "node hil-simulator (role simulator) ended the run at t = .* with its lockstep watchdog: lockstep: step [0-9]* stuck, waiting for hil-speed-controller" "$out/long.err" ||
  fail "the time master's watchdog did not name the paused hil-speed-controller"
for n in hil-master hil-monitor; do
  grep -q "lockstep watchdog" "$out/long/logs/$n.log" && fail "$n's own watchdog fired (it must leave that to the time master)"
done
echo "PASS: a short pause passes unnoticed; a long one is named by the time master's watchdog"
