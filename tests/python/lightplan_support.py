"""Shared by the tests of the `lightplan` module: the module itself (or a skip/fail, see
conftest.py), the CLI binary, and small inputs."""
import json
import os
import subprocess

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
ASSETS = os.path.join(ROOT, "experiments", "assets")
STROKES = os.path.join(ASSETS, "strokes.png")  # 512x384
SHAPES3 = ["builtin:triangle", "builtin:square", "builtin:circle"]


def module():
    try:
        import lightplan
    except ImportError as e:
        if os.environ.get("LIGHTPLAN_PYTHON") or os.environ.get("LIGHTPLAN"):
            pytest.fail(f"cannot import the lightplan module: {e}")
        pytest.skip(f"the lightplan module is not built ({e})")
    return lightplan


def binary():
    b = os.path.abspath(os.environ.get("LIGHTPLAN", os.path.join(ROOT, "build", "release", "lightplan")))
    if not os.access(b, os.X_OK):
        pytest.skip(f"no lightplan binary at {b} (set LIGHTPLAN)")
    return b


def cli(*args, check=True):
    r = subprocess.run([binary(), *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"lightplan {' '.join(map(str, args))}: exit {r.returncode}: {r.stderr}")
    return r


def cli_error(*args):
    """The one-line message of a CLI input error (exit 2), after 'lightplan: error: '."""
    r = cli(*args, check=False)
    assert r.returncode == 2, (r.returncode, r.stderr)
    line = r.stderr.strip().splitlines()[-1]
    prefix = "lightplan: error: "
    assert line.startswith(prefix), line
    return line[len(prefix):]


def random_rows(n, width, height, shapes=3, seed=0):
    """n instances as rows of (x, y, scale, rx, ry, rz, shape, r, g, b)."""
    rng = np.random.default_rng(seed)
    rows = np.zeros((n, 10))
    rows[:, 0] = rng.uniform(0, width, n)
    rows[:, 1] = rng.uniform(0, height, n)
    rows[:, 2] = rng.uniform(4, 30, n)
    rows[:, 3:5] = rng.uniform(-30, 30, (n, 2))
    rows[:, 5] = rng.uniform(-180, 180, n)
    rows[:, 6] = rng.integers(0, shapes, n)
    rows[:, 7:10] = rng.uniform(0, 1, (n, 3))
    return rows


def random_pattern(lp, n=40, width=128, height=96, seed=0, shapes=SHAPES3):
    return lp.Pattern(width, height, shapes, random_rows(n, width, height, len(shapes), seed))
