"""Every reader of run files against the damaged corpus scripts/damaged_runs.py makes (issue 29):
byte flips (many in the first 4 KiB), truncations, links and a virtual dataset reaching another
file, damaged global heaps. Each reader refuses a file with one line (or, for a flip in bytes
nobody reads, reads it) within a second, never a crash or a hang: the studio (one server for
every request), analysis/runfiles.py and the lightplan module (in this process), and a sample of
the CLI's readers (replay, animate, export: a process each, so a sample; scripts/fuzz.sh runs the
same sample with the sanitizer tree's binary)."""
import faulthandler
import http.client
import json
import os
import subprocess
import sys
import time

import pytest

from lightplan_support import ROOT, STROKES, binary

sys.path.insert(0, os.path.join(ROOT, "analysis"))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
sys.path.insert(0, os.path.join(ROOT, "tests", "studio"))
import damaged_runs  # noqa: E402
import runfiles  # noqa: E402
from studio_process import Studio  # noqa: E402

SECOND = 1.0


@pytest.fixture(scope="module")
def corpus(tmp_path_factory):
    root = tmp_path_factory.mktemp("damaged")
    good = str(root / "good.h5")
    subprocess.run([binary(), "optimize", "--guide", STROKES, "--size", "64x48", "--shapes", "builtin:circle",
                    "--threads", "1", "--quiet", "--max-iterations", "300", "-o", good], check=True)
    folder = str(root / "ws" / "runs")
    entries = damaged_runs.make_corpus(good, folder, str(root / "outside"))
    return root, folder, entries


def test_the_corpus_holds_every_kind_of_damage(corpus):
    _, _, entries = corpus
    damages = " | ".join(e["damage"] for e in entries)
    assert sum(e["damage"].startswith("byte ") and int(e["damage"].split()[1]) < 4096 for e in entries) >= 60
    for kind in ("cut to 0 bytes", "global heap at", "reaches "):
        assert kind in damages
    assert sum(e["damage"].startswith("reaches ") for e in entries) == 3


def test_the_studio_refuses_each_with_a_4xx_within_a_second(corpus):
    root, folder, entries = corpus
    studio = Studio(binary(), str(root / "ws"), str(root / "studio.log"))
    port = int(studio.url.rstrip("/").rsplit(":", 1)[1])

    def get(route, **params):
        query = "&".join(f"{k}={v}" for k, v in params.items())
        t0 = time.monotonic()
        c = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
        c.request("GET", f"{route}?{query}" if query else route)
        r = c.getresponse()
        body = r.read()
        c.close()
        return r.status, body, time.monotonic() - t0

    try:
        status, body, took = get("/api/runs")
        assert status == 200, body[:300]
        assert took < SECOND * len(entries) / 10, f"listing {len(entries)} damaged files took {took:.2f} s"
        slow, wrong = [], []
        for e in entries:
            for path in ("/api/runs/detail", "/api/runs/curve", "/api/runs/pattern.png"):
                status, body, took = get(path, path="runs/" + e["file"])
                if took >= SECOND:
                    slow.append(f"{path} {e['file']}: {took:.2f} s")
                refused = status == 400 or (path == "/api/runs/detail" and b'"unreadable"' in body)
                if status >= 500 or (e["must_refuse"] and not refused) or (status == 400 and b"\n" in body.strip()):
                    wrong.append(f"{path} {e['file']} ({e['damage']}): {status} {body[:200]!r}")
        assert not wrong, "\n".join(wrong)
        assert not slow, "\n".join(slow)
    finally:
        assert studio.stop() == 0


def _one_line_refusal(error, path):
    text = str(error)
    return "\n" not in text.strip() and os.path.basename(path) in text


def test_the_python_readers_refuse_each_on_one_line(corpus):
    _, folder, entries = corpus
    lightplan = pytest.importorskip("lightplan")
    faulthandler.dump_traceback_later(60, exit=True)  # a hang fails the run instead of holding it
    try:
        wrong = []
        for e in entries:
            path = os.path.join(folder, e["file"])
            t0 = time.monotonic()
            try:
                with runfiles.open_run(path) as f:
                    for _, g in runfiles.layers(f):
                        runfiles.iterations(g)
                        runfiles.summary(g)
                if e["must_refuse"]:
                    wrong.append(f"runfiles {e['file']} ({e['damage']}): read")
            except runfiles.BadInput as err:
                if not _one_line_refusal(err, path):
                    wrong.append(f"runfiles {e['file']}: {err!r}")
            if time.monotonic() - t0 >= SECOND:
                wrong.append(f"runfiles {e['file']}: {time.monotonic() - t0:.2f} s")
            # The module reads patterns, not run files: a run file given to it is refused on one line.
            with pytest.raises(Exception) as refused:
                lightplan.Pattern.load(path)
            if not _one_line_refusal(refused.value, path):
                wrong.append(f"lightplan.Pattern.load {e['file']}: {refused.value!r}")
        assert not wrong, "\n".join(wrong)
    finally:
        faulthandler.cancel_dump_traceback_later()


def test_the_cli_readers_refuse_a_sample_on_one_line(corpus):
    _, folder, entries = corpus
    problems = damaged_runs.check_cli(binary(), folder, entries)
    assert not problems, "\n".join(problems)
    assert len(damaged_runs.cli_sample(entries, 16)) >= 12
    assert json.load(open(os.path.join(folder, "MANIFEST.json"))) == entries
