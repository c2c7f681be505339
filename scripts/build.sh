#!/usr/bin/env bash
# Configures and builds one build tree (all of it, or the targets named after the kind):
#   bash scripts/build.sh release|asan [TARGET ...]
#   release  build/release: GCC, Release (-O3, no -march), tests, benchmarks, the `lightplan` binary
#            and the Python module (build/release/python, docs/python.md).
#   asan     build/asan: clang, AddressSanitizer + UndefinedBehaviorSanitizer everywhere; the tests,
#            `lightplan` and the libFuzzer targets (fuzz/, docs/fuzzing.md) from one set of
#            objects (the libraries also carry libFuzzer's coverage instrumentation).
# A new tree uses Ninja where it is installed (it keeps both cores busy across targets); an
# existing tree keeps its generator. JOBS (default: the core count) sets the parallel jobs.
# LIGHTPLAN_UNITY=1 and LIGHTPLAN_PCH=1 turn on unity batches and precompiled headers
# (cmake/BuildSpeed.cmake): faster from nothing, slower with a warm ccache; scripts/test.sh sets
# them, a developer's tree leaves them off. LIGHTPLAN_WERROR=1 makes every warning an error
# (LIGHTPLAN_WERROR): scripts/test.sh, CI's command, sets it.
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-release}
shift || true
targets=("$@")  # optional: build only these targets
jobs=${JOBS:-$(nproc)}
tree=build/$kind
onoff() { if [ "${1:-0}" = 1 ]; then echo ON; else echo OFF; fi; }
flags=(-DLIGHTPLAN_UNITY_BUILD="$(onoff "${LIGHTPLAN_UNITY:-0}")" -DLIGHTPLAN_PCH="$(onoff "${LIGHTPLAN_PCH:-0}")"
       -DLIGHTPLAN_WERROR="$(onoff "${LIGHTPLAN_WERROR:-0}")")
case "$kind" in
  release) flags+=(-DCMAKE_BUILD_TYPE=Release) ;;
  asan)
    # -O1 and line tables only: sanitizer reports keep file:line, the compile is 15% cheaper
    # than -O2 -g (benchmarks/RESULTS.md, "CI time").
    flags+=(-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo
            "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG"
            "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG"
            -DLIGHTPLAN_SANITIZE=ON -DLIGHTPLAN_FUZZ=ON -DLIGHTPLAN_BENCHMARKS=OFF
            # A sanitized module could only be imported by an interpreter started with the ASan
            # runtime preloaded; the release tree's module is the one the tests import.
            -DLIGHTPLAN_PYTHON=OFF)
    # A tree configured before the sanitizer tree moved to clang (GCC) cannot switch compilers.
    if [ -f "$tree/CMakeCache.txt" ] && ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++' "$tree/CMakeCache.txt"; then
      echo "build.sh: $tree was configured with another compiler; starting it afresh with clang"
      rm -rf "$tree"
    fi ;;
  *) echo "build.sh: unknown build kind '$kind' (release or asan)" >&2; exit 2 ;;
esac
if [ ! -f "$tree/CMakeCache.txt" ] && command -v ninja > /dev/null; then flags+=(-G Ninja); fi
cmake -S . -B "$tree" "${flags[@]}" > "build-$kind.configure.log" 2>&1 || { cat "build-$kind.configure.log"; exit 1; }
rm -f "build-$kind.configure.log"
cmake --build "$tree" -j "$jobs" ${targets[@]:+--target "${targets[@]}"}
