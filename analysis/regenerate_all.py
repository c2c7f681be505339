#!/usr/bin/python3
"""Redoes every figure and table from existing HDF5 files, no run started.

  /usr/bin/python3 analysis/regenerate_all.py [SWEEPS_DIR] [-o FIGURES_DIR]

SWEEPS_DIR (default ./sweeps) holds one folder per experiment, each with its index.h5, as
`lightplan sweep` writes them. The kind of each is read from the index; the convergence plot is
drawn for every optimize sweep with one run, the whole-run λ table for
experiments/lambda_whole_run_*.json, the λ table for the others, the fidelity plot for
animate sweeps. Prints what it wrote and how long it took.
"""
import argparse
import os
import sys
import time

import runfiles

import convergence  # noqa: E402
import fidelity  # noqa: E402
import lambda_table  # noqa: E402
import lambda_whole_run  # noqa: E402


def regenerate(sweeps, figures):
    written = []
    for name in sorted(os.listdir(sweeps)):
        index = os.path.join(sweeps, name, "index.h5")
        if not os.path.isfile(index):
            continue
        info, rows = runfiles.open_index(index, lower_bounds=False)
        out = os.path.join(figures, name)
        if info["kind"] == "animate":
            fidelity.write(index, out)
            written.append(os.path.join(out, "fidelity.png"))
        elif len(rows) == 1 or info["name"] == "convergence":
            ok = runfiles.done(rows)
            if not ok:
                print(f"{name}: no finished run, skipped", file=sys.stderr)
                continue
            refs = int(info["experiment"].get("analysis", {}).get("references", 6))
            with runfiles.open_run(ok[0]["path"]) as f:
                for layer, fig in convergence.figures(f, refs):
                    path = os.path.join(out, f"convergence.{layer}.png" if layer else "convergence.png")
                    runfiles.save_figure(fig, path)
                    convergence.plt.close(fig)
                    written.append(path)
        elif info["name"].startswith("lambda_whole_run"):  # a grid of strategy blocks, read by budget
            lambda_whole_run.write([index], out)
            written += [os.path.join(out, f"lambda_whole_run.{e}") for e in ("md", "csv", "png")]
        else:
            lambda_table.write(index, out)
            written += [os.path.join(out, "lambda_table.md"), os.path.join(out, "lambda_heatmaps.png")]
    return written


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("sweeps", nargs="?", default="sweeps")
    ap.add_argument("-o", "--figures", default="figures")
    a = ap.parse_args()
    if not os.path.isdir(a.sweeps):
        raise runfiles.BadInput(f"{a.sweeps}: no such folder of sweeps")
    t0 = time.monotonic()
    written = regenerate(a.sweeps, a.figures)
    for w in written:
        print(w)
    print(f"regenerated {len(written)} outputs in {time.monotonic() - t0:.1f} s")


if __name__ == "__main__":
    runfiles.run_main(main)
