"""Makes the `lightplan` Python module (python/, built into BUILD/python) importable for the
tests: LIGHTPLAN_PYTHON names its folder, else the folder beside the LIGHTPLAN binary's tree
(build/release/python). Where the module is absent its tests skip, unless LIGHTPLAN_PYTHON or
LIGHTPLAN was set (scripts/test.sh sets LIGHTPLAN): then they fail, so a broken build cannot
pass as skipped."""
import os
import signal
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))


def module_folder():
    if os.environ.get("LIGHTPLAN_PYTHON"):
        return os.path.abspath(os.environ["LIGHTPLAN_PYTHON"])
    binary = os.environ.get("LIGHTPLAN", os.path.join(ROOT, "build", "release", "lightplan"))
    return os.path.join(os.path.dirname(os.path.abspath(binary)), "python")


sys.path.insert(0, module_folder())


@pytest.fixture
def python_takes_ctrl_c():
    """SIGINT as an interactive interpreter has it, for a test that sends Ctrl-C: a process started
    in the background by a non-interactive shell (`cmd &`, a CI runner's job, nohup'd scripts)
    inherits SIGINT ignored, and Python then installs no handler: os.kill(SIGINT) and
    _thread.interrupt_main() do nothing, and all three Ctrl-C tests failed DID NOT RAISE."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)
