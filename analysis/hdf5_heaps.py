"""HDF5 1.10 (under h5py as under lightplan) reads string attributes from a file's global heap
without checking it: one flipped byte in an object's size or index there and the reader
segfaults. global_heap_problem() walks each collection as the format lays it out, as the C++
readers do (framework/track/hdf5_heaps.h, docs/limits.md), and says what does not hold together."""
import mmap
import os
import struct

_HEAP_HEADER = 16  # "GCOL", version, 3 reserved, 8-byte size
_OBJECT_HEADER = 16  # index, references, 4 reserved, 8-byte size
_MIN_HEAP = 4096


def _heap_problem(b, at):
    (size,) = struct.unpack_from("<Q", b, at + 8)
    if size < _MIN_HEAP or size > len(b) - at:
        return f"its size {size} leaves the file"
    end, p, seen = at + size, at + _HEAP_HEADER, set()
    while end - p >= _OBJECT_HEADER:
        index, obj = struct.unpack_from("<H", b, p)[0], struct.unpack_from("<Q", b, p + 8)[0]
        if index == 0:  # the free space, which ends the collection
            if obj != end - p:
                return "its free space does not end it"
            break
        if obj > end - p - _OBJECT_HEADER:
            return f"object {index} is larger than the collection"
        if index in seen:
            return f"object {index} appears twice"
        seen.add(index)
        p += _OBJECT_HEADER + (obj + 7) // 8 * 8
        if p > end:
            return f"object {index} runs past the collection"
    if seen and max(seen) > 2 * len(seen) + 64:
        return "an object index is out of range"
    return ""


def global_heap_problem(path):
    """'a global heap at byte N: what' for the first damaged collection of the file, else ''."""
    with open(path, "rb") as f:
        if os.fstat(f.fileno()).st_size == 0:
            return ""
        with mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ) as b:
            at = b.find(b"GCOL")
            while at >= 0 and len(b) - at >= _HEAP_HEADER:
                if b[at + 4:at + 8] == b"\x01\x00\x00\x00":  # "GCOL" inside compressed rows is no collection
                    problem = _heap_problem(b, at)
                    if problem:
                        return f"a global heap at byte {at}: {problem}"
                at = b.find(b"GCOL", at + 1)
    return ""
