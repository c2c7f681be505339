"""analysis/strategy_table.py on tiny hand-made run files."""
import csv
import io
import json
import os
import subprocess
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "analysis", "strategy_table.py")
sys.path.insert(0, os.path.dirname(SCRIPT))
import strategy_table  # noqa: E402


def make_run(path, label, zref, evals, wall, accepted, status="done", instances=3, z_lower_bound=0.1,
             guide="strokes"):
    """A schema-1 run file holding only what the table reads (z_lower_bound=None: an older file)."""
    with h5py.File(path, "w") as f:
        cfg = {"metadata": {"guide": guide, "condition": "many", "budget": "evaluations", "label": label}}
        f.attrs["schema"] = "lightplan-run"
        f.attrs["schema_version"] = 1
        if z_lower_bound is not None:
            f.attrs["z_lower_bound"] = z_lower_bound
        f.attrs["config"] = json.dumps(cfg)
        f.attrs["status"] = status
        f.attrs["strategy"] = label
        f.attrs["z_initial"] = 0.5
        f.attrs["z_final"] = float(min(zref))
        f.attrs["iterations"] = len(zref)
        f.attrs["accepted"] = int(sum(accepted))
        it = f.create_group("iterations")
        it["z_reference"] = np.array(zref, dtype="f8")
        it["z_min"] = it["z_max"] = np.array(zref, dtype="f8")
        it["instances"] = np.full(len(zref), instances, dtype="i4")
        it["evaluations"] = np.array(evals, dtype="i8")
        it["wall_s"] = np.array(wall, dtype="f8")
        it["accepted"] = np.array(accepted, dtype="u1")
        f.create_dataset("pattern/final", shape=(instances,), dtype="f8")


def test_table_groups_targets_and_rates(tmp_path):
    a = tmp_path / "a.h5"
    b = tmp_path / "b.h5"
    c = tmp_path / "c.h5"
    make_run(a, "cell", [0.4, 0.3, 0.2], [13, 25, 37], [0.1, 0.2, 0.3], [1, 1, 1])
    make_run(b, "random", [0.45, 0.45, 0.42], [13, 25, 37], [0.1, 0.2, 0.3], [1, 0, 1])
    make_run(c, "random", [0.5, 0.6, 0.1], [13, 25, 37], [0.1, 0.2, 0.3], [0, 1, 1])  # annealing-like rise
    out = tmp_path / "t.md"
    assert strategy_table.main([str(a), str(b), str(c), "-o", str(out), "--target-quantile", "0.5"]) == 0
    rows = {r["strategy"]: r for r in strategy_table.table([strategy_table.read_run(str(p)) for p in (a, b, c)], 0.5)}
    assert rows["cell"]["z_mean"] == 0.2
    assert abs(rows["random"]["z_mean"] - 0.26) < 1e-12
    assert rows["random"]["z_min"] == 0.1 and rows["random"]["z_max"] == 0.42
    assert rows["cell"]["target_z"] == 0.2  # median of 0.2, 0.42, 0.1
    assert rows["cell"]["reached"] == 1 and rows["cell"]["evals_to_target"] == 37
    assert rows["random"]["reached"] == 1 and rows["random"]["s_to_target"] == 0.3
    assert abs(rows["random"]["accept_rate"] - (2 / 3)) < 1e-12
    text = out.read_text()
    assert "| strokes | many | evaluations | cell |" in text
    assert (tmp_path / "t.csv").read_text().splitlines()[0].startswith("guide,condition,budget,strategy")


def test_unfinished_runs_are_left_out_and_bad_files_exit_2(tmp_path):
    a = tmp_path / "a.h5"
    make_run(a, "cell", [0.4], [13], [0.1], [1])
    k = tmp_path / "killed.h5"
    make_run(k, "cell", [0.4], [13], [0.1], [1], status="running")
    r = subprocess.run([sys.executable, SCRIPT, str(a), str(k), "-o", str(tmp_path / "t.md")], capture_output=True, text=True)
    assert r.returncode == 0 and "left out" in r.stderr
    bad = tmp_path / "bad.h5"
    bad.write_text("not hdf5")
    r = subprocess.run([sys.executable, SCRIPT, str(bad), "-o", str(tmp_path / "u.md")], capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.count("\n") == 1


def test_z_over_z_lb_columns_hand_checked_and_blank_without_the_attribute(tmp_path):
    paths = [tmp_path / f"{n}.h5" for n in "abcde"]
    make_run(paths[0], "cell", [0.4, 0.3, 0.2], [13, 25, 37], [0.1, 0.2, 0.3], [1, 1, 1])  # 0.2 / 0.1 = 2
    make_run(paths[1], "random", [0.45, 0.45, 0.42], [13, 25, 37], [0.1, 0.2, 0.3], [1, 0, 1])  # 4.2
    make_run(paths[2], "random", [0.5, 0.6, 0.1], [13, 25, 37], [0.1, 0.2, 0.3], [0, 1, 1])  # 1.0
    make_run(paths[3], "old", [0.3], [13], [0.1], [1], z_lower_bound=None)  # written before z_lower_bound
    make_run(paths[4], "random", [0.3], [13], [0.1], [1], z_lower_bound=0.0, guide="rings")  # binary guide
    out = tmp_path / "t.md"
    assert strategy_table.main([*map(str, paths), "-o", str(out)]) == 0
    rows = {(r["guide"], r["strategy"]): r for r in strategy_table.table([strategy_table.read_run(str(p)) for p in paths], 0.75)}
    cell, rnd, old, rings = rows["strokes", "cell"], rows["strokes", "random"], rows["strokes", "old"], rows["rings", "random"]
    assert cell["z_lower_bound"] == 0.1 and abs(cell["z_over_lb_mean"] - 2.0) < 1e-12
    assert abs(rnd["z_over_lb_mean"] - 2.6) < 1e-12 and abs(rnd["z_over_lb_min"] - 1.0) < 1e-12
    assert abs(rnd["z_over_lb_max"] - 4.2) < 1e-12
    assert old["z_lower_bound"] is None and old["z_over_lb_mean"] is None
    assert rings["z_lower_bound"] == 0.0 and rings["z_over_lb_mean"] is None
    md = out.read_text()
    assert "| z max | z_LB | z/z_LB mean | z/z_LB min | z/z_LB max |" in md
    assert "| strokes | many | evaluations | random | 2 | 0.2600 | 0.1000 | 0.4200 | 0.1000 | 2.600 | 1.000 | 4.200 |" in md
    assert "| strokes | many | evaluations | old | 1 | 0.3000 | 0.3000 | 0.3000 | - | - | - | - |" in md
    table = {r["strategy"] + r["guide"]: r for r in csv.DictReader(io.StringIO((tmp_path / "t.csv").read_text()))}
    assert abs(float(table["randomstrokes"]["z_over_lb_max"]) - 4.2) < 1e-12
    assert table["oldstrokes"]["z_lower_bound"] == "" and table["oldstrokes"]["z_over_lb_mean"] == ""


def test_a_layered_run_and_a_file_of_another_schema_are_refused(tmp_path):
    sys.path.insert(0, HERE)
    import fake_runs
    fake_runs.make_layered_run(tmp_path / "layers.h5")
    r = subprocess.run([sys.executable, SCRIPT, str(tmp_path / "layers.h5"), "-o", str(tmp_path / "t.md")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "a layered run (2 layers)" in r.stderr, r.stderr
    with h5py.File(tmp_path / "other.h5", "w") as f:
        f.attrs["schema"] = "lightplan-sweep"
    r = subprocess.run([sys.executable, SCRIPT, str(tmp_path / "other.h5"), "-o", str(tmp_path / "t.md")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "not a lightplan-run file (schema 'lightplan-sweep')" in r.stderr, r.stderr
    assert not (tmp_path / "t.md").exists()
