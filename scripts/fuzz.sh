#!/usr/bin/env bash
# Builds the fuzz targets in the sanitizer tree (build/asan: clang, ASan + UBSan, the same tree
# as the sanitizer tests; scripts/build.sh asan) and runs every fuzz target for a bounded time,
# one after another (or --parallel N at once). New corpus entries go to a scratch
# folder (build/fuzz-run/<target>/corpus, kept between runs so long runs resume), never into the
# committed seeds (fuzz/corpus/<target>, read as a second corpus). Prints one summary line per
# target and exits 1 if any target found anything (crash, sanitizer report, leak, timeout,
# out-of-memory, or an exception other than lp::InputError); the inputs are in
# build/fuzz-run/<target>/artifacts/. Without --targets it then runs a sample of the damaged
# run-file corpus (scripts/damaged_runs.py) through the CLI's readers. docs/fuzzing.md explains
# the targets and findings.
#
#   bash scripts/fuzz.sh [--seconds S] [--targets "a b"] [--parallel N] [--fork N] [--out DIR]
#                        [--no-build] [--build-only] [--list]
#
#   --no-build     run what build/asan holds
#   --build-only   build the fuzz targets (build/asan) and stop
#
#   --seconds S    time per target (default 60; scripts/test.sh runs FUZZ_SECONDS, default 18)
#   --targets L    only these targets (names as in fuzz/CMakeLists.txt; default all)
#   --parallel N   targets run at the same time (default 1; each is one process unless --fork)
#   --fork N       libFuzzer -fork=N: N child processes per target, which keep going after a
#                  crash is saved (-ignore_crashes=1): for runs of hours
#   --out DIR      scratch folder (default build/fuzz-run)
# Extra libFuzzer flags can be given in LIBFUZZER_FLAGS, e.g. LIBFUZZER_FLAGS="-max_len=8192".
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD

seconds=60 targets="" parallel=1 fork=0 out=build/fuzz-run build=1 build_only=0 list=0
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds=$2; shift 2 ;;
    --targets) targets=$2; shift 2 ;;
    --parallel) parallel=$2; shift 2 ;;
    --fork) fork=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    --build-only) build_only=1; shift ;;
    --list) list=1; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "fuzz.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$seconds$parallel$fork" in *[!0-9]*) echo "fuzz.sh: --seconds, --parallel and --fork take whole numbers" >&2; exit 2 ;; esac

tree=build/asan
if [ "$build" = 1 ]; then
  JOBS=${JOBS:-2} bash scripts/build.sh asan lightplan_fuzz_targets
fi
[ "$build_only" = 1 ] && exit 0

list_file=$tree/fuzz/targets.txt
[ -f "$list_file" ] || { echo "fuzz.sh: $list_file missing: build the sanitizer tree first (bash scripts/build.sh asan)" >&2; exit 1; }
mapfile -t entries < "$list_file"
if [ "$list" = 1 ]; then for e in "${entries[@]}"; do echo "${e%% *}"; done; exit 0; fi

selected=()
for e in "${entries[@]}"; do
  [ -n "$e" ] || continue
  name=${e%% *}
  if [ -z "$targets" ] || [[ " $targets " == *" $name "* ]]; then selected+=("$e"); fi
done
for t in $targets; do
  grep -q "^$t " "$list_file" || { echo "fuzz.sh: unknown target '$t' (--list shows them)" >&2; exit 2; }
done

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=suppressions=$root/fuzz/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}

run_one() {  # name binary dict
  local name=$1 bin=$2 dict=$3 dir=$out/$1
  mkdir -p "$dir/corpus"
  rm -rf "$dir/artifacts" && mkdir -p "$dir/artifacts"
  local flags=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
               -artifact_prefix="$dir/artifacts/")
  [ "$dict" != "-" ] && flags+=(-dict="$dict")
  [ "$fork" -gt 0 ] && flags+=(-fork="$fork" -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  # shellcheck disable=SC2086
  local status=0
  "$bin" "${flags[@]}" ${LIBFUZZER_FLAGS:-} "$dir/corpus" "$root/fuzz/corpus/$name" > "$dir/log" 2>&1 || status=$?
  echo "$status" > "$dir/status"
}

summary() {  # name -> one line; returns 1 on a finding
  local name=$1 dir=$out/$1 status execs secs findings
  status=$(cat "$dir/status")
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log" | tail -n1)
  # Fork mode prints no final stats: take the last progress line ("#N: cov: ...").
  [ -n "$execs" ] || execs=$(sed -n 's/^#\([0-9]*\):\{0,1\}[[:space:]].*/\1/p' "$dir/log" | tail -n1)
  secs=$(sed -n 's/.*Done [0-9]* runs in \([0-9]*\) second.*/\1/p' "$dir/log" | tail -n1)
  findings=$(find "$dir/artifacts" -type f | wc -l)
  local corpus
  corpus=$(find "$dir/corpus" -type f | wc -l)
  if [ "$status" = 0 ] && [ "$findings" = 0 ]; then
    printf 'fuzz: %-11s ok       %12s executions in %ss, corpus %s new files\n' "$name" "${execs:-?}" "${secs:-$seconds}" "$corpus"
    return 0
  fi
  printf 'fuzz: %-11s FINDING  %12s executions, exit %s, %s inputs in %s (log: %s)\n' "$name" "${execs:-?}" "$status" \
    "$findings" "$dir/artifacts" "$dir/log"
  return 1
}

mkdir -p "$out"
forking=""
[ "$fork" -gt 0 ] && forking=", -fork=$fork each"
echo "fuzz: ${#selected[@]} targets, ${seconds}s each, $parallel at a time$forking; scratch in $out"
running=0
for e in "${selected[@]}"; do
  read -r name bin dict <<< "$e"
  run_one "$name" "$bin" "$dict" &
  running=$((running + 1))
  if [ "$running" -ge "$parallel" ]; then wait -n || true; running=$((running - 1)); fi
done
wait || true

failed=0
for e in "${selected[@]}"; do
  summary "${e%% *}" || failed=1
done

# The damaged run-file corpus (scripts/damaged_runs.py, made here from a fresh run, never committed)
# through the sanitizer tree's CLI readers, which catch a bad read that does not crash a Release
# binary: the files that must be refused and every 16th other, one reader each (about 15 process
# starts). Not with --targets, which names fuzz targets only.
if [ -z "$targets" ]; then
  corpus=$out/damaged_runs
  rm -rf "$corpus" && mkdir -p "$corpus"
  if [ ! -x "$tree/lightplan" ]; then
    echo "fuzz: damaged_runs skipped: no $tree/lightplan (bash scripts/build.sh asan)"
  elif ! "$tree/lightplan" optimize --guide experiments/assets/strokes.png --size 64x48 --shapes builtin:circle \
         --threads 1 --quiet --max-iterations 300 -o "$corpus/good.h5" > "$corpus/log" 2>&1; then
    echo "fuzz: damaged_runs FINDING  the good run failed (log: $corpus/log)"; failed=1
  elif /usr/bin/python3 scripts/damaged_runs.py "$corpus/good.h5" "$corpus/files" --check "$tree/lightplan" \
         >> "$corpus/log" 2>&1; then
    echo "fuzz: damaged_runs ok       $(grep -c '"file"' "$corpus/files/MANIFEST.json") damaged run files, a sample through replay, animate, export"
  else
    echo "fuzz: damaged_runs FINDING  (log: $corpus/log)"; failed=1
  fi
fi
if [ "$failed" = 1 ]; then
  echo "fuzz: findings above; reproduce one with: LSAN_OPTIONS=suppressions=fuzz/lsan.supp $tree/fuzz/fuzz_<target> <input>" >&2
fi
exit "$failed"
