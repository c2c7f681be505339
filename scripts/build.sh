#!/usr/bin/env bash
# Configures and builds one build tree: `release` (build/release) or `asan` (build/asan, with
# AddressSanitizer and UndefinedBehaviorSanitizer, benchmarks off).
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-release}
jobs=${JOBS:-$(nproc)}
case "$kind" in
  release) flags=(-DCMAKE_BUILD_TYPE=Release) ;;
  asan) flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DLIGHTPLAN_SANITIZE=ON -DLIGHTPLAN_BENCHMARKS=OFF) ;;
  *) echo "build.sh: unknown build kind '$kind' (release or asan)" >&2; exit 2 ;;
esac
cmake -S . -B "build/$kind" "${flags[@]}" > "build-$kind.configure.log" 2>&1 || { cat "build-$kind.configure.log"; exit 1; }
rm -f "build-$kind.configure.log"
cmake --build "build/$kind" -j "$jobs"
