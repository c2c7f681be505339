"""The analysis scripts on small HDF5 files made by fake_runs: outputs exist and say the right
things; bad input (a run still being written, another schema_version, an index naming missing
run files) is one line and exit code 2."""
import os
import subprocess
import sys

import h5py
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ANALYSIS = os.path.join(HERE, "..", "..", "analysis")
sys.path.insert(0, HERE)
sys.path.insert(0, ANALYSIS)

import fake_runs  # noqa: E402


def script(name, *args, cwd=None):
    return subprocess.run([sys.executable, os.path.join(ANALYSIS, name), *map(str, args)], capture_output=True,
                          text=True, cwd=cwd, timeout=120)


def refused(r, expect):
    assert r.returncode == 2, r.stdout + r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert "error:" in lines[0] and expect in lines[0], r.stderr


@pytest.mark.parametrize("images", [False, True])
def test_convergence_plot(tmp_path, images):
    run = tmp_path / "run.h5"
    fake_runs.make_run(run, images=images)
    r = script("convergence.py", run, "-o", tmp_path / "fig.png", "--references", 3)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "fig.png").stat().st_size > 10000


def test_convergence_refuses_a_running_file_unless_live(tmp_path):
    run = tmp_path / "run.h5"
    fake_runs.make_run(run, status="running")
    refused(script("convergence.py", run, "-o", tmp_path / "fig.png"), "still being written")
    assert not (tmp_path / "fig.png").exists()
    assert script("convergence.py", run, "-o", tmp_path / "fig.png", "--live").returncode == 0


def test_refuses_another_schema_version(tmp_path):
    run = tmp_path / "run.h5"
    fake_runs.make_run(run, schema_version=4)
    refused(script("convergence.py", run), "schema_version 4")


def test_refuses_a_missing_file(tmp_path):
    refused(script("convergence.py", tmp_path / "nope.h5"), "no such file")


def test_lambda_table_names_the_best_settings(tmp_path):
    fake_runs.lambda_sweep(tmp_path)
    r = script("lambda_table.py", tmp_path / "index.h5", "-o", tmp_path / "out")
    assert r.returncode == 0, r.stderr
    md = (tmp_path / "out" / "lambda_table.md").read_text()
    # Lowest z in the fake data: lambda_cre 0.1, lambda_del -0.3.
    assert "**Best final z:** lambda_cre=0.1 lambda_del=-0.3" in md
    assert "Fewest evaluations" in md and "Skipped 1 invalid points" in md
    csv = (tmp_path / "out" / "lambda_table.csv").read_text().splitlines()
    assert len(csv) == 1 + 4
    assert (tmp_path / "out" / "lambda_heatmaps.png").stat().st_size > 10000


def test_index_naming_missing_run_files_is_refused(tmp_path):
    fake_runs.lambda_sweep(tmp_path, missing="run-0002-abcdef02")
    refused(script("lambda_table.py", tmp_path / "index.h5"), "run-0002-abcdef02 names runs/run-0002-abcdef02.h5")


def test_fidelity_mean_and_worst(tmp_path):
    fake_runs.fidelity_sweep(tmp_path)
    r = script("fidelity.py", tmp_path / "index.h5", "-o", tmp_path / "out")
    assert r.returncode == 0, r.stderr
    md = (tmp_path / "out" / "fidelity.md").read_text().splitlines()
    assert len(md) == 4 + 3
    assert (tmp_path / "out" / "fidelity.png").stat().st_size > 10000
    with h5py.File(tmp_path / "runs/run-0002-00000002/animation.h5") as f:
        worst = f["animation/z_frame"][:].max()
    assert f"{worst:.4f}" in md[-1]


def test_regenerate_all_redoes_every_figure_quickly(tmp_path):
    sweeps = tmp_path / "sweeps"
    for name in ("lambda_ablation", "animation_fidelity", "convergence"):
        (sweeps / name / "runs").mkdir(parents=True)
    fake_runs.lambda_sweep(sweeps / "lambda_ablation")
    fake_runs.fidelity_sweep(sweeps / "animation_fidelity")
    conv = sweeps / "convergence"
    fake_runs.make_run(conv / "runs/run-0000-00000000.h5", n=400, images=True)
    fake_runs.make_index(conv, [{"id": "run-0000-00000000", "point": {"strategy.candidates": 12}, "seed": 1,
                                 "status": "done", "file": "runs/run-0000-00000000.h5"}], name="convergence")
    r = script("regenerate_all.py", sweeps, "-o", tmp_path / "figures")
    assert r.returncode == 0, r.stderr
    for out in ("lambda_ablation/lambda_heatmaps.png", "animation_fidelity/fidelity.png", "convergence/convergence.png"):
        assert (tmp_path / "figures" / out).is_file(), out
    seconds = float(r.stdout.strip().splitlines()[-1].split(" in ")[1].split(" s")[0])
    assert seconds < 30
