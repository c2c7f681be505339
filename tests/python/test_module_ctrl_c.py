"""Ctrl-C in the module's long calls wins over what else they would raise: a warning made an
error (-W error) after the interrupt, and an argument being converted when it came. The Ctrl-C
is sent at a fixed point, never after a delay: by the importer's process (a stand-in that
signals its parent, then runs the real lightplan-import) while the call waits for it in C++, or
from inside the argument's own __fspath__."""
import os
import signal
import stat
import warnings

import h5py
import pytest

from lightplan_support import ROOT, STROKES, module

# Its skins and animations are ignored, each said as a warning.
WARNS = os.path.join(ROOT, "tests", "data", "shapes", "assimp", "Collada", "box_nested_animation.dae")


@pytest.fixture
def lp():
    return module()


@pytest.fixture
def ctrl_c_while_importing(lp, tmp_path, monkeypatch, python_takes_ctrl_c):
    """LIGHTPLAN_IMPORT_HELPER: lightplan-import, after a SIGINT to the process that started it."""
    real = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(lp.__file__))), "lightplan-import")
    helper = tmp_path / "ctrl-c-import"
    helper.write_text(f'#!/bin/sh\nkill -INT $PPID\nexec "{real}" "$@"\n')
    helper.chmod(helper.stat().st_mode | stat.S_IXUSR)
    monkeypatch.setenv("LIGHTPLAN_IMPORT_HELPER", str(helper))


def test_ctrl_c_wins_over_a_shape_warning_made_an_error(lp, ctrl_c_while_importing):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(KeyboardInterrupt):
            lp.load_shapes([WARNS])


def test_ctrl_c_wins_over_a_run_warning_made_an_error(lp, tmp_path, ctrl_c_while_importing):
    # The run loads the shape (the Ctrl-C comes), runs until it sees the Ctrl-C (it cannot end by
    # itself first: 60 s, no convergence), closes its file, then says the shape's warnings.
    config = {"size": [64, 48], "stop": {"max_seconds": 60, "converge": False}, "track": {"preview": False}}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(KeyboardInterrupt):
            lp.optimize(config, guide=STROKES, shapes=[WARNS], run_file=tmp_path / "run.h5")
    with h5py.File(tmp_path / "run.h5", "r") as f:
        assert (f.attrs["status"], f.attrs["stop_reason"]) == ("stopped", "interrupted")


def test_without_ctrl_c_the_warning_made_an_error_is_raised(lp):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(UserWarning, match="ignored"):
            lp.load_shapes([WARNS])


class CtrlCInFspath:
    def __fspath__(self):
        signal.raise_signal(signal.SIGINT)  # runs the handler before it returns: KeyboardInterrupt
        return "never.json"


def test_ctrl_c_while_a_path_argument_is_converted_is_a_keyboard_interrupt(lp, tmp_path, python_takes_ctrl_c):
    p = lp.Pattern(8, 8)
    with pytest.raises(KeyboardInterrupt):
        p.save(CtrlCInFspath())
    with pytest.raises(KeyboardInterrupt):
        lp.optimize(guide=STROKES, run_file=CtrlCInFspath())


class FailingFspath:
    def __fspath__(self):
        raise OSError("the path's own failure")


def test_a_path_arguments_own_error_reaches_the_caller_and_a_non_path_is_a_type_error(lp):
    p = lp.Pattern(8, 8)
    with pytest.raises(OSError, match="the path's own failure"):
        p.save(FailingFspath())
    with pytest.raises(TypeError):
        p.save(3)
