"""The studio under slow clients (issue 29, item 8): N clients each send half a request line, never
the rest, and connect again whenever the server cuts them off. Before, every such connection held an
HTTP worker until its 5 s read timeout, and a normal request queued behind them: 4.5 s with 100,
14.5 s with 300, 29 s with 650.

Passes when every normal `GET /api/runs` answers within 1 s while 650 slow clients keep at it, and
SIGTERM still ends the server within a second. (At 300 the old server failed only most times: its
listen backlog of 5 dropped most clients' first SYN, slow and normal alike, so how many slow
clients it held at a given moment varied.)

    /usr/bin/python3 tests/studio/slow_clients_test.py OUT [LIGHTPLAN] [--clients 300]
    /usr/bin/python3 tests/studio/slow_clients_test.py OUT LIGHTPLAN --measure 100,300,650

--measure prints the normal requests' latency under each number of slow clients (no pass or fail).
"""
import argparse
import errno
import http.client
import os
import resource
import selectors
import signal
import socket
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(__file__))
from studio_process import Studio, make_workspace  # noqa: E402

SOURCE = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
HALF_LINE = b"GET /api/ru"


class SlowClients(threading.Thread):
    """N nonblocking sockets that send HALF_LINE and reconnect when cut off."""

    def __init__(self, port, count):
        super().__init__(daemon=True)
        self.port, self.count = port, count
        self.sel = selectors.DefaultSelector()
        self.stopping = threading.Event()
        self.connected = 0    # connections that sent their half line, ever
        self.cut = 0          # connections the server ended

    def open_one(self):
        s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        s.setblocking(False)
        err = s.connect_ex(("127.0.0.1", self.port))
        if err not in (0, errno.EINPROGRESS):
            s.close()
            return False
        self.sel.register(s, selectors.EVENT_WRITE, "connecting")
        return True

    def reopen(self, s):
        self.sel.unregister(s)
        s.close()
        self.cut += 1
        while not self.open_one() and not self.stopping.is_set():
            time.sleep(0.01)

    def run(self):
        for _ in range(self.count):
            self.open_one()
        while not self.stopping.is_set():
            for key, _ in self.sel.select(timeout=0.1):
                s = key.fileobj
                try:
                    if key.data == "connecting":
                        if s.getsockopt(socket.SOL_SOCKET, socket.SO_ERROR) != 0:
                            self.reopen(s)
                            continue
                        s.send(HALF_LINE)
                        self.connected += 1
                        self.sel.modify(s, selectors.EVENT_READ, "waiting")
                    elif not s.recv(4096):
                        self.reopen(s)
                except OSError:
                    self.reopen(s)
        for key in list(self.sel.get_map().values()):
            key.fileobj.close()

    def stop(self):
        self.stopping.set()
        self.join()


def normal_request(port, timeout):
    """Seconds a GET /api/runs took, or None if it did not answer within `timeout`."""
    t0 = time.monotonic()
    try:
        c = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
        c.request("GET", "/api/runs")
        r = c.getresponse()
        r.read()
        c.close()
        return time.monotonic() - t0 if r.status == 200 else None
    except OSError:
        return None


def under_slow_clients(binary, out, count, requests, timeout, check_sigterm, warmup):
    """The latencies of `requests` normal requests while `count` slow clients run; whether SIGTERM
    ended the server within a second (None if not checked)."""
    studio = Studio(binary, make_workspace(SOURCE, os.path.join(out, f"ws{count}")),
                    os.path.join(out, f"studio{count}.log"))
    port = int(studio.url.rstrip("/").rsplit(":", 1)[1])
    slow = SlowClients(port, count)
    slow.start()
    ended_in_time = None
    try:
        end = time.monotonic() + 10
        while slow.connected < count and time.monotonic() < end:
            time.sleep(0.05)
        time.sleep(warmup)  # past a cut-off and the reconnections it sets off
        latencies = []
        for _ in range(requests):
            latencies.append(normal_request(port, timeout))
            time.sleep(0.4)
        if check_sigterm:
            t0 = time.monotonic()
            studio.proc.send_signal(signal.SIGTERM)
            try:
                studio.proc.wait(timeout=1.0)
                ended_in_time = True
            except Exception:
                ended_in_time = False
            print(f"SIGTERM ended the server in {time.monotonic() - t0:.2f} s")
    finally:
        stats = (slow.connected, slow.cut)
        slow.stop()
        studio.stop()
    print(f"{count} slow clients ({stats[0]} connections, {stats[1]} cut): normal requests took "
          + ", ".join("none (timed out)" if t is None else f"{t:.3f} s" for t in latencies))
    return latencies, ended_in_time


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("binary", nargs="?", default=os.path.join(SOURCE, "build/release/lightplan"))
    ap.add_argument("--clients", type=int, default=650)
    ap.add_argument("--measure", default="", help="comma-separated client counts: print latencies only")
    ap.add_argument("--warmup", type=float, default=6.0, help="seconds of slow clients before the first normal request")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    # Two descriptors a client (ours and the server's, which inherits the limit): 1024 is too few.
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    resource.setrlimit(resource.RLIMIT_NOFILE, (max(soft, min(hard, 8192)), hard))
    if args.measure:
        for count in (int(c) for c in args.measure.split(",")):
            under_slow_clients(args.binary, args.out, count, 3, 60, False, args.warmup)
        return 0
    latencies, ended = under_slow_clients(args.binary, args.out, args.clients, 5, 5, True, args.warmup)
    ok = all(t is not None and t < 1.0 for t in latencies) and ended
    print("PASS" if ok else "FAIL: a normal request took 1 s or more, or SIGTERM did not end the server within 1 s")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
