#!/usr/bin/python3
"""Writes the three notebooks (one per experiment) from the cells below, so their JSON is never
edited by hand. Each reads only HDF5: the sweep folders under $LIGHTPLAN_SWEEPS (default
../sweeps, as `lightplan sweep experiments/NAME.json` run from the repository writes them).

  /usr/bin/python3 notebooks/make_notebooks.py
"""
import os

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

SETUP = """import os, sys
sys.path.insert(0, os.path.abspath(os.path.join(os.getcwd(), "..", "analysis")))
import numpy as np
import runfiles, convergence, lambda_table, fidelity  # these pick Agg for scripts; inline again below
%matplotlib inline
SWEEPS = os.environ.get("LIGHTPLAN_SWEEPS", os.path.join("..", "sweeps"))"""

NOTEBOOKS = {
    "convergence.ipynb": [
        new_markdown_cell("# Convergence (the paper's Figure 5)\n\nRun `lightplan sweep experiments/convergence.json` "
                          "first. Per iteration: the lowest (blue) and highest (orange) z of the 12 candidates; red: "
                          "iterations whose best candidate was rejected; dashed: z_LB, the best z any binary render "
                          "reaches (run files that record `z_lower_bound`), with z / z_LB on the right axis. Below: "
                          "reference solutions."),
        new_code_cell(SETUP),
        new_code_cell(""
                      "info, rows = runfiles.open_index(os.path.join(SWEEPS, 'convergence', 'index.h5'))\n"
                      "run = runfiles.done(rows)[0]\n"
                      "f = runfiles.open_run(run['path'])\n"
                      "it = runfiles.iterations(f)\n"
                      "z_lb = runfiles.z_lower_bound(f)  # None for a file written before it was recorded\n"
                      "q = runfiles.ratio(float(f.attrs['z_final']), z_lb)\n"
                      "print(run['id'], 'iterations', len(it['z_min']), 'rejected', int((it['accepted'] == 0).sum()),\n"
                      "      'final z', f.attrs['z_final'], 'z_LB', z_lb, 'z/z_LB', 'n/a' if q is None else round(q, 3))"),
        new_code_cell("from IPython.display import display\n"
                      "for layer, fig in convergence.figures(f, references=6):\n"
                      "    display(fig)"),
        new_code_cell("# How quickly is the reference improving? Accepted steps per 100 iterations.\n"
                      "acc = it['accepted'].astype(float)\n"
                      "window = min(100, len(acc))\n"
                      "rate = np.convolve(acc, np.ones(window) / window, mode='valid')\n"
                      "import matplotlib.pyplot as plt\n"
                      "plt.figure(figsize=(8, 2.5)); plt.plot(rate); plt.ylabel('acceptance rate'); plt.xlabel('iteration')\n"
                      "f.close()"),
    ],
    "lambda_ablation.ipynb": [
        new_markdown_cell("# λ ablation\n\nRun `lightplan sweep experiments/lambda_ablation.json` first. Final z and "
                          "evaluations to the experiment's target z per grid point (mean over seeds), and z / z_LB "
                          "(z_LB: the best z any binary render reaches; n/a for runs that do not record it); invalid "
                          "combinations were skipped by the strategy's own validation."),
        new_code_cell(SETUP),
        new_code_cell(""
                      "index = os.path.join(SWEEPS, 'lambda_ablation', 'index.h5')\n"
                      "info, rows = runfiles.open_index(index)\n"
                      "entries = lambda_table.table(rows)\n"
                      "print(len(runfiles.done(rows)), 'of', len(rows), 'runs done;', len(info['skipped']), 'points skipped')\n"
                      "for e in sorted(entries, key=lambda e: e['z_mean'])[:10]:\n"
                      "    print(f\"{runfiles.short(e['point']):60s} z {e['z_mean']:.4f} ± {e['z_std']:.4f}  \"\n"
                      "          f\"z/z_LB {lambda_table.num(e['z_over_lb_mean'], '{:.3f}') or 'n/a'}  \"\n"
                      "          f\"to target {e['evals_mean']:.0f} ({e['reached']}/{e['seeds']})\")"),
        new_code_cell("by_z, by_evals = lambda_table.best(entries)\n"
                      "print('best final z:', runfiles.short(by_z['point']))\n"
                      "print('fewest evaluations to target:', runfiles.short(by_evals['point']))"),
        new_code_cell("import matplotlib.pyplot as plt\n"
                      "keys = list(entries[0]['point'])\n"
                      "pairs = lambda_table.pairs(info, keys)\n"
                      "fig, axes = plt.subplots(len(pairs), 2, figsize=(10, 4 * len(pairs)), squeeze=False)\n"
                      "for row, (kx, ky) in zip(axes, pairs):\n"
                      "    lambda_table.heatmap(row[0], entries, kx, ky, *lambda_table.quality(entries), '{:.3f}')\n"
                      "    lambda_table.heatmap(row[1], entries, kx, ky, 'evals_mean', 'evaluations to target', '{:.0f}')\n"
                      "fig.tight_layout()"),
    ],
    "animation_fidelity.ipynb": [
        new_markdown_cell("# Animation fidelity\n\nRun `lightplan sweep experiments/animation_fidelity.json` first. "
                          "z of every frame against the static pattern's z, per movement range and β."),
        new_code_cell(SETUP),
        new_code_cell(""
                      "info, rows = runfiles.open_index(os.path.join(SWEEPS, 'animation_fidelity', 'index.h5'))\n"
                      "settings = fidelity.settings(rows)\n"
                      "for e in settings:\n"
                      "    print(f\"{runfiles.short(e['point']):40s} static {e['z_static']:.4f} mean {e['mean']:.4f} \"\n"
                      "          f\"worst {e['worst']:.4f} (frame {e['worst_frame']})\")"),
        new_code_cell("import matplotlib.pyplot as plt\n"
                      "fig, ax = plt.subplots(figsize=(10, 4))\n"
                      "for e in settings:\n"
                      "    ax.plot(e['z'], lw=1, label=runfiles.short(e['point']))\n"
                      "ax.axhline(settings[0]['z_static'], color='k', ls='--', label='static')\n"
                      "ax.set_xlabel('frame'); ax.set_ylabel('z'); ax.legend(fontsize=7)"),
    ],
}


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    for name, cells in NOTEBOOKS.items():
        for i, cell in enumerate(cells):
            cell["id"] = f"cell-{i}"  # nbformat draws random ids: fixed ones keep the diffs to what changed
        nb = new_notebook(cells=cells, metadata={"kernelspec": {"name": "python3", "display_name": "Python 3",
                                                                "language": "python"}})
        nbformat.write(nb, os.path.join(here, name))
        print(os.path.join(here, name))


if __name__ == "__main__":
    main()
