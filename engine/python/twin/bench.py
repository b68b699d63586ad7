"""Benches from Python: the jobs of `twin bench`, run here or on any executor."""

import json
import os

from . import _twin
from .scene import Scene, load_scene


def _run_job(file, overrides, index):
    # one job in whatever process the executor chose: the scene is loaded there
    return _twin.run_bench_job(_twin.load_scene(file, list(overrides)), index)


def bench(scene, seeds=None, controllers=None, executor=None, progress=None):
    """The bench of `scene` (a Scene or a path): its results, equal to `twin bench`'s
    results.json for the same scene.

    seeds: the number of seeds instead of bench.seeds; controllers: registered names
    instead of bench.controllers. executor: any object with submit(fn, *args) returning
    futures with result() — a concurrent.futures executor or a dask.distributed Client
    (the workers must be able to import twin); None runs the jobs here, one by one.
    progress(done, total) is called as jobs finish."""
    if not isinstance(scene, Scene):
        scene = load_scene(scene)
    settings = []
    if seeds is not None:
        settings.append(f"bench.seeds={int(seeds)}")
    if controllers is not None:
        names = list(controllers)
        for name in names:
            if not isinstance(name, str):
                raise TypeError("bench controllers are registered names (" + ", ".join(_twin.controller_names()) + ")")
        settings.append("bench.controllers=" + json.dumps(names))
    file = os.path.abspath(scene.file)
    overrides = list(scene.overrides) + settings
    native = _twin.load_scene(file, overrides)
    jobs = _twin.bench_jobs(native)
    runs = []
    if executor is None:
        for index, *_ in jobs:
            runs.append(_twin.run_bench_job(native, index))
            if progress:
                progress(len(runs), len(jobs))
    else:
        futures = [executor.submit(_run_job, file, overrides, index) for index, *_ in jobs]
        for future in futures:
            runs.append(future.result())
            if progress:
                progress(len(runs), len(jobs))
    return json.loads(_twin.bench_results(native, runs))
