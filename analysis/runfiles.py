"""Reading lightplan's HDF5 files for the analysis scripts and notebooks.

Layouts: docs/run-file-format.md (one optimize run), docs/experiments.md (a sweep's index.h5,
an animation's animation.h5). Everything here reads HDF5 only. Bad input raises BadInput, which
the scripts turn into one line on stderr and exit code 2.
"""
import argparse
import json
import os
import sys

import h5py
import numpy as np

# Run-file schema 2 (stages, extra per-iteration columns) is a superset of 1: both read the same.
# Schema 3 is a layered run: /layers/<k> groups, each laid out like a version-2 file's root.
RUN_SCHEMA, RUN_VERSIONS = "lightplan-run", (1, 2, 3)
SWEEP_SCHEMA, SWEEP_VERSIONS = "lightplan-sweep", (1,)
ANIMATION_VERSION = 1


class BadInput(Exception):
    pass


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def _open(path):
    if not os.path.isfile(path):
        raise BadInput(f"{path}: no such file")
    try:
        # SWMR: a run still being written (or killed) opens as it is on disk.
        return h5py.File(path, "r", libver="latest", swmr=True)
    except OSError:
        try:
            return h5py.File(path, "r")
        except OSError as e:
            raise BadInput(f"{path}: not a readable HDF5 file ({e})") from None


def _check_schema(f, path, schema, versions):
    got = text(f.attrs.get("schema", ""))
    if got != schema:
        raise BadInput(f"{path}: not a {schema} file (schema '{got}')")
    v = int(f.attrs.get("schema_version", -1))
    if v not in versions:
        readable = ", ".join(str(x) for x in versions)
        raise BadInput(f"{path}: schema_version {v}: these scripts read version {readable}")


def open_run(path, live=False):
    """An optimize run file. One still being written is refused unless live=True."""
    f = _open(path)
    _check_schema(f, path, RUN_SCHEMA, RUN_VERSIONS)
    status = text(f.attrs.get("status", ""))
    if status == "running" and not live:
        f.close()
        raise BadInput(f"{path}: still being written (status 'running'); pass --live to read it as it is")
    return f


def layers(f):
    """[(name, group)] of a run: one ("", the file) for a flat run, else each /layers/<k> in order.
    Every group reads like a flat run file (attrs, iterations, references, pattern)."""
    if "layers" not in f.attrs:
        return [("", f)]
    out = []
    for k in range(int(f.attrs["layers"])):
        key = f"layers/{k}"
        if key not in f:
            break  # stopped or killed before this layer began
        out.append((text(f[key].attrs.get("name", str(k))), f[key]))
    return out


def iterations(f):
    g = f["iterations"]
    if f.file.swmr_mode:  # a live file: see the rows flushed since it was opened
        for d in g.values():
            d.refresh()
    n = min(len(g[k]) for k in ("z_min", "z_max", "accepted", "evaluations"))
    return {k: g[k][:n] for k in g.keys()}


def references(f):
    """[(iteration, instances structured array)] of the reference snapshots, and images if any."""
    r = f["references"]
    it, first, count = (r[k][:] for k in ("iteration", "first", "count"))
    inst = r["instances"][:]
    snaps = [(int(i), inst[a:a + c]) for i, a, c in zip(it, first, count)]
    images = r["images"][:] if "images" in r else None
    return snaps, images


def open_index(path):
    """A sweep's index.h5 and its rows. Refuses an index naming finished runs whose files are gone."""
    f = _open(path)
    _check_schema(f, path, SWEEP_SCHEMA, SWEEP_VERSIONS)
    s = f["summary"]
    rows = []
    for i in range(len(s["id"])):
        row = {k: (text(s[k][i]) if s[k].dtype.kind in "OS" else s[k][i].item()) for k in s.keys()}
        row["point"] = json.loads(row["point"])
        rows.append(row)
    base = os.path.dirname(os.path.abspath(path))
    for row in rows:
        row["path"] = os.path.join(base, row["file"])
        if row["status"] == "done" and not os.path.isfile(row["path"]):
            raise BadInput(f"{path}: {row['id']} names {row['file']}, which is missing")
    info = {k: (text(v) if isinstance(v, (bytes, str)) else v) for k, v in f.attrs.items()}
    info["experiment"] = json.loads(info["experiment"])
    info["skipped"] = json.loads(info["skipped"])
    f.close()
    return info, rows


def done(rows):
    return [r for r in rows if r["status"] == "done"]


def open_animation(path):
    f = _open(path)
    if "animation" not in f:
        raise BadInput(f"{path}: no /animation group (not a lightplan animation file)")
    v = int(f["animation"].attrs.get("schema_version", -1))
    if v != ANIMATION_VERSION:
        raise BadInput(f"{path}: /animation schema_version {v}: these scripts read version {ANIMATION_VERSION}")
    return f


def z_frames(path):
    with open_animation(path) as f:
        g = f["animation"]
        return np.asarray(g["z_frame"][:]), float(g.attrs["z_static"])


def short(point):
    """'lambda_cre=0.3 lambda_del=-0.3' from {"strategy.lambda_cre": 0.3, ...}."""
    return " ".join(f"{k.split('.')[-1]}={v}" for k, v in point.items())


def index_command_line(doc):
    """The command line of the scripts that read a sweep's index: INDEX.h5 [-o OUTDIR], with
    `doc` (the script's docstring) as its help. Returns (index, outdir); OUTDIR defaults to the
    index's folder."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("index")
    ap.add_argument("-o", "--outdir")
    a = ap.parse_args()
    return a.index, a.outdir or os.path.dirname(os.path.abspath(a.index))


def run_main(fn):
    try:
        fn()
    except BadInput as e:
        print(f"{os.path.basename(sys.argv[0])}: error: {e}", file=sys.stderr)
        sys.exit(2)


def save_figure(fig, path):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, path)


def write_text_atomic(path, body):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w") as out:
        out.write(body)
    os.replace(tmp, path)
