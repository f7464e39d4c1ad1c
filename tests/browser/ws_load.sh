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
rig_pid=

stop_rig() {  # SIGINT, as Ctrl-C does; SIGKILL if it is still there after 30 s
  [[ -n "$rig_pid" ]] && kill -0 "$rig_pid" 2>/dev/null || return 0
  kill -INT "$rig_pid"
  local deadline=$((SECONDS + 30))
  while kill -0 "$rig_pid" 2>/dev/null; do
    if ((SECONDS >= deadline)); then
      echo "FAIL: hil-rig still runs 30 s after SIGINT: SIGKILL"
      kill -KILL "$rig_pid"
      wait "$rig_pid" 2>/dev/null
      return 1
    fi
    sleep 0.2  # polling a process: bash's wait has no deadline
  done
  wait "$rig_pid" 2>/dev/null
  return 0
}
fail() {
  echo "FAIL: $*"
  if [[ -f "$out/rig.out" ]]; then
    echo "--- hil-rig stdout (last 30 lines)"; tail -n 30 "$out/rig.out"
    echo "--- hil-rig stderr (last 30 lines)"; tail -n 30 "$out/rig.err"
  fi
  stop_rig
  exit 1
}
trap stop_rig EXIT

[[ -x "$rig" ]] || fail "hil-rig '$rig' is not an executable"
node=${HIL_NODE_JS:-node}
command -v "$node" >/dev/null || fail "node not found: '$node' (install Node.js, or set HIL_NODE_JS)"
[[ -d "$js/node_modules/ws" ]] || fail "ws is not installed: npm ci --prefix $js"
export HIL_JS_DIR=$js

scenario=$out/dry_run.yaml
sed "s/^duration_s:.*/duration_s: $duration/" "$here/../../rig/dry_run.yaml" >"$scenario" ||
  fail "cannot copy $here/../../rig/dry_run.yaml"
[[ $(grep -c "^duration_s: $duration\$" "$scenario") == 1 ]] || fail "no 'duration_s: $duration' line in $scenario"

"$rig" run "$scenario" --out "$out/run" --domain "$domain" --no-progress >"$out/rig.out" 2>"$out/rig.err" &
rig_pid=$!
deadline=$((SECONDS + 90))
until grep -q "^panel: http" "$out/rig.out" 2>/dev/null; do
  kill -0 "$rig_pid" 2>/dev/null || fail "hil-rig ended before it printed the panel's address"
  ((SECONDS < deadline)) || fail "no 'panel:' line from hil-rig within 90 s"
  sleep 0.1  # polling a file that hil-rig writes: there is nothing to block on
done
grep "^panel: " "$out/rig.out"
read -r url token < <("$node" -e '
  const d = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
  if (typeof d.url !== "string" || typeof d.token !== "string" || !d.url || !d.token) process.exit(1);
  console.log(d.url, d.token);' "$out/run/panel.json" 2>/dev/null) ||
  fail "$out/run/panel.json does not hold a url and a token"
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
