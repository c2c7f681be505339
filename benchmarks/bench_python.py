"""Speed of the lightplan Python module on W1 (issue 17's targets; figures in benchmarks/RESULTS.md):
  1. Objective.evaluate(pattern) from Python against the C++ benchmark BM_W1_RenderAndScore
     (bench_core) on the same data: target within 10%.
  2. A Python strategy proposing one-instance change sets in batches of 256, driven by the shared
     C++ loop on 2 threads: target >= 200,000 evaluations/s.
Usage: /usr/bin/python3 benchmarks/bench_python.py [BUILD_DIR] [--seconds S] [--rounds N]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


def cpp_render_and_score(build):
    out = subprocess.run([os.path.join(build, "benchmarks", "bench_core"), "--benchmark_filter=BM_W1_RenderAndScore$",
                          "--benchmark_format=json", "--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true"],
                         capture_output=True, text=True, check=True)
    runs = {b["aggregate_name"]: b for b in json.loads(out.stdout)["benchmarks"] if b.get("run_type") == "aggregate"}
    return runs["median"]["cpu_time"], runs["median"]["real_time"], runs["median"]["z"]


def python_evaluate(lp, obj, pattern, seconds=2.0):
    """Median over 5 rounds of the per-call CPU and wall time, microseconds."""
    z = obj.evaluate(pattern)
    n = max(10, int(seconds / 5 / max(1e-6, timed(obj, pattern, 20)[1]) ))
    rounds = [timed(obj, pattern, n) for _ in range(5)]
    return float(np.median([r[0] for r in rounds])) * 1e6, float(np.median([r[1] for r in rounds])) * 1e6, z


def timed(obj, pattern, n):
    c0, w0 = time.process_time(), time.perf_counter()
    for _ in range(n):
        obj.evaluate(pattern)
    return (time.process_time() - c0) / n, (time.perf_counter() - w0) / n


class OneInstanceMoves:
    """Random one-instance moves of W1, 256 a batch. One generator seeded once: the loop asks
    propose() once per iteration, in order, so the run is deterministic for a seed all the same."""
    name = "py_one_instance"
    candidates = 256

    def __init__(self, lp, start):
        self.lp, self.start, self.python_s = lp, start, 0.0

    def begin(self, info):
        self.rng = np.random.default_rng(info["seed"])
        return self.start

    def prepare(self, reference, z):
        t0 = time.perf_counter()
        i = reference.instances  # rows of (x, y, scale, rx, ry, rz, shape, r, g, b): cheap to index
        self.rows = np.column_stack([i["x"], i["y"], i["scale"], i["rotation"], i["shape"], i["color"]])
        self.python_s += time.perf_counter() - t0

    def propose(self, reference, iteration, count):
        t0 = time.perf_counter()
        index = self.rng.integers(0, len(self.rows), count)
        moved = self.rows[index]
        step = self.rng.normal(0, 1, (3, count))
        moved[:, 0] += 2.0 * step[0]
        moved[:, 1] += 2.0 * step[1]
        moved[:, 5] += 5.0 * step[2]
        batch = self.lp.ChangeBatch(index, moved)
        self.python_s += time.perf_counter() - t0
        return batch


def strategy_rate(lp, guide_exr, pattern, seconds, run_file):
    s = OneInstanceMoves(lp, pattern)
    c0 = time.process_time()
    r = lp.optimize({"size": [pattern.width, pattern.height], "stop": {"max_seconds": seconds}, "track": {"preview": False}},
                    guide=guide_exr, shapes=list(pattern.shapes), strategy=s, threads=2, seed=1, run_file=run_file, force=True)
    cpu = time.process_time() - c0
    return r.evaluations / r.wall_s, r.evaluations / cpu, s.python_s / r.wall_s, r


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build", nargs="?", default=os.path.join(ROOT, "build", "release"))
    ap.add_argument("--seconds", type=float, default=10.0, help="length of each strategy run")
    ap.add_argument("--rounds", type=int, default=3)
    a = ap.parse_args()
    sys.path.insert(0, os.path.join(a.build, "python"))
    import lightplan as lp

    work = tempfile.mkdtemp()
    subprocess.run([os.path.join(a.build, "benchmarks", "lightplan_w1_export"), work], check=True)
    pattern = lp.Pattern.load(os.path.join(work, "w1.pattern.json"))
    guide = np.load(os.path.join(work, "w1.guide.npy"))
    obj = lp.objective("mean_abs", guide, lp.load_shapes(list(pattern.shapes)))

    print("load:", open("/proc/loadavg").read().split()[:3])
    # Alternated rounds, the best of each side: the machine is shared, and a round that another
    # process slowed down says nothing about either side.
    cpp, py = [], []
    for _ in range(a.rounds):
        cpp.append(cpp_render_and_score(a.build))
        py.append(python_evaluate(lp, obj, pattern))
    cpu_c, wall_c, z_c = min(cpp)
    cpu_p, wall_p, z_p = min(py)
    assert z_p == z_c or abs(z_p - z_c) < 1e-12, (z_p, z_c)
    print(f"evaluate(W1), best of {a.rounds} alternated rounds (each a median):")
    print(f"  C++ BM_W1_RenderAndScore  {cpu_c:.1f} us CPU ({wall_c:.1f} wall), z = {z_c:.12f}; rounds {[round(c[0]) for c in cpp]}")
    print(f"  Python Objective.evaluate {cpu_p:.1f} us CPU ({wall_p:.1f} wall), z = {z_p:.12f}; rounds {[round(p[0]) for p in py]}")
    print(f"  Python / C++: {cpu_p / cpu_c:.3f} (CPU), {wall_p / wall_c:.3f} (wall)")
    for run_file in (None, os.path.join(work, "run.h5")):
        best = None
        for k in range(a.rounds):
            got = strategy_rate(lp, os.path.join(work, "w1.guide.exr"), pattern, a.seconds, run_file)
            best = got if best is None or got[0] > best[0] else best
        wall_rate, cpu_rate, python_share, r = best
        print(f"Python strategy, 256 one-instance changes per batch, 2 threads, {'with' if run_file else 'without'} a run file, "
              f"best of {a.rounds}: {wall_rate:,.0f} evaluations/s wall ({cpu_rate:,.0f} per CPU-second), {r.iterations} iterations, "
              f"prepare() + propose() {100 * python_share:.1f}% of the wall time, z {r.z_initial:.4f} -> {r.z_final:.4f}")
    print("load:", open("/proc/loadavg").read().split()[:3])


if __name__ == "__main__":
    main()
