"""Python controllers in the loop: the paper's predictor in numpy, and the errors."""

import numpy as np
import pytest

import twin
from conftest import NumpyPredictor

SCENES = {"scenes/paper_section6.yaml": {}, "scenes/bench_nipvss.yaml": {"simulation.duration_s": 3.0}}


@pytest.mark.parametrize("path", SCENES)
def test_a_numpy_predictor_gives_the_built_in_predictors_u(path):
    scene = twin.load_scene(path, set=SCENES[path])
    built_in = twin.run(scene, controller="predictor")
    mine = twin.run(scene, controller=NumpyPredictor())
    assert built_in.status == mine.status == "ok"
    assert len(mine.samples["k"]) == len(built_in.samples["k"])
    np.testing.assert_allclose(mine.samples["u"], built_in.samples["u"], rtol=0, atol=1e-12)
    # the same instants, measurements and delays: the loop is the same
    for name in ("t_s", "used_k", "d", "tau_sc_s", "tau_ca_s", "sc_rejected", "ca_rejected"):
        np.testing.assert_array_equal(mine.samples[name], built_in.samples[name], err_msg=name)
    state = "theta_rad" if scene.cart_pendulum else "x1"
    np.testing.assert_allclose(mine.samples[state], built_in.samples[state], rtol=0, atol=1e-9)
    assert mine.summary["controller"] == "numpy_predictor"


def test_the_controller_sees_every_update_with_the_newest_measurement():
    calls = []

    class Recorder:
        def update(self, k, t_s, measurement, j):
            calls.append((k, t_s, None if measurement is None else measurement.copy(), j))
            return 0.0

    scene = twin.load_scene("scenes/paper_section6.yaml", set={"simulation.duration_s": 10.0})
    r = twin.run(scene, controller=Recorder())
    assert [c[0] for c in calls] == r.samples["k"].tolist()
    assert any(c[2] is None for c in calls) and any(c[2] is not None for c in calls)
    for k, t_s, x, j in calls:
        assert t_s == k * scene.period_s
        assert j == r.samples["used_k"][k]
        if x is None:
            assert j == -1
        else:
            used = np.array([r.samples[f"used_x{i + 1}"][k] for i in range(len(x))])
            np.testing.assert_array_equal(x, used)


class Returns:
    def __init__(self, value, at_k=5):
        self.value, self.at_k = value, at_k

    def update(self, k, t_s, measurement, j):
        if k == self.at_k:
            if isinstance(self.value, Exception):
                raise self.value
            return self.value
        return 0.0


@pytest.mark.parametrize("value, match", [
    (np.zeros(3), "3 values"),
    (float("nan"), "not a finite number"),
    ("fast", "not numbers"),
    (None, "returned None"),
    (ZeroDivisionError("my bug"), "raised ZeroDivisionError: my bug"),
])
def test_a_bad_controller_raises_a_controller_error_naming_k_and_t(value, match):
    scene = twin.load_scene("scenes/paper_section6.yaml", set={"simulation.duration_s": 10.0})
    with pytest.raises(twin.ControllerError, match=match) as e:
        twin.run(scene, controller=Returns(value))
    assert f"k = 5, t = {5 * scene.period_s:g} s" in str(e.value)
    if isinstance(value, Exception):
        assert e.value.__cause__ is value
    # the interpreter goes on: the next run is fine
    assert twin.run(scene, controller=Returns(0.0)).status == "ok"


def test_an_object_without_update_is_refused():
    with pytest.raises(TypeError, match="update"):
        twin.run("scenes/paper_section6.yaml", controller=object())


class Slow:
    """The built-in lqr's law, taking 3 ms of wall time an update."""

    def reset(self, design):
        self.K = design["K_lqr"]

    def update(self, k, t_s, x, j):
        import time
        time.sleep(0.003)
        return 0.0 if x is None else self.K @ x


def test_a_measured_controller_time_delays_its_commands():
    scene = twin.load_scene("scenes/bench_nipvss_fast.yaml", set={"simulation.duration_s": 2.0})
    untimed = twin.run(scene, controller=Slow())
    lqr = twin.run(scene, controller="lqr")
    np.testing.assert_array_equal(untimed.samples["tau_ca_s"], lqr.samples["tau_ca_s"])
    timed = twin.run(scene.with_settings({"simulation.controller_compute_time": "measured"}), controller=Slow())
    extra = timed.samples["tau_ca_s"] - lqr.samples["tau_ca_s"]
    arrived = ~np.isnan(extra)
    assert arrived.sum() > 0.9 * len(extra)
    assert (extra[arrived] >= 0.003).all() and np.median(extra[arrived]) < 0.05
