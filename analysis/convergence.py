#!/usr/bin/python3
"""The paper's Figure 5 from one optimize run file (or the first finished run of a sweep index):
per iteration the lowest (blue) and highest (orange) z of its candidates, rejected iterations'
z_min in red ('Reject'), and below it a row of reference solutions from chosen iterations.

  /usr/bin/python3 analysis/convergence.py RUN.h5|INDEX.h5 [-o convergence.png] [--references 6] [--live]

The references are the recorder's preview images (/references/images) when the run file has
them, else the snapshots' instances drawn as discs of their scale.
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


def figure(f, references=6):
    it = runfiles.iterations(f)
    n = len(it["z_min"])
    x = np.arange(n)
    rejected = it["accepted"] == 0
    snaps, images = runfiles.references(f)
    chosen = pick(len(snaps), references)
    cols = max(1, len(chosen))
    fig = plt.figure(figsize=(max(8, 1.6 * cols), 6.2))
    grid = fig.add_gridspec(2, cols, height_ratios=[2.2, 1])
    ax = fig.add_subplot(grid[0, :])
    ax.plot(x, it["z_max"], color="tab:orange", lw=0.8, label="z_max (highest of the candidates)")
    ax.scatter(x[rejected], it["z_min"][rejected], color="red", s=3 if n > 500 else 8, zorder=4, lw=0,
               label="Reject: z_min of an iteration that kept its reference")
    ax.plot(x, it["z_min"], color="tab:blue", lw=0.8, zorder=3, label="z_min (lowest of the candidates)")
    ax.set_xlabel("iteration")
    ax.set_ylabel("z")
    k = int(f.attrs.get("candidates", 0))
    ax.set_title(f"{n} iterations, {k} candidates each, {int(rejected.sum())} rejected")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_xlim(0, max(1, n - 1))
    width, height = int(f["pattern"].attrs["width"]), int(f["pattern"].attrs["height"])
    for c, s in enumerate(chosen):
        iteration, instances = snaps[s]
        sub = fig.add_subplot(grid[1, c])
        draw_reference(sub, None if images is None else images[s], instances, width, height)
        sub.set_title(f"iteration {iteration}", fontsize=8)
        if iteration < n:
            ax.axvline(iteration, color="grey", lw=0.5, ls=":")
    fig.tight_layout()
    return fig


def resolve(path, live):
    """A run file, or the first finished run of a sweep index."""
    with runfiles._open(path) as f:
        schema = runfiles.text(f.attrs.get("schema", ""))
    if schema == runfiles.SWEEP_SCHEMA:
        _, rows = runfiles.open_index(path)
        ok = runfiles.done(rows)
        if not ok:
            raise runfiles.BadInput(f"{path}: no finished run in this sweep yet")
        return ok[0]["path"]
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("-o", "--output", default="convergence.png")
    ap.add_argument("--references", type=int, default=6, help="reference solutions shown below the plot")
    ap.add_argument("--live", action="store_true", help="read a run that is still being written")
    ap.add_argument("--layer", help="of a layered run, only this layer (default: one plot per layer, "
                                    "OUTPUT's name + .LAYER)")
    a = ap.parse_args()
    with runfiles.open_run(resolve(a.run, a.live), live=a.live) as f:
        groups = runfiles.layers(f)
        layered = groups[0][0] != ""
        if a.layer is not None:
            if not layered:
                raise runfiles.BadInput(f"{a.run}: --layer {a.layer}: this run has no layers")
            groups = [(n, g) for k, (n, g) in enumerate(groups) if a.layer in (n, str(k))]
            if not groups:
                names = ", ".join(n for n, _ in runfiles.layers(f))
                raise runfiles.BadInput(f"{a.run}: no layer '{a.layer}' (layers: {names})")
        for name, g in groups:
            out = a.output
            if layered and a.layer is None:
                stem, ext = os.path.splitext(a.output)
                out = f"{stem}.{name}{ext or '.png'}"
            fig = figure(g, a.references)
            if layered:
                fig.suptitle(f"layer {name}", fontsize=9)
            runfiles.save_figure(fig, out)
            plt.close(fig)
            print(f"convergence plot: {out}")


if __name__ == "__main__":
    runfiles.run_main(main)
