#!/usr/bin/python3
"""Writes the committed seed corpora, fuzz/corpus/<target>/, for the fuzz targets.

Usage: /usr/bin/python3 fuzz/make_corpus.py [--seeds BUILD/fuzz/lightplan_fuzz_seeds]

JSON seeds (pattern, json) are written here. Guide images and glTF/GLB seeds need OpenImageIO
and the tests' glTF builder, so the C++ program fuzz/make_seeds.cpp (built in the sanitizer tree as
lightplan_fuzz_seeds) writes them; without --seeds it is looked for in build/asan/fuzz/ (the sanitizer tree).
Every seed is small (under a few KB) and deterministic. Each target's folder is replaced whole,
so a seed removed here disappears from the corpus too.
"""
import argparse
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CORPUS = os.path.join(ROOT, "fuzz", "corpus")


def pattern_seeds():
    def pattern(width, height, shapes, instances, **extra):
        doc = {"format": "lightplan-pattern", "version": 1, "width": width, "height": height,
               "shapes": shapes, "instances": instances}
        doc.update(extra)
        return doc

    def inst(x, y, scale, rotation=None, shape=0, color=None):
        d = {"x": x, "y": y, "scale": scale}
        if rotation is not None:
            d["rotation"] = rotation
        if shape:
            d["shape"] = shape
        if color is not None:
            d["color"] = color
        return d

    builtins = ["builtin:triangle", "builtin:square", "builtin:circle", "builtin:leaf"]
    return {
        "minimal.json": pattern(32, 32, ["builtin:circle"], [inst(16, 16, 10)]),
        "all_builtins.json": pattern(
            48, 40, builtins,
            [inst(10 + 9 * k, 12 + 5 * k, 8 + k, [0, 0, 30 * k], k, [k / 4, 0.5, 1 - k / 4]) for k in range(4)],
            metadata={"tool": "make_corpus.py"}),
        "tilted.json": pattern(64, 64, ["builtin:square", "builtin:leaf"],
                               [inst(32, 32, 40, [60, 45, 10]), inst(20, 40, 25, [89.9, 0, 0], 1),
                                inst(50, 10, 30, [0, 90, 0], 1)]),
        "offscreen.json": pattern(16, 16, ["builtin:triangle"],
                                  [inst(-1e6, 8, 5), inst(8, 1e9, 3), inst(8, 8, 1e7), inst(8, 8, 1e-9)]),
        "mesh_name.json": pattern(24, 24, ["shape.gltf", "builtin:circle"],
                                  [inst(12, 12, 20, None, 0), inst(6, 6, 4, [0, 0, 45], 1)]),
        "no_instances.json": pattern(8, 4, ["builtin:square"], []),
        "bad_scale.json": pattern(8, 8, ["builtin:square"], [inst(1, 1, -2)]),
    }


def json_seeds():
    return {
        "object.json": '{"guide": {"path": "g.png", "invert": false}, "seed": 7, "size": [64, 48]}',
        "types.json": '{"n": 1.5, "i": 3, "f": 3.0, "b": true, "s": "x", "z": null, "a": [1, [2, {}]], "o": {"k": {}}}',
        "escapes.json": '{"a/b": 1, "c~d": {"~1": "\\u00e9\\ud83d\\ude00\\n"}, "": 0}',
        "numbers.json": '[0, -0, 1e308, -1e-308, 9007199254740993, 18446744073709551615, 1e400]',
        "nested.json": "[" * 20 + "]" * 20,
        "malformed.json": '{"a": [1, 2,\n  "b": }',
        # Issue #18: one level past the depth cap (64), in arrays and in objects; a key given
        # twice, at the root and deeper; bytes after the document, a NUL among them.
        "deep_arrays.json": "[" * 65 + "]" * 65,
        "deep_objects.json": '{"a":' * 65 + "1" + "}" * 65,
        "deep_at_cap.json": '{"m": ' + "[" * 63 + "]" * 63 + "}",
        "duplicate_root.json": '{"seed": 1, "seed": 2}',
        "duplicate_nested.json": '{"a": [{"k": 1}, {"k": 1, "j": 2, "k": 3}]}',
        "trailing.json": '{"a": 1} {"b": 2}',
        "trailing_nul.json": '{"a": 1}\0{"b": 2}',
    }


def config_seeds():
    """The bundled configs, and layered scenes that reach the merge-patch special cases."""
    out = {}
    for name in ("demo.json", "foliage.json", "foliage_layers.json"):
        with open(os.path.join(ROOT, "experiments", name)) as f:
            out[name] = f.read()
    out["layers_merge.json"] = json.dumps({
        "seed": 3, "shapes": ["builtin:leaf"], "animation": {"seed": 5},
        "frames": {"palette": ["#ff0000", [0, 1, 0]], "opacity": 0.5},
        "blur": {"distance_px": 100, "theta_deg": 0.5, "border": "constant", "border_value": 1},
        "strategy": [{"type": "cell_heuristic", "max_seconds": 1}, {"type": "ceres_refine"}],
        "layers": [{"name": "a", "blur": None, "frames": {"foreground": "#000000"}},
                   {"name": "b", "blur": {"filter_image": "sun.png", "radius_px": 4}, "seed": 9,
                    "strategy": {"type": "simulated_annealing", "schedule": "linear"}}]})
    out["layers_bad.json"] = json.dumps({"layers": [{"size": [1, 1]}, {"name": "a"}, {"name": "a"}]})
    # Issue #18: metadata nested past the cap (it once crashed the dump of the kept config), a
    # config with a key twice (written by hand: json.dumps cannot), and one in a layer.
    out["deep_metadata.json"] = '{"seed": 3, "metadata": ' + "[" * 100 + "]" * 100 + "}"
    out["duplicate_seed.json"] = '{"seed": 3, "stop": {"max_seconds": 1}, "seed": 4}'
    out["duplicate_in_layer.json"] = '{"layers": [{"name": "a", "seed": 1, "name": "b"}]}'
    return out


def incremental_seeds():
    """Programs for the differential target (tests/support/incremental_program.cpp): size, guide,
    a starting pattern, change sets. Bytes from a fixed LCG, so the seeds never change."""
    def lcg(seed, n):
        out, x = bytearray(), seed
        for _ in range(n):
            x = (x * 1103515245 + 12345) & 0x7FFFFFFF
            out.append(x >> 16 & 0xFF)
        return bytes(out)
    seeds = {}
    for k, n in enumerate([16, 64, 200, 600, 1500]):
        seeds[f"program{k}.bin"] = lcg(k + 1, n)
    # an empty start, then additions only; everything removed; the last one removed
    seeds["add_only.bin"] = bytes([40, 30, 3, 9, 0]) + b"".join(bytes([12]) + lcg(7 + i, 40) for i in range(6))
    seeds["remove_all.bin"] = bytes([32, 32, 5, 1, 8]) + lcg(3, 80) + bytes([1 | 16, 0xAA, 0xAA]) + bytes([2 | 16])
    return seeds


def assimp_seeds():
    """The assimp target's seeds: files of tests/data/shapes/assimp (assimp's own test models,
    its README says whose) and two small hand-made ones, each behind the byte that picks its
    format (fuzz/assimp_input.h: fbx obj dae ply stl 3ds)."""
    exts = [".fbx", ".obj", ".dae", ".ply", ".stl", ".3ds"]
    models = os.path.join(ROOT, "tests", "data", "shapes", "assimp")
    seeds = {}
    for rel in ["FBX/box.fbx", "FBX/boxWithCompressedCTypeArray.FBX", "OBJ/box.obj", "OBJ/cube_usemtl.obj",
                "OBJ/testmixed.obj", "Collada/cube_tristrips.dae", "PLY/cube.ply", "PLY/cube_binary.ply",
                "STL/triangle.stl", "3DS/RotatingCube.3DS"]:
        with open(os.path.join(models, rel), "rb") as f:
            seeds[os.path.basename(rel).lower()] = bytes([exts.index(os.path.splitext(rel)[1].lower())]) + f.read()
    # an OBJ naming the material library the target's folder holds; a one-triangle binary STL
    seeds["mtl.obj"] = b"\x01mtllib a.mtl\nusemtl m\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"
    seeds["one.stl"] = b"\x04" + bytes(80) + struct.pack("<I", 1) + struct.pack("<12fH", 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0)
    return seeds


def write_target(name, files):
    folder = os.path.join(CORPUS, name)
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    for fname, content in sorted(files.items()):
        mode = "wb" if isinstance(content, bytes) else "w"
        with open(os.path.join(folder, fname), mode) as f:
            f.write(content)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", default=os.path.join(ROOT, "build", "asan", "fuzz", "lightplan_fuzz_seeds"),
                    help="the built seed generator (fuzz/make_seeds.cpp)")
    args = ap.parse_args()

    write_target("pattern", {k: json.dumps(v, indent=1) + "\n" for k, v in pattern_seeds().items()})
    write_target("json", json_seeds())
    write_target("config", config_seeds())
    write_target("incremental", incremental_seeds())
    write_target("assimp", assimp_seeds())

    if not os.access(args.seeds, os.X_OK):
        sys.exit(f"make_corpus.py: {args.seeds} not found: build the sanitizer tree first (bash scripts/build.sh asan lightplan_fuzz_seeds)")
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([args.seeds, tmp], check=True)
        for name in sorted(os.listdir(tmp)):
            src = os.path.join(tmp, name)
            write_target(name, {f: open(os.path.join(src, f), "rb").read() for f in os.listdir(src)})

    for name in sorted(os.listdir(CORPUS)):
        files = os.listdir(os.path.join(CORPUS, name))
        total = sum(os.path.getsize(os.path.join(CORPUS, name, f)) for f in files)
        print(f"{name}: {len(files)} seeds, {total} bytes")


if __name__ == "__main__":
    main()
