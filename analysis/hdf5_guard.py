"""What runfiles.py checks about a file beyond its layout (issue 29): no link or dataset of it
reaches another file (h5py follows external links, soft links through them, virtual datasets and
external raw storage silently, so a run file could answer with another file's data), and what
HDF5 raises on damaged bytes (KeyError "incorrect metadata checksum", OSError, RuntimeError) is
one line naming the file, as the C++ readers say it (framework/track/hdf5_read.h)."""
import functools
import os

import h5py

# h5py's own code: its Python modules' folder, and the name its compiled (Cython) modules give.
_H5PY_FOLDER = os.path.dirname(os.path.abspath(h5py.__file__)) + os.sep
_H5PY_COMPILED = "h5py" + os.sep


class Refused(Exception):
    """Raised with the one line; runfiles.BadInput derives from it."""


def _walk(g, seen):
    for name in g:
        link = g.get(name, getlink=True)
        path = f"{g.name.rstrip('/')}/{name}"
        if isinstance(link, h5py.ExternalLink):
            return f"{path} is an external link to {link.filename}:{link.path}"
        if isinstance(link, h5py.SoftLink):
            continue  # its target is in this file, where the walk meets it
        obj = g[name]
        if isinstance(obj, h5py.Group):
            key = obj.id.__hash__()
            if key not in seen:
                seen.add(key)
                found = _walk(obj, seen)
                if found:
                    return found
        elif isinstance(obj, h5py.Dataset):
            if obj.is_virtual:
                return f"{path} is a virtual dataset (it maps other files)"
            if obj.external:
                return f"{path} keeps its data in another file"
    return ""


def leaving(f):
    """'<object> is an external link to ...' (or a virtual dataset, external storage) for the first
    object of `f` that reaches another file, else ''."""
    return _walk(f, set())


def _from_h5py(e):
    """Whether `e` was raised in h5py (its innermost frame is h5py's): HDF5's refusal of damaged
    bytes, not a reader's own mistake."""
    tb, innermost = e.__traceback__, ""
    while tb is not None:
        innermost, tb = tb.tb_frame.f_code.co_filename, tb.tb_next
    return innermost.startswith(_H5PY_FOLDER) or innermost.startswith(_H5PY_COMPILED)


def refusing(make_error):
    """Decorates a reader whose first argument is a path or an h5py object: what HDF5 raises on a
    damaged file becomes make_error('<file>: damaged: <what HDF5 said>'). A ValueError only when
    h5py raised it (HDF5's bad values, a dataspace numpy refuses): from the reader's own code it is
    the reader's bug, and stays a traceback."""
    def wrap(fn):
        @functools.wraps(fn)
        def reader(first, *args, **kwargs):
            try:
                return fn(first, *args, **kwargs)
            except Refused:
                raise
            except (OSError, KeyError, RuntimeError, ValueError) as e:
                if isinstance(e, ValueError) and not _from_h5py(e):
                    raise
                name = first if isinstance(first, (str, bytes)) or hasattr(first, "__fspath__") else first.file.filename
                what = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
                raise make_error(f"{name}: damaged: {what}") from None
        return reader
    return wrap
