"""analysis/motion_decomposition.py on a hand-checked loop: an 8 x 4 guide lit on its left half,
frames exact, one column too wide, one column too wide again. Each value below is counted by hand
from those three frames; bad input is one line and exit code 2."""
import os
import subprocess
import sys

import numpy as np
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
