#!/usr/bin/python3
"""Where the convergence rule (stop.converge; framework/optimize/rule_stalled.h) would have ended
runs made without it ("converge": false), for several thresholds: the rule replayed on each run
file's recorded wall_s and z_reference, as docs/stopping.md's threshold table was made.

  /usr/bin/python3 analysis/convergence_replay.py RUN.h5 [RUN.h5 ...] [--window 2] [--fraction 0.1]
      [--thresholds 1e-3,3e-4,1e-4,0] [--horizon 10] [-o TABLE.md]

Per run and threshold: the run-clock second the rule fires (or "-" if it never does), z / z_ref
there, and how far that z lies above the z the run had at its end (or at --horizon seconds, the
cap the default run has). z_ref is the file's quality_reference (z_LB, or density's z_ht).
"""
import argparse
import math
import os
import sys

import numpy as np

import runfiles


def replay(wall_s, z_reference, window, fraction, threshold):
    """The run-clock time the rule fires before an iteration, and the best z then; None if never.
    Mirrors StalledRule::check: the rule sees, before iteration i, the time and the best z of the
    iterations before it."""
    improvements = []  # (seconds, z_best) whenever z_best fell
    z_best = math.inf
    for i in range(1, len(wall_s)):
        t, z_best = wall_s[i - 1], min(z_best, z_reference[i - 1])
        if not improvements or z_best < improvements[-1][1]:
            improvements.append((t, z_best))
        start = t - max(window, fraction * t)
        if start < improvements[0][0]:
            continue
        while len(improvements) > 1 and improvements[1][0] <= start:
            improvements.pop(0)
        z_then = improvements[0][1]
        if z_then - z_best <= threshold * z_then:
            return t, z_best
    return None


def rows_of(path, thresholds, window, fraction, horizon):
    with runfiles.open_run(path) as f:
        it = runfiles.iterations(f)
        ref, label = runfiles.quality_reference(f)
        guide = os.path.splitext(os.path.basename(runfiles.text(f.attrs.get("guide_path", path))))[0]
        objective = runfiles.text(f.attrs.get("objective", "?"))
    wall, zr = np.asarray(it["wall_s"]), np.asarray(it["z_reference"])
    within = wall <= horizon if horizon > 0 else np.ones(len(wall), bool)
    z_end = float(np.min(zr[within]))
    out = []
    for th in thresholds:
        hit = replay(wall, zr, window, fraction, th)
        if hit is None or (horizon > 0 and hit[0] > horizon):
            out.append((guide, objective, th, None, z_end, ref, label, z_end))
        else:
            out.append((guide, objective, th, hit[0], hit[1], ref, label, z_end))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--window", type=float, default=2.0)
    ap.add_argument("--fraction", type=float, default=0.1)
    ap.add_argument("--thresholds", default="1e-3,3e-4,1e-4,0")
    ap.add_argument("--horizon", type=float, default=10.0, help="the cap (s) the z at the end is read at; 0: the run's end")
    ap.add_argument("-o", "--output")
    a = ap.parse_args()
    try:
        thresholds = [float(t) for t in a.thresholds.split(",")]
    except ValueError:
        raise runfiles.BadInput(f"--thresholds {a.thresholds}: give numbers separated by commas") from None
    if a.window <= 0 or not 0 <= a.fraction < 1 or any(not 0 <= t < 1 for t in thresholds):
        raise runfiles.BadInput("--window must be > 0, --fraction and every threshold in [0, 1)")
    md = [f"Convergence rule replayed (window {a.window:g} s, fraction {a.fraction:g}); z at the end = the lowest z "
          + (f"within {a.horizon:g} s" if a.horizon > 0 else "of the run"), "",
          "| guide | objective | threshold | stops at (s) | z / z_ref there | z / z_ref at the end | z above the end's |",
          "|---|---|---|---:|---:|---:|---:|"]
    for path in a.runs:
        for guide, obj, th, t, z, ref, label, z_end in rows_of(path, thresholds, a.window, a.fraction, a.horizon):
            q = (lambda v: f"{v / ref:.4f} {label}" if ref else f"{v:.6f}")
            md.append(f"| {guide} | {obj} | {th:g} | {'-' if t is None else f'{t:.1f}'} | {q(z)} | {q(z_end)} | "
                      f"{100 * (z / z_end - 1):+.2f}% |")
    body = "\n".join(md) + "\n"
    if a.output:
        runfiles.write_text_atomic(a.output, body)
    sys.stdout.write(body)


if __name__ == "__main__":
    runfiles.run_main(main)
