"""Opening an HDF5 file as an SWMR reader with HDF5's metadata retries cut (runfiles._open)."""
import os

import h5py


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
