#!/usr/bin/python3
"""The paper's Figure 5 from one optimize run file (or the first finished run of a sweep index):
per iteration the lowest (blue) and highest (orange) z of its candidates, rejected iterations'
z_min in red ('Reject'), and below it a row of reference solutions from chosen iterations.

  /usr/bin/python3 analysis/convergence.py RUN.h5|INDEX.h5 [-o convergence.png] [--references 6] [--live]
      [--x-axis auto|linear|log]

The references are the recorder's preview images (/references/images) when the run file has
them, else the snapshots' instances drawn as discs of their scale. When the run file records
z_lower_bound (z_LB, the best z any binary render reaches), it is drawn as a dashed black line,
labelled, and the right axis reads z / z_LB.

The iteration axis is logarithmic (iterations done, from 1) where a linear one would squeeze the
descent into its first pixels: by default (auto) when the reference's z made 90% of its descent
in the first 10% of at least 100 iterations, as a long run of small accepted moves does.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import runfiles  # noqa: E402


def pick(n_snapshots, wanted):
    if n_snapshots == 0 or wanted <= 0:
        return []
    return sorted(set(np.linspace(0, n_snapshots - 1, min(wanted, n_snapshots)).round().astype(int).tolist()))


def pick_log(iterations, wanted, n):
    """The snapshots nearest (on the log axis: iterations done) to `wanted` log-spaced points from
    the first iteration to the last, so the row shows the descent rather than its long tail."""
    if len(iterations) == 0 or wanted <= 0:
        return []
    done = np.log(np.asarray(iterations, dtype=float) + 1)
    targets = np.log(np.geomspace(1, max(2, n), min(wanted, len(iterations))))
    return sorted({int(np.argmin(np.abs(done - t))) for t in targets})


def draw_reference(ax, image, instances, width, height):
    if image is not None:
        ax.imshow(image, cmap="gray", vmin=0, vmax=255, interpolation="nearest")
    else:
        ax.set_facecolor("black")
        ax.set_xlim(0, width)
        ax.set_ylim(height, 0)
        for r in instances:
            ax.add_patch(plt.Circle((r["x"], r["y"]), 0.5 * r["scale"], color="white", lw=0))
        ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])


# What each quality reference is (runfiles.quality_reference's labels), for the line's legend.
REFERENCE_MEANINGS = {
    "z_LB": "the best any binary render reaches",
    "z_ht": "the best pixel halftone found",
    "z_est": "an estimate of the best the moving pattern can do, not a bound",
}


def draw_lower_bound(ax, z_lb, label="z_LB"):
    """The run's reference as a labelled horizontal line, and z / reference on the right axis (when
    it is > 0): z_LB, the best any binary render reaches; density's z_ht, its best halftone; or
    in_motion's z_est, an estimate. A label not known here is drawn without a meaning."""
    if z_lb is None:
        return
    meaning = REFERENCE_MEANINGS.get(label)
    what = f" ({meaning})" if meaning else ""
    ax.axhline(z_lb, color="black", ls="--", lw=1, zorder=2, label=f"{label} = {z_lb:.4f}{what}")
    ax.annotate(label, (0, z_lb), xycoords=("axes fraction", "data"), xytext=(4, 3), textcoords="offset points",
                fontsize=8, va="bottom")
    if z_lb > 0:
        right = ax.secondary_yaxis("right", functions=(lambda z: z / z_lb, lambda r: r * z_lb))
        right.set_ylabel(f"z / {label}")


def descent_is_early(z_reference, share=0.1):
    """True when z made 90% of its whole descent within the first `share` of the iterations."""
    n = len(z_reference)
    if n < 100:
        return False
    drop = z_reference[0] - np.minimum.accumulate(z_reference)
    if drop[-1] <= 0:
        return False
    return int(np.argmax(drop >= 0.9 * drop[-1])) < share * n


def figure(f, references=6, x_axis="auto"):
    it = runfiles.iterations(f)
    rows = len(it["z_min"])
    n = int(it["iteration"][-1]) + 1 if rows else 0  # iterations done: rows past the size cap may be left out
    log_x = x_axis == "log" or (x_axis == "auto" and descent_is_early(np.asarray(it["z_reference"], dtype=float)))
    x = it["iteration"] + 1 if log_x else it["iteration"]
    rejected = it["accepted"] == 0
    snaps, images = runfiles.references(f)
    chosen = pick_log([it for it, _ in snaps], references, n) if log_x else pick(len(snaps), references)
    cols = max(1, len(chosen))
    fig = plt.figure(figsize=(max(8, 1.6 * cols), 6.2))
    grid = fig.add_gridspec(2, cols, height_ratios=[2.2, 1])
    ax = fig.add_subplot(grid[0, :])
    ax.plot(x, it["z_max"], color="tab:orange", lw=0.8, label="z_max (highest of the candidates)")
    ax.scatter(x[rejected], it["z_min"][rejected], color="red", s=3 if rows > 500 else 8, zorder=4, lw=0,
               label="Reject: z_min of an iteration that kept its reference")
    ax.plot(x, it["z_min"], color="tab:blue", lw=0.8, zorder=3, label="z_min (lowest of the candidates)")
    z_lb, label = runfiles.quality_reference(f)
    draw_lower_bound(ax, z_lb, label)
    if log_x:
        ax.set_xscale("log")
        ax.set_xlabel("iterations done (log scale)")
    else:
        ax.set_xlabel("iteration")
    ax.set_ylabel("z")
    k = int(f.attrs.get("candidates", 0))
    title = f"{n} iterations, {k} candidates each, {int(rejected.sum())} rejected"
    if rows < n:
        title += f" ({rows} rows kept under the size cap)"
    z_final = float(f.attrs.get("z_final", it["z_reference"].min() if n else np.nan))
    q = runfiles.ratio(z_final, z_lb)
    if q is not None:
        title += f"; final z = {q:.3f} {label}"
    ax.set_title(title)
    ax.legend(loc="upper right", fontsize=8)
    if log_x:
        ax.set_xlim(1, max(2, n))
    else:
        ax.set_xlim(0, max(1, n - 1))
    width, height = runfiles.render_size(f)
    for c, s in enumerate(chosen):
        iteration, instances = snaps[s]
        sub = fig.add_subplot(grid[1, c])
        draw_reference(sub, None if images is None else images[s], instances, width, height)
        sub.set_title(f"iteration {iteration}", fontsize=8)
        if iteration < n:
            ax.axvline(iteration + 1 if log_x else iteration, color="grey", lw=0.5, ls=":")
    fig.tight_layout()
    return fig


def resolve(path):
    """A run file, or the first finished run of a sweep index."""
    if runfiles.schema_of(path) == runfiles.SWEEP_SCHEMA:
        _, rows = runfiles.open_index(path, lower_bounds=False)
        ok = runfiles.done(rows)
        if not ok:
            raise runfiles.BadInput(f"{path}: no finished run in this sweep yet")
        return ok[0]["path"]
    return path


def figures(f, references=6, layer=None, name=None, x_axis="auto"):
    """[(layer name, figure)]: one for a flat run, one per layer of a layered run (or only `layer`,
    by name or index). `name` is the run as the user gave it, for messages."""
    groups = runfiles.layers(f)
    layered = runfiles.is_layered(f)
    if layer is not None:
        if not layered:
            raise runfiles.BadInput(f"{name or f.filename}: --layer {layer}: this run has no layers")
        groups = [(n, g) for k, (n, g) in enumerate(groups) if layer in (n, str(k))]
        if not groups:
            names = ", ".join(n for n, _ in runfiles.layers(f))
            raise runfiles.BadInput(f"{name or f.filename}: no layer '{layer}' (layers: {names})")
    if not groups:
        raise runfiles.BadInput(f"{name or f.filename}: a layered run none of whose layers began")
    out = []
    for n, g in groups:
        fig = figure(g, references, x_axis)
        if layered:
            fig.suptitle(f"layer {n}", fontsize=9)
        out.append((n, fig))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("-o", "--output", default="convergence.png")
    ap.add_argument("--references", type=int, default=6, help="reference solutions shown below the plot")
    ap.add_argument("--live", action="store_true", help="read a run that is still being written")
    ap.add_argument("--layer", help="of a layered run, only this layer (default: one plot per layer, "
                                    "OUTPUT's name + .LAYER)")
    ap.add_argument("--x-axis", choices=("auto", "linear", "log"), default="auto",
                    help="the iteration axis (auto: log where the descent fills under a tenth of a linear one)")
    a = ap.parse_args()
    with runfiles.open_run(resolve(a.run), live=a.live) as f:
        per_layer = runfiles.is_layered(f) and a.layer is None
        for name, fig in figures(f, a.references, a.layer, a.run, a.x_axis):
            out = a.output
            if per_layer:
                stem, ext = os.path.splitext(a.output)
                out = f"{stem}.{name}{ext or '.png'}"
            runfiles.save_figure(fig, out)
            plt.close(fig)
            print(f"convergence plot: {out}")


if __name__ == "__main__":
    runfiles.run_main(main)
