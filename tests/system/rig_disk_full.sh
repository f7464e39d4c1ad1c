#!/usr/bin/env bash
# A run whose --out is on a file system that fills up, in a mount
# namespace of its own with small tmpfs mounts (needs root, as CI has):
#   - 3 MB: the disk fills during the run. hil-rig exits 1 naming the files that could not be
#     written and the reason; no summary.json or junit.xml is left claiming anything; the
#     recording is closed as a valid MCAP file up to its last message (read by @mcap/core).
#   - full at start: exit 2, the output folder named as the cause ("No space left on device").
# Usage: rig_disk_full.sh HIL_RIG SCENARIO OUT DOMAIN JS_DIR
set -u
rig=$1 scenario=$2 out=$3 domain=$4 js=$5
if [[ "${HIL_IN_NAMESPACE:-}" != 1 ]]; then
  rm -rf "$out" && mkdir -p "$out"
  HIL_IN_NAMESPACE=1 exec unshare --mount --propagation private bash "$0" "$@"
fi
fail() { echo "FAIL: $*"; for f in "$out"/*.out "$out"/*.err; do echo "--- $f"; cat "$f"; done; exit 1; }
mnt="$out/mnt"
mkdir -p "$mnt"

run() {  # run NAME SIZE: a run onto a fresh tmpfs of SIZE; sets rc
  umount "$mnt" 2>/dev/null
  mount -t tmpfs -o "size=$2" tmpfs "$mnt" || fail "cannot mount a $2 tmpfs (the test needs root)"
  "$rig" run "$scenario" --out "$mnt/run" --domain "$domain" --no-progress >"$out/$1.out" 2>"$out/$1.err"
  rc=$?
  echo "$1 ($2): hil-rig exit code $rc"
}

# 1. The disk fills during the run.
run full3 3m
[[ $rc -eq 1 ]] || fail "3 MB: exit code $rc, expected 1"
grep -q "No space left on device" "$out/full3.err" || fail "3 MB: the reason is not named"
grep -q "hil-monitor: recording: .*recording.mcap" "$out/full3.err" || fail "3 MB: the recording's failure is not named"
grep -q "FAILED" "$out/full3.out" || fail "3 MB: the run did not say FAILED"
grep -q "PASSED" "$out/full3.out" && fail "3 MB: the run said PASSED"
# The files written after the nodes stopped: the monitor's recording gives back the space it kept
# ahead when it closes, so they may fit. Each is then complete and says the run failed, or its
# failure is named, and nothing half-written is left.
if [[ -e "$mnt/run/summary.json" ]]; then
  python3 - "$mnt/run/summary.json" <<'PY' || fail "3 MB: summary.json does not say the run failed for the full disk"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["passed"] is False, "passed"
assert any("No space left on device" in f for f in s.get("failing", [])), s.get("failing")
PY
else
  grep -q "cannot write '.*summary.json': No space left on device" "$out/full3.err" ||
    fail "3 MB: summary.json is missing and its failure is not named"
  for f in junit.xml report.html; do
    [[ ! -e "$mnt/run/$f" ]] || fail "3 MB: $f was left behind ($(stat -c %s "$mnt/run/$f") bytes)"
  done
fi
(cd "$js" && node mcap_check.mjs "$mnt/run/recording.mcap") >"$out/full3-mcap.out" 2>&1 ||
  fail "3 MB: the recording is not a valid MCAP file: $(cat "$out/full3-mcap.out")"
grep "messages" "$out/full3-mcap.out"

# 2. Full before the run starts.
umount "$mnt" 2>/dev/null
mount -t tmpfs -o size=1m tmpfs "$mnt" || fail "cannot mount a 1 MB tmpfs"
dd if=/dev/zero of="$mnt/filler" bs=64k 2>/dev/null
"$rig" run "$scenario" --out "$mnt/run" --domain "$domain" --no-progress >"$out/start.out" 2>"$out/start.err"
rc=$?
echo "full at start: hil-rig exit code $rc"
[[ $rc -eq 2 ]] || fail "full at start: exit code $rc, expected 2"
grep -q -- "--out: cannot write '.*': No space left on device" "$out/start.err" ||
  fail "full at start: the full disk is not named as the cause"
umount "$mnt"
echo "PASS: a full disk fails the run, names the files and the reason, and leaves a valid recording"
