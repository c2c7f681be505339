"""analysis/runfiles.py, the one reader: the sweep index read by columns gives the rows the old
cell-by-cell reads gave (and is timed against them on 2,000 rows); z_lower_bound from run files,
layers and the index; bad files refused with the file and the field named."""
import json
import math
import os
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "..", "analysis"))

import fake_runs  # noqa: E402
import runfiles  # noqa: E402


def cell_by_cell(f):
    """The index reader before issue 13, kept as the reference: one HDF5 read per cell."""
    s = f["summary"]
    rows = []
    for i in range(len(s["id"])):
        row = {k: (runfiles.text(s[k][i]) if s[k].dtype.kind in "OS" else s[k][i].item()) for k in s.keys()}
        row["point"] = json.loads(row["point"])
        rows.append(row)
    return rows


def same(a, b):
    """Rows equal key by key, value and type, NaN equal to NaN."""
    return [sorted((k, repr(v), type(v)) for k, v in r.items()) for r in a] == \
           [sorted((k, repr(v), type(v)) for k, v in r.items()) for r in b]


def big_index(dir, n=2000, column=False):
    os.makedirs(os.path.join(dir, "runs"), exist_ok=True)
    fake_runs.make_run(os.path.join(dir, "runs", "shared.h5"), n=5)
    statuses = ("done", "pending", "failed", "running")
    rows = []
    for i in range(n):
        st = statuses[i % 4]
        rows.append({"id": f"run-{i:04d}-{i * 2654435761 % 2**32:08x}", "status": st, "seed": 2**63 + i,
                     "file": "runs/shared.h5" if st == "done" else f"runs/missing-{i}.h5",
                     "point": {"strategy.lambda_cre": 0.1 * (i % 7), "strategy.name": f"λ{i % 3}", "size": [i, 2]},
                     "z_final": 0.1 + i / n if st == "done" else math.nan, "evaluations": i * 12,
                     "evaluations_to_target": -1 if i % 5 else i, "z_lower_bound": 0.05 if st == "done" else math.nan})
    fake_runs.make_index(dir, rows, lower_bound_column=column)
    return rows


def test_column_reads_give_the_cell_reads_rows_on_2000_rows(tmp_path):
    big_index(tmp_path, column=True)
    with h5py.File(tmp_path / "index.h5", "r") as f:
        t0 = time.perf_counter()
        old = cell_by_cell(f)
        t_old = time.perf_counter() - t0
        t0 = time.perf_counter()
        new = runfiles.summary_rows(f)
        t_new = time.perf_counter() - t0
    assert len(new) == 2000 and len(new[0]) == 15  # the 14 columns of version 1 and z_lower_bound
    assert same(old, new)
    assert new[1]["status"] == "pending" and math.isnan(new[1]["z_final"]) and new[5]["seed"] == 2**63 + 5
    assert new[4]["point"] == {"strategy.lambda_cre": 0.4, "strategy.name": "λ1", "size": [4, 2]}
    print(f"\n2,000-row index: cell by cell {t_old:.3f} s, by columns {t_new:.4f} s ({t_old / t_new:.0f}x)")
    assert t_new * 10 < t_old, (t_old, t_new)


def test_open_index_reads_the_lower_bound_column_when_present_else_the_run_files(tmp_path):
    big_index(tmp_path / "with", n=200, column=True)
    big_index(tmp_path / "without", n=200, column=False)
    with h5py.File(tmp_path / "with" / "runs" / "shared.h5", "r+") as f:
        f.attrs["z_lower_bound"] = 0.07  # the column (0.05) must win where there is one
    _, rows = runfiles.open_index(str(tmp_path / "with" / "index.h5"))
    assert [r["z_lower_bound"] for r in rows[:4]] == [0.05, None, None, None]
    _, rows = runfiles.open_index(str(tmp_path / "without" / "index.h5"))
    assert [r["z_lower_bound"] for r in rows[:4]] == [fake_runs.Z_LB, None, None, None]
    _, rows = runfiles.open_index(str(tmp_path / "without" / "index.h5"), lower_bounds=False)
    assert "z_lower_bound" not in rows[0]


def test_z_lower_bound_of_flat_old_and_layered_runs(tmp_path):
    fake_runs.make_run(tmp_path / "new.h5", z_lower_bound=0.125)
    fake_runs.make_run(tmp_path / "old.h5", z_lower_bound=None)
    fake_runs.make_layered_run(tmp_path / "layers.h5", bounds=(0.03, 0.09))
    with runfiles.open_run(str(tmp_path / "new.h5")) as f:
        assert runfiles.z_lower_bound(f) == 0.125
        assert runfiles.summary(f)["z_lower_bound"] == 0.125
    with runfiles.open_run(str(tmp_path / "old.h5")) as f:
        assert runfiles.z_lower_bound(f) is None
    with runfiles.open_run(str(tmp_path / "layers.h5")) as f:
        assert runfiles.z_lower_bound(f) == pytest.approx(0.06)
        assert [runfiles.z_lower_bound(g) for _, g in runfiles.layers(f)] == [0.03, 0.09]


def test_quality_reference_is_the_runs_labelled_value_and_z_lb_in_older_files(tmp_path):
    fake_runs.make_run(tmp_path / "old.h5", z_lower_bound=0.125)  # before quality_reference: z_LB
    fake_runs.make_run(tmp_path / "density.h5", z_lower_bound=math.nan)
    with h5py.File(tmp_path / "density.h5", "a") as f:  # as density's runs record it
        f.attrs["quality_reference"] = 0.004
        f.attrs["quality_reference_label"] = "z_ht"
        f.attrs["quality_reference_proven"] = 0
    with runfiles.open_run(str(tmp_path / "old.h5")) as f:
        assert runfiles.quality_reference(f) == (0.125, "z_LB")
    with runfiles.open_run(str(tmp_path / "density.h5")) as f:
        assert runfiles.z_lower_bound(f) is None  # no proven bound
        assert runfiles.quality_reference(f) == (0.004, "z_ht")
        s = runfiles.summary(f)
        assert runfiles.reference_of(s) == (0.004, "z_ht")
        assert runfiles.reference_label([s]) == "z_ht"
    with h5py.File(tmp_path / "density.h5", "a") as f:
        f.attrs["quality_reference"] = 1.5
    with runfiles.open_run(str(tmp_path / "density.h5")) as f, pytest.raises(runfiles.BadInput, match="quality_reference"):
        runfiles.quality_reference(f)


def test_ratio():
    assert runfiles.ratio(0.3, 0.1) == pytest.approx(3.0)
    assert runfiles.ratio(0.3, None) is None
    assert runfiles.ratio(0.05, 0.0) is None  # a binary guide: no finite ratio
    assert runfiles.ratio(math.nan, 0.1) is None
    assert runfiles.spread([2.0, 4.0]) == (3.0, 2.0, 4.0, 1.0)
    assert runfiles.spread([2.0, None]) is None and runfiles.spread([]) is None


def test_a_nan_z_lower_bound_is_an_objective_without_one(tmp_path):
    # The recorder writes NaN under density (framework/objective/density.h); every reader takes
    # it as "no bound", so the analysis of a density run draws it without z / z_LB.
    fake_runs.make_run(tmp_path / "density.h5", z_lower_bound=math.nan)
    with runfiles.open_run(str(tmp_path / "density.h5")) as f:
        assert runfiles.z_lower_bound(f) is None
        assert runfiles.summary(f)["z_lower_bound"] is None
    r = subprocess.run([sys.executable, os.path.join(HERE, "..", "..", "analysis", "convergence.py"), str(tmp_path / "density.h5"),
                        "-o", str(tmp_path / "c.png")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "c.png").stat().st_size > 10000


@pytest.mark.parametrize("value", [-0.01, 0.51, "x"])
def test_a_bad_z_lower_bound_is_refused_naming_the_file_and_attribute(tmp_path, value):
    fake_runs.make_layered_run(tmp_path / "run.h5")
    with h5py.File(tmp_path / "run.h5", "r+") as f:
        f["layers/1"].attrs["z_lower_bound"] = value
    with runfiles.open_run(str(tmp_path / "run.h5")) as f:
        with pytest.raises(runfiles.BadInput, match=r"run\.h5: /layers/1 attribute z_lower_bound = .*\[0, 0\.5\]"):
            runfiles.z_lower_bound(runfiles.layers(f)[1][1])


def edit_index(path, fn):
    with h5py.File(path, "r+") as f:
        fn(f["summary"])


@pytest.mark.parametrize("change, message", [
    (lambda s: s.__delitem__("status"), "/summary/status: missing"),
    (lambda s: (s.__delitem__("seed"), s.create_dataset("seed", data=np.arange(3, dtype=np.uint64))),
     "/summary/seed: 3 rows, /summary/id has 8"),
    (lambda s: (s.__delitem__("point"), s.create_dataset("point", data=["{"] * 8, dtype=h5py.string_dtype())),
     "/summary/point: row 0: not a JSON object"),
    (lambda s: (s.__delitem__("z_final"), s.create_dataset("z_final", data=np.zeros((8, 2)))),
     "/summary/z_final: must be 1-D"),
])
def test_a_malformed_index_is_refused_naming_the_dataset(tmp_path, change, message):
    fake_runs.lambda_sweep(tmp_path)
    edit_index(tmp_path / "index.h5", change)
    with pytest.raises(runfiles.BadInput, match="index.h5: " + message.replace("/", r"\/")):
        runfiles.open_index(str(tmp_path / "index.h5"))


def test_a_run_missing_a_documented_dataset_is_refused_naming_it(tmp_path):
    fake_runs.make_run(tmp_path / "run.h5")
    with h5py.File(tmp_path / "run.h5", "r+") as f:
        del f["iterations/z_reference"]
    with runfiles.open_run(str(tmp_path / "run.h5")) as f:
        with pytest.raises(runfiles.BadInput, match=r"run\.h5: /iterations/z_reference: missing"):
            runfiles.iterations(f)


def test_a_bad_lower_bound_column_is_refused_naming_the_run(tmp_path):
    fake_runs.lambda_sweep(tmp_path, column=0.05)
    edit_index(tmp_path / "index.h5", lambda s: s["z_lower_bound"].__setitem__(3, 0.75))
    with pytest.raises(runfiles.BadInput, match=r"index\.h5: /summary/z_lower_bound of run-0003-abcdef03 = 0\.75: "
                                                r"must be a number in \[0, 0\.5\]"):
        runfiles.open_index(str(tmp_path / "index.h5"))


def test_a_flipped_byte_is_refused_at_once(tmp_path):
    # Issue 29, item 3: byte 47 (the superblock's checksum) flipped held h5py's SWMR open in
    # HDF5's metadata retries for minutes; the scripts refuse the file on one line, exit 2.
    from lightplan_support import STROKES, cli
    run = tmp_path / "run.h5"
    cli("optimize", "--guide", STROKES, "--size", "64x48", "--threads", "1", "--quiet", "--max-iterations", "100",
        "-o", run)
    data = bytearray(run.read_bytes())
    data[47] ^= 0xFF
    bad = tmp_path / "bad.h5"
    bad.write_bytes(bytes(data))
    script = os.path.join(HERE, "..", "..", "analysis", "convergence.py")
    # The script's own start (the interpreter, matplotlib, numpy, h5py), timed as --help, is what a
    # loaded machine stretches; the defect was HDF5's retries on top of it, for minutes.
    t0 = time.time()
    subprocess.run([sys.executable, script, "--help"], capture_output=True, timeout=60, check=True)
    start = time.time() - t0
    t0 = time.time()
    r = subprocess.run([sys.executable, script, str(bad), "-o", str(tmp_path / "c.png")], capture_output=True,
                       text=True, timeout=60)
    took = time.time() - t0
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert len(r.stderr.strip().splitlines()) == 1 and str(bad) in r.stderr, r.stderr
    assert took < start + 5, f"refused after {took:.1f} s (the script starts in {start:.1f} s)"


def test_a_damaged_global_heap_is_refused_before_hdf5_reads_it(tmp_path):
    # HDF5 reads string attributes from the file's global heap unchecked: a flipped byte in an
    # object's size there segfaulted h5py inside the attribute read. Refused in one line.
    fake_runs.make_run(tmp_path / "good.h5")
    data = bytearray((tmp_path / "good.h5").read_bytes())
    at = data.find(b"GCOL")
    assert at >= 0
    data[at + 16 + 9] ^= 0xFF  # the first object's size, its second byte: past the collection
    (tmp_path / "bad.h5").write_bytes(bytes(data))
    with runfiles.open_run(str(tmp_path / "good.h5")):
        pass
    with pytest.raises(runfiles.BadInput, match=r"bad\.h5: damaged: a global heap at byte \d+: object 1 is larger"):
        runfiles.open_run(str(tmp_path / "bad.h5"))
