#!/usr/bin/env bash
# Issue 25's experiment, declared in experiments/motion_fidelity.json (EXPERIMENT): on each of its
# guides (or GUIDES), under each base objective, the still-optimized pattern against the
# motion-optimized one (objective in_motion around that base, its defaults: T = 8 frames of a
# 150-frame loop), same seed and time (SECONDS_EACH overrides max_seconds; both cores), each then
# animated over the whole loop (its "frames", 150, of the default motion). analysis/motion_fidelity.py
# tabulates per-frame z (mean, worst), z_LB, z_est and the visible motion, and draws docs/fidelity.png.
# Run files and animations stay in OUT_DIR.
#   LIGHTPLAN=build/release/lightplan [EXPERIMENT=...] [GUIDES="a.png b.png"] [SECONDS_EACH=30] bash scripts/motion_fidelity.sh [OUT_DIR] [FIGURE]
set -euo pipefail
cd "$(dirname "$0")/.."
LIGHTPLAN=${LIGHTPLAN:-build/release/lightplan}
EXPERIMENT=${EXPERIMENT:-experiments/motion_fidelity.json}
dir=${1:-out/motion_fidelity}
figure=${2:-docs/fidelity.png}
[ -x "$LIGHTPLAN" ] || { echo "motion_fidelity: no $LIGHTPLAN (build it: bash scripts/build.sh release)" >&2; exit 2; }
mkdir -p "$dir"
# One line per run: name, guide, frames, then its config written beside it.
plan=$(/usr/bin/python3 - "$EXPERIMENT" "$dir" "${GUIDES:-}" "${SECONDS_EACH:-}" <<'PYEOF'
import json, os, sys
path, out, guides, seconds = sys.argv[1:5]
try:
    e = json.load(open(path))
    here = os.path.dirname(os.path.abspath(path))
    gs = guides.split() if guides else [os.path.join(here, g) for g in e["guides"]]
    secs = float(seconds) if seconds else float(e["max_seconds"])
    for g in gs:
        stem = os.path.splitext(os.path.basename(g))[0]
        for base in e["bases"]:
            for kind, block in e["patterns"].items():
                objective = dict(block, base={"type": base}) if block else {"type": base}
                name = f"{stem}-{base}-{kind}"
                cfg = {"seed": e["seed"], "objective": objective, "stop": {"max_seconds": secs}, "track": {"preview": False}}
                with open(os.path.join(out, name + ".json"), "w") as f:
                    json.dump(cfg, f)
                print(name, g, int(e["frames"]))
except (OSError, ValueError, KeyError, TypeError) as x:
    print(f"motion_fidelity: {path}: {x}", file=sys.stderr)
    sys.exit(2)
PYEOF
)
runs=()
while read -r name guide frames; do
  echo "motion_fidelity: $name" >&2
  "$LIGHTPLAN" optimize "$dir/$name.json" --guide "$guide" -o "$dir/$name.h5" --force --quiet < /dev/null
  "$LIGHTPLAN" animate "$dir/$name.h5" --frames "$frames" -o "$dir/$name-anim" --force < /dev/null > /dev/null
  runs+=("$dir/$name.h5")
done <<< "$plan"
/usr/bin/python3 analysis/motion_fidelity.py "${runs[@]}" -o "$figure"
