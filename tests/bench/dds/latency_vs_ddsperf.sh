#!/usr/bin/env bash
# Latency of the project's typed DDS layer against Cyclone's own ddsperf, measured in one run
# on loopback (both half round trips, waitset-triggered, two processes each):
#
#   bash tests/bench/dds/latency_vs_ddsperf.sh [BUILD_DIR] [SECONDS]
#
# BUILD_DIR defaults to build (it must hold tests/bench/dds/dds_pingpong); SECONDS (default 10)
# is the length of each measurement. Prints both distributions (mean, p50, p99 in us) and the
# ratios wrapper / ddsperf; exits 1 when the mean ratio is above the target 1.3.
# The two alternate in 4 rounds (the machine is shared: load drifts). Each round's figures are
# weighted by its count; ddsperf's come from its per-second reports after the first second
# (so its p50/p99, like the wrapper's across rounds, are count-weighted means of percentiles).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
build=${1:-$root/build}
seconds=${2:-10}
bin=$(find "$build" -name dds_pingpong -type f -perm -u+x | head -1)
[[ -x "$bin" ]] || { echo "dds_pingpong not found under $build (build target dds_pingpong)" >&2; exit 2; }
command -v ddsperf >/dev/null || { echo "ddsperf not found (apt-get install cyclonedds-tools)" >&2; exit 2; }
xml=$root/interfaces/dds/config/loopback.xml
# Two DDS domains of its own, leased for the script's life (interfaces/dds/domain_lease.hpp).
[[ -n ${HIL_DDS_DOMAIN:-} ]] || exec "$build/bin/hil-domain-lease" --count 2 bash "$0" "$@"
domain_wrapper=$HIL_DDS_DOMAIN
domain_ddsperf=$((HIL_DDS_DOMAIN + 1))
tmp=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; rm -rf "$tmp"; }
trap cleanup EXIT

# The two measurements alternate in ROUNDS rounds of SECONDS/ROUNDS each, so that a change of
# load on the machine (it is shared) hits both alike.
rounds=4
slice=$(( (seconds + rounds - 1) / rounds ))
(( slice >= 2 )) || slice=2
export CYCLONEDDS_URI="file://$xml"   # for ddsperf; dds_pingpong picks its profile itself
: > "$tmp/wrapper.txt"; : > "$tmp/ddsperf.txt"
for (( r = 0; r < rounds; r++ )); do
  # 1. The wrapper: about 15k round trips per second here; size each slice to SECONDS/ROUNDS.
  "$bin" pong "$domain_wrapper" $(( slice * 4 + 15 )) & pids+=($!)
  pong_pid=$!
  timeout $(( slice * 4 + 20 )) "$bin" ping "$domain_wrapper" $(( slice * 15000 )) >> "$tmp/wrapper.txt"
  kill "$pong_pid" 2>/dev/null || true
  wait "$pong_pid" 2>/dev/null || true
  # 2. ddsperf, same loopback profile, waitset triggering on both sides.
  ddsperf -D $(( slice + 3 )) -i "$domain_ddsperf" pong waitset > "$tmp/pong.txt" 2>&1 & pids+=($!)
  ddsperf_pong=$!
  timeout $(( slice + 10 )) ddsperf -D $(( slice + 1 )) -i "$domain_ddsperf" ping waitset >> "$tmp/ddsperf.txt" 2>&1 || true
  kill "$ddsperf_pong" 2>/dev/null || true
  wait "$ddsperf_pong" 2>/dev/null || true
done

awk -v wrapper_file="$tmp/wrapper.txt" '
  function num(s) { sub(/us$/, "", s); return s + 0 }
  BEGIN {
    while ((getline line < wrapper_file) > 0) {
      n = split(line, f, " "); c = 0
      for (i = 1; i < n; i++) {
        if (f[i] == "mean") m = num(f[i+1]); if (f[i] == "50%") p50 = num(f[i+1]);
        if (f[i] == "99%") p99 = num(f[i+1]); if (f[i] == "cnt") c = f[i+1] + 0
      }
      wc += c; wm += m * c; w50 += p50 * c; w99 += p99 * c
    }
    if (wc > 0) { wm /= wc; w50 /= wc; w99 /= wc }
  }
  / size [0-9]+ mean / {
    t = $2 + 0; if (t < 1.5) next   # skip the first second (discovery, warm-up)
    for (i = 1; i < NF; i++) {
      if ($i == "mean") m = num($(i+1)); if ($i == "50%") p50 = num($(i+1));
      if ($i == "99%") p99 = num($(i+1)); if ($i == "cnt") c = $(i+1) + 0
    }
    dc += c; dm += m * c; d50 += p50 * c; d99 += p99 * c
  }
  END {
    if (wc == 0 || dc == 0) { print "no measurement (wrapper cnt " wc ", ddsperf cnt " dc ")"; exit 2 }
    dm /= dc; d50 /= dc; d99 /= dc
    printf "%-22s %10s %10s %10s %10s\n", "half round trip (us)", "count", "mean", "p50", "p99"
    printf "%-22s %10d %10.2f %10.2f %10.2f\n", "hil::dds wrapper", wc, wm, w50, w99
    printf "%-22s %10d %10.2f %10.2f %10.2f\n", "ddsperf ping/pong", dc, dm, d50, d99
    printf "%-22s %10s %10.2f %10.2f %10.2f\n", "ratio wrapper/ddsperf", "", wm / dm, w50 / d50, w99 / d99
    ok = (wm / dm <= 1.3)
    printf "target mean ratio <= 1.3: %s\n", ok ? "met" : "NOT met"
    exit ok ? 0 : 1
  }' "$tmp/ddsperf.txt"
