#!/usr/bin/python3
"""The λ ablation's results from a sweep's index.h5: a table per grid point (mean over seeds of
the final z, of z / z_LB and of the evaluations needed to reach the experiment's target_z),
heatmaps of quality and speed over pairs of parameters, and the best settings named. z_LB is a
run's z_lower_bound (the best z any binary render reaches: the index's column, else the run
file's attribute); the z / z_LB columns are blank for a point with a run that lacks it, and the
quality heatmap then shows z.

  /usr/bin/python3 analysis/lambda_table.py INDEX.h5 [-o OUTDIR]

Writes OUTDIR/lambda_table.csv, lambda_table.md, lambda_heatmaps.png (default OUTDIR: the
index's folder). A run that never reached target_z counts as not reaching it (shown as n/a and
ranked last); the skipped invalid points are listed in the Markdown.

With "guide" on the grid (one experiment over several drawings), the Markdown adds a table over
every guide: each λ point's z / z_LB per guide (mean over seeds), their geometric mean and the
worst, ranked by the geometric mean (a ratio's scale differs between drawings: a binary guide's
z_LB is small, so its ratios are large and an arithmetic mean would be that guide's alone), and
names the settings best over every guide (what a default must be); the heatmaps then show that
geometric mean, since the best over guides of z / z_LB would mix drawings.
"""
import math
import os
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import runfiles  # noqa: E402


def table(rows):
    """One entry per grid point, in plan order: values, seeds, mean/std z, mean evaluations to target."""
    points = OrderedDict()
    for r in runfiles.done(rows):
        key = tuple(sorted(r["point"].items()))
        points.setdefault(key, []).append(r)
    out = []
    for key, runs in points.items():
        z = np.array([r["z_final"] for r in runs])
        q = runfiles.spread([runfiles.ratio(r["z_final"], runfiles.reference_of(r)[0]) for r in runs])
        reached = [r["evaluations_to_target"] for r in runs if r["evaluations_to_target"] >= 0]
        out.append({
            "point": dict(key), "seeds": len(runs), "z_mean": float(z.mean()), "z_std": float(z.std()),
            "z_over_lb_mean": q[0] if q else math.nan, "z_over_lb_std": q[3] if q else math.nan,
            "reached": len(reached), "evals_mean": float(np.mean(reached)) if reached else math.nan,
            "evaluations": float(np.mean([r["evaluations"] for r in runs])),
        })
    return out


def across_guides(entries):
    """One entry per point of the grid without its guide axis, for the points run on every guide:
    z / z_LB per guide (mean over seeds), their geometric mean ("z_over_lb_mean", so heatmap()
    reads it) and the worst guide's."""
    guides = sorted({e["point"]["guide"] for e in entries})
    groups = OrderedDict()
    for e in entries:
        rest = tuple((k, v) for k, v in e["point"].items() if k != "guide")
        groups.setdefault(rest, {})[e["point"]["guide"]] = e["z_over_lb_mean"]
    out = []
    for rest, per in groups.items():
        if len(per) < len(guides) or any(math.isnan(v) for v in per.values()):
            continue
        q = [per[g] for g in guides]
        out.append({"point": dict(rest), "per_guide": q, "z_over_lb_mean": float(np.exp(np.mean(np.log(q)))), "worst": float(max(q)),
                    "evals_mean": math.nan})
    return guides, sorted(out, key=lambda e: e["z_over_lb_mean"])


def best(entries):
    by_z = min(entries, key=lambda e: e["z_mean"])
    # Fastest to target among the points where every seed got there; else where most did.
    by_evals = min(entries, key=lambda e: (-(e["reached"] / e["seeds"]), e["evals_mean"] if e["reached"] else math.inf))
    return by_z, by_evals


def quality(entries):
    """(entry key, title) of the quality heatmap: z / z_LB when every point has it, else z."""
    if all(not math.isnan(e["z_over_lb_mean"]) for e in entries):
        return "z_over_lb_mean", "final z / z_LB (best over the other λ)"
    return "z_mean", "final z (best over the other λ)"


def num(v, fmt):
    return "" if math.isnan(v) else fmt.format(v)


def heatmap(ax, entries, kx, ky, value, title, fmt):
    xs = sorted({e["point"][kx] for e in entries})
    ys = sorted({e["point"][ky] for e in entries})
    grid = np.full((len(ys), len(xs)), np.nan)
    for j, y in enumerate(ys):
        for i, x in enumerate(xs):
            v = [e[value] for e in entries if e["point"][kx] == x and e["point"][ky] == y and not math.isnan(e[value])]
            if v:
                grid[j, i] = min(v)  # the best over the other parameters
    im = ax.imshow(grid, origin="lower", cmap="viridis_r", aspect="auto")
    ax.set_xticks(range(len(xs)), [str(x) for x in xs])
    ax.set_yticks(range(len(ys)), [str(y) for y in ys])
    ax.set_xlabel(kx.split(".")[-1])
    ax.set_ylabel(ky.split(".")[-1])
    ax.set_title(title, fontsize=9)
    for j in range(len(ys)):
        for i in range(len(xs)):
            ax.text(i, j, "skipped" if math.isnan(grid[j, i]) else fmt.format(grid[j, i]), ha="center", va="center",
                    fontsize=7, color="white" if not math.isnan(grid[j, i]) else "grey")
    plt.colorbar(im, ax=ax, fraction=0.046)


def pairs(info, keys):
    wanted = info["experiment"].get("analysis", {}).get("heatmaps")
    if wanted:
        return [tuple(p) for p in wanted if all(k in keys for k in p)]
    return [(keys[i], keys[i + 1]) for i in range(0, len(keys) - 1, 2)] or [(keys[0], keys[0])]


def write(index, outdir):
    info, rows = runfiles.open_index(index)
    entries = table(rows)
    if not entries:
        raise runfiles.BadInput(f"{index}: no finished run in this sweep yet")
    keys = list(entries[0]["point"].keys())
    target = float(info.get("target_z", 0.0))
    header = keys + ["seeds", "z_final_mean", "z_final_std", "z_over_lb_mean", "z_over_lb_std", "reached_target",
                     "evaluations_to_target_mean"]
    runfiles.write_csv_atomic(os.path.join(outdir, "lambda_table.csv"), header, [
        [e["point"][k] for k in keys] + [e["seeds"], f"{e['z_mean']:.6f}", f"{e['z_std']:.6f}",
                                         num(e["z_over_lb_mean"], "{:.6f}"), num(e["z_over_lb_std"], "{:.6f}"),
                                         e["reached"], num(e["evals_mean"], "{:.0f}")] for e in entries])

    by_z, by_evals = best(entries)
    short = [k.split(".")[-1] for k in keys]
    label = runfiles.reference_label(runfiles.done(rows))  # z_LB, or density's z_ht
    bounds = {runfiles.reference_of(r)[0] for r in runfiles.done(rows)}
    one = len(bounds) == 1 and None not in bounds
    what = "the best z any binary render reaches" if label == "z_LB" else "the reference z is read against"
    z_lb = f" {label} = {bounds.pop():.4f} ({what})." if one else ""
    md = [f"# λ ablation: {info['name']}", "",
          f"{len(runfiles.done(rows))} of {len(rows)} runs done; target z = {target:g}.{z_lb}", "",
          f"**Best final z:** {runfiles.short(by_z['point'])} (z = {by_z['z_mean']:.4f} ± {by_z['z_std']:.4f}"
          + ("" if math.isnan(by_z["z_over_lb_mean"]) else f", {by_z['z_over_lb_mean']:.3f} {label}") + ")", ""]
    if target > 0:
        md += [f"**Fewest evaluations to z ≤ {target:g}:** {runfiles.short(by_evals['point'])} "
               f"({by_evals['evals_mean']:.0f} evaluations, {by_evals['reached']}/{by_evals['seeds']} seeds reached it)", ""]
    else:
        by_evals = None  # no target_z in the experiment
    md += ["| " + " | ".join(short) + f" | seeds | final z | z / {label} | evaluations to target |",
          "|" + "---|" * (len(short) + 4)]
    for e in entries:
        ev = "n/a" if math.isnan(e["evals_mean"]) else f"{e['evals_mean']:.0f} ({e['reached']}/{e['seeds']})"
        q = "" if math.isnan(e["z_over_lb_mean"]) else f"{e['z_over_lb_mean']:.3f} ± {e['z_over_lb_std']:.3f}"
        md.append("| " + " | ".join(str(e["point"][k]) for k in keys) +
                  f" | {e['seeds']} | {e['z_mean']:.4f} ± {e['z_std']:.4f} | {q} | {ev} |")
    over = None
    if "guide" in keys:
        guides, over = across_guides(entries)
        names = [os.path.splitext(os.path.basename(str(g)))[0] for g in guides]
        rest = [k for k in keys if k != "guide"]
        md += ["", "## Over every guide", ""]
        if over:
            top = over[0]
            md += [f"**Best over every guide (lowest geometric mean of z / z_LB):** {runfiles.short(top['point'])} "
                   f"(geometric mean {top['z_over_lb_mean']:.3f}, worst {top['worst']:.3f})", "",
                   "| " + " | ".join(k.split(".")[-1] for k in rest) + " | " + " | ".join(names) + " | geometric mean | worst |",
                   "|" + "---|" * (len(rest) + len(names) + 2)]
            for e in over:
                md.append("| " + " | ".join(str(e["point"][k]) for k in rest) + " | " +
                          " | ".join(f"{v:.3f}" for v in e["per_guide"]) + f" | {e['z_over_lb_mean']:.3f} | {e['worst']:.3f} |")
        else:
            md.append("No point has z / z_LB on every guide yet.")
    if info["skipped"]:
        md += ["", f"Skipped {len(info['skipped'])} invalid points (the strategy's own validation):", ""]
        md += [f"- {runfiles.short(s['point'])}: {s['reason'].split(': ', 2)[-1]}" for s in info["skipped"]]
    runfiles.write_text_atomic(os.path.join(outdir, "lambda_table.md"), "\n".join(md) + "\n")

    shown, value = (over, ("z_over_lb_mean", "geometric mean of z / z_LB over the guides (best over the other λ)")) if over else \
        (entries, quality(entries))
    ps = [p for p in pairs(info, keys) if "guide" not in p] if over else pairs(info, keys)
    if not ps:
        rest = [k for k in keys if k != "guide"]
        ps = [(rest[i], rest[i + 1]) for i in range(0, len(rest) - 1, 2)] or [(rest[0], rest[0])]
    fig, axes = plt.subplots(len(ps), 2, figsize=(10, 4 * len(ps)), squeeze=False)
    for row, (kx, ky) in zip(axes, ps):
        heatmap(row[0], shown, kx, ky, *value, "{:.3f}")
        heatmap(row[1], entries if not over else shown, kx, ky, "evals_mean", f"evaluations to z ≤ {target:g}", "{:.0f}")
    fig.tight_layout()
    runfiles.save_figure(fig, os.path.join(outdir, "lambda_heatmaps.png"))
    plt.close(fig)
    return (over[0] if over else by_z), by_evals


def main():
    index, outdir = runfiles.index_command_line(__doc__)
    by_z, by_evals = write(index, outdir)
    print(f"best final z (over every guide, if the grid has guides): {runfiles.short(by_z['point'])}"
          + (f"; fewest evaluations: {runfiles.short(by_evals['point'])}" if by_evals else ""))
    print(f"table: {os.path.join(outdir, 'lambda_table.md')} (.csv); heatmaps: {os.path.join(outdir, 'lambda_heatmaps.png')}")


if __name__ == "__main__":
    runfiles.run_main(main)
