#!/usr/bin/env bash
# hil-rig test's selection, expectations and reports, and hil-rig merge, on a folder of short
# lockstep scenarios:
#   a_reaches   tags quick, dive         passes, and its five expectations hold
#   b_misses    tags quick, expected: fail, and it fails    -> expected_failure (green); its
#               expectation fails too
#   c_broken    an unknown key                              -> error (the file is refused)
#   d_slow      tag slow, the 1380 s dive with timeout_s: 3 -> error (timed out)
#   e_surprise  expected: fail, but it passes               -> unexpected_pass (red)
# Checks:
#   - --filter and --tag/--exclude-tag select; a folder whose only failure is expected exits 0
#     and reports it as expected (JUnit: skipped, with the reason);
#   - --fail-fast with --jobs 1: the error of c_broken stops it, d_slow and e_surprise are skipped;
#   - a timed-out run is stopped and is an error; no process is left;
#   - --shard 1/2 and 2/2 split the selection, every scenario in one shard; hil-rig merge joins
#     them into the outcomes of the unsharded run, and refuses a missing or repeated shard; an
#     empty shard is green, an empty selection an error;
#   - every junit.xml written (a run's, a test's, the merge's) is valid against the JUnit schema
#     (xmllint --schema tests/system/junit.xsd), and junitparser, a parser this project did not
#     write, reads the counts of errors, failures and skipped cases the outcomes give; a document
#     the schema refuses is refused (the check can fail).
# Usage: rig_test_select.sh HIL_RIG XSD OUT
set -u
rig=$1 xsd=$2 out=$3
py=/usr/bin/python3  # Debian's, with python3-junitparser
rm -rf "$out" && mkdir -p "$out/s"
log="$out/log.txt"
: >"$log"
fail() { echo "FAIL: $*"; echo "--- output"; tail -n 60 "$log"; exit 1; }
common='mode: lockstep
seed: 1
initial: {depth_m: 10.0}
mission:
  - {at_s: 0.0, command: start, target_depth_m: 12.0, speed_m_per_min: 1.5}'
reach='criteria: {final_depth_error_m: 5.0, require_cruise: false}'
miss='criteria: {final_depth_error_m: 0.001, require_cruise: false}'
# Expectations that hold on the 6 s start of a dive, and one that cannot (b_misses).
holds='expect:
  - {signal: heel_deg, below: 1}
  - {signal: true_depth_m, within: [9.5, 12.5]}
  - {signal: winch_speed_error_m_per_min.T3, below: 0.5, while: diving}
  - {signal: can_bus_load_pct, below: 90}
  - {signal: heel_deg, above: 2, never: true}'
cannot='expect:
  - {signal: depth_m, above: 11.9, eventually_within_s: 5}'
printf 'name: reaches\ntags: [quick, dive]\nduration_s: 6\n%s\n%s\n%s\n' "$common" "$reach" "$holds" >"$out/s/a_reaches.yaml"
printf 'name: misses\ntags: [quick]\nexpected: fail\nexpected_reason: "6 s cannot reach 12 m within 1 mm"\nduration_s: 6\n%s\n%s\n%s\n' \
  "$common" "$miss" "$cannot" >"$out/s/b_misses.yaml"
printf 'name: broken\nduration_s: 6\nspeed: fast\n%s\n' "$common" >"$out/s/c_broken.yaml"
printf 'name: slow\ntags: [slow]\ntimeout_s: 3\nduration_s: 1380\n%s\n%s\n' "$common" "$reach" >"$out/s/d_slow.yaml"
printf 'name: surprise\nexpected: fail\nexpected_reason: "a known failure, since mended"\nduration_s: 6\n%s\n%s\n' \
  "$common" "$reach" >"$out/s/e_surprise.yaml"

run() {  # run NAME EXPECTED_RC ARGS...: hil-rig with ARGS, its output in $out/NAME.out
  local name=$1 want=$2
  shift 2
  "$rig" "$@" >"$out/$name.out" 2>&1
  local rc=$?
  { echo "=== $name: hil-rig $* (exit $rc)"; cat "$out/$name.out"; } >>"$log"
  [[ $rc -eq $want ]] || fail "$name: exit code $rc, expected $want"
}
outcomes() {  # outcomes DIR: "name=outcome ..." of a test's or a merge's summary.json
  python3 -c 'import json,sys; print(" ".join(s["scenario"] + "=" + s["outcome"] for s in json.load(open(sys.argv[1]))["scenarios"]))' \
    "$1/summary.json"
}
expect_outcomes() {  # expect_outcomes DIR WANT
  local got
  got=$(outcomes "$1")
  [[ "$got" == "$2" ]] || fail "$1: outcomes '$got', expected '$2'"
}

# 1. A filter: the passing run and the expected failure; green.
run filter 0 test "$out/s" --filter 'a_*' --filter 'b_*' --out "$out/filter"
expect_outcomes "$out/filter" "a_reaches=passed b_misses=expected_failure"
grep -Eq "XFAIL +b_misses" "$out/filter.out" || fail "b_misses is not reported XFAIL"
grep -q "2 of 2 scenarios green (1 passed, 1 expected_failure)" "$out/filter.out" || fail "no tally line"
# The expectations: judged by hil-monitor, each with its worst value and when.
python3 - "$out/filter" <<'PY' || fail "the expectations are not what the runs measured (above)"
import json, sys
d = sys.argv[1]
def crit(name):
    return {c["name"]: c for c in json.load(open(f"{d}/{name}/summary.json"))["criteria"]}
a = crit("a_reaches")
exp = {n: c for n, c in a.items() if n.startswith("expect[")}
assert len(exp) == 5, sorted(a)
for n, c in exp.items():
    assert c["evaluated"] and c["passed"], (n, c)
assert 0 < a["expect[0] heel_deg below 1"]["value"] < 1 and 0 <= a["expect[0] heel_deg below 1"]["at_s"] <= 6, a
assert a["expect[1] true_depth_m within [9.5, 12.5]"]["at_s"] >= 0, a
assert a["expect[4] never heel_deg above 2"]["value"] == 0, a
assert 0 <= a["heel_max_deg"]["at_s"] <= 6, a["heel_max_deg"]
b = crit("b_misses")["expect[0] depth_m above 11.9 within 5 s"]
assert b["evaluated"] and not b["passed"], b
print("expectations:", {n: (round(c["value"], 4), c["at_s"]) for n, c in exp.items()})
PY
grep -q 'value [0-9.e-]* at t = [0-9.]* s, limit 1' "$out/filter/junit.xml" || fail "the JUnit output has no worst value and time"
# 2. Tags: quick but not dive is b_misses; c_broken, whose tags cannot be read, is not left out.
run tags 1 test "$out/s" --tag quick --exclude-tag dive --out "$out/tags"
expect_outcomes "$out/tags" "b_misses=expected_failure c_broken=error"
# 3. --fail-fast, one at a time: c_broken's error stops the rest.
run failfast 1 test "$out/s" --jobs 1 --fail-fast --out "$out/failfast"
expect_outcomes "$out/failfast" "a_reaches=passed b_misses=expected_failure c_broken=error d_slow=skipped e_surprise=skipped"
grep -q "not run: --fail-fast after c_broken was not green" "$out/failfast/summary.json" || fail "no fail-fast reason"
# 4. The timeout: d_slow is stopped after 3 s of wall time, and nothing of it is left.
run timeout 1 test "$out/s" --filter d_slow --out "$out/timeout"
expect_outcomes "$out/timeout" "d_slow=error"
grep -q "timed out after 3 s of wall time" "$out/timeout/summary.json" || fail "no timeout message"
left=$(pgrep -f -- "$out/timeout/d_slow" || true)
[[ -z "$left" ]] || fail "processes of the timed-out run left: $left"
# 5. Shards of everything but the slow one, merged, against the unsharded run.
run whole 1 test "$out/s" --exclude-tag slow --out "$out/whole"
run shard1 1 test "$out/s" --exclude-tag slow --shard 1/2 --out "$out/shard1"
run shard2 1 test "$out/s" --exclude-tag slow --shard 2/2 --out "$out/shard2"
expect_outcomes "$out/shard1" "a_reaches=passed c_broken=error"
expect_outcomes "$out/shard2" "b_misses=expected_failure e_surprise=unexpected_pass"
run merge 1 merge "$out/shard2" "$out/shard1" --out "$out/merged"
[[ "$(outcomes "$out/merged")" == "$(outcomes "$out/whole")" ]] ||
  fail "merged '$(outcomes "$out/merged")' is not the unsharded '$(outcomes "$out/whole")'"
run merge_missing 2 merge "$out/shard1" --out "$out/merge_bad"
grep -q "shard 2 of 2 not given" "$out/merge_missing.out" || fail "a missing shard is not named"
run merge_twice 2 merge "$out/shard1" "$out/shard1" --out "$out/merge_bad"
grep -q "are both shard 1 of 2" "$out/merge_twice.out" || fail "a repeated shard is not named"
run shard_bad 2 test "$out/s" --shard 3/2 --out "$out/shard_bad"
run none 2 test "$out/s" --filter 'nothing_*' --out "$out/none"
grep -q "no scenario is selected" "$out/none.out" || fail "an empty selection is not named"
# A shard a small folder leaves empty is green, with an empty report.
run empty_shard 0 test "$out/s" --filter a_reaches --shard 2/2 --out "$out/empty_shard"
expect_outcomes "$out/empty_shard" ""

# 6. Every JUnit file against the schema, and read by junitparser.
n=0
while IFS= read -r f; do
  xmllint --noout --schema "$xsd" "$f" >>"$log" 2>&1 || fail "$f is not valid against $xsd"
  n=$((n + 1))
done < <(find "$out" -name junit.xml | sort)
echo "$n JUnit files valid against the schema"
[[ $n -ge 12 ]] || fail "only $n junit.xml files were written"
printf '<testsuites><testsuite name="x"><testcase name="y"/></testsuite></testsuites>\n' >"$out/bad.xml"
xmllint --noout --schema "$xsd" "$out/bad.xml" >/dev/null 2>&1 && fail "the schema accepts a testsuite without tests"
"$py" - "$out" <<'PY' || fail "junitparser does not read what the outcomes say (above)"
import json, sys
from junitparser import JUnitXml, Error, Failure, Skipped
out = sys.argv[1]
# What each outcome's suite holds, case by case: (errors, failures, skipped) at least.
want = {"passed": (0, 0, 0), "expected_failure": (0, 0, 2), "error": (1, 0, 0),
        "unexpected_pass": (0, 1, 0), "skipped": (0, 0, 1)}
for test in ("filter", "failfast", "whole", "merged"):
    outcomes = {s["scenario"]: s["outcome"] for s in json.load(open(f"{out}/{test}/summary.json"))["scenarios"]}
    xml = JUnitXml.fromfile(f"{out}/{test}/junit.xml")
    seen = set()
    for suite in xml:
        seen.add(suite.name)
        kinds = {Error: 0, Failure: 0, Skipped: 0}
        for case in suite:
            for r in case.result:
                kinds[type(r)] += 1
        got = (kinds[Error], kinds[Failure], kinds[Skipped])
        assert (suite.errors, suite.failures, suite.skipped) == got, (test, suite.name, got, suite.errors)
        e, f, s = want[outcomes[suite.name]]
        assert got[0] == e and got[1] == f and got[2] >= s, (test, suite.name, outcomes[suite.name], got)
        props = {p.name: p.value for p in suite.properties()}
        if outcomes[suite.name] in ("passed", "expected_failure", "unexpected_pass"):
            for k in ("seed", "mode", "version", "commit", "params_sha256", "report", "recording"):
                assert k in props, (test, suite.name, k, props)
            assert suite.timestamp and suite.hostname, (test, suite.name)
    assert seen == set(outcomes), (test, seen, outcomes)
# The expected failure names its reason; the unexpected pass says so; the error quotes the file.
x = open(f"{out}/merged/junit.xml").read()
assert "expected failure (6 s cannot reach 12 m within 1 mm)" in x, "no reason"
assert "expected to fail (a known failure, since mended), but every criterion passed" in x, "no xpass"
assert "speed" in x and "is an unknown key" in x, "c_broken's error does not say why"
print("junitparser reads every suite as its outcome says")
PY
echo "PASS"
