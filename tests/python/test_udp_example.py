"""scripts/examples/udp_lqr.py, the template for a controller in another language, as the
peer of `twin serve` in lockstep: its u is the built-in LQR's to 1e-9, sample by sample,
with ground truth and with the camera."""

import csv
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest


from conftest import CLI as TWIN, ROOT
SCENE = str(ROOT / "scenes" / "nipvss.yaml")
MODELLED = "vision.compute_time={mode: model, delay: {model: uniform, min_s: 0.012, max_s: 0.018}}"


def columns(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [int(r["k"]) for r in rows], [float(r["u"]) for r in rows]


@pytest.mark.parametrize("source", ["ground_truth", "vision"])
def test_the_python_peer_gives_the_built_in_lqr_s_inputs(source):
    sets = ["--set", "simulation.duration_s=3", "--set", f"sensing.source={source}", "--set", MODELLED]
    with tempfile.TemporaryDirectory() as work:
        work = Path(work)
        subprocess.run([TWIN, "run", SCENE, *sets, "--controller", "lqr", "--out", str(work / "run")], check=True,
                       capture_output=True, timeout=120)
        serve = subprocess.Popen([TWIN, "serve", SCENE, *sets, "--listen", "127.0.0.1:0", "--out", str(work / "served")],
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            line = serve.stdout.readline()
            assert "listening on 127.0.0.1:" in line, line
            port = line.split("listening on ")[1].split()[0]
            peer = subprocess.run([sys.executable, str(ROOT / "scripts" / "examples" / "udp_lqr.py"), SCENE,
                                   "--connect", port, "--twin", TWIN], capture_output=True, text=True, timeout=120)
            assert peer.returncode == 0, peer.stderr
            assert serve.wait(timeout=60) == 0, serve.stdout.read()
        finally:
            serve.kill()
            serve.wait()
        k_run, u_run = columns(work / "run" / "samples.csv")
        k_served, u_served = columns(work / "served" / "samples.csv")
    assert k_served == k_run and len(k_run) == 151
    assert max(abs(a - b) for a, b in zip(u_run, u_served)) <= 1e-9
    assert any(u != 0 for u in u_run)
