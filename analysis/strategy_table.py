#!/usr/bin/python3
"""The strategy comparison table (issue #4) from lightplan run files, and nothing else.

    /usr/bin/python3 analysis/strategy_table.py out/compare/*.h5 -o out/compare/table.md

Runs are grouped by the config's metadata (guide, condition, budget; scripts/compare_strategies.sh
writes it), falling back to the guide file's name, "-" and "-". Within a group, one row per strategy
label (metadata.label, else the run's "strategy" attribute): final z (mean, min, max), the
guide's z_LB (the run file's z_lower_bound: the best z any binary render reaches) and z / z_LB per
run (mean, min, max; blank when a run of the row lacks z_lower_bound or it is 0), final
instances, the accepted-move rate (accepted iterations / iterations), and how many runs reached the
group's target z with the median evaluations and seconds they needed. The target is a quantile
(--target-quantile, default 0.75) of every final z in the group: a level most runs reach, so the
columns compare speed, not only the end point. "Reached" uses the best z seen so far (annealing's
reference may rise). Writes Markdown to -o and CSV beside it (same name, .csv).
"""
import argparse
import os
import statistics
import sys

import numpy as np

import runfiles


def read_run(path):
    """A flat run's numbers for the table (runfiles.summary) and its group; a layered run is
    refused (its layers have different guides and budgets, so they are not one table row)."""
    with runfiles.open_run(path, live=True) as f:
        if runfiles.is_layered(f):
            raise runfiles.BadInput(f"{path}: a layered run ({int(f.attrs['layers'])} layers): "
                                    "the strategy table compares flat runs")
        run = runfiles.summary(f)
    meta = run["config"].get("metadata", {})
    meta = meta if isinstance(meta, dict) else {}
    run.update({
        "path": path,
        "guide": meta.get("guide") or os.path.splitext(os.path.basename(run["guide_path"]))[0],
        "condition": meta.get("condition", "-"),
        "budget": meta.get("budget", "-"),
        "label": meta.get("label") or run["strategy"],
    })
    return run


def time_to_target(run, target):
    """(evaluations, seconds) when the best z so far first reached `target`, or None."""
    if run["z_initial"] <= target:
        return 1, 0.0
    best = np.minimum.accumulate(run["z_reference"]) if len(run["z_reference"]) else np.array([])
    hit = np.nonzero(best <= target)[0]
    if len(hit) == 0:
        return None
    i = int(hit[0])
    return int(run["evaluations"][i]), float(run["wall_s"][i])


def table(runs, quantile):
    groups = {}
    for r in runs:
        groups.setdefault((r["guide"], r["condition"], r["budget"]), []).append(r)
    rows = []
    for key in sorted(groups):
        group = groups[key]
        target = float(np.quantile([r["z_final"] for r in group], quantile))
        by_label = {}
        for r in group:
            by_label.setdefault(r["label"], []).append(r)
        for label in sorted(by_label):
            rs = by_label[label]
            z = [r["z_final"] for r in rs]
            # z / reference (z_LB, or density's z_ht) per run; blank for the row when one of its
            # runs lacks one (or it is 0).
            q = runfiles.spread([runfiles.ratio(r["z_final"], runfiles.reference_of(r)[0]) for r in rs])
            z_lb = runfiles.spread([runfiles.reference_of(r)[0] for r in rs])
            hits = [h for h in (time_to_target(r, target) for r in rs) if h is not None]
            rows.append({
                "guide": key[0], "condition": key[1], "budget": key[2], "strategy": label, "runs": len(rs),
                "z_mean": statistics.fmean(z), "z_min": min(z), "z_max": max(z),
                "z_lower_bound": z_lb[0] if z_lb else None, "reference_label": runfiles.reference_label(rs),
                "z_over_lb_mean": q[0] if q else None,
                "z_over_lb_min": q[1] if q else None, "z_over_lb_max": q[2] if q else None,
                "instances": statistics.fmean(r["instances"] for r in rs),
                "evaluations": statistics.fmean(int(r["evaluations"][-1]) if len(r["evaluations"]) else 0 for r in rs),
                "seconds": statistics.fmean(float(r["wall_s"][-1]) if len(r["wall_s"]) else 0.0 for r in rs),
                "accept_rate": statistics.fmean(r["accepted"] / max(1, r["iterations"]) for r in rs),
                "target_z": target, "reached": len(hits),
                "evals_to_target": statistics.median(h[0] for h in hits) if hits else None,
                "s_to_target": statistics.median(h[1] for h in hits) if hits else None,
            })
    return rows


COLUMNS = [("guide", "guide", "{}"), ("condition", "condition", "{}"), ("budget", "budget", "{}"),
           ("strategy", "strategy", "{}"), ("runs", "runs", "{}"), ("z_mean", "z mean", "{:.4f}"),
           ("z_min", "z min", "{:.4f}"), ("z_max", "z max", "{:.4f}"), ("z_lower_bound", "z_LB", "{:.4f}"),
           ("z_over_lb_mean", "z/z_LB mean", "{:.3f}"), ("z_over_lb_min", "z/z_LB min", "{:.3f}"),
           ("z_over_lb_max", "z/z_LB max", "{:.3f}"), ("instances", "instances", "{:.0f}"),
           ("evaluations", "evaluations", "{:.0f}"), ("seconds", "seconds", "{:.2f}"),
           ("accept_rate", "accepted", "{:.3f}"), ("target_z", "target z", "{:.4f}"), ("reached", "reached", "{}"),
           ("evals_to_target", "evals to target", "{:.0f}"), ("s_to_target", "s to target", "{:.2f}")]


def markdown(rows):
    # The reference columns take the rows' label: z_LB (a proven bound) or z_ht (density's halftone).
    labels = {r.get("reference_label", "z_LB") for r in rows}
    label = labels.pop() if len(labels) == 1 else "ref"
    out = ["| " + " | ".join(h.replace("z_LB", label) for _, h, _ in COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    for r in rows:
        cells = []
        for key, _, fmt in COLUMNS:
            v = r[key]
            cells.append("-" if v is None else (fmt.format(v) if key != "reached" else f"{v}/{r['runs']}"))
        out.append("| " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="run files (.h5)")
    ap.add_argument("-o", "--output", required=True, help="Markdown table to write (CSV beside it)")
    ap.add_argument("--target-quantile", type=float, default=0.75)
    a = ap.parse_args(argv)
    try:
        if not 0.0 <= a.target_quantile <= 1.0:
            raise runfiles.BadInput(f"--target-quantile {a.target_quantile}: must be in [0, 1]")
        runs = []
        for p in a.runs:
            run = read_run(p)
            if run["status"] != "done":
                print(f"strategy_table: warning: {p}: status {run['status']!r}, left out", file=sys.stderr)
                continue
            runs.append(run)
        rows = table(runs, a.target_quantile)
        md = markdown(rows)
        runfiles.write_text_atomic(a.output, md)
        runfiles.write_csv_atomic(os.path.splitext(a.output)[0] + ".csv", [k for k, _, _ in COLUMNS],
                                  [[r[k] for k, _, _ in COLUMNS] for r in rows])
    except runfiles.BadInput as e:
        print(f"strategy_table: error: {e}", file=sys.stderr)
        return 2
    except runfiles.OutputError as e:
        print(f"strategy_table: error: {e}", file=sys.stderr)
        return 1
    sys.stdout.write(md)
    return 0


if __name__ == "__main__":
    sys.exit(main())
