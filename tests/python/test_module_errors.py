"""Every error path of the lightplan module: the project's one-line input errors arrive as
ValueError with the CLI's message; wrong arrays are TypeError/ValueError, never a crash."""
import json

import numpy as np
import pytest

from lightplan_support import SHAPES3, STROKES, cli_error, module, random_pattern, random_rows


@pytest.fixture
def lp():
    return module()


def message(excinfo):
    return str(excinfo.value)


def test_input_errors_carry_the_cli_message(lp, tmp_path):
    p = random_pattern(lp, n=3, width=64, height=48)
    p.save(tmp_path / "p.json")
    missing = tmp_path / "missing.png"
    with pytest.raises(ValueError) as e:
        lp.load_guide(missing, size=(64, 48))
    assert message(e) == cli_error("score", tmp_path / "p.json", "--guide", missing)
    bad = tmp_path / "bad.json"
    doc = json.loads(p.to_json())
    doc["instances"][1]["scale"] = -2
    bad.write_text(json.dumps(doc))
    with pytest.raises(ValueError) as e:
        lp.Pattern.load(bad)
    assert message(e) == cli_error("score", bad, "--guide", STROKES)
    assert "/instances/1/scale" in message(e)
    with pytest.raises(ValueError) as e:
        lp.Pattern.from_json(json.dumps(doc), source=str(bad))
    assert message(e) == cli_error("score", bad, "--guide", STROKES)
    with pytest.raises(ValueError, match="does not match|aspect|384"):
        lp.load_guide(STROKES, size=(64, 64))
    with pytest.raises(ValueError, match="channel"):
        lp.load_guide(STROKES, channel="purple")
    with pytest.raises(ValueError, match="unknown built-in shape"):
        lp.load_shapes(["builtin:hexagon"])
    with pytest.raises(ValueError):
        lp.load_shapes([str(tmp_path / "none.glb")])
    with pytest.raises(ValueError, match="malformed JSON"):
        lp.Pattern.from_json("{not json")


def test_objective_errors(lp):
    guide = lp.load_guide(STROKES, size=(64, 48))
    with pytest.raises(ValueError, match="mean_abs"):  # the message lists the known types
        lp.objective("mean_squares", guide, SHAPES3)
    with pytest.raises(ValueError, match="sigma"):
        lp.objective("density", guide, SHAPES3, sigma=-1)
    with pytest.raises(ValueError, match="colour|unknown|not an option|key"):
        lp.objective("mean_abs", guide, SHAPES3, colour=1)
    with pytest.raises(TypeError):
        lp.objective("mean_abs", (guide * 255).astype(np.uint8), SHAPES3)
    with pytest.raises(ValueError):
        lp.objective("mean_abs", guide[None], SHAPES3)
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        lp.objective("mean_abs", guide * 2, SHAPES3)
    with pytest.raises(TypeError):
        lp.objective("mean_abs", [[0.5]], SHAPES3)
    obj = lp.objective("mean_abs", guide, SHAPES3)
    with pytest.raises(ValueError, match="64x48"):
        obj.evaluate(random_pattern(lp, n=3, width=32, height=48))
    p = random_pattern(lp, n=3, width=64, height=48)
    p.instances["shape"][1] = 7
    with pytest.raises(ValueError, match=r"instances\[1\]\.shape = 7"):
        obj.evaluate(p)
    p.instances["shape"][1] = 0
    p.instances["x"][2] = np.nan
    with pytest.raises(ValueError, match=r"instances\[2\]\.x = NaN"):
        obj.evaluate(p)
    with pytest.raises(ValueError, match=r"instances\[2\]\.x"):
        lp.render(p)
    p.instances["x"][2] = 3
    p.instances["scale"][0] = 0
    with pytest.raises(ValueError, match="scale = 0: must be > 0"):
        obj.reference(p)
    p.instances["scale"][0] = 5
    ref = obj.reference(p)
    with pytest.raises(ValueError, match="outside the reference's 3 instances"):
        ref.evaluate(lp.Change(removed=[3]))
    with pytest.raises(ValueError, match="ascend"):
        ref.evaluate_many([lp.Change(removed=[2, 1])])
    with pytest.raises(ValueError, match="both replaced and removed"):
        ref.apply(lp.Change(replace_index=[1], replace=random_rows(1, 64, 48), removed=[1]))
    with pytest.raises(ValueError, match="outside"):
        ref.evaluate_many(lp.ChangeBatch([0, 5], random_rows(2, 64, 48)))
    with pytest.raises(TypeError, match="Change like the first"):
        ref.evaluate_many([lp.Change(), p])
    with pytest.raises(TypeError):
        ref.evaluate_many("changes")
    with pytest.raises(TypeError, match="takes patterns"):
        obj.evaluate_many([lp.Change()])
    with pytest.raises(ValueError, match="threads"):
        obj.evaluate_many([p], threads=-1)
    assert ref.z == obj.evaluate(p)  # nothing above changed the state


def test_array_errors(lp):
    with pytest.raises(TypeError, match="dtype"):
        lp.load_guide(np.zeros((4, 4), dtype=complex))
    with pytest.raises(TypeError, match="dtype"):
        lp.load_guide(np.zeros((4, 4), dtype=bool))
    with pytest.raises(TypeError, match="dtype"):
        lp.load_guide(np.zeros((4, 4), dtype=np.int32))
    with pytest.raises(ValueError, match="channels"):
        lp.load_guide(np.zeros((4, 4, 5), dtype=np.uint8))
    with pytest.raises(ValueError, match="dimensions"):
        lp.load_guide(np.zeros(4, dtype=np.uint8))
    with pytest.raises(ValueError, match="side"):
        lp.load_guide(np.zeros((0, 4), dtype=np.uint8))
    with pytest.raises(ValueError, match="alpha"):
        lp.load_guide(np.zeros((4, 4, 3), dtype=np.uint8), channel="alpha")
    with pytest.raises(ValueError, match="size"):
        lp.load_guide(np.zeros((4, 4), dtype=np.uint8), size=(0, 4))
    with pytest.raises(TypeError):
        lp.load_guide(12)
    with pytest.raises(ValueError, match=r"shape \(N, 10\)"):
        lp.Pattern(16, 16, SHAPES3, np.zeros((3, 9)))
    with pytest.raises(TypeError, match="dtype"):
        lp.Pattern(16, 16, SHAPES3, np.array(["a", "b"]))
    with pytest.raises(ValueError, match="whole number"):
        lp.Pattern(16, 16, SHAPES3, [[1, 1, 5, 0, 0, 0, 0.5, 1, 1, 1]])
    with pytest.raises(ValueError, match=r"color\[1\]"):
        lp.Pattern(16, 16, SHAPES3, [[1, 1, 5, 0, 0, 0, 1, 1, 2, 1]])
    with pytest.raises(ValueError, match="16384"):
        lp.Pattern(0, 16)
    with pytest.raises(ValueError, match="at least one"):
        lp.Pattern(16, 16, [])
    p = lp.Pattern(16, 16, SHAPES3, [[1, 1, 5, 0, 0, 0, 1, 1, 1, 1]])
    with pytest.raises(ValueError, match="shape"):
        p.instances = [[1, 1, 5, 0, 0, 0, 3, 1, 1, 1]]
    assert len(p) == 1 and p.instances["shape"][0] == 1  # a refused assignment changes nothing
    with pytest.raises(ValueError, match=r"pattern\.instances\[1\]\.scale = 0: must be > 0"):
        p.instances = np.array([(1, 1, 5, (0, 0, 0), 0, (1, 1, 1)), (1, 1, 0, (0, 0, 0), 0, (1, 1, 1))], lp.instance_dtype)
    with pytest.raises(TypeError, match="integers"):
        lp.ChangeBatch([0.5], random_rows(1, 16, 16))
    with pytest.raises(TypeError, match="integers"):
        lp.ChangeBatch([0], random_rows(1, 16, 16), op=[0.5])
    with pytest.raises(TypeError):
        lp.Change(removed="ab")
    with pytest.raises(TypeError):
        lp.objective("mean_abs", np.zeros((4, 4), np.float32), 5)
    with pytest.raises(ValueError, match="indices but"):
        lp.ChangeBatch([0, 1], random_rows(3, 16, 16))
    with pytest.raises(ValueError, match="op"):
        lp.ChangeBatch([0], random_rows(1, 16, 16), op=[4])
    with pytest.raises(ValueError, match="not an index"):
        lp.ChangeBatch([-1], random_rows(1, 16, 16))
    with pytest.raises(ValueError, match="entries"):
        lp.Change(replace_index=[0, 1], replace=random_rows(1, 16, 16))
    with pytest.raises(ValueError, match="r, g, b"):
        lp.render(p, binary=False, background=(2, 0, 0))
    with pytest.raises(ValueError, match="subsamples"):
        lp.render(p, binary=False, subsamples=0)
    with pytest.raises(ValueError, match="shape"):
        lp.render(p, shapes=lp.load_shapes(["builtin:circle"]))


def test_pattern_load_refuses_a_named_pipe(lp, tmp_path):
    # Issue 29, item 6: Pattern.load of a FIFO with no writer blocked in open() for good.
    import os
    import subprocess
    import sys
    fifo = tmp_path / "pf.json"
    os.mkfifo(fifo)
    code = f"import lightplan\ntry: lightplan.Pattern.load({str(fifo)!r})\nexcept ValueError as e: print(e)"
    r = subprocess.run(["/usr/bin/python3", "-c", code], capture_output=True, text=True, timeout=20,
                       env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
    assert r.stdout.strip() == f"{fifo}: is a FIFO (named pipe), expected a JSON file", r.stdout + r.stderr
