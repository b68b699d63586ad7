"""Benches from Python over executors, against `twin bench`'s results.json."""

import json
from concurrent.futures import ProcessPoolExecutor

import distributed
import pytest

import twin
from conftest import NumpyPredictor, cli

# a small bench of the shipped scene: two seeds, two points of its sweep, short runs
SETTINGS = {"bench.seeds": 2, "bench.controllers": ["predictor", "lqr"], "simulation.duration_s": 2.0,
            "bench.sweep.axes": [{"key": "delay_scale", "values": [1, 3], "actuator": False}],
            "bench.sweep.duration_s": 2.0}
SCENE = "scenes/bench_nipvss.yaml"


@pytest.fixture(scope="module")
def cli_results(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench")
    args = ["bench", SCENE, "--out", str(out), "--force", "--no-margin"]
    for key, value in SETTINGS.items():
        args += ["--set", f"{key}={json.dumps(value)}"]
    cli(*args)
    return json.load(open(out / "results.json"))


def scene():
    return twin.load_scene(SCENE, set=dict(SETTINGS, **{"bench.margin": None}))


def test_a_bench_here_equals_twin_bench(cli_results):
    done = []
    results = twin.bench(scene(), progress=lambda d, t: done.append((d, t)))
    assert results == cli_results
    assert done[-1][0] == done[-1][1] == len(twin._twin.bench_jobs(scene()._native))


def test_a_bench_on_a_process_pool_equals_twin_bench(cli_results):
    with ProcessPoolExecutor(max_workers=2) as pool:
        assert twin.bench(scene(), executor=pool) == cli_results


def test_a_bench_on_a_dask_cluster_equals_twin_bench(cli_results):
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c, \
            distributed.Client(c) as client:
        assert twin.bench(scene(), executor=client) == cli_results


def assert_close(a, b, path=""):
    if isinstance(a, dict):
        assert set(a) == set(b), path
        for key in a:
            assert_close(a[key], b[key], f"{path}.{key}")
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            assert_close(x, y, f"{path}[{i}]")
    elif isinstance(a, float) and isinstance(b, float):
        assert a == pytest.approx(b, rel=1e-9, abs=1e-12), path
    else:
        assert a == b, path


def test_a_python_controller_enters_a_bench_by_name():
    controllers = {"predictor": "predictor", "mine": NumpyPredictor, "lqr": "lqr"}
    with ProcessPoolExecutor(max_workers=2) as pool:
        results = twin.bench(scene(), controllers=controllers, executor=pool)
    assert set(results["controllers"]) == {"predictor", "mine", "lqr"}
    assert "normalized_to_lqr" in results["controllers"]["mine"]
    # the numpy predictor is the built-in one to rounding: so are its indices, at every sweep point too
    assert_close(results["controllers"]["mine"], results["controllers"]["predictor"])
    with pytest.raises(ValueError, match="registered controller's name"):
        twin.bench(scene(), controllers={"lqr": NumpyPredictor})


def test_seeds_and_controllers_override_the_scenes():
    results = twin.bench(scene(), seeds=1, controllers=["predictor"])
    assert results["seeds"] == 1 and list(results["controllers"]) == ["predictor"]
    with pytest.raises(TypeError, match="named by a string"):
        twin.bench(scene(), controllers=[object()])
