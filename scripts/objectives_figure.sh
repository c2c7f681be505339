#!/usr/bin/env bash
# docs/objectives-<guide>.png: each bundled guide (or GUIDES) optimized under each objective,
# mean_abs (the paper's z) and density (the default: its own defaults), by the default strategy
# on both cores, seed 1, SECONDS_EACH (default 10) each, then drawn by analysis/objectives_figure.py
# beside the guide, and blurred below: mean_abs leaves greys below 0.5 dark and fills those above;
# density dithers them with instances and keeps black-and-white parts crisp. The run files stay
# in OUT_DIR (default out/objectives).
#   LIGHTPLAN=build/release/lightplan [GUIDES="a.png b.png"] [SECONDS_EACH=10] bash scripts/objectives_figure.sh [OUT_DIR] [FIGURE_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
LIGHTPLAN=${LIGHTPLAN:-build/release/lightplan}
guides=${GUIDES:-"experiments/assets/ramp.png experiments/assets/rooftop.png experiments/assets/foliage.png experiments/assets/strokes.png experiments/assets/shapes.png"}
seconds=${SECONDS_EACH:-10}
dir=${1:-out/objectives}
figures=${2:-docs}
[ -x "$LIGHTPLAN" ] || { echo "objectives_figure: no $LIGHTPLAN (build it: bash scripts/build.sh release)" >&2; exit 2; }
mkdir -p "$dir" "$figures"
for guide in $guides; do
  g=$(basename "$guide" .png)
  runs=()
  for objective in '{"type": "mean_abs"}' '{"type": "density"}'; do
    name=$(/usr/bin/python3 -c 'import json, sys; print(json.loads(sys.argv[1])["type"])' "$objective")
    printf '{"seed": 1, "objective": %s, "stop": {"max_seconds": %s}, "track": {"preview": false}}\n' "$objective" "$seconds" > "$dir/$g-$name.json"
    "$LIGHTPLAN" optimize "$dir/$g-$name.json" --guide "$guide" -o "$dir/$g-$name.h5" --force --quiet
    runs+=("$dir/$g-$name.h5")
  done
  /usr/bin/python3 analysis/objectives_figure.py "${runs[@]}" -o "$figures/objectives-$g.png"
done
