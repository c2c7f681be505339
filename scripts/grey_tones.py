#!/usr/bin/python3
"""How a binary render reads a grey guide: per 16x16 block (and per vertical band, for a ramp)
the mean coverage of the render against the guide's mean grey.

    /usr/bin/python3 scripts/grey_tones.py guide.png render_binary.png [--bands 16]

Prints one JSON line: block_error (mean over blocks of |mean render - mean guide|), band_error
(the same over `bands` vertical bands, the ramp's measure), z (mean |G - I'|) and z_lb
(mean min(G, 1 - G)). The render is `lightplan render run.pattern.json --binary`; the guide is
read as luminance and resized to the render (nearest) if its size differs.
"""
import argparse
import json

import numpy as np
from PIL import Image


def grey(path, size=None):
    im = Image.open(path).convert("L")
    if size and im.size != size:
        im = im.resize(size, Image.BILINEAR)
    return np.asarray(im, dtype=np.float64) / 255.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("guide")
    ap.add_argument("render")
    ap.add_argument("--bands", type=int, default=16)
    ap.add_argument("--block", type=int, default=16)
    a = ap.parse_args()
    r = grey(a.render)
    g = grey(a.guide, (r.shape[1], r.shape[0]))
    r = (r > 0.5).astype(np.float64)
    h, w = g.shape
    b = a.block
    hb, wb = h // b, w // b
    gb = g[: hb * b, : wb * b].reshape(hb, b, wb, b).mean(axis=(1, 3))
    rb = r[: hb * b, : wb * b].reshape(hb, b, wb, b).mean(axis=(1, 3))
    edges = np.linspace(0, w, a.bands + 1).astype(int)
    band = [abs(r[:, x0:x1].mean() - g[:, x0:x1].mean()) for x0, x1 in zip(edges[:-1], edges[1:])]
    print(json.dumps({"block_error": float(np.abs(gb - rb).mean()), "band_error": float(np.mean(band)),
                      "bands": [round(float(r[:, x0:x1].mean()), 3) for x0, x1 in zip(edges[:-1], edges[1:])],
                      "z": float(np.abs(g - r).mean()), "z_lb": float(np.minimum(g, 1 - g).mean())}))


if __name__ == "__main__":
    main()
