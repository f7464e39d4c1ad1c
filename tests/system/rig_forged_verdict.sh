#!/usr/bin/env bash
# A participant that does not belong to the rig publishes hil/verdict with passed = true (sample
# time 4e9 s) during a run that fails its criteria. hil-rig takes
# the verdict from the monitor it started, on the monitor's own channel: the run still fails
# (exit 1), the forged samples are counted in summary.json, and the monitor raises an alarm.
# Usage: rig_forged_verdict.sh HIL_RIG FORGE SCENARIO OUT DOMAIN
set -u
rig=$1 forge=$2 scenario=$3 out=$4 domain=$5
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*"; for f in "$out"/*.out "$out"/*.err; do echo "--- $f"; cat "$f"; done; exit 1; }
# The scenario cannot pass: its depth criterion is 1 mm at the end of a dive still under way.
sed 's/final_depth_error_m: [0-9.]*/final_depth_error_m: 0.001/' "$scenario" >"$out/failing.yaml"
"$forge" --domain "$domain" --topic verdict --count 200000 --period-ms 1 --wait-readers-s 60 \
  >"$out/forge.out" 2>"$out/forge.err" &
forge_pid=$!
"$rig" run "$out/failing.yaml" --out "$out/run" --domain "$domain" --no-progress >"$out/rig.out" 2>"$out/rig.err"
rc=$?
kill "$forge_pid" 2>/dev/null; wait "$forge_pid" 2>/dev/null
echo "hil-rig exit code $rc"
[[ $rc -eq 1 ]] || fail "exit code $rc, expected 1: a forged verdict decided the run"
grep -q '"passed": false' "$out/run/summary.json" || fail "summary.json does not say passed: false"
n=$(sed -n 's/.*"foreign_verdicts": \([0-9]*\).*/\1/p' "$out/run/summary.json")
[[ -n "$n" && "$n" -gt 0 ]] || fail "summary.json counts no foreign verdicts ('$n')"
grep -q "alarm \[error\] hil-monitor: a hil/verdict from another participant" "$out/rig.err" ||
  fail "no alarm named the forged verdict"
echo "PASS: $n forged verdicts were ignored and alarmed; the run failed on its own verdict"
