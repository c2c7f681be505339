"""lightplan.optimize and Python strategies: the CLI's run files (analysis/ reads them), every
registered strategy, Python observers that stop a run, a Python random search that is
deterministic at any thread count, and exceptions from Python that end the run cleanly."""
import json
import os
import sys

import h5py
import numpy as np
import pytest

from lightplan_support import ROOT, SHAPES3, STROKES, cli, module

sys.path.insert(0, os.path.join(ROOT, "analysis"))
import runfiles  # noqa: E402

SMALL = {"size": [64, 48], "stop": {"max_iterations": 30, "max_seconds": 0}, "track": {"preview": False}}


@pytest.fixture
def lp():
    return module()


class RandomSearch:
    """One-instance moves drawn from (seed, iteration) only: the same run at any thread count."""
    name = "py_random"
    candidates = 32
    options = {"sigma": 2.0}

    def begin(self, info):
        self.seed, self.width, self.height = info["seed"], info["width"], info["height"]
        self.shapes = len(info["shapes"])

    def prepare(self, reference, z):
        self.count = len(reference)

    def propose(self, reference, iteration, count):
        rng = np.random.default_rng([self.seed, iteration])
        rows = np.zeros((count, 10))
        rows[:, 0] = rng.uniform(0, self.width, count)
        rows[:, 1] = rng.uniform(0, self.height, count)
        rows[:, 2] = rng.uniform(4, 14, count)
        rows[:, 5] = rng.uniform(-180, 180, count)
        rows[:, 6] = rng.integers(0, self.shapes, count)
        rows[:, 7:10] = 1
        if self.count == 0:
            return lp_module().ChangeBatch(np.zeros(count, int), rows, np.full(count, 2))
        op = rng.integers(0, 3, count)
        index = rng.integers(0, self.count, count)
        moved = reference.instances[index]
        moved["x"] += rng.normal(0, self.options["sigma"], count)
        moved["y"] += rng.normal(0, self.options["sigma"], count)
        replace = op == 0
        rows[replace, 0], rows[replace, 1] = moved["x"][replace], moved["y"][replace]
        rows[replace, 2], rows[replace, 6] = moved["scale"][replace], moved["shape"][replace]
        return lp_module().ChangeBatch(index, rows, op)


def lp_module():
    import lightplan
    return lightplan


def test_every_registered_strategy_writes_a_run_file_analysis_reads(lp, tmp_path):
    for name in lp.strategy_names():
        out = tmp_path / f"{name}.h5"
        config = dict(SMALL, strategy={"type": name}, stop={"max_iterations": 5, "max_seconds": 0})
        r = lp.optimize(config, guide=STROKES, shapes=SHAPES3, run_file=out, seed=3)
        assert r.files == [str(out), str(tmp_path / f"{name}.pattern.json"), str(tmp_path / f"{name}.png")]
        with runfiles.open_run(out) as f:
            s = runfiles.summary(f)
        assert s["status"] == "done" and s["strategy"] == name
        assert s["z_final"] == r.z_final
        assert lp.Pattern.load(tmp_path / f"{name}.pattern.json") == r.pattern


def test_optimize_equals_the_cli(lp, tmp_path):
    config = dict(SMALL, strategy={"type": "random_search", "candidates": 6}, seed=5, threads=2)
    (tmp_path / "c.json").write_text(json.dumps(config))
    cli("optimize", tmp_path / "c.json", "--guide", STROKES, "-o", tmp_path / "cli.h5", "--quiet")
    r = lp.optimize(str(tmp_path / "c.json"), guide=STROKES, run_file=tmp_path / "py.h5")
    with h5py.File(tmp_path / "cli.h5") as a, h5py.File(tmp_path / "py.h5") as b:
        ia, ib = runfiles.iterations(a), runfiles.iterations(b)
        np.testing.assert_array_equal(ia["z_reference"], ib["z_reference"])
        np.testing.assert_array_equal(ia["z_candidates"], ib["z_candidates"])
        assert a.attrs["strategy"] == b.attrs["strategy"] and a.attrs["schema_version"] == b.attrs["schema_version"]
        assert json.loads(a.attrs["config"]) == json.loads(b.attrs["config"])
    assert lp.Pattern.load(tmp_path / "cli.pattern.json") == r.pattern


def test_python_observer_sees_every_iteration_and_stops_the_run(lp, tmp_path):
    seen = []

    def watch(record):
        seen.append(record)
        return record["iteration"] == 6

    r = lp.optimize(dict(SMALL, strategy={"type": "random_search", "candidates": 4}), guide=STROKES,
                    run_file=tmp_path / "run.h5", observers=[watch])
    assert r.reason == "observer" or "observer" in r.reason
    assert [s["iteration"] for s in seen] == list(range(7)) and r.iterations == 7
    assert len(seen[0]["z_candidates"]) == 4 and seen[-1]["z_reference"] == r.z_final
    with runfiles.open_run(tmp_path / "run.h5") as f:
        s = runfiles.summary(f)
        assert s["status"] == "stopped" and s["iterations"] == 7
        np.testing.assert_array_equal(s["z_reference"], [x["z_reference"] for x in seen])


def test_python_random_search_is_deterministic_and_recorded(lp, tmp_path):
    curves = []
    for threads in (1, 2, 2):
        out = tmp_path / f"run{threads}_{len(curves)}.h5"
        r = lp.optimize(SMALL, guide=STROKES, shapes=SHAPES3, run_file=out, strategy=RandomSearch(), seed=7, threads=threads)
        with runfiles.open_run(out) as f:
            s = runfiles.summary(f)
            assert s["status"] == "done" and s["strategy"] == "py_random"
            assert f.attrs["threads"] == threads
            assert runfiles.text(f["stages/0"].attrs["type"]) == "py_random"
            assert json.loads(runfiles.text(f["stages/0"].attrs["options"])) == {"sigma": 2.0}
            curves.append((s["z_reference"], runfiles.iterations(f)["z_candidates"], r.pattern))
        assert s["z_final"] < s["z_initial"] and s["accepted"] > 0
    for z, cand, pattern in curves[1:]:
        np.testing.assert_array_equal(z, curves[0][0])
        np.testing.assert_array_equal(cand, curves[0][1])
        assert pattern == curves[0][2]
    # Another seed, another run.
    r = lp.optimize(SMALL, guide=STROKES, strategy=RandomSearch(), seed=8)
    assert r.pattern != curves[0][2]
    # The analysis scripts read the Python strategy's run file.
    table = tmp_path / "table.md"
    out = __import__("subprocess").run([sys.executable, os.path.join(ROOT, "analysis", "strategy_table.py"),
                                        str(tmp_path / "run1_0.h5"), "-o", str(table)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "py_random" in table.read_text()


def test_python_strategy_candidates_are_scored_as_the_objective_scores_them(lp):
    """Every z the loop reports for a Python candidate is the objective's value of that candidate."""
    guide = lp.load_guide(STROKES, size=(64, 48))
    obj = lp.objective("mean_abs", guide, SHAPES3)
    log = []

    class Recording(RandomSearch):
        def propose(self, reference, iteration, count):
            batch = super().propose(reference, iteration, count)
            log.append(obj.reference(reference).evaluate_many(batch))
            return batch

    seen = []
    lp.optimize(dict(SMALL, stop={"max_iterations": 8, "max_seconds": 0}), guide=STROKES, strategy=Recording(),
                observers=lambda r: seen.append(r["z_candidates"].copy()))
    assert len(seen) == 8
    for a, b in zip(log, seen):
        np.testing.assert_array_equal(a, b)


def test_proposing_patterns_and_changes(lp):
    class Whole:
        candidates = 3

        def propose(self, reference, iteration, count):
            rows = np.array([[20 + k, 20, 10, 0, 0, 0, 0, 1, 1, 1] for k in range(count)], float)
            return [lp.Pattern(reference.width, reference.height, reference.shapes, rows[: k + 1]) for k in range(count)]

    r = lp.optimize(SMALL, guide=STROKES, strategy=Whole())
    assert r.iterations == 30 and len(r.pattern) in (1, 2, 3)

    class Changes:
        candidates = 2
        accepted = 0

        def propose(self, reference, iteration, count):
            rows = np.array([[10 + iteration, 10, 6, 0, 0, 0, 2, 1, 1, 1]], float)
            return [lp.Change(added=rows), lp.Change()]

        def accept(self, z_best, z_reference, iteration):
            self.accepted += 1
            return iteration < 5

    s = Changes()
    r = lp.optimize(SMALL, guide=STROKES, strategy=s)
    assert s.accepted == 30 and r.accepted == 5


def test_exceptions_from_python_end_the_run_cleanly(lp, tmp_path):
    class Boom(Exception):
        pass

    def observer(record):
        if record["iteration"] == 3:
            raise Boom("from the observer")

    with pytest.raises(Boom, match="from the observer"):
        lp.optimize(dict(SMALL, strategy={"type": "local_search"}), guide=STROKES, run_file=tmp_path / "a.h5", observers=observer)

    class Failing(RandomSearch):
        def propose(self, reference, iteration, count):
            if iteration == 4:
                raise Boom("from propose")
            return super().propose(reference, iteration, count)

    with pytest.raises(Boom, match="from propose"):
        lp.optimize(SMALL, guide=STROKES, run_file=tmp_path / "b.h5", strategy=Failing())
    for name, rows in (("a", 4), ("b", 4)):
        with runfiles.open_run(tmp_path / f"{name}.h5") as f:  # closed, readable, marked failed
            assert runfiles.text(f.attrs["status"]) == "failed"
            assert len(runfiles.iterations(f)["z_reference"]) == rows
            assert "Boom" in runfiles.text(f.attrs["stop_reason"])
        assert not (tmp_path / f"{name}.pattern.json").exists()

    class Short(RandomSearch):
        def propose(self, reference, iteration, count):
            return super().propose(reference, iteration, count - 1) if iteration == 2 else super().propose(reference, iteration, count)

    with pytest.raises(ValueError, match="returned 31 candidates at iteration 2; expected candidates = 32"):
        lp.optimize(SMALL, guide=STROKES, strategy=Short())

    class BadIndex(RandomSearch):
        def propose(self, reference, iteration, count):
            return lp.ChangeBatch(np.full(count, 10**6), np.zeros((count, 10)) + [1, 1, 5, 0, 0, 0, 0, 1, 1, 1])

    with pytest.raises(ValueError, match="outside the reference"):
        lp.optimize(SMALL, guide=STROKES, strategy=BadIndex())
    with pytest.raises(TypeError, match="propose"):
        lp.optimize(SMALL, guide=STROKES, strategy=object())
    with pytest.raises(TypeError, match="ChangeBatch"):
        lp.optimize(SMALL, guide=STROKES, strategy=type("Bad", (), {"propose": lambda self, r, i, c: 3})())


def test_optimize_input_errors(lp, tmp_path):
    (tmp_path / "c.json").write_text(json.dumps({"strategy": {"type": "random_search", "lambda_x": 1}}))
    with pytest.raises(ValueError) as e:
        lp.optimize(str(tmp_path / "c.json"), guide=STROKES, run_file=tmp_path / "r.h5")
    assert str(e.value) == cli_message("optimize", tmp_path / "c.json", "--guide", STROKES, "-o", tmp_path / "r2.h5")
    assert not (tmp_path / "r.h5").exists()
    with pytest.raises(ValueError, match="no guide image"):
        lp.optimize({})
    with pytest.raises(ValueError, match="strategy="):
        lp.optimize({"strategy": {"type": "local_search"}}, guide=STROKES, strategy=RandomSearch())
    with pytest.raises(ValueError, match="seed"):
        lp.optimize(SMALL, guide=STROKES, seed=-1)
    lp.optimize(SMALL, guide=STROKES, run_file=tmp_path / "x.h5")
    with pytest.raises(ValueError, match="exists"):
        lp.optimize(SMALL, guide=STROKES, run_file=tmp_path / "x.h5")
    with pytest.raises(TypeError):
        lp.optimize(12)
    with pytest.raises(TypeError, match="observers"):
        lp.optimize(SMALL, guide=STROKES, observers=[3])


def cli_message(*args):
    from lightplan_support import cli_error
    return cli_error(*args)


def test_ctrl_c_stops_the_run_cleanly_and_is_raised(lp, tmp_path, python_takes_ctrl_c):
    import _thread
    import threading
    import time

    # Ctrl-C as the interpreter takes it (no OS signal), sent once the run is under way (its run
    # file is there), and a run that cannot end by itself first (no convergence, 60 s): a timer
    # fixed at 0.5 s after the test began raced the run's start and its convergence at load.
    run = tmp_path / "run.h5"

    def send():
        while not run.exists():
            time.sleep(0.005)
        _thread.interrupt_main()

    threading.Thread(target=send, daemon=True).start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        lp.optimize(dict(SMALL, stop={"max_seconds": 60, "converge": False}), guide=STROKES, run_file=run)
    assert time.monotonic() - t0 < 30  # not the 60 s limit: the run stopped at the Ctrl-C
    with runfiles.open_run(run) as f:
        assert (runfiles.text(f.attrs["status"]), runfiles.text(f.attrs["stop_reason"])) == ("stopped", "interrupted")
    assert (tmp_path / "run.pattern.json").exists()


def test_guide_as_an_array_runs_as_the_file_does(lp, tmp_path):
    config = dict(SMALL, strategy={"type": "random_search", "candidates": 6})
    a = lp.optimize(config, guide=STROKES, run_file=tmp_path / "file.h5", seed=4)
    b = lp.optimize(config, guide=lp.load_guide(STROKES, size=(64, 48)), run_file=tmp_path / "array.h5", seed=4)
    assert a.pattern == b.pattern and a.z_final == b.z_final
    with runfiles.open_run(tmp_path / "file.h5") as f, runfiles.open_run(tmp_path / "array.h5") as g:
        np.testing.assert_array_equal(runfiles.iterations(f)["z_reference"], runfiles.iterations(g)["z_reference"])
        assert runfiles.text(g.attrs["guide_path"]) == "(array)"
    # Any size: fitted to the render size as a file's pixels are.
    c = lp.optimize(dict(SMALL, stop={"max_iterations": 3, "max_seconds": 0}), guide=lp.load_guide(STROKES))
    assert (c.pattern.width, c.pattern.height) == (64, 48)
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        lp.optimize(SMALL, guide=np.full((48, 64), 2.0, np.float32))
    with pytest.raises(ValueError, match="array is for a config without layers"):
        lp.optimize({"layers": [{"name": "a"}, {"name": "b"}], "size": [64, 48]}, guide=lp.load_guide(STROKES, size=(64, 48)))


def test_a_run_bound_by_time_ends_once_converged(lp):
    # The same rule as the CLI's: 64x48 strokes settle in well under the 60 s cap, never before 2 s.
    r = lp.optimize(dict(SMALL, stop={"max_seconds": 60}), guide=STROKES)
    assert r.reason == "converged (no improvement)"
    assert 2.0 <= r.wall_s < 50
    # An iteration count is done exactly, whatever the rule would say.
    assert lp.optimize(dict(SMALL, stop={"max_iterations": 3000, "max_seconds": 0}), guide=STROKES).iterations == 3000


def test_a_shapes_warning_reaches_python_as_a_warning(lp, tmp_path):
    # The CLI prints a shape's warning on stderr; the module's caller gets it as a UserWarning
    # (it was printed on the interpreter's stderr, where warnings filters cannot reach it).
    box = os.path.join(ROOT, "tests/data/shapes/assimp/FBX/box.fbx")
    config = {"size": [48, 36], "seed": 1, "stop": {"max_iterations": 2}}
    with pytest.warns(UserWarning, match=r"box\.fbx: materials ignored \(1\)"):
        lp.optimize(config, guide=STROKES, shapes=[box], quiet=True)
