#!/usr/bin/python3
"""The same drawing under different objectives (docs/objectives.md): one column per optimize run,
the guide first. Top row: the guide and each run's binary render (OUT.png beside OUT.h5), titled
with its objective, final z and z / z_LB where the objective has a lower bound. Bottom row: the
same images blurred by the density runs' sigma (the first one's), which is what density compares:
under mean_abs a grey below 0.5 is left dark, under density it is dithered to a matching density.

  /usr/bin/python3 analysis/objectives_figure.py RUN.h5 [RUN.h5 ...] [-o objectives.png]

The guide is read from the first run's guide_path and resampled to its render size.
"""
import argparse
import json
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image  # noqa: E402

import runfiles  # noqa: E402


def gaussian_blur(img, sigma):
    """Separable Gaussian, zero outside (as density's): for display, in floating point."""
    r = max(1, math.ceil(3 * sigma))
    k = np.exp(-0.5 * (np.arange(-r, r + 1) / sigma) ** 2)
    k /= k.sum()
    rows = np.apply_along_axis(lambda v: np.convolve(v, k, mode="same"), 1, img)
    return np.apply_along_axis(lambda v: np.convolve(v, k, mode="same"), 0, rows)


def grey(path, size=None):
    """An image file as grey values in [0, 1], resampled to size (width, height) if given."""
    try:
        img = Image.open(path).convert("L")
    except OSError as e:
        raise runfiles.BadInput(f"{path}: cannot read the image ({e})") from None
    if size is not None:
        img = img.resize(size, Image.BILINEAR)
    return np.asarray(img, dtype=np.float64) / 255.0


def read_run(path):
    with runfiles.open_run(path) as f:
        if runfiles.is_layered(f):
            raise runfiles.BadInput(f"{path}: a layered run; give one run file per objective")
        s = runfiles.summary(f)
        objective = runfiles.text(f.attrs.get("objective", "mean_abs"))
        width, height = runfiles.render_size(f)
    render = os.path.splitext(path)[0] + ".png"
    if not os.path.isfile(render):
        raise runfiles.BadInput(f"{path}: no render beside it ({render})")
    # The config as given: without a sigma, the default of the version that wrote it (3 since
    # density became the default objective; 2 before).
    sigma = (s["config"].get("objective") or {}).get("sigma", 3.0) if objective == "density" else None
    return {"path": path, "objective": objective, "sigma": sigma, "z": s["z_final"], "z_lb": s["reference"], "z_lb_label": s["reference_label"],
            "instances": s["instances"], "guide": s["guide_path"], "size": (width, height), "render": grey(render)}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("-o", "--output", default="objectives.png")
    a = ap.parse_args()
    runs = [read_run(p) for p in a.runs]
    first = runs[0]
    guide = grey(first["guide"], first["size"])
    sigma = next((r["sigma"] for r in runs if r["sigma"]), 3.0)
    columns = [("guide", guide)] + [(title(r), r["render"]) for r in runs]
    fig, axes = plt.subplots(2, len(columns), figsize=(3.2 * len(columns), 5.2), squeeze=False)
    for k, (name, img) in enumerate(columns):
        axes[0][k].imshow(img, cmap="gray", vmin=0, vmax=1, interpolation="nearest")
        axes[0][k].set_title(name, fontsize=8)
        axes[1][k].imshow(gaussian_blur(img, sigma), cmap="gray", vmin=0, vmax=1)
        axes[1][k].set_title(f"blurred, sigma {sigma:g} px", fontsize=8)
        for ax in (axes[0][k], axes[1][k]):
            ax.set_xticks([])
            ax.set_yticks([])
    fig.tight_layout()
    runfiles.save_figure(fig, a.output)
    plt.close(fig)
    print(f"figure: {a.output}")


def title(r):
    name = r["objective"] + (f" (sigma {r['sigma']:g})" if r["sigma"] else "")
    q = runfiles.ratio(r["z"], r["z_lb"])
    return f"{name}: z = {r['z']:.4f}" + (f" ({q:.2f} {r['z_lb_label']})" if q else "") + f", {r['instances']} instances"


if __name__ == "__main__":
    runfiles.run_main(main)
