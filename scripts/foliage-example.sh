#!/usr/bin/env bash
# The foliage-shadow example (paper section 5) in one command: optimizes maple leaves into the
# bundled canopy plan (~20 s), then animates them into soft light masks and an MP4 under
# out/foliage/. With --layers, the two-layer scene of experiments/foliage_layers.json (a blurred
# high canopy over a sharper low branch, like the paper's Figure 9) under out/foliage-layers/.
# Set LIGHTPLAN to use an existing binary instead of building build/release.
#   scripts/foliage-example.sh [--layers] [FRAMES] [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
config=experiments/foliage.json
out=out/foliage
if [[ "${1:-}" == "--layers" ]]; then
  config=experiments/foliage_layers.json
  out=out/foliage-layers
  shift
fi
frames=${1:-150}
seconds=${2:-20}
if [[ -z "${LIGHTPLAN:-}" ]]; then
  [[ -x build/release/lightplan ]] || bash scripts/build.sh release
  LIGHTPLAN=build/release/lightplan
fi
mkdir -p "$out"
if [[ "$config" == experiments/foliage_layers.json ]]; then
  # Each layer gets the time on its own: half of SECONDS each.
  per_layer=$(awk -v s="$seconds" 'BEGIN { print s / 2 }')
  echo "== 1/2 optimize $config (two layers, ${per_layer} s each)"
  "$LIGHTPLAN" optimize "$config" -o "$out/run.h5" --force --max-seconds "$per_layer"
else
  echo "== 1/2 optimize $config (${seconds} s)"
  "$LIGHTPLAN" optimize "$config" -o "$out/run.h5" --force --max-seconds "$seconds"
fi
echo "== 2/2 animate ${frames} frames (blurred light masks)"
"$LIGHTPLAN" animate "$out/run.h5" "$config" --frames "$frames" -o "$out/frames" \
  --video "$out/foliage.mp4" --force
echo
echo "outputs:"
echo "  run file:     $out/run.h5 (patterns: $out/run*.pattern.json, render: $out/run.png)"
echo "  light masks:  $out/frames/frame.%04d.png (black leaves on white, soft-shadow blurred)"
echo "  video:        $out/foliage.mp4"
echo "  fidelity:     $out/frames/animation.h5"
echo "load the masks as a gobo on a light: docs/light-masks.md"
