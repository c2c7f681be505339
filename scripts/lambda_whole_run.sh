#!/usr/bin/env bash
# Issue 26's λ experiment: cell_heuristic's λ points and random_search over the whole run, under
# density (the default objective) then mean_abs (the paper's z): the two sweeps of
# experiments/lambda_whole_run_{density,mean_abs}.json, one run at a time on 2 threads (each run
# has an evaluation budget, so the machine's load changes its time, not its result), then
# analysis/lambda_whole_run.py's table and figure (FIGURE, default docs/lambda_whole_run.png).
# Resumable: rerun it and the finished runs are kept. About 1,000 CPU-seconds (35 min at load 9).
#   LIGHTPLAN=build/release/lightplan bash scripts/lambda_whole_run.sh [SWEEP_DIR] [FIGURE]
set -euo pipefail
cd "$(dirname "$0")/.."
LIGHTPLAN=${LIGHTPLAN:-build/release/lightplan}
dir=${1:-out/lambda_whole_run}
figure=${2:-docs/lambda_whole_run.png}
[ -x "$LIGHTPLAN" ] || { echo "lambda_whole_run: no $LIGHTPLAN (build it: bash scripts/build.sh release)" >&2; exit 2; }
indexes=()
for objective in density mean_abs; do
  "$LIGHTPLAN" sweep "experiments/lambda_whole_run_$objective.json" --jobs 1 -o "$dir/lambda_whole_run_$objective"
  indexes+=("$dir/lambda_whole_run_$objective/index.h5")
done
/usr/bin/python3 analysis/lambda_whole_run.py "${indexes[@]}" -o "$dir"
cp "$dir/lambda_whole_run.png" "$figure"
echo "figure: $figure"
