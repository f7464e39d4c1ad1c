#!/usr/bin/env bash
# What DDS Security costs (docs/operating.md, "DDS Security"), in alternated runs with it off and
# on, so that the host's drift falls on both alike:
#   - lockstep: the default scenario's real-time factor (summary.json wall.real_time_factor);
#   - real time: the feedback-to-command latency of rt_bench.sh (a drive's TPDO1 leaving the
#     simulator to the speed controller's next RPDO1 arriving back), p50 and p99.
# Usage: bash tests/bench/rig/security_bench.sh BUILD_DIR [PAIRS] [RT_SECONDS] [OUT_DIR]   (root)
set -euo pipefail
build=$(cd "${1:-build}" && pwd)
pairs=${2:-3}
rt_s=${3:-30}
out=${4:-out/security_bench}
here=$(cd "$(dirname "$0")/../../.." && pwd)
rm -rf "$out" && mkdir -p "$out"
out=$(cd "$out" && pwd)
"$build/rig/hil-rig" pki init "$out/pki" >/dev/null
sed "s|^  profile: loopback .*|  profile: loopback\n  security: $out/pki|" "$here/rig/rig.yaml" >"$out/rig_secured.yaml"
grep -q "security: $out/pki" "$out/rig_secured.yaml"
for i in $(seq 1 "$pairs"); do
  for sec in off on; do
    rig=$here/rig/rig.yaml pki=
    if [[ $sec == on ]]; then rig=$out/rig_secured.yaml pki=$out/pki; fi
    "$build/rig/hil-rig" run --rig "$rig" --out "$out/lockstep_${sec}_$i" --no-progress \
      >"$out/lockstep_${sec}_$i.out" 2>&1 || echo "lockstep $sec $i: the run failed (see $out/lockstep_${sec}_$i.out)"
    HIL_BENCH_DDS_SECURITY=$pki bash "$here/tests/bench/rig/rt_bench.sh" "$build" "$rt_s" "$out/rt_${sec}_$i" >"$out/rt_${sec}_$i.txt" 2>&1 ||
      echo "real time $sec $i: rt_bench failed (see $out/rt_${sec}_$i.txt)"
  done
done
python3 - "$out" "$pairs" <<'PY'
import json, sys
out, pairs = sys.argv[1], int(sys.argv[2])
print(f"{'pair':>4} {'security':>8} {'lockstep factor':>16} {'fb->cmd p50 us':>15} {'fb->cmd p99 us':>15}")
rows = []
for i in range(1, pairs + 1):
    for sec in ("off", "on"):
        try:
            f = json.load(open(f"{out}/lockstep_{sec}_{i}/summary.json"))["wall"]["real_time_factor"]
        except (OSError, KeyError, ValueError):
            f = float("nan")
        try:
            fa = json.load(open(f"{out}/rt_{sec}_{i}/rt_bench.json"))["feedback_to_command_arrival_ns"]
            p50, p99 = fa["p50"] / 1e3, fa["p99"] / 1e3
        except (OSError, KeyError, ValueError):
            p50 = p99 = float("nan")
        rows.append((i, sec, f, p50, p99))
        print(f"{i:4d} {sec:>8} {f:16.1f} {p50:15.1f} {p99:15.1f}")
def med(xs):
    xs = sorted(x for x in xs if x == x)
    return xs[len(xs) // 2] if xs else float("nan")
for sec in ("off", "on"):
    r = [x for x in rows if x[1] == sec]
    print(f"median {sec:>3}: lockstep {med([x[2] for x in r]):.1f}x real time, feedback to command "
          f"p50 {med([x[3] for x in r]):.1f} us, p99 {med([x[4] for x in r]):.1f} us")
json.dump([dict(zip(("pair", "security", "lockstep_factor", "fb_cmd_p50_us", "fb_cmd_p99_us"), x)) for x in rows],
          open(f"{out}/security_bench.json", "w"), indent=2)
PY
