#!/usr/bin/env bash
# What recording costs in real time: hil-monitor's CPU share (utime + stime from /proc/PID/stat
# between 10 s and 50 s of a 60 s real-time dive) with the built-in rig file, which records every
# topic (--record, --series), and with the same file without them.
# Usage: bash tests/bench/rig/record_cost.sh [BUILD_DIR]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/../../.."
build=${1:-build}
rig="$build/rig/hil-rig"
# A DDS domain of its own, leased for the script's life (interfaces/dds/domain_lease.hpp).
[[ -n ${HIL_DDS_DOMAIN:-} ]] || exec "$build/bin/hil-domain-lease" bash "$0" "$@"
domain=$HIL_DDS_DOMAIN
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/rt60.yaml" <<'YAML'
name: record-cost
mode: realtime
seed: 1
duration_s: 60
initial: {depth_m: 10.0}
mission:
  - {at_s: 0.0, command: start, target_depth_m: 40.0, speed_m_per_min: 1.5}
YAML
cp rig/rig.yaml "$tmp/record.yaml"
python3 - "$tmp" <<'PY'
import sys
d = sys.argv[1]
s = open(d + "/record.yaml").read()
cut = '--record, "{out}/recording.mcap", --series, "{out}/series.csv",\n           '
assert cut in s, "rig/rig.yaml lacks the monitor's --record line this script removes"
open(d + "/no_record.yaml", "w").write(s.replace(cut, ""))
PY
hz=$(getconf CLK_TCK)
for v in no_record record; do
  "$rig" run "$tmp/rt60.yaml" --rig "$tmp/$v.yaml" --out "$tmp/out_$v" --domain "$domain" --no-progress \
    > "$tmp/$v.log" 2>&1 &
  run=$!
  pid=""
  for _ in $(seq 300); do
    pid=$(pgrep -f "hil-monitor .*--domain $domain( |\$)" | head -1 || true)
    [[ -n "$pid" ]] && break
    sleep 0.1
  done
  [[ -n "$pid" ]] || { echo "no hil-monitor started" >&2; exit 1; }
  sleep 10
  a=$(awk '{print $14 + $15}' "/proc/$pid/stat"); t0=$(date +%s.%N)
  sleep 40
  b=$(awk '{print $14 + $15}' "/proc/$pid/stat"); t1=$(date +%s.%N)
  wait "$run" || true
  python3 -c "print('$v: hil-monitor %.2f %% of one core' % (100.0 * ($b - $a) / $hz / ($t1 - $t0)))"
done
