#!/usr/bin/env bash
# Performance line: 20 browser clients (WebSocket connections) watching at once cost hil-monitor no
# dropped DDS samples (its own counters, monitor.samples_dropped in the snapshots) and each gets
# updates at least 10 times a second. The dry run (real time) dives to 40 m at 1.5 m/min, started
# through the panel protocol by an authorised client; hil-monitor's CPU time is measured over 20 s
# without our clients (the baseline) and over the 20 s that 20 clients watch (ws_clients.mjs).
# Writes OUT/ws_load.json. Usage: ws_load.sh HIL_RIG OUT DOMAIN JS_DIR
#   node: $HIL_NODE_JS (default node on PATH); JS_DIR holds node_modules (npm ci --prefix JS_DIR).
set -u
if (($# != 4)); then echo "usage: ws_load.sh HIL_RIG OUT DOMAIN JS_DIR"; exit 2; fi
rig=$1 out=$2 domain=$3 js=$4
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
duration=300      # s; longer than start-up + 20 s baseline + 20 s of clients: stopped by SIGINT
clients=20 seconds=20 baseline=20
rm -rf "$out" && mkdir -p "$out"

# shellcheck source=dry_run_lib.sh
source "$here/dry_run_lib.sh"
trap stop_rig EXIT

require_tools ws
export HIL_JS_DIR=$js

start_dry_run "$duration"
[[ -n "$token" ]] || fail "$out/run/panel.json holds no token"
mon_pids=$(pgrep -f -- "hil-monitor.*--domain $domain( |\$)")
(($(wc -w <<<"$mon_pids") == 1)) || fail "expected one hil-monitor of domain $domain, found: '${mon_pids}'"
mon_pid=$mon_pids
echo "hil-monitor pid $mon_pid"

# The dive, as an operator would start it from the panel.
timeout 30 "$node" "$here/ws_clients.mjs" start --url "$url" --token "$token" --depth 40 --speed 1.5 ||
  fail "the start through the panel protocol was not accepted by hil-master"

# 20 s baseline, then 20 clients for 20 s (ws_clients.mjs has its own deadlines; 120 s overall).
timeout 120 "$node" "$here/ws_clients.mjs" watch --url "$url" --out "$out/ws_load.json" \
  --clients "$clients" --seconds "$seconds" --min-rate 10 \
  --monitor-pid "$mon_pid" --baseline-s "$baseline" --clk-tck "$(getconf CLK_TCK)"
rc=$?
kill -0 "$rig_pid" 2>/dev/null || fail "hil-rig ended during the measurement (duration $duration s)"
stop_rig || fail "hil-rig did not end after SIGINT"
rig_pid=
((rc == 0)) || fail "ws_clients.mjs watch (exit code $rc); figures in $out/ws_load.json"
echo "PASS: $clients WebSocket clients for $seconds s: every one at >= 10 updates/s, no DDS sample dropped"
