"""analysis/motion_decomposition.py on a hand-checked loop: an 8 x 4 guide lit on its left half,
frames exact, one column too wide, one column too wide again. Each value below is counted by hand
from those three frames; bad input is one line and exit code 2. Then end to end: animate's
binary frames are the masks it counts, so the script reads its motion and z exactly."""
import glob
import json
import os
import subprocess
import sys

import h5py
import numpy as np
import pytest
from PIL import Image

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "..", "analysis", "motion_decomposition.py")


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *map(str, args)], capture_output=True, text=True, timeout=120)


def write_grey(path, lit_columns):
    a = np.zeros((4, 8), dtype=np.uint8)
    a[:, :lit_columns] = 255
    Image.fromarray(a, "L").save(path)


def test_held_and_changing_error_by_region_of_a_hand_counted_loop(tmp_path):
    write_grey(tmp_path / "guide.png", 4)
    (tmp_path / "f").mkdir()
    for k, lit in enumerate([4, 5, 5]):
        write_grey(tmp_path / "f" / f"frame.{k + 1:04d}.png", lit)
    r = run("--edge-px", 1, tmp_path / "guide.png", f"loop={tmp_path / 'f'}")
    assert r.returncode == 0, r.stderr
    row = [c.strip() for c in r.stdout.splitlines()[-1].strip("|").split("|")]
    # z: frames wrong on 0, 4, 4 of 32 pixels; motion: 4 pixels change into frame 2 and into
    # frame 1 (the loop's wrap), none into frame 3.
    assert row[0] == "loop" and float(row[1]) == round(8 / 96, 5) and float(row[2]) == round(8 / 96, 5)
    # All of it at the edge (column 4 is within 1 px of the boundary): frame 2's error changed in,
    # frame 3's was held.
    held, changing, motion = (float(v) for v in row[3].split("/"))
    assert (held, changing, motion) == (round(4 / 96, 5), round(4 / 96, 5), round(8 / 96, 5))
    for other in row[4:]:
        assert [float(v) for v in other.split("/")] == [0.0, 0.0, 0.0]


def test_bad_input_is_one_line_and_exit_two(tmp_path):
    write_grey(tmp_path / "guide.png", 4)
    (tmp_path / "empty").mkdir()
    for args, expect in [((tmp_path / "guide.png", f"a={tmp_path / 'empty'}"), "whole loop"),
                         ((tmp_path / "guide.png", "nolabel"), "LABEL=FRAME_DIR"),
                         ((tmp_path / "missing.png", f"a={tmp_path / 'empty'}"), "missing.png")]:
        r = run(*args)
        assert r.returncode == 2, r.stdout + r.stderr
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and "error:" in lines[0] and expect in lines[0], r.stderr


def lightplan_cli():
    b = os.path.abspath(os.environ.get("LIGHTPLAN", os.path.join(HERE, "..", "..", "build", "release", "lightplan")))
    if not os.access(b, os.X_OK):
        pytest.skip(f"no lightplan binary at {b} (set LIGHTPLAN)")
    return b


def optimized_disk(tmp_path):
    """A 64 x 48 disk guide and a short mean_abs run on it."""
    yy, xx = np.mgrid[0:48, 0:64]
    Image.fromarray(np.where((xx - 32) ** 2 + (yy - 24) ** 2 < 15 ** 2, 255, 0).astype(np.uint8), "L").save(
        tmp_path / "disk.png")
    (tmp_path / "still.json").write_text(json.dumps({
        "guide": {"path": "disk.png"}, "objective": {"type": "mean_abs"},
        "strategy": {"type": "local_search", "scale_min": 4, "scale_max": 10},
        "stop": {"max_iterations": 300, "max_seconds": 0}}))
    cli = lightplan_cli()
    r = subprocess.run([cli, "optimize", "still.json", "-o", "run.h5", "--quiet"], cwd=tmp_path, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    return cli


def animate(cli, tmp_path, frames_block, out, extra=None):
    doc = {"frames": frames_block, "animation": {"group": {"major": 6}}, **(extra or {})}
    (tmp_path / f"{out}.json").write_text(json.dumps(doc))
    return subprocess.run([cli, "animate", "run.h5", f"{out}.json", "--frames", "24", "-o", out], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300)


def test_binary_frames_are_the_masks_animate_counts_so_the_script_reads_its_motion_and_z(tmp_path):
    cli = optimized_disk(tmp_path)
    r = animate(cli, tmp_path, {"binary": True}, "bin")
    assert r.returncode == 0, r.stderr
    names = sorted(glob.glob(str(tmp_path / "bin" / "*.png")))
    assert len(names) == 24
    frames = np.stack([np.asarray(Image.open(n).convert("L")) for n in names])
    assert set(np.unique(frames)) <= {0, 255}
    lit = frames == 255
    with h5py.File(tmp_path / "bin" / "animation.h5", "r") as f:
        motion = f["animation/motion_frame"][:]
        z = f["animation/z_frame"][:]
        attr = float(f["animation"].attrs["motion"])
    # Pixel for pixel: each frame's change from the one before (frame 0 from the last: a loop)
    # and its error against the binary guide, counted here from the files.
    guide = np.asarray(Image.open(tmp_path / "disk.png")) == 255
    assert motion[1] > 0  # the test could not fail on a frozen loop
    for k in range(24):
        assert motion[k] == (lit[k] != lit[k - 1]).mean(), k
        assert z[k] == pytest.approx((lit[k] != guide).mean(), abs=1e-12), k
    s = run(tmp_path / "disk.png", f"bin={tmp_path / 'bin'}")
    assert s.returncode == 0 and "note:" not in s.stderr, s.stderr
    row = [c.strip() for c in s.stdout.splitlines()[-1].strip("|").split("|")]
    assert float(row[1]) == round(float(z.mean()), 5) and float(row[2]) == round(attr, 5)
    # The styled frames are antialiased: the script says so.
    r = animate(cli, tmp_path, {}, "aa")
    assert r.returncode == 0, r.stderr
    assert "antialiased" in run(tmp_path / "disk.png", f"aa={tmp_path / 'aa'}").stderr


def test_binary_frames_refuse_colour_antialiasing_and_blur_keys(tmp_path):
    cli = optimized_disk(tmp_path)
    for block, extra, field in [({"binary": True, "palette": ["#ffffff"]}, None, "/frames/palette"),
                                ({"binary": True, "subsamples": 2}, None, "/frames/subsamples"),
                                ({"binary": True, "mask": True}, None, "/frames/mask"),
                                ({"binary": True, "color_range": ["#000000", "#ffffff"]}, None, "/frames/color_range"),
                                ({"binary": True, "foreground": "#ff0000"}, None, "/frames/foreground"),
                                ({"binary": True, "background": "#101010"}, None, "/frames/background"),
                                ({"binary": True, "opacity": 0.5}, None, "/frames/opacity"),
                                ({"binary": True, "blend": "add"}, None, "/frames/blend"),
                                ({"binary": True}, {"blur": {"distance_px": 400, "theta_deg": 0.5}}, "/blur")]:
        r = animate(cli, tmp_path, block, "bad", extra)
        assert r.returncode == 2, r.stderr
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and "bad.json" in lines[0] and field in lines[0] and "binary" in lines[0], r.stderr
        assert not (tmp_path / "bad").exists()
