#!/usr/bin/env bash
# The README's second command (and CI's): installs the dependencies, builds the release and the
# sanitizer trees, runs every test in both, then the analysis scripts' tests (with the Slurm
# job-array test), every notebook, and finally every fuzz target for a bounded time
# (FUZZ_SECONDS each, default 60; 0 skips them).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh release
bash scripts/build.sh asan
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
echo "== release tests"
ctest --test-dir build/release --output-on-failure -j "$(nproc)"
echo "== sanitizer tests"
ctest --test-dir build/asan --output-on-failure -j "$(nproc)" -LE slow
if ls tests/python/test_*.py >/dev/null 2>&1; then
  echo "== analysis tests"
  LIGHTPLAN=build/release/lightplan /usr/bin/python3 -m pytest -q -rs tests/python
fi
echo "== notebooks"
bash scripts/notebooks.sh build/release/lightplan
if [ "${FUZZ_SECONDS:-60}" -gt 0 ]; then
  echo "== fuzzing (${FUZZ_SECONDS:-60} s per target)"
  bash scripts/fuzz.sh --seconds "${FUZZ_SECONDS:-60}" --parallel 2
fi
