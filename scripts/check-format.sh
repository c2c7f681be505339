#!/usr/bin/env bash
# Checks the C++ files a branch changes against .clang-format (clang-format 14, Debian's):
#   bash scripts/check-format.sh [BASE]      BASE: a revision, default main
# The files are those that differ between the working tree and BASE's merge base with HEAD
# (committed or not). Prints clang-format's complaints for each file that it would change and
# exits 1 if there is one, 2 on a bad BASE or without clang-format. Not part of CI: the tree as a
# whole is not formatted yet.
set -euo pipefail
cd "$(dirname "$0")/.."
base=${1:-main}
command -v clang-format > /dev/null || { echo "check-format.sh: clang-format is not installed (apt-get install clang-format)" >&2; exit 2; }
if ! git rev-parse --verify -q "$base^{commit}" > /dev/null; then
  echo "check-format.sh: $base: not a revision" >&2
  exit 2
fi
mapfile -t files < <(git diff --name-only --diff-filter=ACMR "$(git merge-base "$base" HEAD)" -- '*.h' '*.cpp')
bad=0
for f in "${files[@]}"; do
  if ! clang-format --style=file --dry-run --Werror "$f" 2> /dev/null; then
    clang-format --style=file --dry-run "$f" 2>&1 | head -20 || true  # head may close the pipe first
    bad=$((bad + 1))
  fi
done
echo "check-format.sh: ${#files[@]} changed C++ files against $base, $bad not formatted"
[ "$bad" = 0 ]
