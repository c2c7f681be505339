"""The analysis scripts on files the lightplan binary wrote (a tiny two-point sweep), so the
fake files of fake_runs cannot drift from the real layouts unnoticed."""
import json
import os
import shutil
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))


def lightplan_binary():
    binary = os.path.abspath(os.environ.get("LIGHTPLAN", os.path.join(ROOT, "build", "release", "lightplan")))
    if not os.access(binary, os.X_OK):
        pytest.skip(f"no lightplan binary at {binary} (set LIGHTPLAN)")
    return binary


def check_lower_bound(runfiles, g):
    """z_lower_bound, where the binary records it (issue 14), is a bound: no iteration's best
    candidate, a binary render, scores below it."""
    z_lb = runfiles.z_lower_bound(g)
    if z_lb is not None:
        assert z_lb <= runfiles.iterations(g)["z_min"].min() + 1e-12
    return z_lb


def test_scripts_read_a_real_sweep(tmp_path):
    binary = lightplan_binary()
    shutil.copy(os.path.join(ROOT, "experiments/assets/strokes.png"), tmp_path / "guide.png")
    exp = tmp_path / "tiny.json"
    exp.write_text(json.dumps({
        "guide": "guide.png", "base": {"size": [48, 36], "strategy": {"type": "cell_heuristic", "candidates": 6, "cell_size": 8, "scale_min": 2,
                                                                      "scale_max": 8}, "track": {"pattern_every": 2}},
        "grid": {"strategy.lambda_cre": [0.2, 0.4]}, "budget": {"max_iterations": 60}, "target_z": 0.3}))
    out = tmp_path / "sweep"
    r = subprocess.run([binary, "sweep", str(exp), "-o", str(out), "--jobs", "2"], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    py = [sys.executable]
    t = subprocess.run(py + [os.path.join(ROOT, "analysis/lambda_table.py"), str(out / "index.h5")],
                       capture_output=True, text=True)
    assert t.returncode == 0, t.stderr
    assert "Best final z" in (out / "lambda_table.md").read_text()
    c = subprocess.run(py + [os.path.join(ROOT, "analysis/convergence.py"), str(out / "index.h5"), "-o",
                             str(tmp_path / "c.png")], capture_output=True, text=True)
    assert c.returncode == 0, c.stderr
    sys.path.insert(0, os.path.join(ROOT, "analysis"))
    import runfiles
    _, rows = runfiles.open_index(str(out / "index.h5"))
    with runfiles.open_run(rows[0]["path"]) as f:
        snaps, images = runfiles.references(f)
        assert images is not None and images.shape[0] == len(snaps) > 0
        assert len(runfiles.iterations(f)["z_min"]) == 60
        check_lower_bound(runfiles, f)
    t = subprocess.run(py + [os.path.join(ROOT, "analysis/strategy_table.py"), *[r["path"] for r in rows], "-o",
                             str(tmp_path / "table.md")], capture_output=True, text=True)
    assert t.returncode == 0, t.stderr
    assert len((tmp_path / "table.csv").read_text().splitlines()) == 2  # one guide, one strategy


def test_convergence_plots_each_layer_of_a_real_layered_run(tmp_path):
    binary = lightplan_binary()
    shutil.copy(os.path.join(ROOT, "experiments/assets/foliage.png"), tmp_path / "guide.png")
    cfg = tmp_path / "scene.json"
    cfg.write_text(json.dumps({
        "guide": {"path": "guide.png", "invert": True}, "size": [64, 48], "shapes": ["builtin:leaf"],
        "strategy": {"type": "cell_heuristic", "cell_size": 8}, "stop": {"max_iterations": 30, "max_seconds": 0},
        "track": {"pattern_every": 5, "preview": False},
        "layers": [{"name": "far"}, {"name": "near", "shapes": ["builtin:circle"]}]}))
    r = subprocess.run([binary, "optimize", str(cfg), "--quiet", "-o", str(tmp_path / "run.h5")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    script = os.path.join(ROOT, "analysis/convergence.py")
    c = subprocess.run([sys.executable, script, str(tmp_path / "run.h5"), "-o", str(tmp_path / "c.png")],
                       capture_output=True, text=True)
    assert c.returncode == 0, c.stderr
    assert (tmp_path / "c.far.png").is_file() and (tmp_path / "c.near.png").is_file()
    one = subprocess.run([sys.executable, script, str(tmp_path / "run.h5"), "--layer", "near", "-o",
                          str(tmp_path / "n.png")], capture_output=True, text=True)
    assert one.returncode == 0 and (tmp_path / "n.png").is_file(), one.stderr
    bad = subprocess.run([sys.executable, script, str(tmp_path / "run.h5"), "--layer", "mid"],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "no layer 'mid' (layers: far, near)" in bad.stderr, bad.stderr
    sys.path.insert(0, os.path.join(ROOT, "analysis"))
    import runfiles
    with runfiles.open_run(str(tmp_path / "run.h5")) as f:
        groups = runfiles.layers(f)
        assert [n for n, _ in groups] == ["far", "near"]
        assert all(len(runfiles.iterations(g)["z_min"]) == 30 for _, g in groups)
        bounds = [check_lower_bound(runfiles, g) for _, g in groups]
        if None not in bounds:  # the layered root holds the mean over its layers
            assert abs(runfiles.z_lower_bound(f) - sum(bounds) / len(bounds)) < 1e-12


def test_objectives_figure_from_real_runs_of_both_objectives(tmp_path):
    """analysis/objectives_figure.py on a mean_abs and a density run the binary wrote; the density
    run file's z_lower_bound is NaN (no bound), which the readers take as none."""
    binary = lightplan_binary()
    sys.path.insert(0, os.path.join(ROOT, "analysis"))
    import runfiles
    runs = []
    for objective in ({"type": "mean_abs"}, {"type": "density", "sigma": 1.5}):
        cfg = tmp_path / f"{objective['type']}.json"
        cfg.write_text(json.dumps({"size": [64, 48], "objective": objective, "seed": 3,
                                   "stop": {"max_iterations": 300, "max_seconds": 0}, "track": {"preview": False}}))
        run = tmp_path / f"{objective['type']}.h5"
        r = subprocess.run([binary, "optimize", str(cfg), "--guide", os.path.join(ROOT, "experiments/assets/strokes.png"),
                            "-o", str(run), "--quiet"], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        runs.append(str(run))
    with runfiles.open_run(runs[1]) as f:
        assert runfiles.z_lower_bound(f) is None and runfiles.text(f.attrs["objective"]) == "density"
    out = tmp_path / "objectives.png"
    r = subprocess.run([sys.executable, os.path.join(ROOT, "analysis", "objectives_figure.py"), *runs, "-o", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert out.stat().st_size > 20000
    # A run without its render beside it is refused in one line, exit 2, nothing written.
    os.remove(tmp_path / "density.png")
    r = subprocess.run([sys.executable, os.path.join(ROOT, "analysis", "objectives_figure.py"), *runs, "-o",
                        str(tmp_path / "x.png")], capture_output=True, text=True)
    assert r.returncode == 2 and "density.h5: no render beside it" in r.stderr and len(r.stderr.splitlines()) == 1
    assert not (tmp_path / "x.png").exists()
