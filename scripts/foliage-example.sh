#!/usr/bin/env bash
# The foliage-shadow example (paper section 5) in one command: optimizes maple leaves into the
# bundled canopy plan (~20 s), then animates them into soft light masks and an MP4 under
# out/foliage/. Set LIGHTPLAN to use an existing binary instead of building build/release.
#   scripts/foliage-example.sh [FRAMES] [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-150}
seconds=${2:-20}
if [[ -z "${LIGHTPLAN:-}" ]]; then
  [[ -x build/release/lightplan ]] || bash scripts/build.sh release
  LIGHTPLAN=build/release/lightplan
fi
out=out/foliage
mkdir -p "$out"
echo "== 1/2 optimize experiments/foliage.json (${seconds} s)"
"$LIGHTPLAN" optimize experiments/foliage.json -o "$out/run.h5" --force --max-seconds "$seconds"
echo "== 2/2 animate ${frames} frames (blurred light masks)"
"$LIGHTPLAN" animate "$out/run.h5" experiments/foliage.json --frames "$frames" -o "$out/frames" \
  --video "$out/foliage.mp4" --force
echo
echo "outputs:"
echo "  run file:     $out/run.h5 (pattern: $out/run.pattern.json, render: $out/run.png)"
echo "  light masks:  $out/frames/frame.%04d.png (black leaves on white, soft-shadow blurred)"
echo "  video:        $out/foliage.mp4"
echo "  fidelity:     $out/frames/animation.h5"
echo "load the masks as a gobo on a light: docs/light-masks.md"
