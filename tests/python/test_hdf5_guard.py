"""analysis/hdf5_guard.py's refusing(): what HDF5 raises on a file becomes one line naming it, but
a ValueError of the reader's own making (a bug in the reader, not damaged bytes) stays what it is."""
import os
import sys

import h5py
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "..", "analysis"))

import fake_runs  # noqa: E402
import hdf5_guard  # noqa: E402


class Damaged(hdf5_guard.Refused):
    pass


def test_a_value_error_from_the_readers_own_code_is_not_reported_as_a_damaged_file(tmp_path):
    fake_runs.make_run(tmp_path / "run.h5")

    @hdf5_guard.refusing(Damaged)
    def reader(path):
        with h5py.File(path, "r") as f:
            return int(f.attrs["status"])  # "done": the reader's mistake

    with pytest.raises(ValueError, match="invalid literal"):
        reader(str(tmp_path / "run.h5"))


def test_a_value_error_raised_in_h5py_is_one_line_naming_the_file(tmp_path):
    fake_runs.make_run(tmp_path / "run.h5")

    @hdf5_guard.refusing(Damaged)
    def reader(path):
        with h5py.File(path, "r") as f:
            f.create_group("x")  # HDF5 refuses it, as a ValueError raised in h5py

    with pytest.raises(Damaged, match=r"run\.h5: damaged: Unable to create group"):
        reader(str(tmp_path / "run.h5"))
