#!/usr/bin/env bash
# Issue 26's targets for the default run (no config: local_search, density, the convergence rule
# on): `lightplan optimize --guide G --max-seconds 10` on every bundled guide, one at a time, then
# per guide the stop reason and time, z / z_ref, the binary render's band error (the ramp's
# target: <= 0.05) and its mean_abs z / z_LB (a binary guide's target: <= 1.10). Then the same
# runs without the rule for LONG_SECONDS (default 20) and the rule replayed on them at several
# thresholds (analysis/convergence_replay.py): is 1e-4 right under density too (LONG_SECONDS=0
# skips them)? Wall-time runs: each row says the process's CPU seconds (user + system, z_ht's
# search before the run clock starts included) and the 1-minute load at its end, so figures from
# a loaded machine read as such. Files stay in OUT_DIR (default out/default_runs).
#   LIGHTPLAN=build/release/lightplan [LONG_SECONDS=20] bash scripts/default_runs_check.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
LIGHTPLAN=${LIGHTPLAN:-build/release/lightplan}
long=${LONG_SECONDS:-20}
dir=${1:-out/default_runs}
[ -x "$LIGHTPLAN" ] || { echo "default_runs_check: no $LIGHTPLAN (build it: bash scripts/build.sh release)" >&2; exit 2; }
mkdir -p "$dir"
echo "load at start: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "| guide | stop reason | stopped at (run clock, s) | iterations | CPU s | load | z / z_ref | band error | mean_abs z / z_LB |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|"
for g in strokes foliage shapes ramp rooftop; do
  guide=experiments/assets/$g.png
  TIMEFORMAT='%U %S'
  cpu=$( { time "$LIGHTPLAN" optimize --guide "$guide" --max-seconds 10 -o "$dir/$g.h5" --force --quiet >/dev/null 2>"$dir/$g.stderr"; } 2>&1)
  cpu=$(awk '{printf "%.1f", $1 + $2}' <<<"$cpu")
  load=$(cut -d' ' -f1 /proc/loadavg)
  "$LIGHTPLAN" render "$dir/$g.pattern.json" --binary -o "$dir/$g.binary.png" --force >/dev/null
  tones=$(/usr/bin/python3 scripts/grey_tones.py "$guide" "$dir/$g.binary.png")
  /usr/bin/python3 - "$dir/$g.h5" "$g" "$tones" "$cpu" "$load" <<'PYEOF'
import json, sys
sys.path.insert(0, "analysis")
import runfiles
path, g, tones, cpu, load = sys.argv[1], sys.argv[2], json.loads(sys.argv[3]), sys.argv[4], sys.argv[5]
with runfiles.open_run(path) as f:
    s = runfiles.summary(f)
    ref, label = runfiles.quality_reference(f)
    reason = runfiles.text(f.attrs["stop_reason"])
q = f"{s['z_final'] / ref:.3f} {label}" if ref else f"{s['z_final']:.5f}"
lb = tones["z_lb"]
ma = f"{tones['z'] / lb:.3f}" if lb > 0 else f"z {tones['z']:.4f} (z_LB 0)"
print(f"| {g} | {reason} | {float(s['wall_s'][-1]):.1f} | {s['iterations']:,} | {cpu} | {load} | {q} | {tones['band_error']:.3f} | {ma} |")
PYEOF
done
[ "$long" = 0 ] && { echo "load at end: $(cut -d' ' -f1-3 /proc/loadavg)"; exit 0; }
runs=()
for g in strokes foliage shapes ramp rooftop; do
  "$LIGHTPLAN" optimize --guide "experiments/assets/$g.png" --max-seconds "$long" --set stop.converge=false \
    -o "$dir/$g.long.h5" --force --quiet
  runs+=("$dir/$g.long.h5")
done
/usr/bin/python3 analysis/convergence_replay.py "${runs[@]}" --horizon 0 -o "$dir/replay.md"
echo "load at end: $(cut -d' ' -f1-3 /proc/loadavg)"
