"""twin.Env: the loop one update at a time, equal to twin.run."""

import numpy as np
import pytest

import twin
from conftest import NumpyPredictor


def rollout(env, controller, seed=None):
    obs, info = env.reset(seed=seed)
    controller.reset(env.scene.design())
    steps = 0
    while True:
        j = info["j"]
        action = controller.update(info["k"], info["t_s"], None if j < 0 else obs, j)
        obs, reward, terminated, truncated, info = env.step(action)
        steps += 1
        if terminated or truncated:
            return steps, terminated, truncated


@pytest.mark.parametrize("path, settings", [
    ("scenes/paper_section6.yaml", {}),
    ("scenes/bench_nipvss.yaml", {"simulation.duration_s": 2.0}),
])
def test_an_env_rollout_equals_twin_run(path, settings):
    scene = twin.load_scene(path, set=settings)
    env = twin.Env(scene)
    steps, terminated, truncated = rollout(env, NumpyPredictor())
    assert truncated and not terminated
    built_in = twin.run(scene, controller="predictor")
    stepped = env.result()
    assert steps == len(built_in.samples["k"])
    for name, column in built_in.samples.items():
        if name.startswith("gain_"):  # a law from outside gives no predicted state
            continue
        if name == "u":
            np.testing.assert_allclose(stepped.samples[name], column, rtol=0, atol=1e-12)
        elif column.dtype == np.float64 and name not in ("t_s", "tau_sc_s", "tau_ca_s", "processing_s"):
            np.testing.assert_allclose(stepped.samples[name], column, rtol=0, atol=1e-9, err_msg=name)
        else:
            np.testing.assert_array_equal(stepped.samples[name], column, err_msg=name)
    assert stepped.summary["status"] == "ok"


def test_spaces_observations_and_info():
    env = twin.Env("scenes/paper_section6.yaml")
    assert env.observation_space.shape == (2,) and env.action_space.shape == (1,)
    assert env.action_space.sample().shape == (1,)
    obs, info = env.reset()
    assert np.isnan(obs).all() and info["j"] == -1 and info["k"] == 0
    for _ in range(10):
        obs, reward, terminated, truncated, info = env.step(np.zeros(1))
    assert not np.isnan(obs).any() and 0 <= info["j"] < info["k"] == 10
    assert set(info) >= {"k", "t_s", "j", "d", "tau_sc_s", "tau_ca_s", "x_true"}
    assert reward == 0.0
    with pytest.raises(ValueError, match="the input has 1"):
        env.step(np.zeros(2))
    with pytest.raises(ValueError, match="observe"):
        twin.Env("scenes/paper_section6.yaml", observe="pixels")


def test_a_push_without_control_terminates_with_the_fall():
    env = twin.Env("scenes/bench_nipvss.yaml", reward=lambda obs, action, info: -abs(info["x_true"][1]))
    env.reset()
    for _ in range(100000):
        obs, reward, terminated, truncated, info = env.step(0.0)
        if terminated or truncated:
            break
    assert terminated and not truncated and info["status"] == "fell"
    assert reward < 0
    assert env.result().status == "fell"


def test_image_observations_are_the_cameras_frames():
    env = twin.Env(twin.load_scene("scenes/nipvss.yaml", set={"simulation.duration_s": 0.2}), observe="both")
    (x, image), info = env.reset(seed=3)
    assert image.shape == (494, 659) and image.dtype == np.uint8
    for _ in range(5):
        (x, image), *_ = env.step(0.0)
    assert image.max() > image.min()
    assert env.observation_space.spaces[1].shape == (494, 659)
