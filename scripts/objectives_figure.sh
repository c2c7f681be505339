#!/usr/bin/env bash
# docs/objectives.png: one drawing (the bundled foliage plan, mostly grey) optimized under each
# objective by the default strategy, side by side with the guide: mean_abs leaves greys below 0.5
# dark and fills those above; density dithers them with instances.
#   LIGHTPLAN=build/release/lightplan bash scripts/objectives_figure.sh [SECONDS] [OUT.png]
set -euo pipefail
cd "$(dirname "$0")/.."
LIGHTPLAN=${LIGHTPLAN:-build/release/lightplan}
SECONDS_EACH=${1:-10}
OUT=${2:-docs/objectives.png}
[ -x "$LIGHTPLAN" ] || { echo "objectives_figure: no $LIGHTPLAN (build it: bash scripts/build.sh release)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
guide=experiments/assets/foliage.png
for objective in '{"type": "mean_abs"}' '{"type": "density", "sigma": 2}'; do
  name=$(echo "$objective" | sed 's/.*"type": "\([a-z_]*\)".*/\1/')
  echo "{\"guide\": \"$PWD/$guide\", \"size\": [384, 288], \"objective\": $objective, \"track\": {\"preview\": false}}" > "$work/$name.json"
  "$LIGHTPLAN" optimize "$work/$name.json" --max-seconds "$SECONDS_EACH" --quiet -o "$work/$name.h5"
  "$LIGHTPLAN" score "$work/$name.pattern.json" --guide "$guide" --json > "$work/$name.score.json"
done
/usr/bin/python3 - "$work" "$guide" "$OUT" <<'PYEOF'
import json, sys
from PIL import Image, ImageDraw
work, guide, out = sys.argv[1:]
panels = [(Image.open(guide).convert("L").resize((384, 288)), "guide")]
for name in ("mean_abs", "density"):
    z = json.load(open(f"{work}/{name}.score.json")).get("z")
    panels.append((Image.open(f"{work}/{name}.png").convert("L"), f"objective {name} (mean_abs z = {z:.4f})"))
W, H, pad = 384, 288, 24
fig = Image.new("L", (3 * W + 4 * 8, H + pad + 8), 255)
d = ImageDraw.Draw(fig)
for i, (img, label) in enumerate(panels):
    x = 8 + i * (W + 8)
    fig.paste(img, (x, pad))
    d.text((x, 6), label, fill=0)
fig.save(out)
print(out)
PYEOF
