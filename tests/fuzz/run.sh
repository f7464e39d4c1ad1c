#!/usr/bin/env bash
# Runs the fuzz targets of tests/fuzz for longer than CI does (docs/operating.md, "Fuzzing").
#
#   tests/fuzz/run.sh SECONDS [TARGET...]    fuzz each TARGET (default: all) for SECONDS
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
all_targets=(can_codec canopen cannelloni candump mcap_reader params scenario rig_config panel_protocol dds_validate)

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
run_one() {  # fuzz $1 for $seconds; writes fuzz.log and cpu (user sys real) into work/$1
  local t="$1"
  seed "$t"
  local TIMEFORMAT='%U %S %R'
  # shellcheck disable=SC2046
  { time ("$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
            -artifact_prefix="$work/$t/findings/" $(dict_of "$t") "$work/$t/corpus" >"$work/$t/fuzz.log" 2>&1;
          echo $? >"$work/$t/rc"); } 2>"$work/$t/cpu"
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
  execs="$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | awk '{print $2}' | tail -1)"
  eps="$(grep -o 'stat::average_exec_per_sec: [0-9]*' "$log" | awk '{print $2}' | tail -1)"
  last="$(grep -E '^#[0-9]+' "$log" | tail -1)"
  cov="$(grep -o 'cov: [0-9]*' <<<"$last" | awk '{print $2}')"
  ft="$(grep -o 'ft: [0-9]*' <<<"$last" | awk '{print $2}')"
  read -r user sys _real <"$work/$t/cpu"
  cpu="$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.0f", u + s }')"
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
