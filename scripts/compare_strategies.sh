#!/usr/bin/env bash
# Issue #4's comparison: every strategy x guide x condition x seed of an experiment
# (EXPERIMENT, default experiments/strategy_comparison.json), once per budget (equal evaluations,
# equal wall time), its "parallel" runs at a time (default 2: both cores for one-thread runs), into
# OUT_DIR; then the table from the run files. experiments/default_comparison.json is issue #14's:
# every strategy with {} as its options, 10 s on both cores, on every bundled guide.
#   LIGHTPLAN=build/release/lightplan [EXPERIMENT=...] bash scripts/compare_strategies.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
LIGHTPLAN=${LIGHTPLAN:-build/release/lightplan}
OUT=${1:-out/compare}
EXPERIMENT=${EXPERIMENT:-experiments/strategy_comparison.json}
PY=/usr/bin/python3
[ -x "$LIGHTPLAN" ] || { echo "compare_strategies: no $LIGHTPLAN (build it: bash scripts/build.sh release)" >&2; exit 2; }
mkdir -p "$OUT/configs"
rm -f "$OUT"/*.h5 "$OUT"/*.pattern.json "$OUT"/*.png "$OUT/jobs.txt"

# One config per run; a job line is: config output (no spaces in either).
"$PY" - "$OUT" "$EXPERIMENT" <<'PYEOF'
import json, os, sys, copy
out = sys.argv[1]
exp = json.load(open(sys.argv[2]))
base = os.path.abspath("experiments")
cell_keys = {"cell_size", "instance_cell_factor", "lambda_cre", "lambda_inc", "lambda_rec", "lambda_del"}
jobs = []
def stage_block(block, cond):
    b = dict(block)
    b.pop("reserve", None)
    if b["type"] not in ("cell_heuristic", "ceres_refine") and not (b["type"] == "simulated_annealing" and b.get("moves") == "cell_heuristic"):
        cond = {k: v for k, v in cond.items() if k not in cell_keys}
    if b["type"] != "ceres_refine":
        b.update(cond)
    return b
for guide in exp["guides"]:
    gname = os.path.splitext(os.path.basename(guide))[0]
    for cname, cond in exp["conditions"].items():
        for bname, budget in exp["budgets"].items():
            for sname, strat in exp["strategies"].items():
                for seed in exp["seeds"]:
                    if isinstance(strat, list):
                        first = strat[0]
                        keep = 1.0 - first.get("reserve", 0.1)
                        stages = [stage_block(s, cond) for s in strat]
                        for k, v in budget.items():
                            stages[0][k] = int(v * keep) if isinstance(v, int) else v * keep
                        strategy = stages
                    else:
                        strategy = stage_block(strat, cond)
                    # Equal budgets: no run ends early by the convergence rule (docs/stopping.md).
                    stop = {"max_seconds": 0, "converge": False, **budget}
                    cfg = {"guide": {"path": os.path.join(base, guide), "aspect": "stretch"},
                           "seed": seed, "threads": exp["threads"], "strategy": strategy, "stop": stop,
                           "objective": exp.get("objective", {"type": "mean_abs"}),
                           "track": {"preview": False, "pattern_every": 0},
                           "metadata": {"experiment": exp["name"], "guide": gname, "condition": cname,
                                        "budget": bname, "label": sname}}
                    if "size" in exp:
                        cfg["size"] = exp["size"]
                    name = f"{gname}-{cname}-{bname}-{sname.replace('+', '_')}-s{seed}"
                    path = os.path.join(out, "configs", name + ".json")
                    json.dump(cfg, open(path, "w"), indent=1)
                    jobs.append(f"{path} {os.path.join(out, name + '.h5')}")
open(os.path.join(out, "jobs.txt"), "w").write("\n".join(jobs) + "\n")
open(os.path.join(out, "parallel"), "w").write(str(exp.get("parallel", 2)))
print(f"compare_strategies: {len(jobs)} runs", file=sys.stderr)
PYEOF

export LIGHTPLAN
xargs -P "$(cat "$OUT/parallel")" -L 1 sh -c '"$LIGHTPLAN" optimize "$0" --quiet --force -o "$1" > /dev/null' < "$OUT/jobs.txt"
"$PY" analysis/strategy_table.py "$OUT"/*.h5 -o "$OUT/table.md"
