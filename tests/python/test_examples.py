"""The examples of engine/python/examples run, and say what they should."""

import os
import subprocess
import sys

from conftest import ROOT

EXAMPLES = ROOT / "engine" / "python" / "examples"


def run_example(name, *args):
    p = subprocess.run([sys.executable, str(EXAMPLES / name), *args], cwd=ROOT, capture_output=True, text=True,
                       timeout=600, env=os.environ)
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_own_lqr_runs_beside_the_built_in_controllers():
    out = run_example("own_lqr.py", "5")
    lines = {line.split()[0]: line.split() for line in out.splitlines()[1:]}
    assert set(lines) == {"predictor", "lqr", "observer_lqr"}
    assert all(fields[1] == "ok" for fields in lines.values())


def test_env_rollouts_fill_a_replay_buffer_of_frames():
    out = run_example("env_rollouts.py", "2", "0.5")
    assert "episode 1: 26 steps" in out
    assert "replay buffer: 52 frames of (124, 165), actions (52, 1)" in out


def test_the_centroid_estimator_balances_the_pendulum():
    out = run_example("centroid_estimator.py", "5")
    mine = next(line for line in out.splitlines() if line.startswith("numpy centroid"))
    assert mine.split()[2] == "ok"
    theta_rms = float(mine.split("θ error rms ")[1].split()[0])
    assert theta_rms < 0.01
