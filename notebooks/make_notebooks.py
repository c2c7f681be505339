#!/usr/bin/python3
"""Writes the notebooks from the cells below, so their JSON is never edited by hand. The three
experiment notebooks read only HDF5: the sweep folders under $LIGHTPLAN_SWEEPS (default
../sweeps, as `lightplan sweep experiments/NAME.json` run from the repository writes them).
python_strategy.ipynb drives the `lightplan` Python module (docs/python.md) from
$LIGHTPLAN_PYTHON (default ../build/release/python).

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

PY_SETUP = """import os, sys, tempfile
sys.path.insert(0, os.path.abspath(os.environ.get("LIGHTPLAN_PYTHON", os.path.join("..", "build", "release", "python"))))
sys.path.insert(0, os.path.abspath(os.path.join(os.getcwd(), "..", "analysis")))
import numpy as np
import lightplan as lp
import runfiles
import matplotlib.pyplot as plt
%matplotlib inline
GUIDE = os.path.abspath(os.path.join("..", "experiments", "assets", "strokes.png"))
SHAPES = ["builtin:triangle", "builtin:square", "builtin:circle"]
OUT = tempfile.mkdtemp()
# A small, quick problem: 128x96 pixels, every strategy gets the same number of evaluations.
BASE = {"size": [128, 96], "seed": 3, "threads": 2, "track": {"preview": False},
        "stop": {"max_evaluations": 30000, "max_seconds": 0}}"""

PY_STRATEGY = """class Jitter:
    \"\"\"One-instance moves: move, resize or turn one instance, add one or drop one. Each iteration's
    candidates come from (seed, iteration) alone, so the run is the same at any thread count.\"\"\"
    name = "py_jitter"
    candidates = 64
    options = {"sigma": 3.0, "scale": [4.0, 16.0]}

    def begin(self, info):
        self.seed, self.w, self.h = info["seed"], info["width"], info["height"]
        self.shapes = len(info["shapes"])

    def prepare(self, reference, z):
        self.instances = reference.instances      # a view of this reference (read only below)

    def propose(self, reference, iteration, count):
        rng = np.random.default_rng([self.seed, iteration])
        n = len(self.instances)
        op = rng.choice(3, count, p=[0.7, 0.1, 0.2]) if n else np.full(count, 2)   # replace, remove, add
        index = rng.integers(0, max(n, 1), count)
        rows = np.zeros(count, lp.instance_dtype)
        if n:
            rows[:] = self.instances[index]
        sigma = self.options["sigma"]
        rows["x"] += rng.normal(0, sigma, count); rows["y"] += rng.normal(0, sigma, count)
        rows["rotation"][:, 2] += rng.normal(0, 10, count)
        rows["scale"] = np.clip(rows["scale"] * np.exp(rng.normal(0, 0.1, count)), *self.options["scale"])
        new = op == 2                               # additions: anywhere, any shape
        rows["x"][new] = rng.uniform(0, self.w, new.sum()); rows["y"][new] = rng.uniform(0, self.h, new.sum())
        rows["scale"][new] = rng.uniform(*self.options["scale"], new.sum())
        rows["shape"][new] = rng.integers(0, self.shapes, new.sum())
        rows["color"] = 1
        return lp.ChangeBatch(index, rows, op)"""

NOTEBOOKS = {
    "python_strategy.ipynb": [
        new_markdown_cell("# A strategy in Python\n\nThe `lightplan` module (docs/python.md) runs a search method "
                          "written here in the same C++ loop the built-in strategies use: Python proposes each "
                          "iteration's candidates as one batch of change sets, C++ scores them in parallel and "
                          "accepts the best. Below, a one-instance random search in 40 lines, against the C++ "
                          "strategies on the bundled strokes guide at an equal number of evaluations; every run "
                          "writes the CLI's HDF5 run file, read back with analysis/runfiles.py."),
        new_code_cell(PY_SETUP),
        new_code_cell(PY_STRATEGY),
        new_code_cell("runs = {}\n"
                      "for name in ['py_jitter', 'local_search', 'random_search', 'cell_heuristic']:\n"
                      "    path = os.path.join(OUT, name + '.h5')\n"
                      "    if name == 'py_jitter':\n"
                      "        r = lp.optimize(BASE, guide=GUIDE, shapes=SHAPES, strategy=Jitter(), run_file=path)\n"
                      "    else:\n"
                      "        r = lp.optimize(dict(BASE, strategy={'type': name}), guide=GUIDE, shapes=SHAPES, run_file=path)\n"
                      "    runs[name] = (r, path)\n"
                      "z_lb = lp.objective('mean_abs', lp.load_guide(GUIDE, size=(128, 96)), SHAPES).lower_bound\n"
                      "for name, (r, path) in runs.items():\n"
                      "    print(f'{name:15s} z {r.z_final:.4f}  z/z_LB {r.z_final / z_lb:.3f}  {r.evaluations} evaluations  '\n"
                      "          f'{r.instances} instances  {r.wall_s:.1f} s')"),
        new_code_cell("fig, ax = plt.subplots(figsize=(8, 3.5))\n"
                      "for name, (r, path) in runs.items():\n"
                      "    with runfiles.open_run(path) as f:\n"
                      "        s = runfiles.summary(f)\n"
                      "    ax.plot(s['evaluations'], s['z_reference'] / z_lb, label=f\"{name} ({s['strategy']})\")\n"
                      "ax.set_xlabel('evaluations'); ax.set_ylabel('z / z_LB'); ax.set_yscale('log'); ax.legend()"),
        new_code_cell("fig, axes = plt.subplots(1, len(runs) + 1, figsize=(3 * (len(runs) + 1), 2.4))\n"
                      "axes[0].imshow(lp.load_guide(GUIDE, size=(128, 96)), cmap='gray'); axes[0].set_title('guide')\n"
                      "for ax, (name, (r, path)) in zip(axes[1:], runs.items()):\n"
                      "    ax.imshow(lp.render(r.pattern), cmap='gray'); ax.set_title(name)\n"
                      "for ax in axes:\n"
                      "    ax.axis('off')"),
        new_code_cell("# Same seed, same run, whatever the thread count: the Python strategy is as deterministic as the C++ ones.\n"
                      "a = lp.optimize(dict(BASE, threads=1), guide=GUIDE, shapes=SHAPES, strategy=Jitter())\n"
                      "b = lp.optimize(dict(BASE, threads=2), guide=GUIDE, shapes=SHAPES, strategy=Jitter())\n"
                      "assert a.pattern == b.pattern and a.z_final == b.z_final\n"
                      "print('1 and 2 threads: identical patterns, z', a.z_final)"),
    ],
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
