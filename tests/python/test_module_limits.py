"""Issue #29, items 10, 11, 12 and 19: the module's limits and messages. The pattern file's
instance limit holds for every way into the module; a large change is scored by a full
evaluation and long calls stop at Ctrl-C; an observer's begin()/end() exceptions reach the
caller; a wrong argument is one line naming it."""
import os
import signal
import sys
import threading
import time

import h5py
import numpy as np
import pytest

from lightplan_support import SHAPES3, STROKES, module

ROW = np.array([10.0, 10.0, 5.0, 0, 0, 0, 0, 1, 1, 1])


def random_rows(n, width, height, scale):
    rng = np.random.default_rng(1)
    rows = np.zeros((n, 10))
    rows[:, 0], rows[:, 1] = rng.uniform(0, width, n), rng.uniform(0, height, n)
    rows[:, 2], rows[:, 5], rows[:, 7:] = scale, rng.uniform(0, 90, n), 1
    return rows


@pytest.fixture
def lp():
    return module()


@pytest.fixture
def limit():
    if os.environ.get("LIGHTPLAN_MEMORY_BUDGET"):
        pytest.skip("the limit below is the default budget's")
    return (1536 << 20) // 2048  # framework/pattern/pattern_io.h: 786,432


def one_line(e):
    text = str(e.value)
    assert "\n" not in text, text
    assert "Unable to cast" not in text and "incompatible" not in text, text
    return text


def test_the_instance_limit_holds_for_every_way_in(lp, limit):
    over = np.broadcast_to(ROW, (limit + 1, 10))
    p = lp.Pattern(64, 48)
    for make in (lambda: setattr(p, "instances", over), lambda: lp.Pattern(64, 48, instances=over),
                 lambda: lp.Change(added=over), lambda: lp.ChangeBatch(np.zeros(limit + 1, int), over, np.full(limit + 1, 2))):
        with pytest.raises(ValueError) as e:
            make()
        assert f"more than the limit of {limit}" in one_line(e)
    # Far beyond it, refused before a row is copied (10^8 rows took 7 GB and over 40 s).
    with pytest.raises(ValueError, match="limit"):
        p.instances = np.broadcast_to(ROW, (10**8, 10))
    # Below it, a change may not take a pattern past it.
    half = lp.Pattern(64, 48, instances=np.broadcast_to(ROW, (limit // 2 + 1, 10)))
    with pytest.raises(ValueError, match="limit"):
        half.with_change(lp.Change(added=np.broadcast_to(ROW, (limit // 2 + 1, 10))))


def test_a_large_change_is_scored_whole(lp):
    guide = lp.load_guide(STROKES, size=(512, 384))
    change = lp.Change(added=random_rows(300_000, 512, 384, 8.0))
    for name in lp.objective_names():
        o = lp.objective(name, guide, SHAPES3)
        ref = o.reference(lp.Pattern(512, 384))
        t0 = time.monotonic()
        z = ref.evaluate(change)
        took = time.monotonic() - t0
        changed = ref.pattern.with_change(change)
        t0 = time.monotonic()
        whole = o.evaluate(changed)
        took_whole = time.monotonic() - t0
        assert z == whole, name
        # A full evaluation takes about 0.05 s; the incremental path about 10 s, growing as N^2.
        # Timed against the full evaluation just after it, not against a fixed 2 s, which a loaded
        # machine passed (in_motion, 4.0 s at load 11).
        assert took < 10 * took_whole + 0.5, f"{name}: {took:.2f} s, a full evaluation {took_whole:.2f} s"
        assert ref.apply(change) == z


class Trigger:
    """A candidate list whose last item, once fetched, has Ctrl-C sent as soon as the calling
    thread is back in C++ (its Python frame is the caller's again): the signal arrives while the
    candidates are evaluated, whatever the machine's speed."""

    def __init__(self, items, caller):
        self.items, self.caller = items, caller

    def __len__(self):
        return len(self.items)

    def __getitem__(self, k):
        if k == len(self.items) - 1:
            main = threading.get_ident()

            def send():
                while sys._current_frames()[main].f_code is not self.caller:
                    time.sleep(0.001)
                os.kill(os.getpid(), signal.SIGINT)

            threading.Thread(target=send, daemon=True).start()
        return self.items[k]


def test_ctrl_c_stops_a_long_evaluate_many(lp, python_takes_ctrl_c):
    o = lp.objective("mean_abs", np.zeros((1024, 1024), np.float32), SHAPES3)
    p = lp.Pattern(1024, 1024, instances=random_rows(1000, 1024, 1024, 300.0))
    me = sys._getframe().f_code
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        o.evaluate_many(Trigger([p] * 1500, me), threads=1)  # 28 ms each: 40 s of work at one thread
    assert time.monotonic() - t0 < 20


class Raises:
    def __init__(self, where):
        self.where = where

    def begin(self, info):
        if self.where == "begin":
            raise RuntimeError("from begin")

    def end(self, summary):
        if self.where == "end":
            raise RuntimeError("from end")


def test_an_observer_whose_begin_or_end_raises_reaches_the_caller(lp, tmp_path):
    guide = lp.load_guide(STROKES, size=(64, 48))
    for where in ("begin", "end"):
        with pytest.raises(RuntimeError, match="from " + where):
            lp.optimize({"stop": {"max_iterations": 5}}, guide=guide, shapes=SHAPES3, observers=[Raises(where)],
                        run_file=tmp_path / f"{where}.h5")
    with h5py.File(tmp_path / "begin.h5", "r") as f:
        assert f.attrs["status"] == "failed"


class CtrlCInTheRun:
    """Sends Ctrl-C once the run is back in C++ after begin()."""

    def __init__(self, caller):
        self.caller = caller

    def begin(self, info):
        main = threading.get_ident()

        def send():
            while sys._current_frames()[main].f_code is not self.caller:
                time.sleep(0.001)
            os.kill(os.getpid(), signal.SIGINT)

        threading.Thread(target=send, daemon=True).start()


def test_ctrl_c_is_recorded_as_interrupted(lp, tmp_path, python_takes_ctrl_c):
    guide = lp.load_guide(STROKES, size=(64, 48))
    config = {"stop": {"max_seconds": 60, "converge": False}}
    with pytest.raises(KeyboardInterrupt):
        lp.optimize(config, guide=guide, shapes=SHAPES3, observers=[CtrlCInTheRun(sys._getframe().f_code)],
                    run_file=tmp_path / "run.h5")
    with h5py.File(tmp_path / "run.h5", "r") as f:
        assert (f.attrs["status"], f.attrs["stop_reason"]) == ("stopped", "interrupted")


def test_wrong_types_and_values_name_the_argument(lp):
    guide = lp.load_guide(STROKES, size=(64, 48))
    with pytest.raises(TypeError) as e:
        lp.objective("mean_abs", guide, None)
    assert one_line(e).startswith("shapes: ")
    with pytest.raises(TypeError) as e:
        lp.Pattern(64, 48, shapes=None)
    assert one_line(e).startswith("shapes: ")
    with pytest.raises(ValueError) as e:
        lp.load_guide(STROKES, size=(2**31, 1))
    assert one_line(e).startswith("size = (2147483648, 1): ")
    with pytest.raises(TypeError) as e:
        lp.load_guide(STROKES, size="64x48")
    assert one_line(e).startswith("size: ")
    nan_guide = guide.copy()
    nan_guide[3, 5] = np.nan
    with pytest.raises(ValueError) as e:
        lp.objective("mean_abs", nan_guide, SHAPES3)
    with pytest.raises(ValueError) as e:
        lp.load_guide(nan_guide)
    assert "NaN" in one_line(e) or "nan" in one_line(e)
    with pytest.raises(ValueError) as e:
        lp.objective("density", guide, SHAPES3, sigma=float("nan"))
    assert "malformed JSON" not in one_line(e) and "/sigma = nan" in one_line(e)
    with pytest.raises(ValueError) as e:
        lp.optimize({"stop": {"max_seconds": float("inf")}}, guide=guide, shapes=SHAPES3)
    assert "/stop/max_seconds = inf" in one_line(e)


class BadStrategy:
    candidates = 2

    def __init__(self, accept=True, candidates=2):
        self.answer, self.candidates = accept, candidates

    def propose(self, reference, iteration, count):
        return [lp_module().Change(added=ROW.reshape(1, 10)) for _ in range(count)]

    def accept(self, z_best, z_reference, iteration):
        return self.answer


def lp_module():
    import lightplan
    return lightplan


def test_a_python_strategy_of_the_wrong_types_is_told_which(lp):
    guide = lp.load_guide(STROKES, size=(64, 48))
    config = {"stop": {"max_iterations": 3}}
    with pytest.raises(TypeError) as e:
        lp.optimize(config, guide=guide, shapes=SHAPES3, strategy=BadStrategy(accept="yes"))
    assert "accept()" in one_line(e) and "str" in one_line(e)
    with pytest.raises(TypeError) as e:
        lp.optimize(config, guide=guide, shapes=SHAPES3, strategy=BadStrategy(candidates="many"))
    assert "candidates = 'many'" in one_line(e)
    r = lp.optimize(config, guide=guide, shapes=SHAPES3, strategy=BadStrategy(accept=np.bool_(True)))
    assert r.iterations == 3
