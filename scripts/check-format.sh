#!/usr/bin/env bash
# Checks C++ sources against .clang-format (clang-format 14, Debian's):
#   bash scripts/check-format.sh [BASE]      the files a branch changes against BASE (default main)
#   bash scripts/check-format.sh --all       every .h and .cpp of the project (CTest's
#                                            layers.clang_format runs this: CI checks the whole tree,
#                                            which includes any branch's changed files)
# BASE's files are those that differ between the working tree and BASE's merge base with HEAD
# (committed or not). Prints clang-format's complaints for each file that it would change and
# exits 1 if there is one, 2 on a bad BASE or without clang-format. `clang-format -i FILE` mends.
set -euo pipefail
cd "$(dirname "$0")/.."
command -v clang-format > /dev/null || { echo "check-format.sh: clang-format is not installed (apt-get install clang-format)" >&2; exit 2; }
if [ "${1:-}" = "--all" ]; then
  what="C++ files"
  mapfile -t files < <(find app benchmarks framework fuzz python strategies tests -name '*.h' -o -name '*.cpp' | sort)
else
  base=${1:-main}
  if ! git rev-parse --verify -q "$base^{commit}" > /dev/null; then
    echo "check-format.sh: $base: not a revision" >&2
    exit 2
  fi
  what="changed C++ files against $base"
  mapfile -t files < <(git diff --name-only --diff-filter=ACMR "$(git merge-base "$base" HEAD)" -- '*.h' '*.cpp')
fi
# One clang-format for every file first (a process per file costs 35 s on the whole tree), then
# per file only where that one found something.
bad=0
if [ "${#files[@]}" -gt 0 ] && ! clang-format --style=file --dry-run --Werror "${files[@]}" 2> /dev/null; then
  for f in "${files[@]}"; do
    if ! clang-format --style=file --dry-run --Werror "$f" 2> /dev/null; then
      clang-format --style=file --dry-run "$f" 2>&1 | head -20 || true  # head may close the pipe first
      bad=$((bad + 1))
    fi
  done
fi
echo "check-format.sh: ${#files[@]} $what, $bad not formatted"
[ "$bad" = 0 ]
