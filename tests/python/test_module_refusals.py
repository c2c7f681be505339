"""Issue 25's and 26's bad inputs through the module, as the CLI meets them: in_motion's T below
1 or above the loop, a base that is no objective, density's sigma at or below 0 or wider than the
render, a convergence window <= 0 or a threshold outside [0, 1), T states over the memory budget. Each is one ValueError line
naming the field (lp.objective: its block's pointer; lp.optimize: "config: /objective/..."), and
lp.optimize writes nothing: no run file, no pattern, no image, no folder for them."""
import numpy as np
import pytest

from lightplan_support import module

IN_MOTION = {"type": "in_motion", "base": {"type": "mean_abs"}}
OBJECTIVE_CASES = [
    (dict(IN_MOTION, frames=0), "/frames = 0: must be an integer in [1, 1024]"),
    (dict(IN_MOTION, frames=20, loop=10), "/frames = 20: must be at most the loop's 10 frames"),
    ({"type": "in_motion", "base": {"type": "nope"}}, '/base/type = "nope": unknown objective'),
    ({"type": "in_motion", "base": {"type": "in_motion"}}, "must be an objective of one frame"),
    ({"type": "density", "sigma": 0}, "/sigma = 0: must be in [0.25, 64]"),
    ({"type": "density", "sigma": -1}, "/sigma = -1: must be in [0.25, 64]"),
    ({"type": "density", "sigma": 30}, "/sigma = 30: must be at most 10.666666666666666 for a 32x24 render"),
]
STOP_CASES = [
    ({"converge_window_s": 0}, "/stop/converge_window_s = 0: must be > 0"),
    ({"converge_window_s": -2}, "/stop/converge_window_s = -2: must be > 0"),
    ({"converge_threshold": 1}, "/stop/converge_threshold = 1: must be in [0, 1)"),
    ({"converge_threshold": -0.01}, "/stop/converge_threshold = -0.01: must be in [0, 1)"),
]


@pytest.fixture
def lp():
    return module()


def refusal_guide():
    guide = np.zeros((24, 32), dtype=np.float32)
    guide[6:18, 8:24] = 1.0
    return guide


def one_line(e):
    text = str(e.value)
    assert "\n" not in text, text
    return text


@pytest.mark.parametrize("block,line", OBJECTIVE_CASES)
def test_a_bad_objective_block_is_one_line_naming_its_field(lp, block, line):
    with pytest.raises(ValueError) as e:
        lp.objective(block, refusal_guide(), ["builtin:circle"])
    assert line in one_line(e)


@pytest.mark.parametrize("config,line", [({"objective": b}, "/objective" + l) if l.startswith("/") else
                                         ({"objective": b}, l) for b, l in OBJECTIVE_CASES] +
                         [({"stop": s}, l) for s, l in STOP_CASES])
def test_a_refused_run_writes_nothing(lp, tmp_path, config, line):
    config = dict(config, track={"preview": False})
    config.setdefault("stop", {})
    config["stop"] = dict(config["stop"], max_iterations=2)
    with pytest.raises(ValueError) as e:
        lp.optimize(config, guide=refusal_guide(), shapes=["builtin:circle"], run_file=tmp_path / "runs" / "r.h5")
    text = one_line(e)
    assert text.startswith("config: /"), text
    assert line in text, text
    assert list(tmp_path.iterdir()) == []


def test_t_states_over_the_memory_budget_are_refused_before_any_is_made(lp, tmp_path):
    config = {"size": [2048, 1536], "guide": {"aspect": "stretch"}, "track": {"preview": False},
              "objective": {"type": "in_motion", "frames": 1024, "loop": 2000}, "stop": {"max_iterations": 2}}
    with pytest.raises(ValueError) as e:
        lp.optimize(config, guide=refusal_guide(), shapes=["builtin:circle"], run_file=tmp_path / "runs" / "r.h5")
    assert "config: /objective/frames = 1024: 1024 frames' states" in one_line(e)
    assert list(tmp_path.iterdir()) == []
