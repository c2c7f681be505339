#!/usr/bin/env bash
# Issue 25's experiment: on each bundled guide (or GUIDES), under each base objective (mean_abs,
# density), the still-optimized pattern against the motion-optimized one (objective in_motion
# around that base, its defaults: T = 8 frames of a 150-frame loop), same seed and time
# (SECONDS_EACH, default 30, on both cores), each then animated over the whole loop (150 frames of
# the default motion). analysis/motion_fidelity.py tabulates per-frame z (mean, worst), the bound
# and the visible motion, and draws docs/fidelity.png. Run files and animations stay in OUT_DIR.
#   LIGHTPLAN=build/release/lightplan [GUIDES="a.png b.png"] [SECONDS_EACH=30] bash scripts/motion_fidelity.sh [OUT_DIR] [FIGURE]
set -euo pipefail
cd "$(dirname "$0")/.."
LIGHTPLAN=${LIGHTPLAN:-build/release/lightplan}
guides=${GUIDES:-"experiments/assets/strokes.png experiments/assets/shapes.png experiments/assets/foliage.png experiments/assets/ramp.png experiments/assets/rooftop.png"}
seconds=${SECONDS_EACH:-30}
dir=${1:-out/motion_fidelity}
figure=${2:-docs/fidelity.png}
[ -x "$LIGHTPLAN" ] || { echo "motion_fidelity: no $LIGHTPLAN (build it: bash scripts/build.sh release)" >&2; exit 2; }
mkdir -p "$dir"
runs=()
for guide in $guides; do
  g=$(basename "$guide" .png)
  for base in mean_abs density; do
    for kind in still moving; do
      if [ "$kind" = still ]; then objective="{\"type\": \"$base\"}"
      else objective="{\"type\": \"in_motion\", \"base\": {\"type\": \"$base\"}}"; fi
      name="$g-$base-$kind"
      printf '{"seed": 1, "objective": %s, "stop": {"max_seconds": %s}, "track": {"preview": false}}\n' "$objective" "$seconds" > "$dir/$name.json"
      echo "motion_fidelity: $name" >&2
      "$LIGHTPLAN" optimize "$dir/$name.json" --guide "$guide" -o "$dir/$name.h5" --force --quiet
      "$LIGHTPLAN" animate "$dir/$name.h5" --frames 150 -o "$dir/$name-anim" --force > /dev/null
      runs+=("$dir/$name.h5")
    done
  done
done
/usr/bin/python3 analysis/motion_fidelity.py "${runs[@]}" -o "$figure"
