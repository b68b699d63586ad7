"""Python estimators in the camera's loop."""

import numpy as np
import pytest

import twin

SETTINGS = {"simulation.duration_s": 1.0}
SCENE = "scenes/bench_nipvss.yaml"  # the camera in the loop with a modelled compute time


def test_the_built_in_estimator_called_from_python_gives_the_same_samples():
    scene = twin.load_scene(SCENE, set=SETTINGS)
    built_in = twin.run(scene)
    calls = []
    own = twin.Estimator(scene)

    def estimator(image, info):
        assert image.shape == (494, 659) and image.dtype == np.uint8
        calls.append(info["k"])
        return own(image, info)

    through_python = twin.run(scene, estimator=estimator)
    assert calls == list(range(len(calls))) and len(calls) >= len(built_in.samples["k"]) - 1
    for name, column in built_in.samples.items():
        np.testing.assert_array_equal(through_python.samples[name], column, err_msg=name)
    assert through_python.summary == built_in.summary


def test_an_estimator_sees_the_frames_and_its_values_are_the_measurements():
    scene = twin.load_scene(SCENE, set=SETTINGS)
    result = twin.run(scene, estimator=lambda image, info: (0.01 * info["k"], 0.001))
    detected = result.samples["detected"]
    assert detected[1:].all()
    np.testing.assert_allclose(result.samples["meas_alpha_m"][1:], 0.01 * result.samples["k"][1:], rtol=0, atol=1e-15)
    np.testing.assert_array_equal(result.samples["meas_theta_rad"][1:], 0.001)


def test_an_estimator_returning_none_is_no_detection():
    result = twin.run(twin.load_scene(SCENE, set=SETTINGS), estimator=lambda image, info: None)
    assert not result.samples["detected"].any()
    assert result.summary["vision"]["frames_without_detection"] == result.summary["vision"]["frames"]


@pytest.mark.parametrize("returned, match", [
    (ValueError("no rod"), "raised ValueError: no rod"),
    ((1.0, 2.0, 3.0), r"\(alpha_m, theta_rad\) or None"),
    ((float("nan"), 0.0), "not a finite number"),
])
def test_a_bad_estimator_raises_an_estimator_error_naming_k(returned, match):
    def estimator(image, info):
        if info["k"] == 3:
            if isinstance(returned, Exception):
                raise returned
            return returned
        return (0.0, 0.0)

    with pytest.raises(twin.EstimatorError, match=match) as e:
        twin.run(twin.load_scene(SCENE, set=SETTINGS), estimator=estimator)
    assert "at k = 3, t = 0.06 s" in str(e.value)
    if isinstance(returned, Exception):
        assert e.value.__cause__ is returned


def test_an_estimator_needs_the_camera():
    with pytest.raises(ValueError, match="camera in the loop"):
        twin.run("scenes/paper_section6.yaml", estimator=lambda image, info: None)
    with pytest.raises(ValueError, match="494"):
        twin.Estimator(SCENE).estimate(np.zeros((10, 10), np.uint8))


def test_a_python_estimators_wall_time_is_the_measured_compute_time():
    import time

    own = twin.Estimator(SCENE)

    def slow(image, info):
        time.sleep(0.004)
        return own(image, info)

    measured = {"vision.compute_time": {"mode": "measured", "scale": 1, "offset_s": 0.0}}
    scene = twin.load_scene(SCENE, set=dict(SETTINGS, **measured))
    fast = twin.run(scene)
    slowed = twin.run(scene, estimator=slow)
    sent = slowed.samples["detected"]
    # the compute time that entered τsc is the call's wall time: the sleep and the estimate
    assert (slowed.samples["processing_s"][sent] >= 0.004).all()
    assert np.median(fast.samples["processing_s"][fast.samples["detected"]]) < 0.004
    assert slowed.summary["vision"]["compute_time_mode"] == "measured"
