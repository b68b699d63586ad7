"""What the Python tests share: the source tree, the `twin` executable of the same
build (TWIN_CLI, set by CTest), the shipped scenes and the numpy controllers."""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
CLI = os.environ.get("TWIN_CLI", str(ROOT / "build" / "twin"))
SCENES = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "scenes").rglob("*.yaml"))
# a model compute time instead of a measured one: the run then repeats bit for bit
MODEL_COMPUTE = {"mode": "model", "delay": {"model": "uniform", "min_s": 0.015, "max_s": 0.016}}


def cli(*args, check=True):
    """The command line's output (it runs in the source tree)."""
    p = subprocess.run([CLI, *args], cwd=ROOT, capture_output=True, text=True, timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"twin {' '.join(args)} exited {p.returncode}: {p.stderr}")
    return p


@pytest.fixture(autouse=True)
def in_source_tree(monkeypatch):
    monkeypatch.chdir(ROOT)


class NumpyPredictor:
    """(13) + (42) from scene.design() alone: u_k = K ẑ_{k-1} with x̂(s_{k-1}) predicted
    from the newest x(s_j) by iterating x̂(s_{i+1}) = Ā x̂(s_i) + B̄1 u_{i-N2+1} + B̄2 u_{i-N2}
    d = k-1-j times, and u_k = 0 before the first measurement, as (2) sets."""

    name = "numpy_predictor"

    def reset(self, design):
        self.Abar, self.B1, self.B2, self.K = design["Abar"], design["B1"], design["B2"], design["K"]
        self.N2, self.H = design["N2"], design["input_history"]
        self.m = self.B1.shape[1]
        self.inputs = []  # u_0, u_1, ...

    def u(self, i):
        return self.inputs[i] if i >= 0 else np.zeros(self.m)

    def update(self, k, t_s, measurement, j):
        if measurement is None:
            u = np.zeros(self.m)
        else:
            d = k - 1 - j
            x = measurement
            # the law's history: hist(i) = u_{k-1-i}
            for step in range(d, 0, -1):
                x = self.Abar @ x + self.B1 @ self.u(k - 1 - (self.N2 + step - 1)) + self.B2 @ self.u(k - 1 - (self.N2 + step))
            z = np.concatenate([x] + [self.u(k - 1 - i) for i in range(self.H)])
            u = self.K @ z
        self.inputs.append(u)
        return u
