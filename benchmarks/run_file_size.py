"""Run-file size (issue 26, item 5): the default run on each bundled guide, and local_search with one
candidate on a 48x48 guide for 60 s; for each, the file's size per minute of the run's wall time
against the cap (50 MB/min + 1 MB) and the rows recorded against the iterations run.

    LIGHTPLAN=build/release/lightplan /usr/bin/python3 benchmarks/run_file_size.py [--seconds 60] [--only k1]

Prints one Markdown table row per run (the table in benchmarks/RESULTS.md)."""
import argparse
import os
import subprocess
import sys
import tempfile

import h5py

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import runfiles  # noqa: E402

ASSETS = os.path.join(ROOT, "experiments", "assets")
GUIDES = ("strokes", "shapes", "foliage", "ramp", "rooftop")


def measure(binary, out, args):
    subprocess.run([binary, "optimize", *args, "--quiet", "--set", "track.preview=false", "-o", out], check=True,
                   stdout=subprocess.DEVNULL)
    size = os.path.getsize(out)
    with h5py.File(out, "r") as f:
        wall, iterations = float(f.attrs["wall_s"]), int(f.attrs["iterations"])
        rows = len(runfiles.iterations(f)["z_min"])
        kept = len(runfiles.iterations(f)["candidate_iteration"])
        reason = runfiles.text(f.attrs["stop_reason"])
    cap = 1.0 + 50.0 * wall / 60.0
    return (f"| {wall:.1f} s ({reason}) | {iterations:,} | {rows:,} | {kept:,} | {size / 1e6:.2f} MB | "
            f"{size / 1e6 / (wall / 60.0):.1f} | {cap:.1f} MB | {'yes' if size / 1e6 <= cap else 'NO'} |")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seconds", type=float, default=60.0, help="the one-candidate run's length")
    p.add_argument("--only", choices=("guides", "k1"), help="one half of the table")
    a = p.parse_args()
    binary = os.environ.get("LIGHTPLAN", os.path.join(ROOT, "build", "release", "lightplan"))
    print("| run | wall time | iterations | rows | candidate rows | file | MB per min | cap | within |")
    print("|---|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as d:
        if a.only != "k1":
            for g in GUIDES:
                row = measure(binary, os.path.join(d, g + ".h5"), ["--guide", os.path.join(ASSETS, g + ".png")])
                print(f"| default, {g}.png {row}", flush=True)
        if a.only != "guides":
            row = measure(binary, os.path.join(d, "k1.h5"),
                          ["--guide", os.path.join(ASSETS, "strokes.png"), "--size", "48x48", "--set", "guide.aspect=stretch",
                           "--set", "strategy.type=local_search", "--set", "strategy.candidates=1", "--set",
                           "stop.converge=false", "--threads", "1", "--max-seconds", str(a.seconds)])
            print(f"| local_search K=1, 48x48 strokes, {a.seconds:g} s {row}", flush=True)


if __name__ == "__main__":
    main()
