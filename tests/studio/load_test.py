"""The studio under load on loopback (issue 15): 50 clients hold event streams for 30 s while a run
optimizes, a poller times the API, and 10 more clients connect and drop mid-stream over and over.

Passes when: API p99 < 100 ms; the server's resident memory is flat (over the second half of the
load it grows less than 6 MiB beyond what the same run grows by over the same iterations in
`lightplan optimize`); every dropped stream is released (open streams back to 0 after the clients go);
and the watched run's z curve is bit-identical to an unwatched `lightplan optimize` run of the
same config, seed and iteration count.

    /usr/bin/python3 tests/studio/load_test.py OUT [LIGHTPLAN] [--seconds 30] [--clients 50]
"""
import argparse
import http.client
import json
import os
import socket
import statistics
import subprocess
import sys
import threading
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from studio_process import Studio, make_workspace, wait_until  # noqa: E402

SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SOURCE, "analysis"))
import runfiles  # noqa: E402
# A run that goes on until the test stops it: no limit, and no convergence rule to end it first.
CONFIG = {"guide": "guides/strokes.png", "size": [192, 144], "seed": 11, "threads": 1,
          "stop": {"max_seconds": 0, "max_iterations": 0, "converge": False}, "track": {"preview": False}}


class Api:
    def __init__(self, url):
        self.host, self.port = url.split("//")[1].rstrip("/").split(":")
        self.port = int(self.port)

    def call(self, method, path, body=None):
        c = http.client.HTTPConnection(self.host, self.port, timeout=10)
        c.request(method, path, body=None if body is None else json.dumps(body),
                  headers={"Content-Type": "application/json"})
        r = c.getresponse()
        data = r.read()
        c.close()
        if r.status >= 400:
            raise RuntimeError(f"{method} {path}: {r.status} {data[:200]!r}")
        return json.loads(data) if r.getheader("Content-Type", "").startswith("application/json") else data


def stream(api, job, stop, counts, k, drop_after=None):
    """Holds an event stream; with drop_after, closes the socket abruptly after that many seconds."""
    s = socket.create_connection((api.host, api.port), timeout=10)
    s.sendall(f"GET /api/jobs/{job}/events HTTP/1.1\r\nHost: {api.host}:{api.port}\r\n\r\n".encode())
    start = time.time()
    try:
        while not stop.is_set():
            chunk = s.recv(65536)
            if not chunk:
                break
            counts[k] += chunk.count(b"event: state")
            if drop_after is not None and time.time() - start > drop_after:
                break
    except OSError:
        pass
    finally:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, b"\x01\x00\x00\x00\x00\x00\x00\x00")  # RST
        s.close()


def rss_mib(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def curve(path):
    with runfiles.open_run(path) as f:  # any schema: version 4 keeps z as integer sums
        return np.array(runfiles.iterations(f)["z_reference"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("binary", nargs="?", default=os.path.join(SOURCE, "build/release/lightplan"))
    ap.add_argument("--seconds", type=float, default=30)
    ap.add_argument("--clients", type=int, default=50)
    a = ap.parse_args()
    out = os.path.abspath(a.out)
    os.makedirs(out, exist_ok=True)
    ws = make_workspace(SOURCE, os.path.join(out, "workspace"))
    studio = Studio(os.path.abspath(a.binary), ws, os.path.join(out, "studio.log"))
    api = Api(studio.url)
    pid = studio.proc.pid
    try:
        job = api.call("POST", "/api/optimize", {"config": CONFIG, "output": "runs/watched.h5"})["id"]
        stop = threading.Event()
        counts = [0] * a.clients
        holders = [threading.Thread(target=stream, args=(api, job, stop, counts, k), daemon=True) for k in range(a.clients)]
        for t in holders:
            t.start()
        drops = [0]

        def churn():  # clients that leave mid-stream, over and over
            while not stop.is_set():
                ts = [threading.Thread(target=stream, args=(api, job, stop, [0], 0, 0.3), daemon=True) for _ in range(10)]
                for t in ts:
                    t.start()
                for t in ts:
                    t.join()
                drops[0] += 10
        churner = threading.Thread(target=churn, daemon=True)
        churner.start()

        latencies, memory = [], []
        t0 = time.time()
        next_sample = t0
        while time.time() - t0 < a.seconds:
            for path in (f"/api/jobs/{job}", "/api/info", "/api/jobs"):
                s = time.perf_counter()
                answer = api.call("GET", path)
                latencies.append((time.perf_counter() - s) * 1000.0)
                if path == f"/api/jobs/{job}":
                    iteration = answer["iteration"]
            if time.time() >= next_sample:
                memory.append((time.time() - t0, rss_mib(pid), iteration))
                next_sample += 1.0
            time.sleep(0.02)
        state = api.call("GET", f"/api/jobs/{job}")
        open_streams = api.call("GET", "/api/server")["streams"]
        stop.set()
        api.call("POST", f"/api/jobs/{job}/stop", {})
        done = wait_until(lambda: (lambda s: s if s["state"] != "running" else None)(api.call("GET", f"/api/jobs/{job}")),
                          60, "the watched run to stop")
        for t in holders:
            t.join(timeout=10)
        churner.join(timeout=10)
        released = wait_until(lambda: api.call("GET", "/api/server")["streams"] == 0 or None, 10,
                              "every stream released")
        latencies.sort()
        p50 = statistics.median(latencies)
        p99 = latencies[int(0.99 * (len(latencies) - 1))]
        # The second half: the allocator's arenas and the run file's caches fill in the first
        # seconds (steps of a few MiB, at a moment that varies with the load); a leak per request
        # or per dropped stream keeps growing to the end (130 drops and 3,000 requests in 30 s).
        warm = [(m, i) for t, m, i in memory if t >= a.seconds / 2]
        growth = max(m for m, _ in warm) - warm[0][0]
        warm_iteration = warm[0][1]
        events = sum(counts) / a.clients / a.seconds
    finally:
        code = studio.stop()

    iterations = done["iteration"] + 1
    # The same run unwatched, by the CLI: the studio and the CLI write the same run files.
    cfg = dict(CONFIG, guide=os.path.join(ws, "guides/strokes.png"), stop={"max_seconds": 0, "max_iterations": iterations})
    with open(os.path.join(out, "plain.json"), "w") as f:
        json.dump(cfg, f)
    # Its memory, sampled from the point where it has done as many iterations as the studio had at
    # half time (at its steady rate): what the run itself grows by (the run file's chunk caches, the
    # live state), so that what is left of the studio's growth is the serving's.
    cli = subprocess.Popen([os.path.abspath(a.binary), "optimize", os.path.join(out, "plain.json"), "-o",
                            os.path.join(out, "plain.h5"), "--force", "--quiet"], stdout=subprocess.DEVNULL)
    cli_memory, c0 = [], time.time()
    while cli.poll() is None:
        cli_memory.append((time.time() - c0, rss_mib(cli.pid)))
        time.sleep(0.05)
    assert cli.returncode == 0, f"lightplan optimize exited {cli.returncode}"
    cli_seconds = time.time() - c0
    start = cli_seconds * warm_iteration / iterations
    cli_warm = [m for t, m in cli_memory if t >= start and m == m]
    cli_growth = max(cli_warm) - cli_warm[0] if len(cli_warm) > 1 else 0.0
    serving_growth = growth - cli_growth
    watched, plain = curve(os.path.join(ws, "runs/watched.h5")), curve(os.path.join(out, "plain.h5"))
    identical = watched.shape == plain.shape and np.array_equal(watched, plain)
    result = {"seconds": a.seconds, "clients": a.clients, "dropped_clients": drops[0], "api_requests": len(latencies),
              "api_p50_ms": round(p50, 2), "api_p99_ms": round(p99, 2), "api_max_ms": round(latencies[-1], 2),
              "events_per_s_per_client": round(events, 1), "open_streams_during_load": open_streams,
              "rss_mib_start": round(warm[0][0], 1), "rss_mib_end": round(warm[-1][0], 1), "rss_growth_mib": round(growth, 1),
              "cli_rss_growth_mib": round(cli_growth, 1), "serving_rss_growth_mib": round(serving_growth, 1),
              "rss_mib_by_second": [round(m, 1) for _, m, _ in memory],
              "iterations": iterations, "evals_per_s": round(state["evals_per_s"], 0),
              "curve_identical": bool(identical), "streams_released": bool(released), "studio_exit": code}
    print(json.dumps(result, indent=1))
    with open(os.path.join(out, "load.json"), "w") as f:
        json.dump(result, f, indent=1)
    failures = []
    if p99 >= 100:
        failures.append(f"API p99 {p99:.1f} ms >= 100 ms")
    if not serving_growth < 6:
        failures.append(f"server memory grew {growth:.1f} MiB, {serving_growth:.1f} MiB more than the unwatched run's")
    if not identical:
        failures.append(f"watched curve ({watched.shape}) differs from the unwatched one ({plain.shape})")
    if open_streams < a.clients:
        failures.append(f"only {open_streams} of {a.clients} streams open during the load")
    if code != 0:
        failures.append(f"studio exited {code}")
    if failures:
        sys.exit("load test failed: " + "; ".join(failures))
    print("load test passed")


if __name__ == "__main__":
    main()
