#!/usr/bin/env bash
# Soak test (issue #9): resident memory must stay flat over long runs. Not part of CI: it takes
# about 10 minutes for the optimization plus however long the animation takes on this machine.
#
#   scripts/soak.sh [animate|optimize|both] [BINARY]
#
#   animate   `lightplan animate` of SOAK_FRAMES (20000) frames at 640x360, --no-sequence, into a
#             video. By default the video goes to a stand-in ffmpeg that reads and discards the
#             frames (lightplan still does all its work and the pipe stays full), so the machine's
#             encoder speed does not dominate; SOAK_REAL_FFMPEG=1 encodes for real into a temp file.
#             VmRSS of the lightplan process is read from /proc every 0.2 s and reported each time
#             the frame count passes a multiple of 1000; the count is the bytes the encoder has read
#             from its pipe (/proc/PID/io rchar) over the 640x360x3 bytes of a frame (real ffmpeg
#             also reads its own files, so its count runs a little ahead).
#   optimize  `lightplan optimize` for SOAK_SECONDS (600) on the same guide, VmRSS every 30 s.
#
# For each it prints the samples and PASS/FAIL: max/min of VmRSS over the samples taken after the
# first 100 frames (animate) or after the first sample (optimize) must be <= 1.10.
# Put the figures in benchmarks/RESULTS.md.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-both}
bin=${2:-build/release/lightplan}
frames=${SOAK_FRAMES:-20000}
seconds=${SOAK_SECONDS:-600}
[[ -x $bin ]] || { echo "soak: no binary at $bin (build first, or pass its path)" >&2; exit 2; }
work=$(mktemp -d "${TMPDIR:-/tmp}/lightplan-soak.XXXXXX")
trap '[[ -n ${SOAK_KEEP:-} ]] || rm -rf "$work"' EXIT

rss_kb() { awk '/^VmRSS:/ {print $2}' "/proc/$1/status" 2>/dev/null || true; }

# Verdict over "label rss_kb" lines on stdin.
verdict() {
  awk -v what="$1" '{ if (min == "" || $2 < min) min = $2; if ($2 > max) max = $2; n++ }
    END { if (n == 0) { print what ": no samples"; exit 1 }
          r = max / min; printf "%s: %d samples, VmRSS min %.1f MiB max %.1f MiB, max/min %.3f -> %s\n",
                 what, n, min / 1024, max / 1024, r, (r <= 1.10 ? "PASS" : "FAIL") }'
}

# A 640x360 guide (binary PGM): a soft bright blob, enough for the optimizer to place shapes.
python3 - "$work/guide.pgm" <<'EOF'
import math, sys
w, h = 640, 360
px = bytes(int(255 * math.exp(-((x - 280) ** 2 + (y - 180) ** 2) / (2 * 110.0 ** 2))) for y in range(h) for x in range(w))
open(sys.argv[1], "wb").write(b"P5 %d %d 255\n" % (w, h) + px)
EOF
echo '{"seed": 7}' > "$work/config.json"

soak_optimize() {
  echo "== optimize: ${seconds} s on a 640x360 guide, VmRSS every 30 s"
  "$bin" optimize "$work/config.json" --guide "$work/guide.pgm" --shapes builtin:circle builtin:square \
    --max-seconds "$seconds" --quiet -o "$work/soak_run.h5" > "$work/optimize.log" 2>&1 &
  local pid=$! t=0
  : > "$work/optimize.samples"
  while kill -0 "$pid" 2>/dev/null; do
    sleep 30; t=$((t + 30))
    local r; r=$(rss_kb "$pid"); [[ -n $r ]] || break
    echo "t=${t}s $r" | tee -a "$work/optimize.samples"
  done
  wait "$pid" || { echo "optimize failed:"; cat "$work/optimize.log"; return 1; }
  tail -n +2 "$work/optimize.samples" | verdict "optimize"
}

# A pattern for the animation: a short optimization of the same guide.
make_pattern() {
  [[ -f $work/pattern.pattern.json ]] && return
  "$bin" optimize "$work/config.json" --guide "$work/guide.pgm" --shapes builtin:circle builtin:square \
    --max-seconds 20 --quiet -o "$work/pattern.h5" > "$work/pattern.log" 2>&1 ||
    { cat "$work/pattern.log"; return 1; }
  # The optimizer renders at most 512 px wide; scale the pattern up to exactly 640x360.
  python3 - "$work/pattern.pattern.json" <<'EOF'
import json, sys
p = json.load(open(sys.argv[1]))
k = 640.0 / p["width"]
p["width"], p["height"] = 640, 360
for i in p["instances"]:
    i["x"] *= k; i["y"] *= k; i["scale"] *= k
json.dump(p, open(sys.argv[1], "w"))
EOF
}

soak_animate() {
  make_pattern
  local ffmpeg=ffmpeg video="$work/soak.mp4"
  if [[ ${SOAK_REAL_FFMPEG:-0} != 1 ]]; then
    ffmpeg="$work/null-ffmpeg"
    # Reads every frame, then leaves an empty file at the output name (its last argument).
    printf '#!/bin/sh\nfor a; do last=$a; done\n: > "$last"\nexec cat > /dev/null\n' > "$ffmpeg"
    chmod +x "$ffmpeg"
  fi
  echo '{"seed": 7, "frames": {"preset": "ultrafast"}}' > "$work/anim.json"
  echo "== animate: ${frames} frames at 640x360, VmRSS each 1000 frames (ffmpeg: $ffmpeg)"
  "$bin" animate "$work/pattern.pattern.json" "$work/anim.json" --frames "$frames" -o "$work/anim" \
    --no-sequence --video "$video" --ffmpeg "$ffmpeg" > "$work/animate.log" 2>&1 &
  local pid=$! next=1000 done_frames=0 start=$SECONDS child="" frame_bytes=$((640 * 360 * 3))
  : > "$work/animate.samples"
  while kill -0 "$pid" 2>/dev/null; do
    sleep 0.2
    local r; r=$(rss_kb "$pid"); [[ -n $r ]] || break
    # Frames sent so far = bytes the encoder has read from its pipe (exact with the stand-in).
    [[ -n $child ]] || child=$(pgrep -P "$pid" | head -1 || true)
    [[ -n $child ]] || continue
    local rchar; rchar=$(awk '/^rchar:/ {print $2}' "/proc/$child/io" 2>/dev/null || true)
    [[ -n $rchar ]] || continue
    done_frames=$((rchar / frame_bytes))
    [[ -z ${SOAK_DEBUG:-} ]] || echo "debug t=$((SECONDS - start)) rchar=$rchar frames=$done_frames rss=$r" >&2
    if ((done_frames >= 100)) && [[ ! -s $work/animate.samples ]]; then
      echo "frame=$done_frames $r (first sample after frame 100)" | tee -a "$work/animate.samples"
    fi
    # The last frames are sent as the process tears down; a sample there is not steady state.
    while ((done_frames >= next && next < frames)); do
      echo "frame=$done_frames $r t=$((SECONDS - start))s" | tee -a "$work/animate.samples"
      next=$((next + 1000))
    done
  done
  wait "$pid" || { echo "animate failed:"; cat "$work/animate.log"; return 1; }
  echo "animate: ${frames} frames in $((SECONDS - start)) s"
  verdict "animate" < "$work/animate.samples"
}

case $mode in
  animate) soak_animate ;;
  optimize) soak_optimize ;;
  both) soak_animate; soak_optimize ;;
  *) echo "usage: scripts/soak.sh [animate|optimize|both] [BINARY]" >&2; exit 2 ;;
esac
