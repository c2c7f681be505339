#!/usr/bin/env bash
# Executes every notebook (notebooks/*.ipynb) on small sweeps made here, so the notebooks cannot
# rot: the bundled experiments shrunk to second-long budgets, run by `lightplan sweep`, then
# `jupyter nbconvert --execute` on each notebook with LIGHTPLAN_SWEEPS pointing at them; then
# python_strategy.ipynb with the Python module built beside the binary (BUILD/python).
#   scripts/notebooks.sh [LIGHTPLAN_BINARY]      (default build/release/lightplan)
set -euo pipefail
cd "$(dirname "$0")/.."
lightplan=$(realpath "${1:-${LIGHTPLAN:-build/release/lightplan}}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 - "$work" <<'PY'
import json, os, sys
work = sys.argv[1]
def shrink(name, **changes):
    d = json.load(open(f"experiments/{name}.json"))
    for key in ("guide",):
        d[key] = os.path.abspath(os.path.join("experiments", d[key]))
    d.update(changes)
    json.dump(d, open(os.path.join(work, f"{name}.json"), "w"))
shrink("convergence", budget={"max_iterations": 150, "max_seconds": 10}, threads=1)
shrink("lambda_ablation", budget={"max_seconds": 0.5}, seeds=[1],
       grid={"strategy.lambda_cre": [0.1, 0.3], "strategy.lambda_inc": [0.05, 0.2], "strategy.lambda_del": [-0.3]})
d = json.load(open("experiments/animation_fidelity.json"))
shrink("animation_fidelity", frames=8, source=dict(d["source"], stop={"max_seconds": 1}),
       grid={"animation.group.range": [5, 40], "animation.group.beta": [2]})
PY
notebooks=(convergence lambda_ablation animation_fidelity)
if ! "$lightplan" animate --help >/dev/null 2>&1; then
  echo "notebooks: SKIPPED animation_fidelity: this lightplan has no 'animate' command yet"
  notebooks=(convergence lambda_ablation)
fi
for nb in "${notebooks[@]}"; do
  "$lightplan" sweep "$work/$nb.json" -o "$work/sweeps/$nb" --quiet
done
for nb in "${notebooks[@]}"; do
  LIGHTPLAN_SWEEPS="$work/sweeps" jupyter nbconvert --to notebook --execute --ExecutePreprocessor.timeout=120 \
    --output-dir "$work/out" "notebooks/$nb.ipynb" 2>&1 | grep -v -e "frozen modules" -e "PYDEVD" -e "^0.00s" || true
  [ -s "$work/out/$nb.ipynb" ] || { echo "notebooks: $nb.ipynb did not execute" >&2; exit 1; }
  echo "notebooks: $nb.ipynb executed"
done
module_dir=$(dirname "$lightplan")/python
if ! ls "$module_dir"/lightplan.*.so >/dev/null 2>&1; then
  echo "notebooks: no Python module in $module_dir (the lightplan_python target)" >&2
  exit 1
fi
LIGHTPLAN_PYTHON="$module_dir" jupyter nbconvert --to notebook --execute --ExecutePreprocessor.timeout=120 \
  --output-dir "$work/out" notebooks/python_strategy.ipynb 2>&1 | grep -v -e "frozen modules" -e "PYDEVD" -e "^0.00s" || true
[ -s "$work/out/python_strategy.ipynb" ] || { echo "notebooks: python_strategy.ipynb did not execute" >&2; exit 1; }
echo "notebooks: python_strategy.ipynb executed"
