#!/usr/bin/env bash
# Foxglove's live view of a running rig: hil-rig run starts hil-monitor with its Foxglove
# WebSocket on a free port (panel.json names it); tests/js/foxglove_client.mjs, built on
# @foxglove/ws-protocol, connects while the run goes, subscribes to every channel and decodes
# what comes with the advertised OMG IDL schemas. Once in real time (the short dive) and once in
# lockstep (the same dive over 120 simulated s, which lockstep runs in seconds). Checks: every
# one of the topics below comes (at least 20 messages each, decoded, stamped with their sample
# time), the server's time moves, and each run still passes.
# Usage: foxglove_live.sh HIL_RIG SCENARIO JS_DIR OUT DOMAIN
set -u
rig=$1 scenario=$2 js=$3 out=$4 domain=$5
rm -rf "$out" && mkdir -p "$out"
run_pid=""
trap '[[ -n $run_pid ]] && kill -TERM $run_pid 2>/dev/null; wait 2>/dev/null' EXIT
fail() { echo "FAIL: $*"; for f in "$out"/*.out; do echo "--- $f"; tail -n 30 "$f"; done; exit 1; }
want=hil/ground_truth,hil/sensor_readings,hil/winch_states,hil/winch_speed_instructions,hil/mission_status,hil/verdict

live() {  # MODE DURATION: one run, one client
  local mode=$1 duration=$2 dir="$out/$1"
  sed -e "s/^mode: .*/mode: $mode/" -e "s/^duration_s: .*/duration_s: $duration/" "$scenario" >"$out/$mode.yaml"
  "$rig" run "$out/$mode.yaml" --out "$dir" --domain "$domain" --no-progress >"$out/run_$mode.out" 2>&1 &
  run_pid=$!
  local url="" deadline=$((SECONDS + 30))
  while [[ -z $url && $SECONDS -lt $deadline ]] && kill -0 $run_pid 2>/dev/null; do
    url=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1])).get('foxglove_url',''))" "$dir/panel.json" 2>/dev/null)
    [[ -z $url ]] && sleep 0.1
  done
  [[ -n $url ]] || fail "$mode: no foxglove_url in $dir/panel.json"
  echo "$mode: $url"
  (cd "$js" && node foxglove_client.mjs "$url" --want "$want" --min 20 --timeout 30) >"$out/client_$mode.out" 2>&1 ||
    fail "$mode: the Foxglove client did not get every topic"
  cat "$out/client_$mode.out"
  wait $run_pid
  local rc=$?
  run_pid=""
  [[ $rc -eq 0 ]] || fail "$mode: hil-rig run exit code $rc"
  grep -q "^foxglove: ws://" "$out/run_$mode.out" || fail "$mode: hil-rig did not print the Foxglove URL"
}
live realtime 15
live lockstep 120
echo PASS
