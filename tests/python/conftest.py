"""Makes the `lightplan` Python module (python/, built into BUILD/python) importable for the
tests: LIGHTPLAN_PYTHON names its folder, else the folder beside the LIGHTPLAN binary's tree
(build/release/python). Where the module is absent its tests skip, unless LIGHTPLAN_PYTHON or
LIGHTPLAN was set (scripts/test.sh sets LIGHTPLAN): then they fail, so a broken build cannot
pass as skipped."""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))


def module_folder():
    if os.environ.get("LIGHTPLAN_PYTHON"):
        return os.path.abspath(os.environ["LIGHTPLAN_PYTHON"])
    binary = os.environ.get("LIGHTPLAN", os.path.join(ROOT, "build", "release", "lightplan"))
    return os.path.join(os.path.dirname(os.path.abspath(binary)), "python")


sys.path.insert(0, module_folder())
