#!/usr/bin/env bash
# A reused --out never shows an earlier run's result as this run's:
# after a passing run, a run refused for bad configuration (exit 2) and a run whose hil-rig is
# killed by SIGKILL each leave no summary.json, junit.xml or report.html behind.
# Usage: rig_stale_results.sh HIL_RIG SCENARIO OUT DOMAIN
set -u
source "$(dirname "$0")/rig_lib.sh"
rig=$1 scenario=$2 out=$3 domain=$4
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; for f in "$out"/*.out "$out"/*.err; do echo "--- $f"; cat "$f"; done; exit 1; }
results() { for f in summary.json junit.xml report.html; do [[ -e "$out/run/$f" ]] && echo "$f"; done; }

"$rig" run "$scenario" --out "$out/run" --domain "$domain" --no-progress >"$out/pass.out" 2>"$out/pass.err"
rc=$?
[[ $rc -eq 0 ]] || fail "the first run: exit code $rc, expected 0"
grep -q '"passed": true' "$out/run/summary.json" || fail "the first run's summary.json does not say passed: true"

# A configuration error: the mission goes deeper than any depth meter reads.
sed 's/target_depth_m: [0-9.]*/target_depth_m: 140.0/' "$scenario" >"$out/bad.yaml"
"$rig" run "$out/bad.yaml" --out "$out/run" --domain "$domain" --no-progress >"$out/bad.out" 2>"$out/bad.err"
rc=$?
[[ $rc -eq 2 ]] || fail "the bad run: exit code $rc, expected 2"
left=$(results)
[[ -z "$left" ]] || fail "after an exit-2 configuration error these are left: $left"

# Passing again, then a SIGKILL of hil-rig once the dive is under way.
"$rig" run "$scenario" --out "$out/run" --domain "$domain" --no-progress >"$out/pass2.out" 2>"$out/pass2.err" ||
  fail "the second passing run failed"
[[ -n "$(results)" ]] || fail "the second passing run left no results"
"$rig" run "$scenario" --out "$out/run" --domain "$domain" --no-progress >"$out/kill.out" 2>"$out/kill.err" &
rig_pid=$!
wait_for_dive "$rig_pid" "$out/kill.out" 90
kill -9 "$rig_pid"
wait "$rig_pid" 2>/dev/null
left=$(results)
[[ -z "$left" ]] || fail "after a SIGKILL of hil-rig these are left: $left"
echo "PASS: neither a configuration error nor a killed run leaves an earlier run's results"
