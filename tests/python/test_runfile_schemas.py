"""Issue 26 item 5 from Python: analysis/runfiles.py reads schema 4 (integer z sums over z_divisor,
/iterations/committed) bit for bit and the files earlier lightplan versions wrote (tests/data/runs)
as before; the analysis scripts plot both."""
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
ANALYSIS = os.path.join(ROOT, "analysis")
OLD = os.path.join(ROOT, "tests", "data", "runs")
sys.path.insert(0, HERE)
sys.path.insert(0, ANALYSIS)

import runfiles  # noqa: E402
from lightplan_support import cli  # noqa: E402


@pytest.fixture(scope="module")
def new_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("schema4")
    guide = os.path.join(ROOT, "experiments", "assets", "strokes.png")
    cli("optimize", "--guide", guide, "--size", "64x48", "--threads", "1", "--quiet", "--max-iterations", "200",
        "--set", "strategy.candidates=5", "--set", "track.preview=false", "-o", d / "run.h5")
    return d / "run.h5"


def test_schema_4_z_is_the_sum_over_the_divisor_bit_for_bit(new_run):
    with runfiles.open_run(new_run) as f:
        assert int(f.attrs["schema_version"]) == 4 and "z_min" not in f["iterations"]
        it = runfiles.iterations(f)
        s = runfiles.summary(f)
        divisor = f.attrs["z_divisor"]
        raw = f["iterations/z_reference_sum"][:]
        assert raw.dtype == np.int64 and f["iterations/z_reference_sum"].compression == "gzip"
        np.testing.assert_array_equal(it["z_reference"], raw / divisor)
        assert it["z_reference"][-1] == f.attrs["z_final"]  # the optimizer's double, exactly
        assert s["z_final"] == f.attrs["z_final"] and len(s["z_reference"]) == 200
        assert it["z_candidates"].shape == (200, 5) and np.all(it["z_candidates"].min(axis=1) == it["z_min"])
        assert list(f["iterations/committed"][:]) == [200, 200]


def test_readers_take_the_committed_rows_of_a_killed_file(new_run, tmp_path):
    # A killed run's compressed tables may hold more rows than were committed: the count rules.
    killed = tmp_path / "killed.h5"
    shutil.copy(new_run, killed)
    with h5py.File(killed, "r+") as f:
        f["iterations/committed"][...] = [37, 12]
        f.attrs["status"] = "running"
        for a in ("iterations", "evaluations", "accepted", "z_initial", "z_final", "wall_s"):
            del f.attrs[a]  # a killed run has no summary
    with runfiles.open_run(killed, live=True) as f:
        it = runfiles.iterations(f)
        assert {len(v) for k, v in it.items() if k not in ("z_candidates", "candidate_iteration")} == {37}
        assert len(it["z_candidates"]) == 12 and len(it["candidate_iteration"]) == 12
        assert runfiles.summary(f)["iterations"] == 37


def test_a_sum_column_without_its_divisor_is_refused_naming_it(new_run, tmp_path):
    bad = tmp_path / "bad.h5"
    shutil.copy(new_run, bad)
    with h5py.File(bad, "r+") as f:
        del f.attrs["z_divisor"]
    with runfiles.open_run(bad) as f:
        with pytest.raises(runfiles.BadInput, match="attribute z_divisor: missing"):
            runfiles.iterations(f)


@pytest.mark.parametrize("name, rows", [("flat_schema2.h5", {"": 200}), ("layered_schema3.h5", {"a": 80, "b": 80})])
def test_old_schema_files_read_as_before(name, rows):
    with runfiles.open_run(os.path.join(OLD, name)) as f:
        for layer, g in runfiles.layers(f):
            it = runfiles.iterations(g)
            assert len(it["z_min"]) == rows[layer] and it["z_min"].dtype == np.float64
            assert it["z_reference"][-1] == g.attrs["z_final"]
            assert runfiles.summary(g)["iterations"] == rows[layer]


@pytest.mark.parametrize("run", ["new", "flat_schema2.h5"])
def test_the_convergence_plot_reads_both_schemas(run, new_run, tmp_path):
    path = new_run if run == "new" else os.path.join(OLD, run)
    r = subprocess.run([sys.executable, os.path.join(ANALYSIS, "convergence.py"), str(path), "-o", str(tmp_path / "c.png")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "c.png").stat().st_size > 10000
