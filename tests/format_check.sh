#!/usr/bin/env bash
# Checks the tracked C++ files (*.cpp, *.hpp, *.h) against .clang-format with clang-format-14
# (`--dry-run -Werror`: nothing is written). Exits 0 when no file would change, 1 listing every
# file clang-format would change (with its count of changed lines), 2 when clang-format-14 or Git
# is missing. Runs from anywhere inside the work tree.
#
# Usage: tests/format_check.sh [FILE...]     (no FILE: every tracked C++ file)
#   CLANG_FORMAT=clang-format-14 (default) names the binary.
set -u
cf="${CLANG_FORMAT:-clang-format-14}"
command -v "$cf" >/dev/null || { echo "format_check.sh: $cf not found (Debian: apt-get install clang-format-14)" >&2; exit 2; }
top="$(git rev-parse --show-toplevel 2>/dev/null)" || { echo "format_check.sh: not inside a Git work tree" >&2; exit 2; }
[[ -f $top/.clang-format ]] || { echo "format_check.sh: no .clang-format in $top" >&2; exit 2; }

if (($# > 0)); then
  files=()
  for f in "$@"; do
    [[ -f $f ]] || { echo "format_check.sh: $f: no such file" >&2; exit 2; }
    files+=("$(realpath --relative-to="$top" "$f")")
  done
  cd "$top" || exit 2
else
  cd "$top" || exit 2
  mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp' '*.h')
fi

bad=0
lines=0
for f in "${files[@]}"; do
  if ! "$cf" --dry-run -Werror --style=file "$f" >/dev/null 2>&1; then
    n=$("$cf" --style=file "$f" | diff "$f" - | grep -c '^[<>]')
    echo "$f: $n line(s) would change"
    bad=$((bad + 1))
    lines=$((lines + n))
  fi
done
if ((bad > 0)); then
  echo "format_check.sh: $bad of ${#files[@]} file(s) differ from .clang-format ($lines changed line(s));" \
       "format them with: $cf -i --style=file FILE..." >&2
  exit 1
fi
echo "format_check.sh: all ${#files[@]} file(s) match .clang-format"
