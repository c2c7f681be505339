"""Small HDF5 files in the layouts of docs/run-file-format.md and docs/experiments.md, made
directly with h5py so the analysis tests need no lightplan binary (test_real_sweep.py checks the
same scripts on files the binary wrote)."""
import json
import os

import h5py
import numpy as np

INSTANCE = np.dtype([("x", "<f8"), ("y", "<f8"), ("scale", "<f8"), ("rotation", "<f8", (3,)), ("shape", "<i4"),
                     ("color", "<f4", (3,))])


# The z_lower_bound of the fake runs (a run file's attribute since issue 14); every fake z is above it.
Z_LB = 0.05


def make_run(path, n=60, k=12, status="done", schema_version=1, snapshots=4, images=False, seed=1,
             z_lower_bound=Z_LB):
    """A flat run file; z_lower_bound=None makes one from before that attribute existed."""
    with h5py.File(path, "w", libver="latest") as f:
        f.attrs.update({"schema": "lightplan-run", "schema_version": schema_version})
        fill_run(f, n, k, status, snapshots, images, seed, z_lower_bound)


def make_layered_run(path, bounds=(0.03, 0.09), n=40, status="done"):
    """A version-3 file: one /layers/<k> group per z_LB in bounds (None: a layer without it)."""
    with h5py.File(path, "w", libver="latest") as f:
        f.attrs.update({"schema": "lightplan-run", "schema_version": 3, "status": status, "layers": len(bounds),
                        "layer_names": json.dumps([f"layer{k}" for k in range(len(bounds))])})
        if None not in bounds:
            f.attrs["z_lower_bound"] = float(np.mean(bounds))
        for k, b in enumerate(bounds):
            g = f.create_group(f"layers/{k}")
            g.attrs.update({"schema": "lightplan-run", "schema_version": 2, "name": f"layer{k}"})
            fill_run(g, n, 6, status, 3, False, k + 1, b)


def fill_run(f, n, k, status, snapshots, images, seed, z_lower_bound):
    """A run's attributes and groups into f (a file's root or a layer group)."""
    rng = np.random.default_rng(seed)
    z_ref = 0.5 * np.exp(-np.arange(n) / 20.0) + 0.06
    zc = z_ref[:, None] + rng.uniform(-0.01, 0.05, size=(n, k))
    f.attrs.update({"status": status, "candidates": k, "seed": seed, "stop_reason": "time limit"})
    if z_lower_bound is not None:
        f.attrs["z_lower_bound"] = float(z_lower_bound)
    it = f.create_group("iterations")
    it["z_candidates"] = zc
    it["z_min"] = zc.min(axis=1)
    it["z_max"] = zc.max(axis=1)
    it["z_reference"] = z_ref
    it["accepted"] = (rng.uniform(size=n) < 0.6).astype(np.uint8)
    it["instances"] = np.arange(n, dtype=np.int32) + 20
    it["evaluations"] = 1 + k * (np.arange(n, dtype=np.int64) + 1)
    it["wall_s"] = np.linspace(0.01, 1.0, n)
    p = f.create_group("pattern")
    p.attrs.update({"width": 64, "height": 48, "shapes": json.dumps(["builtin:circle"])})
    inst = np.zeros(10, INSTANCE)
    inst["x"], inst["y"], inst["scale"] = rng.uniform(0, 64, 10), rng.uniform(0, 48, 10), 6
    p["final"] = inst
    r = f.create_group("references")
    r["instances"] = np.concatenate([inst] * snapshots)
    r["iteration"] = np.linspace(0, n - 1, snapshots).astype(np.int64)
    r["first"] = np.arange(snapshots, dtype=np.int64) * 10
    r["count"] = np.full(snapshots, 10, np.int64)
    if images:
        r["images"] = rng.integers(0, 255, size=(snapshots, 24, 32), dtype=np.uint8)
    if status == "done":
        f.attrs.update({"z_final": float(z_ref[-1]), "evaluations": int(it["evaluations"][-1]), "wall_s": 1.0,
                        "iterations": n})


def make_animation(path, frames=30, z_static=0.1, spread=0.02, seed=1, motion=None):
    """Schema 1, or schema 2 with a visible motion of `motion` in every frame but the first."""
    rng = np.random.default_rng(seed)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with h5py.File(path, "w") as f:
        g = f.create_group("animation")
        g["z_frame"] = z_static + spread * np.abs(np.sin(np.arange(frames) / 5.0)) + rng.uniform(0, 0.002, frames)
        g.attrs.update({"z_static": z_static, "schema_version": 1 if motion is None else 2, "stopped": 0, "frames": frames})
        if motion is not None:
            g["motion_frame"] = np.concatenate([[np.nan], np.full(frames - 1, motion)])


def make_index(dir, rows, kind="optimize", name="lambda_ablation", target_z=0.1, experiment=None, skipped=(),
               lower_bound_column=False):
    """rows: dicts with id, point, seed, status, file, and the summary numbers; lower_bound_column
    adds the optional /summary/z_lower_bound (each row's "z_lower_bound", else NaN)."""
    str_t = h5py.string_dtype()
    with h5py.File(os.path.join(dir, "index.h5"), "w") as f:
        f.attrs.update({"schema": "lightplan-sweep", "schema_version": 1, "name": name, "kind": kind,
                        "experiment": json.dumps(experiment or {"name": name}), "experiment_path": "x.json",
                        "target_z": target_z, "planned": len(rows), "finished": len(rows),
                        "skipped": json.dumps(list(skipped)), "updated": "now"})
        s = f.create_group("summary")
        for key in ("id", "status", "file"):
            s.create_dataset(key, data=[r[key] for r in rows], dtype=str_t)
        s.create_dataset("point", data=[json.dumps(r["point"]) for r in rows], dtype=str_t)
        s["seed"] = np.array([r["seed"] for r in rows], np.uint64)
        for key in ("z_final", "wall_s", "z_static", "z_mean", "z_worst"):
            s[key] = np.array([r.get(key, np.nan) for r in rows], np.float64)
        for key in ("evaluations", "iterations", "evaluations_to_target", "frames"):
            s[key] = np.array([r.get(key, -1) for r in rows], np.int64)
        if lower_bound_column:
            s["z_lower_bound"] = np.array([r.get("z_lower_bound", np.nan) for r in rows], np.float64)
        g = f.create_group("runs")
        for r in rows:
            g[r["id"]] = h5py.ExternalLink(r["file"], "/")


def lambda_sweep(dir, missing=None, z_lower_bound=Z_LB, without=(), column=None, guides=None):
    """2 x 2 points x 2 seeds; index z_final = 0.1 + 0.2 cre + 0.05 del + 0.001 seed. The run files
    carry z_lower_bound (None: none of them; `without`: the ids that lack it); column: the index
    gets a z_lower_bound column of that value for every row. guides: {guide: (z_lower_bound,
    z(cre, dele, seed))}, a "guide" axis first on the grid, each guide's runs with its own bound
    and z."""
    rows, i = [], 0
    os.makedirs(os.path.join(dir, "runs"), exist_ok=True)
    plain = {None: (z_lower_bound, lambda cre, dele, seed: 0.1 + 0.2 * cre + 0.05 * dele + 0.001 * seed)}
    for guide, (bound, zf) in (guides or plain).items():
        for cre in (0.1, 0.3):
            for dele in (-0.1, -0.3):
                for seed in (1, 2):
                    rid = f"run-{i:04d}-abcdef{i:02d}"
                    file = f"runs/{rid}.h5"
                    if rid != missing:
                        make_run(os.path.join(dir, file), seed=seed + i, z_lower_bound=None if rid in without else bound)
                    z = zf(cre, dele, seed)
                    point = {"strategy.lambda_cre": cre, "strategy.lambda_del": dele}
                    if guide is not None:
                        point = {"guide": guide, **point}
                    rows.append({"id": rid, "point": point, "seed": seed,
                                 "status": "done", "file": file, "z_final": z, "evaluations": 1000,
                                 "evaluations_to_target": -1 if cre > 0.2 and seed == 2 else 100 + int(1000 * z),
                                 "z_lower_bound": column})
                    i += 1
    make_index(dir, rows, lower_bound_column=column is not None, skipped=[{"point": {"strategy.lambda_cre": 0.0, "strategy.lambda_del": -0.1},
                                    "reason": "x.json: point {}: /strategy/lambda_inc = 0.05: must be <= lambda_cre"}])
    return rows


def fidelity_sweep(dir):
    rows = []
    for i, (rng_, beta) in enumerate([(5, 1), (20, 1), (20, 2)]):
        rid = f"run-{i:04d}-0000000{i}"
        file = f"runs/{rid}/animation.h5"
        make_animation(os.path.join(dir, file), spread=0.005 * (i + 1), seed=i, motion=0.0125 if i == 1 else None)
        rows.append({"id": rid, "point": {"animation.group.range": rng_, "animation.group.beta": beta}, "seed": 1,
                     "status": "done", "file": file})
    make_index(dir, rows, kind="animate", name="animation_fidelity")
    return rows
