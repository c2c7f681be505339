"""Starts `lightplan studio` on a free loopback port for the studio's tests and stops it."""
import os
import re
import shutil
import signal
import subprocess
import time


class Studio:
    def __init__(self, binary, workspace, log):
        self.log = open(log, "w")
        self.proc = subprocess.Popen([binary, "studio", "--workspace", workspace, "--port", "0"],
                                     stdout=subprocess.PIPE, stderr=self.log, text=True)
        line = self.proc.stdout.readline()
        m = re.search(r"(http://127\.0\.0\.1:\d+/)", line)
        if not m:
            self.stop()
            raise RuntimeError(f"studio did not print its URL: {line!r}")
        self.url = m.group(1)

    def stop(self):
        """Ctrl-C, as an artist would; returns the exit code."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout=60)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()
        return self.proc.returncode


def make_workspace(source_dir, folder):
    """A workspace holding the bundled guide, as an artist's project folder would."""
    if os.path.exists(folder):
        shutil.rmtree(folder)
    os.makedirs(os.path.join(folder, "guides"))
    shutil.copy(os.path.join(source_dir, "experiments/assets/strokes.png"), os.path.join(folder, "guides"))
    return folder


def wait_until(predicate, timeout, what):
    end = time.time() + timeout
    while time.time() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")
