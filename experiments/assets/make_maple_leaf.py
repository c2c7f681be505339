#!/usr/bin/python3
"""Writes maple_leaf.gltf: a flat five-lobed maple leaf in the XY plane (+Y up, stem down).

The outline is a polar curve r(theta) around the leaf's centre, so the centre sees all of it and
a triangle fan from there is a valid triangulation (no ear clipping needed). The buffer is
embedded as a base64 data URI so the asset is a single file. Run from anywhere:
    /usr/bin/python3 experiments/assets/make_maple_leaf.py
"""
import base64
import json
import math
import pathlib

import numpy as np

N = 720  # outline samples: enough for the serrations to stay sharp at 1080p sizes

# (centre angle in degrees, length, half-width in degrees): top, upper pair, lower pair, stem.
LOBES = [(90, 0.66, 30), (90 + 58, 0.6, 28), (90 - 58, 0.6, 28),
         (90 + 122, 0.42, 22), (90 - 122, 0.42, 22)]
STEM = (270, 0.42, 2.2)
BASE = 0.30  # the sinuses between lobes


def radius(theta):
    r = BASE
    for centre, length, width in LOBES:
        d = math.degrees(math.atan2(math.sin(theta - math.radians(centre)), math.cos(theta - math.radians(centre))))
        if abs(d) < width:
            t = 1.0 - abs(d) / width
            # Pointed lobe tips, and teeth along each lobe's sides as real maple leaves have.
            lobe = length * t ** 0.9 * (1.0 + 0.07 * abs(math.sin(math.radians(d) * 7.0 * 180.0 / width)))
            r = max(r, BASE + lobe * (1.0 - BASE))
    c, length, width = STEM
    d = math.degrees(math.atan2(math.sin(theta - math.radians(c)), math.cos(theta - math.radians(c))))
    if abs(d) < width:
        r = max(r, length)
    return r


def main():
    angles = np.linspace(0.0, 2.0 * math.pi, N, endpoint=False)
    rs = np.array([radius(a) for a in angles])
    ring = np.stack([rs * np.cos(angles), rs * np.sin(angles), np.zeros(N)], axis=1)
    positions = np.vstack([[0.0, 0.0, 0.0], ring]).astype(np.float32)
    # Fan from the centre, counter-clockwise, so the face looks along +Z.
    indices = np.array([[0, 1 + i, 1 + (i + 1) % N] for i in range(N)], dtype=np.uint16).ravel()
    idx_bytes = indices.tobytes()
    pad = (4 - len(idx_bytes) % 4) % 4
    data = idx_bytes + b"\0" * pad + positions.tobytes()
    gltf = {
        "asset": {"version": "2.0", "generator": "lightplan make_maple_leaf.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "name": "maple_leaf"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 1}, "indices": 0, "mode": 4}]}],
        "buffers": [{"byteLength": len(data),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": len(idx_bytes), "target": 34963},
            {"buffer": 0, "byteOffset": len(idx_bytes) + pad, "byteLength": positions.nbytes, "target": 34962},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5123, "count": int(indices.size), "type": "SCALAR"},
            {"bufferView": 1, "componentType": 5126, "count": int(len(positions)), "type": "VEC3",
             "min": positions.min(axis=0).tolist(), "max": positions.max(axis=0).tolist()},
        ],
    }
    out = pathlib.Path(__file__).resolve().parent / "maple_leaf.gltf"
    out.write_text(json.dumps(gltf, indent=1) + "\n")
    print(f"wrote {out} ({N} triangles)")


if __name__ == "__main__":
    main()
