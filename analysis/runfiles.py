"""The one reader of lightplan's HDF5 files for the analysis scripts, notebooks and tests.

Layouts: docs/run-file-format.md (one optimize run, schemas 1-3), docs/experiments.md (a sweep's
index.h5, an animation's animation.h5). Everything here reads HDF5 only and checks what it reads:
a file of another schema or version, or one missing a dataset the layout promises, raises
BadInput, which run_main turns into one line on stderr and exit code 2. An output that cannot be
written raises OutputError: one line, exit code 1 (both, and the writers of outputs, in
script_io.py; opening a file under SWMR in hdf5_open.py).
"""
import json
import math
import os
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hdf5_guard  # noqa: E402
import hdf5_heaps  # noqa: E402
from hdf5_open import open_checked as _open  # noqa: E402
# The scripts' errors and outputs live in script_io; the scripts know them as runfiles.NAME.
from script_io import (BadInput, OutputError, index_command_line, run_main, save_figure,  # noqa: E402,F401
                       write_csv_atomic, write_text_atomic)

# Run-file schema 2 (stages, extra per-iteration columns) is a superset of 1: both read the same.
# Schema 3 is a layered run: /layers/<k> groups, each laid out like a version-2 file's root.
# Schema 4 stores the z columns as the objective's integer sums (z_min_sum ..., z = sum / the
# group's z_divisor) and /iterations/committed; iterations() reads every version alike.
RUN_SCHEMA, RUN_VERSIONS = "lightplan-run", (1, 2, 3, 4)
NO_Z_SUM = np.iinfo(np.int64).min  # a z_*_sum cell for a NaN z
SWEEP_SCHEMA, SWEEP_VERSIONS = "lightplan-sweep", (1,)
ANIMATION_VERSIONS = (1, 2, 3)  # 2 adds /animation/motion_frame, 3 flicker_frame and z_flicker_bound
# The /summary columns of an index, version 1 (docs/experiments.md); z_lower_bound is optional.
INDEX_COLUMNS = ("id", "point", "status", "file", "seed", "z_final", "wall_s", "evaluations", "iterations",
                 "evaluations_to_target", "frames", "z_static", "z_mean", "z_worst")
ITERATION_COLUMNS = ("z_min", "z_max", "z_reference", "accepted", "instances", "evaluations", "wall_s")


_refused = hdf5_guard.refusing(BadInput)  # HDF5's errors on a damaged file: one line naming it


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def _where(g, name=""):
    """'run.h5: /layers/1/iterations/z_min' for messages."""
    base = g.name.rstrip("/")
    return f"{g.file.filename}: {base}/{name}" if name else f"{g.file.filename}: {g.name}"


def need(g, name):
    """g[name], or BadInput naming the file and the missing path."""
    if name not in g:
        raise BadInput(f"{_where(g, name)}: missing")
    return g[name]


def need_attr(g, name):
    if name not in g.attrs:
        raise BadInput(f"{_where(g)} attribute {name}: missing")
    return g.attrs[name]


@_refused
def schema_of(path):
    """The file's `schema` attribute ('lightplan-run', 'lightplan-sweep', or '')."""
    with _open(path) as f:
        return text(f.attrs.get("schema", ""))


def _check_schema(f, path, schema, versions):
    got = text(f.attrs.get("schema", ""))
    if got != schema:
        raise BadInput(f"{path}: not a {schema} file (schema '{got}')")
    v = int(f.attrs.get("schema_version", -1))
    if v not in versions:
        readable = ", ".join(str(x) for x in versions)
        raise BadInput(f"{path}: schema_version {v}: these scripts read version {readable}")


@_refused
def open_run(path, live=False):
    """An optimize run file. One still being written is refused unless live=True."""
    f = _open(path)
    try:
        _check_schema(f, path, RUN_SCHEMA, RUN_VERSIONS)
        if text(f.attrs.get("status", "")) == "running" and not live:
            raise BadInput(f"{path}: still being written (status 'running'); pass --live to read it as it is")
        out = hdf5_guard.leaving(f)
        if out:
            raise BadInput(f"{path}: {out}")
    except Exception:
        f.close()
        raise
    return f


def is_layered(f):
    return "layers" in f.attrs


@_refused
def layers(f):
    """[(name, group)] of a run: one ("", the file) for a flat run, else each /layers/<k> in order.
    Every group reads like a flat run file (attrs, iterations, references, pattern)."""
    if not is_layered(f):
        return [("", f)]
    out = []
    for k in range(int(f.attrs["layers"])):
        key = f"layers/{k}"
        if key not in f:
            break  # stopped or killed before this layer began
        out.append((text(f[key].attrs.get("name", str(k))), f[key]))
    return out


@_refused
def z_lower_bound(g):
    """The run's (or layer's) z_LB = mean over pixels of min(G, 1 - G), the best z any binary render
    reaches; a layered root's is the mean over its layers. None for files written before it existed
    and for an objective without one (NaN in the file)."""
    if "z_lower_bound" not in g.attrs:
        return None
    return _lower_bound(g.attrs["z_lower_bound"], f"{_where(g)} attribute z_lower_bound")


def _lower_bound(value, where):
    """A stored z_LB, or None for NaN: the recorder's word for an objective without a lower bound
    (density; docs/run-file-format.md)."""
    if isinstance(value, (float, np.floating)) and math.isnan(value):
        return None
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = math.nan
    if not 0.0 <= v <= 0.5:
        raise BadInput(f"{where} = {value}: must be a number in [0, 0.5], or NaN (no lower bound)")
    return v


@_refused
def quality_reference(g):
    """(value, label): what the run's z is read against, the run file's quality_reference and its
    label ("z_LB": a proven lower bound; "z_ht": the z of density's best pixel halftone, reached, not a
    bound). Files written before it: z_lower_bound, as z_LB. value None when unknown (NaN)."""
    if "quality_reference" not in g.attrs:
        return z_lower_bound(g), "z_LB"
    label = text(g.attrs.get("quality_reference_label", "z_LB")) or "z_LB"
    v = g.attrs["quality_reference"]
    if isinstance(v, (float, np.floating)) and math.isnan(v):
        return None, label
    try:
        v = float(v)
    except (TypeError, ValueError):
        v = math.nan
    if not 0.0 <= v <= 1.0:
        raise BadInput(f"{_where(g)} attribute quality_reference = {g.attrs['quality_reference']}: must be in [0, 1], or NaN")
    return v, label


def reference_of(row):
    """(value, label) of a summary() or index row: its quality reference, else its z_lower_bound as z_LB."""
    if "reference" in row:
        return row["reference"], row.get("reference_label") or "z_LB"
    return row.get("z_lower_bound"), "z_LB"


def reference_label(rows):
    """The label a table's z / reference column takes: its rows' common one, else "ref"."""
    labels = {reference_of(r)[1] for r in rows if reference_of(r)[0] is not None}
    return labels.pop() if len(labels) == 1 else ("z_LB" if not labels else "ref")


def ratio(z, z_lb):
    """z / z_LB, or None when z_LB is unknown or 0 (a binary guide: every z > 0 is then infinitely far)."""
    if z_lb is None or z_lb == 0.0 or z is None or math.isnan(z):
        return None
    return z / z_lb


def _z_from_sums(g, d):
    """A schema-4 z_*_sum column as the optimizer's z, bit for bit: sum / z_divisor."""
    divisor = float(g.attrs.get("z_divisor", np.nan))
    if not divisor > 0:
        raise BadInput(f"{_where(g)} attribute z_divisor: missing or not > 0 (needed by {d.name})")
    sums = d[:]
    z = sums.astype(np.float64) / divisor
    z[sums == NO_Z_SUM] = np.nan
    return z


@_refused
def iterations(g):
    """Every /iterations column of a run (or layer) group as z values, whatever the schema (a
    version-4 z_min_sum comes out as z_min), cut to the rows /iterations/committed names (version 4)
    or else to the rows the documented ones all hold (a live or killed file's columns may differ
    by the batch being appended). "iteration" names each row's iteration: a version-4 run past its
    size cap keeps only the rows that carry the descent (accepts), older files every row."""
    it = need(g, "iterations")
    if g.file.swmr_mode:  # a live file: see the rows flushed since it was opened
        for d in it.values():
            d.refresh()
    cols = {}
    for k, d in it.items():
        if k == "committed":
            continue
        if k.startswith("z_") and k.endswith("_sum"):
            cols[k[:-len("_sum")]] = _z_from_sums(g, d)
        else:
            cols[k] = d[:]
    for k in ITERATION_COLUMNS:
        if k not in cols:
            raise BadInput(f"{_where(it, k)}: missing")
    if "committed" in it:
        committed = it["committed"][:]
        if committed.shape != (2,) or committed.min() < 0:
            raise BadInput(f"{_where(it, 'committed')}: must hold two row counts >= 0, has {committed}")
        n, kept = int(committed[0]), int(committed[1])
    else:
        n = kept = min(len(cols[k]) for k in ITERATION_COLUMNS)
    if "iteration" not in cols:  # before version 4, row i was iteration i
        cols["iteration"] = np.arange(n, dtype=np.int64)
    candidate_tables = ("z_candidates", "candidate_iteration")
    return {k: v[:kept] if k in candidate_tables else v[:n] for k, v in cols.items()}


@_refused
def references(g):
    """[(iteration, instances structured array)] of the reference snapshots, and images if any."""
    r = need(g, "references")
    it, first, count = (need(r, k)[:] for k in ("iteration", "first", "count"))
    inst = need(r, "instances")[:]
    snaps = [(int(i), inst[a:a + c]) for i, a, c in zip(it, first, count)]
    images = r["images"][:] if "images" in r else None
    return snaps, images


@_refused
def render_size(g):
    p = need(g, "pattern")
    return int(need_attr(p, "width")), int(need_attr(p, "height"))


@_refused
def summary(g):
    """One flat run (or layer) group's numbers: its attributes, with what a killed run lacks taken
    from /iterations, and the per-iteration z_reference, evaluations and wall_s."""
    a = g.attrs
    it = iterations(g)
    zref = it["z_reference"]
    try:
        config = json.loads(text(a.get("config", "{}")) or "{}")
    except ValueError as e:
        raise BadInput(f"{_where(g)} attribute config: not JSON ({e})") from None
    return {
        "status": text(a.get("status", "")),
        "strategy": text(a.get("strategy", "")),
        "config": config if isinstance(config, dict) else {},
        "guide_path": text(a.get("guide_path", "")),
        "z_initial": float(a.get("z_initial", zref[0] if len(zref) else np.nan)),
        "z_final": float(a.get("z_final", zref.min() if len(zref) else np.nan)),
        "iterations": int(a.get("iterations", int(it["iteration"][-1]) + 1 if len(zref) else 0)),
        "accepted": int(a.get("accepted", int(it["accepted"].sum()))),
        "instances": int(need(g, "pattern/final").shape[0]),
        "z_lower_bound": z_lower_bound(g),
        "reference": quality_reference(g)[0],
        "reference_label": quality_reference(g)[1],
        "z_reference": zref,
        "evaluations": it["evaluations"],
        "wall_s": it["wall_s"],
    }


def _column(d):
    if d.ndim != 1:
        raise BadInput(f"{_where(d.parent, d.name.rsplit('/', 1)[-1])}: must be 1-D, has shape {d.shape}")
    values = d[:]  # one read per column: each read costs 0.1 ms or more, so cell by cell took seconds
    if d.dtype.kind in "OS":
        return [text(v) for v in values]
    return values.tolist()


@_refused
def summary_rows(f):
    """The index's /summary as one dict per row, every column read whole."""
    s = need(f, "summary")
    columns = {}
    for k in INDEX_COLUMNS:
        columns[k] = _column(need(s, k))
    for k in s.keys():
        if k not in columns:
            columns[k] = _column(s[k])
    n = len(columns["id"])
    for k, v in columns.items():
        if len(v) != n:
            raise BadInput(f"{_where(s, k)}: {len(v)} rows, /summary/id has {n}")
    rows = [dict(zip(columns, cells)) for cells in zip(*columns.values())]
    for i, row in enumerate(rows):
        try:
            row["point"] = json.loads(row["point"])
        except ValueError:
            row["point"] = None
        if not isinstance(row["point"], dict):
            raise BadInput(f"{_where(s, 'point')}: row {i}: not a JSON object")
    return rows


def _json_attr(f, path, name):
    try:
        return json.loads(text(need_attr(f, name)))
    except ValueError as e:
        raise BadInput(f"{path}: attribute {name}: not JSON ({e})") from None


@_refused
def open_index(path, lower_bounds=True):
    """A sweep's index.h5: (info, rows). Refuses an index naming finished runs whose files are gone.
    With lower_bounds, each row of an optimize sweep gets `z_lower_bound` (None when unknown): from
    the index's column when it has one, else from each finished run file's attribute."""
    with _open(path) as f:
        _check_schema(f, path, SWEEP_SCHEMA, SWEEP_VERSIONS)
        rows = summary_rows(f)
        info = {k: (text(v) if isinstance(v, (bytes, str)) else v) for k, v in f.attrs.items()}
        info["experiment"] = _json_attr(f, path, "experiment")
        info["skipped"] = _json_attr(f, path, "skipped")
    base = os.path.dirname(os.path.abspath(path))
    for row in rows:
        row["path"] = os.path.join(base, row["file"])
        if row["status"] == "done" and not os.path.isfile(row["path"]):
            raise BadInput(f"{path}: {row['id']} names {row['file']}, which is missing")
    if lower_bounds:
        for row in rows:
            if "z_lower_bound" in row:  # the index's column: NaN where the run did not record it
                v = row["z_lower_bound"]
                nan = isinstance(v, float) and math.isnan(v)
                row["z_lower_bound"] = None if nan else _lower_bound(v, f"{path}: /summary/z_lower_bound of {row['id']}")
            elif row["status"] == "done" and info.get("kind", "optimize") == "optimize":
                with open_run(row["path"]) as run:
                    row["z_lower_bound"] = z_lower_bound(run)
                    row["reference"], row["reference_label"] = quality_reference(run)
            else:
                row["z_lower_bound"] = None
    return info, rows


def done(rows):
    return [r for r in rows if r["status"] == "done"]


@_refused
def open_animation(path):
    f = _open(path)
    if "animation" not in f:
        f.close()
        raise BadInput(f"{path}: no /animation group (not a lightplan animation file)")
    v = int(f["animation"].attrs.get("schema_version", -1))
    if v not in ANIMATION_VERSIONS:
        f.close()
        raise BadInput(f"{path}: /animation schema_version {v}: these scripts read versions "
                       f"{', '.join(map(str, ANIMATION_VERSIONS))}")
    return f


@_refused
def z_frames(path):
    with open_animation(path) as f:
        g = f["animation"]
        return np.asarray(need(g, "z_frame")[:]), float(need_attr(g, "z_static"))


@_refused
def motion_frames(path):
    """The visible motion per frame (NaN where no frame precedes), or None for a schema 1 file."""
    with open_animation(path) as f:
        g = f["animation"]
        return np.asarray(g["motion_frame"][:]) if "motion_frame" in g else None


@_refused
def flicker_bound(path):
    """z_LB + mean flicker / 2 (framework/animate/flicker_bound.h), or None where animate wrote none."""
    with open_animation(path) as f:
        v = f["animation"].attrs.get("z_flicker_bound")
        return None if v is None else float(v)


def spread(values):
    """(mean, min, max, std) of a group's values, or None if any is None (a run without it)."""
    if not values or any(v is None for v in values):
        return None
    v = np.asarray(values, dtype=float)
    return float(v.mean()), float(v.min()), float(v.max()), float(v.std())


def short(point):
    """'lambda_cre=0.3 lambda_del=-0.3' from {"strategy.lambda_cre": 0.3, ...}."""
    return " ".join(f"{k.split('.')[-1]}={v}" for k, v in point.items())
