#!/usr/bin/python3
"""cell_heuristic's λ points ranked over the whole run, not at one wall-time budget (issue 26):
from the sweeps of experiments/lambda_whole_run_*.json (one index per objective), z / z_ref read
off each run's /iterations rows at fixed iteration counts, from the paper's 300 iterations up
to the experiment's budget (what an idle 2-core run does in about 5 s). z_ref is the run file's
quality_reference: z_LB under mean_abs, density's halftone z_ht under density.

  /usr/bin/python3 analysis/lambda_whole_run.py INDEX.h5 [INDEX.h5 ...] [-o OUTDIR]

Writes OUTDIR/lambda_whole_run.md (the ranking per objective and over both, and the paper's
claim: each λ point against random_search at 300 iterations, per guide), lambda_whole_run.csv
(every run x budget) and lambda_whole_run.png (z / z_ref against evaluations, mean over seeds).
Points are ranked by the geometric mean over guides and budgets of z / z_ref (mean over seeds):
ratios of different drawings differ in scale, a binary guide's z_LB being small.
"""
import argparse
import math
import os
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import runfiles  # noqa: E402

PAPER_ITERATIONS = 300
BUDGET_STEPS = 3  # budgets: 300 iterations x (top / 300)^(j / 3), j = 0 .. 3, log-spaced up to the experiment's


def strategy_label(block):
    if block.get("type") != "cell_heuristic":
        return block.get("type", "?")
    return "λ " + "/".join(f"{block[k]:g}" for k in ("lambda_cre", "lambda_inc", "lambda_rec", "lambda_del"))


def z_at(evaluations, z_reference, budget):
    """The reference's z after the last iteration within `budget` evaluations."""
    last = int(np.searchsorted(evaluations, budget, side="right")) - 1
    if last < 0:
        raise runfiles.BadInput(f"no iteration within {budget} evaluations")
    return float(z_reference[last])


def read_sweep(index):
    """(objective, budgets in evaluations, {(guide, strategy): {budget: [z / z_ref per seed]}})."""
    info, rows = runfiles.open_index(index)
    exp = info["experiment"]
    top = int(exp.get("budget", {}).get("max_iterations", 0))
    if top <= 0:
        raise runfiles.BadInput(f"{index}: the experiment's budget has no max_iterations (this script reads iteration counts)")
    objective = exp.get("base", {}).get("objective", {}).get("type", "?")
    done = runfiles.done(rows)
    if not done:
        raise runfiles.BadInput(f"{index}: no finished run in this sweep yet")
    k = None
    cells = OrderedDict()
    for r in done:
        with runfiles.open_run(r["path"]) as f:
            it = runfiles.iterations(f)
            ref, _ = runfiles.quality_reference(f)
            k = k or int(f.attrs["candidates"])
        ev, zr = np.asarray(it["evaluations"]), np.asarray(it["z_reference"])
        budgets = [1 + k * round(PAPER_ITERATIONS * (top / PAPER_ITERATIONS) ** (j / BUDGET_STEPS)) for j in range(BUDGET_STEPS + 1)]
        guide = os.path.splitext(os.path.basename(str(r["point"]["guide"])))[0]
        per = cells.setdefault((guide, strategy_label(r["point"]["strategy"])), OrderedDict())
        for b in budgets:
            per.setdefault(b, []).append(runfiles.ratio(z_at(ev, zr, b), ref))
    return objective, budgets, cells


def geometric_mean(values):
    return float(np.exp(np.mean(np.log(values))))


def ranking(cells, budgets):
    """[(strategy, score, {guide: mean ratio at the top budget})], best first; strategies lacking
    a guide or a ratio are left out."""
    guides = sorted({g for g, _ in cells})
    out = []
    for s in OrderedDict.fromkeys(s for _, s in cells):
        try:
            means = [np.mean(cells[(g, s)][b]) for g in guides for b in budgets]
        except (KeyError, TypeError):
            continue
        out.append((s, geometric_mean(means), {g: float(np.mean(cells[(g, s)][budgets[-1]])) for g in guides}))
    return guides, sorted(out, key=lambda e: e[1])


def claim_rows(cells, budget):
    """Per guide and λ point: mean and range of z / z_ref at `budget` against random_search's."""
    out = []
    for (g, s), per in cells.items():
        if s == "random_search" or (g, "random_search") not in cells:
            continue
        mine, theirs = per[budget], cells[(g, "random_search")][budget]
        out.append((g, s, float(np.mean(mine)), min(mine), max(mine), float(np.mean(theirs)), min(theirs), max(theirs)))
    return out


def markdown(sweeps):
    md = ["# cell_heuristic's λ over the whole run", ""]
    overall = {}
    for objective, budgets, cells in sweeps:
        guides, ranked = ranking(cells, budgets)
        md += [f"## {objective}: geometric mean of z / z_ref over {len(guides)} guides and the budgets "
               + ", ".join(f"{b:,}" for b in budgets) + " evaluations", "",
               "| strategy | score | " + " | ".join(f"{g} (top budget)" for g in guides) + " |",
               "|---|---:|" + "---:|" * len(guides)]
        for s, score, top in ranked:
            md.append(f"| {s} | {score:.4f} | " + " | ".join(f"{top[g]:.4f}" for g in guides) + " |")
            overall.setdefault(s, []).append(score)
        paper = budgets[0]
        md += ["", f"### {objective}: the paper's claim at {PAPER_ITERATIONS} iterations ({paper:,} evaluations), "
               "z / z_ref mean (min–max over seeds)", "",
               "| guide | λ point | cell_heuristic | random_search | beats random? |", "|---|---|---:|---:|---|"]
        for g, s, m, lo, hi, rm, rlo, rhi in sorted(claim_rows(cells, paper)):
            md.append(f"| {g} | {s} | {m:.4f} ({lo:.4f}–{hi:.4f}) | {rm:.4f} ({rlo:.4f}–{rhi:.4f}) | "
                      + ("yes" if hi < rlo else "no" if lo > rhi else ("mean better" if m < rm else "mean worse")) + " |")
        md.append("")
    both = sorted(((s, geometric_mean(v)) for s, v in overall.items() if len(v) == len(sweeps)), key=lambda e: e[1])
    md += ["## Over both objectives (geometric mean of the scores above)", "", "| strategy | score |", "|---|---:|"]
    md += [f"| {s} | {v:.4f} |" for s, v in both]
    return "\n".join(md) + "\n", both


def figure(sweeps, path):
    guides = sorted({g for _, _, cells in sweeps for g, _ in cells})
    labels = sorted({s for _, _, cells in sweeps for _, s in cells if s != "random_search"})
    colour = {s: plt.cm.tab10(i) for i, s in enumerate(labels)} | {"random_search": "black"}  # one per strategy, every panel
    fig, axes = plt.subplots(len(sweeps), len(guides), figsize=(3.2 * len(guides), 3.0 * len(sweeps)), squeeze=False)
    for row, (objective, budgets, cells) in zip(axes, sweeps):
        for ax, g in zip(row, guides):
            for (cg, s), per in cells.items():
                if cg != g:
                    continue
                ys = [np.mean(per[b]) for b in budgets]
                ax.plot(budgets, ys, "o-" if s != "random_search" else "s--", color=colour[s], ms=3, lw=1, label=s)
            ax.set_xscale("log")
            ax.axvline(budgets[0], color="grey", lw=0.5)
            ax.set_title(f"{g}, {objective}", fontsize=9)
            ax.set_xlabel("evaluations", fontsize=8)
            ax.tick_params(labelsize=7)
        row[0].set_ylabel("z / z_ref (mean over seeds)", fontsize=8)
    for row in axes:
        row[-1].legend(fontsize=6)
    fig.tight_layout()
    runfiles.save_figure(fig, path)
    plt.close(fig)


def write_csv(sweeps, path):
    rows = []
    for objective, budgets, cells in sweeps:
        for (g, s), per in cells.items():
            for b in budgets:
                rows += [[objective, g, s, b, i + 1, f"{v:.6f}"] for i, v in enumerate(per[b])]
    runfiles.write_csv_atomic(path, ["objective", "guide", "strategy", "evaluations", "seed_index", "z_over_ref"], rows)


def write(indexes, outdir):
    """The table, the CSV and the figure of these sweeps into outdir; returns the ranking over
    every objective given."""
    sweeps = [read_sweep(i) for i in indexes]
    body, both = markdown(sweeps)
    runfiles.write_text_atomic(os.path.join(outdir, "lambda_whole_run.md"), body)
    write_csv(sweeps, os.path.join(outdir, "lambda_whole_run.csv"))
    figure(sweeps, os.path.join(outdir, "lambda_whole_run.png"))
    return both


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("index", nargs="+")
    ap.add_argument("-o", "--outdir")
    a = ap.parse_args()
    outdir = a.outdir or os.path.dirname(os.path.abspath(a.index[0]))
    both = write(a.index, outdir)
    print(f"best over every objective: {both[0][0]} (score {both[0][1]:.4f})" if both else "no point on every objective")
    print(f"table: {os.path.join(outdir, 'lambda_whole_run.md')}; figure: {os.path.join(outdir, 'lambda_whole_run.png')}")


if __name__ == "__main__":
    runfiles.run_main(main)
