#!/usr/bin/env python3
"""Where a moving pattern's frame error and visible motion are, by region of the drawing.

Reads binary frames written by `lightplan animate` (a config with "frames": {"subsamples": 1},
so each pixel is its binary coverage, as the optimizer scores it) and the guide, and splits each
frame's mean_abs error |G - I_t| and the visible motion (pixels whose coverage changes between
consecutive frames of the loop) by where they happen:

  edge        within EDGE_PX pixels of the guide's edge (G = 0.5 crossing)
  thin        lit (G >= 0.5), not edge, in a part narrower than 2 * THIN_PX (removed by an
              opening of radius THIN_PX): the parts a group's sway moves off themselves
  interior    lit, neither edge nor thin
  background  dark, not edge

Each region's error is its excess over the floor no render escapes, |G - I_t| - min(G, 1 - G)
(z_LB's term), split into "held" (the pixel did not change into this frame) and "changing" (it
did: a changing pixel is wrong in one of the two frames, which the motion forces; the flicker
bound of docs/animation.md). The held part is what a better pattern or motion could still recover while
showing the same motion. Each value is a mean over the frame's pixels, so z = z_LB + the sum of
the excesses.

    /usr/bin/python3 analysis/motion_decomposition.py [--edge-px 2] [--thin-px 6] GUIDE.png LABEL=FRAME_DIR ...

Frames must be a whole loop (`--frames` = the loop), so the last frame leads into the first,
written as binary frames (`"frames": {"binary": true}`): the masks animate scores, so the z and
visible motion printed beside each directory equal its animation.h5's mean /animation/z_frame and
`motion` attribute (the guide is read here as the Rec. 709 luminance of its 8-bit values, as
lightplan reads a grey guide). Antialiased frames thresholded at 0.5 are not those masks: on the
bundled strokes their motion reads 7% below animate's, so such frames get a note on stderr.

To split by the part of the motion, animate the same pattern again with the other part's
magnitudes at 0 (an instance's signals are keyed by its id, so zeroing one part leaves the
other's offsets as they were): `"instance": {"offset": 0, "rotation": 0}` for the groups' sway
alone, `"group": {"major": 0, "minor": 0}` for the instances' own motion alone.
"""
import argparse
import glob
import os
import sys

import numpy as np
from PIL import Image
from scipy import ndimage

from script_io import BadInput, run_main

EDGE_PX = 2
THIN_PX = 6
REGIONS = ("edge", "thin", "interior", "background")


def decomposition_guide(path):
    """The guide's grey in [0, 1]: Rec. 709 luminance of the 8-bit values (alpha ignored)."""
    a = np.asarray(Image.open(path).convert("RGB"), dtype=np.float64) / 255.0
    return a[..., 0] * 0.2126 + a[..., 1] * 0.7152 + a[..., 2] * 0.0722


def _disk(radius):
    return np.hypot(*np.mgrid[-radius:radius + 1, -radius:radius + 1]) <= radius


def region_masks(g, edge_px=EDGE_PX, thin_px=THIN_PX):
    lit = g >= 0.5
    disk, edge_disk = _disk(thin_px), _disk(edge_px)
    boundary = lit ^ ndimage.binary_erosion(lit, border_value=1)
    boundary |= ~lit ^ ndimage.binary_erosion(~lit, border_value=1)
    edge = ndimage.binary_dilation(boundary, structure=edge_disk)
    thin = lit & ~edge & ~ndimage.binary_opening(lit, structure=disk)
    interior = lit & ~edge & ~thin
    background = ~lit & ~edge
    return {"edge": edge, "thin": thin, "interior": interior, "background": background}


def read_frames(folder):
    names = sorted(glob.glob(os.path.join(folder, "*.png")))
    if len(names) < 2:
        raise BadInput(f"{folder}: needs the frames of a whole loop (.png), found {len(names)}")
    grey = np.stack([np.asarray(Image.open(n).convert("L")) for n in names])
    if np.any((grey != 0) & (grey != 255)):
        print(f"note: {folder}: the frames are antialiased, not the masks animate scores; their motion reads "
              "below animate's (write them with \"frames\": {\"binary\": true})", file=sys.stderr)
    return grey.astype(np.float64) / 255.0 >= 0.5


def decompose(g, frames, masks):
    """Per region: excess held, excess changing, visible motion (each a mean over the loop's frames)."""
    n = frames.size // len(frames)
    prev = np.roll(frames, 1, axis=0)  # a finished loop: frame 0 follows the last
    err = np.abs(g[None] - frames) - np.minimum(g, 1.0 - g)[None]
    changed = frames != prev
    out = {}
    for name, m in masks.items():
        held = (err * (~changed) * m[None]).sum() / (n * len(frames))
        moving = (err * changed * m[None]).sum() / (n * len(frames))
        out[name] = (held, moving, (changed & m[None]).sum() / (n * len(frames)))
    return float(err.mean() + np.minimum(g, 1.0 - g).mean()), out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--edge-px", type=int, default=EDGE_PX, help="edge band half-width, pixels")
    ap.add_argument("--thin-px", type=int, default=THIN_PX, help="parts narrower than twice this are thin, pixels")
    ap.add_argument("guide")
    ap.add_argument("frames", nargs="+", metavar="LABEL=FRAME_DIR")
    a = ap.parse_args()
    if a.edge_px < 1 or a.thin_px < 1:
        ap.error("--edge-px and --thin-px must be at least 1")
    try:
        g = decomposition_guide(a.guide)
    except OSError as e:
        raise BadInput(f"{a.guide}: {e}")
    masks = region_masks(g, a.edge_px, a.thin_px)
    share = " ".join(f"{r} {masks[r].mean():.3f}" for r in REGIONS)
    print(f"pixels: {share}")
    print("| pattern | z mean | motion | " + " | ".join(f"{r} held / chg / motion" for r in REGIONS) + " |")
    print("|---|---:|---:|" + "---:|" * len(REGIONS))
    for arg in a.frames:
        label, _, folder = arg.partition("=")
        if not folder:
            raise BadInput(f"{arg}: must be LABEL=FRAME_DIR")
        frames = read_frames(folder)
        if frames.shape[1:] != g.shape:
            raise BadInput(f"{folder}: frames of {frames.shape[2]} x {frames.shape[1]} pixels, the guide "
                           f"{g.shape[1]} x {g.shape[0]}")
        z, parts = decompose(g, frames, masks)
        motion = sum(p[2] for p in parts.values())
        cells = " | ".join(f"{parts[r][0]:.5f} / {parts[r][1]:.5f} / {parts[r][2]:.5f}" for r in REGIONS)
        print(f"| {label} | {z:.5f} | {motion:.5f} | {cells} |")


if __name__ == "__main__":
    run_main(main)
