#!/usr/bin/env bash
# The README's second command (and CI's, through .ci/run): installs the dependencies, builds the
# release tree and runs its tests, the analysis scripts' and the Python module's tests (with the
# Slurm job-array test) and every notebook; then builds the sanitizer tree (clang, ASan + UBSan: the tests and the libFuzzer
# targets from one set of objects), runs its tests and every fuzz target for FUZZ_SECONDS each
# (default 18, 2 at a time; 0 skips them; longer runs: scripts/fuzz.sh --seconds).
#
# Order: what fails most often and cheapest comes first (release tests ~9 min in on an idle
# machine), the sanitizer tree after. Phases run one after another: builds, ctest -j2 and fuzzing
# two at a time each fill both cores (whether the Python phases do was not measured idle).
#
# A phase is a block that starts with `phase "name"`, which prints `== name` and the time the
# previous phase took; a summary of every phase's wall time closes the run. Append new phases
# (their packages go into scripts/install-deps.sh) before the fuzzing, which is the longest
# optional phase.
#
# Measured (benchmarks/RESULTS.md, "CI time"; CPU seconds, from nothing, on a machine shared
# with 6-8 other builds, so wall times there are 5-10x these idle estimates):
#   install      fresh machine ~4-7 min (659 packages, 555 MB); provisioned: seconds
#   release build  before 1436 CPU s (~12 min idle), now 926 CPU s (~8 min idle: unity, Ninja)
#   sanitizer build  before two trees (GCC ASan, clang fuzz), ~4000 CPU s estimated; now one
#                    clang tree at -O1 -gline-tables-only with unity batches: 1017 CPU s (~8.5 min idle)
#   fuzzing      before 9 x 60 s / 2 = 300 s, then 11 x 20 s / 2 = ~115 s; with the assimp target
#                12 x 18 s / 2 = ~110 s (the budget kept: 216 target-seconds, was 220)
#   sanitizer tests  scale tests skipped there (tests/support/sanitizers.h): ~360 CPU s less
set -euo pipefail
cd "$(dirname "$0")/.."

# Whole trees from nothing: unity batches and precompiled headers pay off (cmake/BuildSpeed.cmake).
export LIGHTPLAN_UNITY=${LIGHTPLAN_UNITY:-1} LIGHTPLAN_PCH=${LIGHTPLAN_PCH:-1}
# A warning fails CI's build (GCC 12 in the release tree, clang 14 in the sanitizer tree).
export LIGHTPLAN_WERROR=${LIGHTPLAN_WERROR:-1}
fuzz_seconds=${FUZZ_SECONDS:-18}

# Wall and CPU seconds (user + sys of every finished child) per phase, with the load average at
# its end: on a shared machine the CPU seconds are the figure that does not depend on the others.
times_file=$(mktemp)
cpu_now() {  # sets cpu: CPU seconds of every child so far (`times` in this shell, not a subshell)
  times > "$times_file"
  cpu=$(awk 'NR == 2 { for (i = 1; i <= 2; i++) { split($i, a, "m"); s += a[1] * 60 + a[2] } printf "%d", s }' "$times_file")
}
phase_names=() phase_lines=() phase_start=$SECONDS phase_cpu=0 cpu=0
phase_end() {
  cpu_now
  phase_lines+=("$(printf '%-30s %5d s wall %6d s CPU  load %s' "${phase_names[-1]}" $((SECONDS - phase_start)) \
    $((cpu - phase_cpu)) "$(cut -d' ' -f1 /proc/loadavg)")")
}
phase() {
  if [ ${#phase_names[@]} -gt ${#phase_lines[@]} ]; then phase_end; echo "-- ${phase_lines[-1]}"; fi
  cpu_now
  phase_names+=("$1") phase_start=$SECONDS phase_cpu=$cpu
  echo "== $1"
}
summary() {
  local status=$?
  if [ ${#phase_names[@]} -gt ${#phase_lines[@]} ]; then phase_end; fi
  cpu_now
  rm -f "$times_file"
  echo "== wall time per phase$([ "$status" = 0 ] || echo " (stopped by a failure, exit $status)")"
  printf '   %s\n' "${phase_lines[@]}"
  printf '   %-30s %5d s wall %6d s CPU\n' total "$SECONDS" "$cpu"
}
trap summary EXIT

# A CTest test is a GoogleTest suite (tests/gtest_suites.cmake), to which a test that skipped is one
# that passed: list those the suites' processes skipped, with the reason GoogleTest printed.
list_skipped() {
  awk '/^\[ RUN      \]/ { why = "" } /: Skipped$/ { getline; why = $0 }
       /^\[  SKIPPED \] [^ ]+\.[^ ]+ \(/ { n++; lines = lines "   " $4 ": " why "\n" }
       END { printf "-- GoogleTest tests skipped in %s: %d\n%s", dir, n, lines }' \
    dir="$1" "$1/Testing/Temporary/LastTest.log"
}

phase "install dependencies"
bash scripts/install-deps.sh

phase "release build"
bash scripts/build.sh release

phase "release tests"
ctest --test-dir build/release --output-on-failure -j "$(nproc)"
list_skipped build/release

if ls tests/python/test_*.py >/dev/null 2>&1; then
  # The analysis scripts' tests and the Python module's (tests/python/conftest.py finds the module
  # beside the binary, build/release/python).
  phase "analysis and Python module tests"
  LIGHTPLAN=build/release/lightplan /usr/bin/python3 -m pytest -q -rs tests/python
fi

phase "notebooks"
bash scripts/notebooks.sh build/release/lightplan

phase "sanitizer build"
bash scripts/build.sh asan

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
phase "sanitizer tests"
ctest --test-dir build/asan --output-on-failure -j "$(nproc)" -LE slow
list_skipped build/asan

if [ "$fuzz_seconds" -gt 0 ]; then
  phase "fuzzing (${fuzz_seconds} s per target)"
  bash scripts/fuzz.sh --no-build --seconds "$fuzz_seconds" --parallel 2
fi
