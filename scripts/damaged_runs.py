"""Damaged run files, made from a good one (issue 29): byte flips at many offsets (every 61st of the
first 4 KiB, where the superblock, root group and first object headers are, and a few past it),
truncations, an external link, a soft link through one, a virtual dataset mapping another file, and
global heap collections with a flipped object size, count or index. Written at test time, never
committed; MANIFEST.json lists each file with `must_refuse` (false where the damage may land in
bytes nobody reads, so the file may still read correctly).

    /usr/bin/python3 scripts/damaged_runs.py GOOD.h5 FOLDER
    /usr/bin/python3 scripts/damaged_runs.py GOOD.h5 FOLDER --check LIGHTPLAN [--every N]

--check runs the CLI's run-file readers (replay, animate, export) on the files that must be refused
and every 16th other one (--every 1: every file through all three), and exits 1 unless each refused
on one line naming the file with exit 2, or read it, within 10 s (scripts/fuzz.sh runs it with the
sanitizer tree's binary; tests/python/test_damaged_runs.py adds the studio and Python readers).
`render` and `score` read pattern files, not run files.
"""
import argparse
import concurrent.futures
import json
import os
import shutil
import subprocess
import sys
import time

import h5py
import numpy as np

FIRST_PAGE = 4096
FLIP_STEP = 61
READERS = ("replay", "animate", "export")


def _copy(good, folder, name):
    path = os.path.join(folder, name)
    shutil.copyfile(good, path)
    return path


def _flip(path, offset, mask=0xFF):
    with open(path, "r+b") as f:
        f.seek(offset)
        b = f.read(1)
        f.seek(offset)
        f.write(bytes([b[0] ^ mask]))


def _heaps(data):
    """Offsets of the file's global heap collections ("GCOL", version 1)."""
    at, found = data.find(b"GCOL"), []
    while at >= 0:
        if data[at + 4] == 1 and data[at + 5:at + 8] == b"\0\0\0":
            found.append(at)
        at = data.find(b"GCOL", at + 1)
    return found


def _links(good, folder, outside):
    made = []
    path = _copy(good, folder, "link-external.h5")
    with h5py.File(path, "r+") as f:
        del f["pattern/final"]
        f["pattern/final"] = h5py.ExternalLink(outside, "/pattern/final")
    made.append(path)
    path = _copy(good, folder, "link-soft-out.h5")
    with h5py.File(path, "r+") as f:
        f["elsewhere"] = h5py.ExternalLink(outside, "/")
        del f["pattern/final"]
        f["pattern/final"] = h5py.SoftLink("/elsewhere/pattern/final")
    made.append(path)
    path = _copy(good, folder, "virtual-dataset.h5")
    with h5py.File(path, "r+") as f:
        n = f["iterations/wall_s"].shape[0]
        del f["iterations/wall_s"]
        layout = h5py.VirtualLayout(shape=(n,), dtype="f8")
        layout[:] = h5py.VirtualSource(outside, "/iterations/wall_s", shape=(n,))
        f.create_virtual_dataset("iterations/wall_s", layout)
    made.append(path)
    return made


def make_corpus(good, folder, outside=None):
    """Writes the damaged files into `folder` (made empty first), the file the links reach into
    `outside` (default FOLDER/outside); returns the manifest's entries."""
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    data = open(good, "rb").read()
    size = len(data)
    entries = []
    for offset in list(range(0, min(FIRST_PAGE, size), FLIP_STEP)) + [size // 4, size // 2, 3 * size // 4, size - 1]:
        path = _copy(good, folder, f"flip-{offset:07d}.h5")
        _flip(path, offset)
        entries.append({"file": os.path.basename(path), "damage": f"byte {offset} flipped", "must_refuse": False})
    for cut in (0, 96, 1000, FIRST_PAGE, size // 3, size - 1):
        path = _copy(good, folder, f"cut-{cut:07d}.h5")
        os.truncate(path, cut)
        entries.append({"file": os.path.basename(path), "damage": f"cut to {cut} bytes", "must_refuse": True})
    for i, at in enumerate(_heaps(data)[:2]):
        # The collection's size, its first object's index and its first object's size.
        for what, offset, mask in (("collection size", at + 9, 0x80), ("object index", at + 17, 0x40),
                                   ("object size", at + 24, 0x01), ("object size", at + 29, 0x10)):
            path = _copy(good, folder, f"heap{i}-{offset - at:02d}.h5")
            _flip(path, offset, mask)
            entries.append({"file": os.path.basename(path), "damage": f"global heap at {at}: {what}",
                            "must_refuse": False})
    outside = os.path.join(outside or os.path.join(folder, "outside"), "other.h5")
    os.makedirs(os.path.dirname(outside), exist_ok=True)
    shutil.copyfile(good, outside)
    for path in _links(good, folder, outside):
        entries.append({"file": os.path.basename(path), "damage": "reaches " + outside, "must_refuse": True})
    with open(os.path.join(folder, "MANIFEST.json"), "w") as f:
        json.dump(entries, f, indent=1)
    return entries


def one_line_refusal(proc, path):
    """'' if `proc` read the file or refused it as the CLI must (exit 2, one line naming it)."""
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    if proc.returncode == 0:
        return ""
    if proc.returncode != 2:
        return f"exit {proc.returncode}: {proc.stderr[-400:]!r}"
    if len(lines) != 1 or not lines[0].startswith("lightplan: error: ") or os.path.basename(path) not in lines[0]:
        return f"not one line naming the file: {proc.stderr[-400:]!r}"
    return ""


def reader_args(reader, path, scratch, i):
    if reader == "replay":
        return ["replay", path, "-o", os.path.join(scratch, f"r{i}.gif")]
    if reader == "animate":
        return ["animate", path, "--frames", "2", "-o", os.path.join(scratch, f"frames{i}")]
    return ["export", path, "-o", os.path.join(scratch, f"scene{i}.glb")]


def cli_sample(entries, every):
    """(reader, entry) pairs: each file that must be refused, and every `every`-th other one, through
    one reader in turn (a process start costs 0.5-1 s on a loaded 2-core machine); every=1: all
    files through all readers."""
    if every == 1:
        return [(r, e) for e in entries for r in READERS]
    chosen = [e for i, e in enumerate(entries) if e["must_refuse"] or i % every == 0]
    return [(READERS[i % len(READERS)], e) for i, e in enumerate(chosen)]


def _check_one(binary, folder, scratch, i, reader, e):
    path = os.path.join(folder, e["file"])
    t0 = time.monotonic()
    try:
        proc = subprocess.run([binary] + reader_args(reader, path, scratch, i), capture_output=True, text=True,
                              timeout=10)
    except subprocess.TimeoutExpired:
        return f"{reader} {e['file']} ({e['damage']}): no answer within 10 s"
    why = one_line_refusal(proc, path)
    if not why and e["must_refuse"] and proc.returncode == 0:
        why = "read it"
    return f"{reader} {e['file']} ({e['damage']}, {time.monotonic() - t0:.1f} s): {why}" if why else ""


def check_cli(binary, folder, entries, every=16, parallel=2):
    """Problems found running the CLI's readers on the corpus (cli_sample's pairs)."""
    scratch = os.path.join(folder, "outside", "scratch")
    os.makedirs(scratch, exist_ok=True)
    pairs = cli_sample(entries, every)
    with concurrent.futures.ThreadPoolExecutor(parallel) as pool:
        found = pool.map(lambda t: _check_one(binary, folder, scratch, t[0], *t[1]), enumerate(pairs))
        return [p for p in found if p]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("good")
    ap.add_argument("folder")
    ap.add_argument("--check", metavar="LIGHTPLAN", help="run the CLI's readers on every file")
    ap.add_argument("--every", type=int, default=16, help="1: every file through every reader")
    args = ap.parse_args()
    entries = make_corpus(args.good, args.folder)
    print(f"damaged_runs: {len(entries)} files in {args.folder}")
    if not args.check:
        return 0
    problems = check_cli(args.check, args.folder, entries, args.every)
    for p in problems:
        print("damaged_runs: " + p, file=sys.stderr)
    print(f"damaged_runs: {'FAIL' if problems else 'ok'}: {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
