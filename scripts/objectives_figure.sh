#!/usr/bin/env bash
# docs/objectives.png: one drawing (by default the bundled foliage plan, mostly grey) optimized
# under each objective, mean_abs and density (sigma 2), by the default strategy on both cores,
# seed 1, SECONDS_EACH (default 10) each, then drawn by analysis/objectives_figure.py beside the
# guide, and blurred below: mean_abs leaves greys below 0.5 dark and fills those above; density
# dithers them with instances. The run files stay in OUT_DIR (default out/objectives).
#   LIGHTPLAN=build/release/lightplan [GUIDE=...] [SECONDS_EACH=10] bash scripts/objectives_figure.sh [OUT_DIR] [OUT.png]
set -euo pipefail
cd "$(dirname "$0")/.."
LIGHTPLAN=${LIGHTPLAN:-build/release/lightplan}
guide=${GUIDE:-experiments/assets/foliage.png}
seconds=${SECONDS_EACH:-10}
dir=${1:-out/objectives}
figure=${2:-docs/objectives.png}
[ -x "$LIGHTPLAN" ] || { echo "objectives_figure: no $LIGHTPLAN (build it: bash scripts/build.sh release)" >&2; exit 2; }
mkdir -p "$dir"
runs=()
for objective in '{"type": "mean_abs"}' '{"type": "density", "sigma": 2}'; do
  name=$(/usr/bin/python3 -c 'import json, sys; print(json.loads(sys.argv[1])["type"])' "$objective")
  printf '{"seed": 1, "objective": %s, "stop": {"max_seconds": %s}, "track": {"preview": false}}\n' "$objective" "$seconds" > "$dir/$name.json"
  "$LIGHTPLAN" optimize "$dir/$name.json" --guide "$guide" -o "$dir/$name.h5" --force --quiet
  runs+=("$dir/$name.h5")
done
/usr/bin/python3 analysis/objectives_figure.py "${runs[@]}" -o "$figure"
