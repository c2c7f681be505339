#!/usr/bin/python3
"""Still-optimized against motion-optimized patterns (scripts/motion_fidelity.sh): for each run
NAME.h5 with its animation NAME-anim/animation.h5, z of every frame of the whole loop, its mean and
worst frame, the lower bound z_LB (a bound for any motion: every frame is a binary render; none for
density), the flicker bound (z_LB + half the visible motion weighted by what a change costs where it
happens: what the frames' own motion forces, docs/animation.md) and the share of the distance above
z_LB it accounts for ("forced"), the moving run's z_est (docs/animation.md: an estimate of how close a pattern swaying
with its groups can get, not a bound) and the visible motion (the mean fraction of pixels that change between consecutive
frames). Runs are paired by name: GUIDE-BASE-still and GUIDE-BASE-moving.

  /usr/bin/python3 analysis/motion_fidelity.py RUN.h5 ... [-o FIGURE.png]

Prints a Markdown table (and writes it beside the figure as .md); draws one panel per guide and
base objective, the per-frame z of both patterns with the bound.
"""
import argparse
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import runfiles  # noqa: E402


def measure(run):
    stem = run[:-3] if run.endswith(".h5") else run
    guide, base, kind = os.path.basename(stem).rsplit("-", 2)
    with runfiles.open_run(run) as f:
        lb = runfiles.z_lower_bound(f)
        ref, label = runfiles.quality_reference(f)
        z_run = float(runfiles.summary(f)["z_final"])
    z, _ = runfiles.z_frames(stem + "-anim/animation.h5")
    m = runfiles.motion_frames(stem + "-anim/animation.h5")
    flicker = runfiles.flicker_bound(stem + "-anim/animation.h5")
    return {"flicker": flicker, "guide": guide, "base": base, "kind": kind, "z": z, "mean": float(z.mean()), "worst": float(z.max()),
            "z_run": z_run, "lb": lb, "est": ref if label == "z_est" else None, "motion": float(np.nanmean(m)) if m is not None else math.nan}


def fmt(v, digits=5):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else f"{v:.{digits}f}"


def estimates(rows):
    """(guide, base) -> the moving run's z_est, which holds for the still pattern's frames too (a variant's own,
    e.g. with a rest_weight, only where no plain "moving" run is given)."""
    out = {}
    for r in sorted((r for r in rows if r["est"] is not None), key=lambda r: r["kind"] == "moving"):
        out[(r["guide"], r["base"])] = r["est"]
    return out


def forced_share(r):
    """The share of the frames' distance above z_LB that their own visible motion forces (flicker bound)."""
    if r["flicker"] is None or r["lb"] is None or not r["mean"] > r["lb"]:
        return None
    return (r["flicker"] - r["lb"]) / (r["mean"] - r["lb"])


def table(rows):
    out = ["| guide | base | pattern | run z | frames: mean | worst | z_LB | mean / z_LB | flicker bound | forced "
           "| z_est | mean / z_est | motion | mean / still | worst / still | motion / still |",
           "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    still = {(r["guide"], r["base"]): r for r in rows if r["kind"] == "still"}
    est = estimates(rows)
    for r in rows:
        s = still.get((r["guide"], r["base"]))
        e = est.get((r["guide"], r["base"]))
        rel = [r[k] / s[k] if s and s[k] else None for k in ("mean", "worst", "motion")]
        out.append(f"| {r['guide']} | {r['base']} | {r['kind']} | {fmt(r['z_run'])} | {fmt(r['mean'])} | {fmt(r['worst'])} | "
                   f"{fmt(r['lb'])} | {fmt(runfiles.ratio(r['mean'], r['lb']), 3)} | {fmt(r['flicker'])} | "
                   f"{fmt(forced_share(r), 3)} | {fmt(e)} | "
                   f"{fmt(runfiles.ratio(r['mean'], e), 3)} | {fmt(r['motion'])} | "
                   + " | ".join(fmt(v, 3) for v in rel) + " |")
    return "\n".join(out)


def figure(rows, path):
    panels = sorted({(r["guide"], r["base"]) for r in rows})
    cols = 2
    n = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(n, cols, figsize=(11, 2.6 * n), squeeze=False)
    for ax, (guide, base) in zip(axes.flat, panels):
        for r in (r for r in rows if (r["guide"], r["base"]) == (guide, base)):
            ax.plot(r["z"], label=f"{r['kind']}-optimized: mean {r['mean']:.4f}, motion {r['motion']:.4f}",
                    color="C0" if r["kind"] == "still" else "C3")
            if r["lb"] is not None:
                ax.axhline(r["lb"], color="grey", ls=":", lw=1)
            if r["est"] is not None:
                ax.axhline(r["est"], color="grey", ls="--", lw=1)
            if r["flicker"] is not None:
                ax.axhline(r["flicker"], color="C0" if r["kind"] == "still" else "C3", ls="-.", lw=1)
        ax.set_title(f"{guide}, {base}  (dotted: z_LB, dashed: z_est, dash-dot: each pattern's flicker bound)",
                     fontsize=9)
        ax.set_xlabel("frame of the loop", fontsize=8)
        ax.set_ylabel("z", fontsize=8)
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(panels):]:
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("-o", "--output", default="fidelity.png")
    a = ap.parse_args()
    try:
        rows = [measure(r) for r in a.runs]
    except (runfiles.BadInput, OSError, KeyError, ValueError) as e:
        print(f"motion_fidelity: {e}", file=sys.stderr)
        return 2
    t = table(rows)
    print(t)
    figure(rows, a.output)
    with open(os.path.splitext(a.output)[0] + ".md", "w") as f:
        f.write(t + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
