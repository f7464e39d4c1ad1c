#!/usr/bin/env bash
# hil-rig test DIR: a folder of two short lockstep scenarios, one that passes and one
# whose final-depth limit it cannot meet, run two at a time. Checks:
#   - exit code 1 (not every scenario passed), and a line per scenario naming PASSED/FAILED,
#     the failed one followed by the criterion that failed;
#   - each scenario ran in its own DDS domains (base, base + 2: two apart) and has its own summary.json;
#   - the aggregate junit.xml: one testsuite per scenario, the failing criterion a <failure>,
#     the passing scenario none; the aggregate summary.json says passed: false;
#   - no process of either run is left.
# Usage: rig_test_folder.sh HIL_RIG OUT DOMAIN_BASE
set -u
rig=$1 out=$2 base=$3
rm -rf "$out" && mkdir -p "$out/scenarios"
fail() { echo "FAIL: $*"; echo "--- hil-rig test output"; cat "$out/test.out"; exit 1; }
left() { pgrep -f -- "--domain ($base|$((base + 1))|$((base + 2))|$((base + 3)))( |\$)" | grep -v "^$$\$" || true; }
common='mode: lockstep
seed: 1
duration_s: 6
initial: {depth_m: 10.0}
mission:
  - {at_s: 0.0, command: start, target_depth_m: 12.0, speed_m_per_min: 1.5}'
printf 'name: reaches\n%s\ncriteria: {final_depth_error_m: 5.0, require_cruise: false}\n' "$common" \
  >"$out/scenarios/a_reaches.yaml"
# 6 s at rest and on the start ramp cannot bring the platform within 1 mm of 12 m.
printf 'name: misses\n%s\ncriteria: {final_depth_error_m: 0.001, require_cruise: false}\n' "$common" \
  >"$out/scenarios/b_misses.yaml"

"$rig" test "$out/scenarios" --jobs 2 --out "$out/runs" --domain-base "$base" >"$out/test.out" 2>&1
rc=$?
echo "hil-rig test exit code $rc"
[[ $rc -eq 1 ]] || fail "exit code $rc, expected 1 (one of two scenarios fails)"
grep -Eq "PASSED +a_reaches" "$out/test.out" || fail "a_reaches is not reported PASSED"
grep -Eq "FAILED +b_misses" "$out/test.out" || fail "b_misses is not reported FAILED"
grep -A3 -E "FAILED +b_misses" "$out/test.out" | grep -Eq "^ +failing: .*depth" ||
  fail "the FAILED line of b_misses is not followed by its failing depth criterion"
grep -q "started a_reaches .*(domain $base)" "$out/test.out" || fail "a_reaches did not run in domain $base"
grep -q "started b_misses .*(domain $((base + 2)))" "$out/test.out" || fail "b_misses did not run in domain $((base + 2))"
grep -q "1 of 2 scenarios green (1 passed, 1 failed)" "$out/test.out" || fail "no '1 of 2 scenarios green' line"
python3 - "$out/runs" <<'PY' || fail "the reports do not say what ran (above)"
import json, sys, xml.etree.ElementTree as ET
runs = sys.argv[1]
suites = {s.get("name"): s for s in ET.parse(f"{runs}/junit.xml").getroot().iter("testsuite")}
assert set(suites) == {"a_reaches", "b_misses"}, f"testsuites {sorted(suites)}"
def failures(name):
    return [c.get("name") for c in suites[name].iter("testcase") if c.find("failure") is not None]
assert failures("a_reaches") == [], f"a_reaches failures {failures('a_reaches')}"
bad = failures("b_misses")
# The criterion is the failure; the run itself had no error.
assert any("depth" in n for n in bad) and "run" not in bad, f"b_misses failures {bad}"
agg = json.load(open(f"{runs}/summary.json"))
assert agg["passed"] is False, agg
assert [(s["scenario"], s["passed"], s["outcome"]) for s in agg["scenarios"]] == [
    ("a_reaches", True, "passed"), ("b_misses", False, "failed")], agg
for name, passed in (("a_reaches", True), ("b_misses", False)):
    s = json.load(open(f"{runs}/{name}/summary.json"))
    assert s["passed"] is passed and s["mode"] == "lockstep", (name, s["passed"], s["mode"])
print("junit.xml and summary.json agree with the runs; b_misses fails", bad)
PY
[[ -z "$(left)" ]] || fail "processes left: $(left)"
echo "PASS"
