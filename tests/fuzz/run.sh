#!/usr/bin/env bash
# Runs the fuzz targets of tests/fuzz for longer than CI does (docs/operating.md, "Fuzzing").
#
#   tests/fuzz/run.sh SECONDS [TARGET...]    fuzz each TARGET (default: all) for SECONDS of CPU
#                                            time (not wall time: at nice 19 on a busy machine a
#                                            target gets less CPU than the clock shows)
#   tests/fuzz/run.sh merge [TARGET...]      minimise committed corpus + work corpus (-merge=1)
#                                            into build-fuzz/work/TARGET/minimised
#
# Builds build-fuzz (clang-14, -DHIL_FUZZ=ON) if needed. Each target runs over a working corpus
# outside the repository, build-fuzz/work/TARGET/corpus, seeded from tests/fuzz/corpus/TARGET
# and tests/fuzz/regressions/TARGET; crashes, timeouts and leaks go to
# build-fuzz/work/TARGET/findings/. Prints a table per target (exec/s, libFuzzer's cov: and
# ft:, CPU seconds, findings) and writes it to build-fuzz/work/summary.{md,json}.
# Environment: HIL_FUZZ_JOBS (targets at once, default 1), HIL_FUZZ_BUILD (default build-fuzz).
# Run it at low priority on a shared machine: nice -n 19 tests/fuzz/run.sh 900
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${HIL_FUZZ_BUILD:-$root/build-fuzz}"
jobs="${HIL_FUZZ_JOBS:-1}"
all_targets=(can_codec canopen lockstep_frames cannelloni candump mcap_reader params scenario rig_config panel_protocol dds_validate)

usage() {
  echo "usage: tests/fuzz/run.sh SECONDS|merge [TARGET...]; targets: ${all_targets[*]}" >&2
  exit 2
}
(($# >= 1)) || usage
mode="$1"
shift
if [[ "$mode" != merge && ! "$mode" =~ ^[0-9]+$ ]]; then usage; fi
targets=("$@")
((${#targets[@]})) || targets=("${all_targets[@]}")
for t in "${targets[@]}"; do
  [[ " ${all_targets[*]} " == *" $t "* ]] || { echo "unknown target '$t'" >&2; usage; }
done

if [[ ! -f "$build/CMakeCache.txt" ]]; then
  CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$build" -DHIL_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DHIL_BUILD_BENCHMARKS=OFF >/dev/null
fi
cmake --build "$build" --target fuzz_targets -j"$(nproc)" >/dev/null

work="$build/work"
mkdir -p "$work"

seed() {  # seed the working corpus of $1 from the committed one and the reproducers
  local t="$1"
  mkdir -p "$work/$t/corpus" "$work/$t/findings"
  cp -n "$here/corpus/$t/"* "$work/$t/corpus/" 2>/dev/null || true
  if [[ -d "$here/regressions/$t" ]]; then cp -n "$here/regressions/$t/"* "$work/$t/corpus/" 2>/dev/null || true; fi
}

dict_of() {
  if [[ -f "$here/dict/$1.dict" ]]; then echo "-dict=$here/dict/$1.dict"; fi
}

if [[ "$mode" == merge ]]; then
  for t in "${targets[@]}"; do
    seed "$t"
    rm -rf "$work/$t/minimised"
    mkdir -p "$work/$t/minimised"
    # shellcheck disable=SC2046
    "$build/tests/fuzz/fuzz_$t" -merge=1 $(dict_of "$t") "$work/$t/minimised" "$here/corpus/$t" "$work/$t/corpus" \
      >"$work/$t/merge.log" 2>&1
    echo "$t: $(ls "$work/$t/minimised" | wc -l) files, $(du -sb "$work/$t/minimised" | cut -f1) bytes in $work/$t/minimised"
  done
  exit 0
fi

seconds="$mode"
tck="$(getconf CLK_TCK)"
run_one() {  # fuzz $1 for $seconds of CPU time; writes fuzz.log, cpu (s) and rc into work/$1
  local t="$1"
  seed "$t"
  # libFuzzer stops on wall time only: give it ample, and interrupt it (SIGINT: it prints its
  # final stats and exits with 72) once its CPU time reaches $seconds.
  # shellcheck disable=SC2046
  "$build/tests/fuzz/fuzz_$t" -max_total_time=$((seconds * 20 + 60)) -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$work/$t/findings/" $(dict_of "$t") \
    "$work/$t/corpus" >"$work/$t/fuzz.log" 2>&1 &
  local pid=$! cpu=0 stat
  while kill -0 "$pid" 2>/dev/null; do
    if stat="$(cat "/proc/$pid/stat" 2>/dev/null)"; then
      stat="${stat##*) }"  # the fields after the command name; utime and stime are 12th and 13th
      read -r -a f <<<"$stat"
      cpu=$(((f[11] + f[12]) / tck))
      if ((cpu >= seconds)); then kill -INT "$pid" 2>/dev/null || true; fi
    fi
    sleep 2
  done
  local rc=0
  wait "$pid" || rc=$?
  ((rc != 72)) || rc=0  # interrupted by us
  echo "$rc" >"$work/$t/rc"
  echo "$cpu" >"$work/$t/cpu"
}

running=0
for t in "${targets[@]}"; do
  if ((running >= jobs)); then
    wait -n || true
    running=$((running - 1))
  fi
  echo "fuzzing $t for ${seconds} s"
  run_one "$t" &
  running=$((running + 1))
done
wait

md="$work/summary.md"
json="$work/summary.json"
{
  echo "| target | exec/s | cov | ft | executions | CPU s | corpus | findings |"
  echo "| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |"
} >"$md"
echo "[" >"$json"
first=1
for t in "${targets[@]}"; do
  log="$work/$t/fuzz.log"
  execs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | awk '{print $2}' | tail -1)"
  eps="$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | awk '{print $2}' | tail -1)"
  last="$(grep -E '^#[0-9]+' "$log" | tail -1)"
  cov="$(grep -o 'cov: [0-9]*' <<<"$last" | awk '{print $2}')"
  ft="$(grep -o 'ft: [0-9]*' <<<"$last" | awk '{print $2}')"
  cpu="$(cat "$work/$t/cpu")"
  corpus="$(ls "$work/$t/corpus" | wc -l)"
  found=()
  while IFS= read -r f; do found+=("$(basename "$f")"); done < <(find "$work/$t/findings" -type f | sort)
  rc="$(cat "$work/$t/rc")"
  if ((${#found[@]} == 0)) && [[ "$rc" != 0 ]]; then found=("exit code $rc, see $log"); fi
  findings="none"
  ((${#found[@]} == 0)) || findings="${found[*]}"
  echo "| $t | ${eps:-?} | ${cov:-?} | ${ft:-?} | ${execs:-?} | $cpu | $corpus | $findings |" >>"$md"
  ((first)) || echo "," >>"$json"
  first=0
  printf '  {"target": "%s", "exec_per_s": %s, "cov": %s, "ft": %s, "executions": %s, "cpu_s": %s, "corpus": %s, "findings": "%s"}' \
    "$t" "${eps:-null}" "${cov:-null}" "${ft:-null}" "${execs:-null}" "$cpu" "$corpus" "$findings" >>"$json"
done
printf '\n]\n' >>"$json"
cat "$md"
echo "written: $md, $json"
# A finding fails the run.
if tail -n +3 "$md" | grep -v '| none |$' | grep -q .; then exit 1; fi
