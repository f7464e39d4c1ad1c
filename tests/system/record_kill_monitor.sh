#!/usr/bin/env bash
# Kills hil-monitor with SIGKILL in the middle of a real-time run and reads its recording back
# with @mcap/core's streaming reader (tests/js/mcap_check.mjs): every record written before
# the kill must be readable, up to about one second (the flush period) before it.
# Usage: record_kill_monitor.sh HIL_RIG SCENARIO OUT DOMAIN JS_DIR
set -u
source "$(dirname "$0")/rig_lib.sh"
rig=$1 scenario=$2 out=$3 domain=$4 js=$5
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; echo "--- hil-rig stdout"; cat "$out/rig.out"; echo "--- hil-rig stderr"; cat "$out/rig.err"; exit 1; }
[[ -d "$js/node_modules/@mcap/core" ]] || fail "@mcap/core is not installed: npm ci --prefix $js"

"$rig" run "$scenario" --mode realtime --out "$out/run" --domain "$domain" --no-progress \
  >"$out/rig.out" 2>"$out/rig.err" &
rig_pid=$!
# Wait (with a deadline) until the dive has gone on for 5 s, then kill the monitor.
deadline=$((SECONDS + 90))
wait_for_dive "$rig_pid" "$out/rig.out" 90
until (($(wc -l < "$out/run/series.csv" 2>/dev/null || echo 0) > 50)); do
  ((SECONDS < deadline)) || fail "the monitor wrote no 5 s of series within 90 s"
  sleep 0.1
done
mon_pid=$(pgrep -f -- "hil-monitor .*--domain $domain( |\$)" | head -1)
[[ -n "$mon_pid" ]] || fail "no hil-monitor process of domain $domain"
# CLOCK_MONOTONIC at the kill: in real time the recording's log times are on that clock.
killed_ns=$(python3 -c 'import time; print(time.monotonic_ns())')
kill -9 "$mon_pid"
echo "killed hil-monitor (pid $mon_pid) at CLOCK_MONOTONIC $killed_ns ns"
wait "$rig_pid"
echo "hil-rig exit code $? (the run fails: its monitor died)"
# Everything up to about one second before the kill: allow the flush period plus 0.5 s.
min_ns=$((killed_ns - 1500000000))
(cd "$js" && node mcap_check.mjs "$out/run/recording.mcap" --truncated --min-last-log-time-ns "$min_ns") ||
  fail "the recording cut by SIGKILL does not read back"
echo "PASS: the recording of the killed monitor reads back up to 1.5 s before the kill"
