#!/usr/bin/env bash
# Nothing outside interfaces/time reads a clock: every C++ source and header of the tracked tree
# (tests included) is searched for a direct clock read, and each one found is printed as
# file:line. Time comes from a time::Clock handed in; waits go through time::Deadline, elapsed
# times through time::Stopwatch (interfaces/time/deadline.hpp).
# Usage: no_clock_reads.sh SRC_DIR
set -euo pipefail
src=${1:?usage: no_clock_reads.sh SRC_DIR}
cd "$src"

# A direct read: the std::chrono clocks' now() (also through an alias such as
# `using Clock = std::chrono::steady_clock`), the POSIX clock calls and time(nullptr).
pattern='(steady_clock|system_clock|high_resolution_clock|Clock)::now[[:space:]]*\(|\bclock_gettime[[:space:]]*\(|\bgettimeofday[[:space:]]*\(|\btime[[:space:]]*\((nullptr|NULL|0)\)'

# Files that may read a clock, each with its reason.
allowed=(
  # Written against the rig's contract alone (hil.idl, hil.dbc, Cyclone's C API): they use none
  # of the project's headers by design, to show a third party can build a node from the ICD.
  tests/swap/pid_speed_controller/main.cpp
  # The Fast DDS peer of the interop test: an independent DDS implementation that links no
  # project library.
  tests/interop/fastdds_peer.cpp
  # The node mains being rebuilt from components; each moves to a handed-in Clock and leaves
  # this list (empty once they have).
)

if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  list_files() { git ls-files -- '*.cpp' '*.hpp' '*.h' '*.cc' '*.hh' '*.cxx' '*.c'; }
else  # an unpacked source archive: every source outside build trees
  list_files() {
    find . -path './build*' -prune -o -path './.git' -prune -o -type f \
      \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.cc' -o -name '*.hh' -o -name '*.cxx' -o -name '*.c' \) \
      -print | sed 's|^\./||'
  }
fi

mapfile -t files < <(list_files | grep -v '^interfaces/time/' | sort)
if (( ${#files[@]} < 100 )); then
  echo "found only ${#files[@]} C++ files under $src: the scan is broken" >&2
  exit 1
fi

offenders=0 allowed_hits=0
for f in "${files[@]}"; do
  hits=$(grep -nE "$pattern" "$f" || true)
  [[ -z $hits ]] && continue
  is_allowed=0
  for a in "${allowed[@]}"; do [[ $f == "$a" ]] && is_allowed=1; done
  while IFS= read -r h; do
    if (( is_allowed )); then
      allowed_hits=$((allowed_hits + 1))
    else
      echo "$f:$h"
      offenders=$((offenders + 1))
    fi
  done <<<"$hits"
done

if (( offenders > 0 )); then
  echo "$offenders clock reads outside interfaces/time (above); take a time::Clock& or use time::Deadline / time::Stopwatch" >&2
  exit 1
fi
echo "ok: ${#files[@]} C++ files read no clock outside interfaces/time (${allowed_hits} reads in the ${#allowed[@]} allowed files)"
