"""The Slurm job-array example for real: starts the one-node cluster of
scripts/slurm/start-local-cluster.sh, submits a 4-run sweep as an array of
experiments/slurm/sweep-array.sbatch, waits for it (bounded), checks that the index holds 4
finished runs, and stops the daemons it started. Skipped, with the reason, only where the
binary is not built or the daemons cannot start."""
import json
import os
import shutil
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "analysis"))

import runfiles  # noqa: E402


def lightplan():
    b = os.path.abspath(os.environ.get("LIGHTPLAN", os.path.join(ROOT, "build", "release", "lightplan")))
    if not os.access(b, os.X_OK):
        pytest.skip(f"no lightplan binary at {b} (set LIGHTPLAN)")
    return b


@pytest.fixture
def cluster(tmp_path):
    if shutil.which("slurmctld") is None and not os.path.exists("/usr/sbin/slurmctld"):
        pytest.skip("slurm: slurm-wlm is not installed (scripts/install-deps.sh installs it)")
    state = str(tmp_path / "slurm")
    env = dict(os.environ, LIGHTPLAN_SLURMCTLD_PORT="16817", LIGHTPLAN_SLURMD_PORT="16818")
    start = subprocess.run(["bash", os.path.join(ROOT, "scripts/slurm/start-local-cluster.sh"), state], env=env,
                           capture_output=True, text=True, timeout=90)
    if start.returncode != 0:
        subprocess.run(["bash", os.path.join(ROOT, "scripts/slurm/stop-local-cluster.sh"), state], timeout=60)
        pytest.skip(f"slurm: the daemons cannot start here: {start.stderr.strip()}")
    env["SLURM_CONF"] = os.path.join(state, "slurm.conf")
    try:
        yield env
    finally:
        subprocess.run(["bash", os.path.join(ROOT, "scripts/slurm/stop-local-cluster.sh"), state], timeout=60)


def test_a_four_run_sweep_as_a_job_array(tmp_path, cluster):
    binary = lightplan()
    shutil.copy(os.path.join(ROOT, "experiments/assets/strokes.png"), tmp_path / "guide.png")
    exp = tmp_path / "array.json"
    exp.write_text(json.dumps({
        "guide": "guide.png", "base": {"size": [48, 36], "shapes": ["builtin:circle"],
                                       "strategy": {"type": "cell_heuristic", "candidates": 4, "cell_size": 8, "scale_min": 2, "scale_max": 8}},
        "grid": {"strategy.lambda_cre": [0.2, 0.4]}, "seeds": [1, 2], "budget": {"max_seconds": 0.5}}))
    out = tmp_path / "sweep"
    listing = subprocess.run([binary, "sweep", str(exp), "-o", str(out), "--list"], capture_output=True, text=True,
                             check=True).stdout.splitlines()
    assert len(listing) == 4
    env = dict(cluster, LIGHTPLAN=binary)
    submit = subprocess.run(["sbatch", "--wait", f"--array=0-{len(listing) - 1}", f"--chdir={tmp_path}",
                             f"--output={tmp_path}/slurm-%A_%a.out",
                             os.path.join(ROOT, "experiments/slurm/sweep-array.sbatch"), str(exp), str(out)],
                            env=env, capture_output=True, text=True, timeout=120)
    logs = "".join(open(os.path.join(tmp_path, f)).read() for f in sorted(os.listdir(tmp_path)) if f.startswith("slurm-"))
    assert submit.returncode == 0, submit.stdout + submit.stderr + logs
    info, rows = runfiles.open_index(str(out / "index.h5"))
    assert [r["status"] for r in rows] == ["done"] * 4, logs
    assert info["finished"] == 4
    assert sorted(r["id"] for r in rows) == sorted(line.split("\t")[0] for line in listing)
