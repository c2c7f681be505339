"""Opening a run file for reading: checked first (its global heap), then as an SWMR reader with
HDF5's metadata retries cut."""
import os

import h5py

import hdf5_heaps
from script_io import BadInput


# SWMR readers retry a failed metadata checksum 100 times with a doubling sleep: one flipped byte
# held the open for minutes. 4 tries cover a live file's torn read (as framework/track/hdf5_read.cpp).
READ_ATTEMPTS = 4


def _hdf5_library():
    """The libhdf5 mapped into this process (h5py's), for H5Pset_metadata_read_attempts."""
    import ctypes
    try:
        with open("/proc/self/maps") as maps:
            names = {line.split()[-1] for line in maps if "/libhdf5" in line and "_hl" not in line}
    except OSError:
        return None
    for name in sorted(names):
        try:
            lib = ctypes.CDLL(name)
            lib.H5Pset_metadata_read_attempts.argtypes = [ctypes.c_int64, ctypes.c_uint]
            return lib
        except (OSError, AttributeError):
            pass
    return None


def open_swmr(path):
    """An SWMR reader with the retries cut to READ_ATTEMPTS; None where they cannot be cut."""
    fapl = h5py.h5p.create(h5py.h5p.FILE_ACCESS)
    fapl.set_libver_bounds(h5py.h5f.LIBVER_LATEST, h5py.h5f.LIBVER_LATEST)
    lib = _hdf5_library()
    if lib is None or lib.H5Pset_metadata_read_attempts(fapl.id, READ_ATTEMPTS) < 0:
        return None
    fid = h5py.h5f.open(os.fsencode(path), h5py.h5f.ACC_RDONLY | h5py.h5f.ACC_SWMR_READ, fapl=fapl)
    return h5py.File(fid)


def open_checked(path):
    """A run, index or animation file opened for reading: refused as BadInput when it is not a file,
    its global heap is damaged, or HDF5 cannot open it."""
    if not os.path.isfile(path):
        raise BadInput(f"{path}: no such file")
    damaged = hdf5_heaps.global_heap_problem(path)  # before HDF5 reads it: a damaged heap segfaults it
    if damaged:
        raise BadInput(f"{path}: damaged: {damaged}")
    try:
        # SWMR: a run still being written (or killed) opens as it is on disk.
        f = open_swmr(path)
        return f if f is not None else h5py.File(path, "r", libver="latest", swmr=True)
    except OSError:
        try:
            return h5py.File(path, "r")
        except OSError as e:
            raise BadInput(f"{path}: not a readable HDF5 file ({e})") from None
