"""The experiment readers of issue 26: z at a fixed evaluation count (analysis/lambda_whole_run.py)
and the convergence rule replayed on a recorded run (analysis/convergence_replay.py), on
hand-made trajectories whose answers are worked out below."""
import os
import sys

import numpy as np
import pytest

ANALYSIS = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "analysis")
sys.path.insert(0, ANALYSIS)

import convergence_replay  # noqa: E402
import lambda_whole_run  # noqa: E402
import runfiles  # noqa: E402


def test_z_at_takes_the_last_iteration_within_the_budget():
    evaluations = np.array([1, 13, 25, 37])
    z = np.array([0.5, 0.4, 0.3, 0.2])
    assert lambda_whole_run.z_at(evaluations, z, 25) == 0.3  # iteration 2 ends at exactly 25
    assert lambda_whole_run.z_at(evaluations, z, 36) == 0.3
    assert lambda_whole_run.z_at(evaluations, z, 1000) == 0.2
    with pytest.raises(runfiles.BadInput):
        lambda_whole_run.z_at(evaluations, z, 0)


def test_replay_stops_a_flat_run_once_its_window_has_passed():
    # z falls until 1 s, then stays: with W = 2 s the first check whose window starts at or after
    # the last improvement (1 s) comes at t = 3 s.
    t = np.arange(0, 10.01, 0.5)
    z = np.where(t < 1.0, 1.0 - 0.1 * t, 0.9)
    hit = convergence_replay.replay(t, z, 2.0, 0.1, 1e-4)
    assert hit is not None and hit[0] == pytest.approx(3.0) and hit[1] == pytest.approx(0.9)


def test_replay_lets_a_run_that_still_improves_go_on():
    t = np.arange(0, 20.01, 0.1)
    z = 0.5 * np.exp(-0.05 * t)  # 10% less every 2 s, far above 1e-4
    assert convergence_replay.replay(t, z, 2.0, 0.1, 1e-4) is None
    # and a threshold above that gain ends it as soon as the first window is full
    hit = convergence_replay.replay(t, z, 2.0, 0.1, 0.2)
    assert hit is not None and hit[0] == pytest.approx(2.0, abs=0.11)
