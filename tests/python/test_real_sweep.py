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


def test_scripts_read_a_real_sweep(tmp_path):
    binary = os.path.abspath(os.environ.get("LIGHTPLAN", os.path.join(ROOT, "build", "release", "lightplan")))
    if not os.access(binary, os.X_OK):
        pytest.skip(f"no lightplan binary at {binary} (set LIGHTPLAN)")
    shutil.copy(os.path.join(ROOT, "experiments/assets/strokes.png"), tmp_path / "guide.png")
    exp = tmp_path / "tiny.json"
    exp.write_text(json.dumps({
        "guide": "guide.png", "base": {"size": [48, 36], "strategy": {"candidates": 6, "cell_size": 8, "scale_min": 2,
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
