#!/usr/bin/python3
"""Animation fidelity from a sweep's index.h5 (kind "animate"): z of every frame against the
static pattern's z, one curve per setting, and a table of the mean and worst frame per setting
with its visible motion (the mean fraction of pixels that change between consecutive frames;
"-" for records written before lightplan measured it). Fidelity bought by stillness shows there.

  /usr/bin/python3 analysis/fidelity.py INDEX.h5 [-o OUTDIR]

Writes OUTDIR/fidelity.png, fidelity.csv and fidelity.md (default OUTDIR: the index's folder).
"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import runfiles  # noqa: E402


def settings(rows):
    out = []
    for r in runfiles.done(rows):
        z, z_static = runfiles.z_frames(r["path"])
        m = runfiles.motion_frames(r["path"])
        motion = float(np.nanmean(m)) if m is not None and np.isfinite(m).any() else None
        out.append({"id": r["id"], "point": r["point"], "seed": r["seed"], "z": z, "z_static": z_static,
                    "mean": float(z.mean()), "worst": float(z.max()), "worst_frame": int(z.argmax()), "motion": motion})
    return out


def motion_text(e, digits):
    return "-" if e["motion"] is None else f"{e['motion']:.{digits}f}"


def write(index, outdir):
    info, rows = runfiles.open_index(index, lower_bounds=False)
    s = settings(rows)
    if not s:
        raise runfiles.BadInput(f"{index}: no finished animation in this sweep yet")
    fig, ax = plt.subplots(figsize=(10, 5))
    cmap = plt.get_cmap("tab10")
    for i, e in enumerate(s):
        ax.plot(np.arange(len(e["z"])), e["z"], color=cmap(i % 10), lw=1, label=runfiles.short(e["point"]))
    ax.axhline(s[0]["z_static"], color="black", ls="--", lw=1, label=f"static pattern (z = {s[0]['z_static']:.4f})")
    ax.set_xlabel("frame")
    ax.set_ylabel("z against the guide")
    ax.set_title(f"{info['name']}: fidelity of each frame")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    runfiles.save_figure(fig, os.path.join(outdir, "fidelity.png"))
    plt.close(fig)

    keys = list(s[0]["point"].keys())
    runfiles.write_csv_atomic(os.path.join(outdir, "fidelity.csv"),
                              keys + ["seed", "z_static", "z_mean", "z_worst", "worst_frame", "motion"],
                              [[e["point"][k] for k in keys] + [e["seed"], f"{e['z_static']:.6f}", f"{e['mean']:.6f}",
                                                                f"{e['worst']:.6f}", e["worst_frame"], motion_text(e, 6)] for e in s])
    md = [f"# Animation fidelity: {info['name']}", "", "| " + " | ".join(k.split(".", 1)[-1] for k in keys) +
          " | z static | mean z | worst z (frame) | visible motion |", "|" + "---|" * (len(keys) + 4)]
    for e in s:
        md.append("| " + " | ".join(str(e["point"][k]) for k in keys) +
                  f" | {e['z_static']:.4f} | {e['mean']:.4f} | {e['worst']:.4f} ({e['worst_frame']}) | {motion_text(e, 4)} |")
    runfiles.write_text_atomic(os.path.join(outdir, "fidelity.md"), "\n".join(md) + "\n")
    return s


def main():
    index, outdir = runfiles.index_command_line(__doc__)
    s = write(index, outdir)
    worst = max(s, key=lambda e: e["worst"])
    print(f"{len(s)} settings; worst frame: {runfiles.short(worst['point'])} frame {worst['worst_frame']} z {worst['worst']:.4f}")
    print(f"plot: {os.path.join(outdir, 'fidelity.png')}; table: {os.path.join(outdir, 'fidelity.md')} (.csv)")


if __name__ == "__main__":
    runfiles.run_main(main)
