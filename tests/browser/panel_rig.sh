#!/usr/bin/env bash
# The operator panel against a real rig: the dry run (rig/dry_run.yaml, real time, no mission) for
# 60 s; headless Chromium (tests/browser/panel_test.mjs) loads the panel that hil-monitor serves,
# unlocks it with the operator token from OUT/run/panel.json and runs steps a-g and i (a refused start
# at 3.0 m/min, a start, hold, resume, the emergency stop and its latency, acknowledging its alarm).
# Then hil-master's log must show that nothing refused by the panel reached it: no command at
# 3.00 m/min, and exactly the four commands the panel accepted (start, hold, resume, emergency
# stop). When the run has ended by itself, step h checks its report.html (the dry run's verdict
# fails: that is expected).
# Usage: panel_rig.sh HIL_RIG OUT DOMAIN JS_DIR
#   Chromium: $HIL_CHROMIUM (default /usr/bin/chromium); node: $HIL_NODE_JS (default node on PATH);
#   JS_DIR holds node_modules (npm ci --prefix JS_DIR).
set -u
if (($# != 4)); then echo "usage: panel_rig.sh HIL_RIG OUT DOMAIN JS_DIR"; exit 2; fi
rig=$1 out=$2 domain=$3 js=$4
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd -P)
duration=60                      # s of rig time: start-up, steps a-g and i (about 15 s), and room
chromium=${HIL_CHROMIUM:-/usr/bin/chromium}
rm -rf "$out" && mkdir -p "$out/artifacts"
failures=()

# shellcheck source=dry_run_lib.sh
source "$here/dry_run_lib.sh"
trap stop_rig EXIT

require_tools playwright-core
[[ -x "$chromium" ]] || fail "Chromium not found: '$chromium' (install chromium, or set HIL_CHROMIUM to its path)"
export HIL_CHROMIUM=$chromium HIL_JS_DIR=$js

# The dry run, ending by itself after $duration s.
start=$SECONDS
start_dry_run "$duration"
[[ -n "$token" ]] || fail "$out/run/panel.json holds no token"

# Steps a-g and i in the browser (their own timeouts are a few seconds each; 180 s for the whole).
echo "--- panel_test.mjs steps a-g, i against $url"
timeout 180 "$node" "$here/panel_test.mjs" --url "$url" --token "$token" --out "$out/artifacts" 2>&1 |
  tee "$out/panel_test.out"
rc=${PIPESTATUS[0]}
((rc == 0)) || failures+=("panel_test.mjs steps a-g, i (exit code $rc)")
latency=$("$node" -e '
  const d = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
  console.log(d.latency_ms === null ? "none" : d.latency_ms);' "$out/artifacts/panel_test.json" 2>/dev/null)
echo "emergency stop latency: ${latency:-none} ms (click to 'emergency_stop' shown in the panel, limit 200 ms)"

# Nothing the panel refused reaches hil-master; what it accepted does, once each.
master_log=$out/run/logs/hil-master.log
panel_commands() { grep -E "command [0-9]+ from '[^']*panel/" "$master_log" 2>/dev/null; }
deadline=$((SECONDS + 5))
until (($(panel_commands | wc -l) >= 4)) || ((SECONDS >= deadline)); do
  sleep 0.1  # hil-master's log is the only signal of what it received
done
echo "--- commands from the panel in $master_log"
panel_commands
n=$(panel_commands | wc -l)
((n == 4)) || failures+=("hil-master received $n commands from the panel, expected 4 (start, hold, resume, emergency stop)")
at3=$(grep -E "command [0-9]+ from .*speed 3\.00" "$master_log" 2>/dev/null)
[[ -z "$at3" ]] || failures+=("the start refused by the panel reached hil-master: $at3")
[[ -n "$at3" ]] || echo "no command at 3.00 m/min reached hil-master"

# The run ends by itself after $duration s (plus start-up and its report).
deadline=$((start + duration + 60))
while kill -0 "$rig_pid" 2>/dev/null && ((SECONDS < deadline)); do
  sleep 0.2  # polling a process: bash's wait has no deadline
done
if kill -0 "$rig_pid" 2>/dev/null; then
  failures+=("hil-rig did not end within $((duration + 60)) s of its start (duration $duration s): SIGINT")
  stop_rig
else
  wait "$rig_pid"
  echo "hil-rig exit code $? (the dry run's verdict fails: expected)"
fi
rig_pid=

# Step h: the report of the run.
report=$out/run/report.html
if [[ -f "$report" ]]; then
  echo "--- panel_test.mjs step h on $report"
  timeout 120 "$node" "$here/panel_test.mjs" --report "$report" --out "$out/artifacts" 2>&1 |
    tee "$out/report_test.out"
  rc=${PIPESTATUS[0]}
  ((rc == 0)) || failures+=("panel_test.mjs step h (exit code $rc)")
else
  failures+=("hil-rig wrote no $report")
fi

if ((${#failures[@]})); then
  for f in "${failures[@]}"; do echo "FAIL: $f"; done
  exit 1
fi
echo "PASS: the panel commands the real rig, refused commands stay in hil-monitor, the report draws"
