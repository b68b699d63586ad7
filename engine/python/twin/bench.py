"""Benches from Python: the jobs of `twin bench`, run here or on any executor."""

import json
import os

from . import _twin
from .scene import Scene, load_scene


def _bench_scene(file, overrides, names):
    native = _twin.load_scene(file, list(overrides))
    return native if names is None else _twin.with_bench_controllers(native, list(names))


def _run_job(file, overrides, names, index, factory):
    # one job in whatever process the executor chose: the scene is loaded there
    return _twin.run_bench_job(_bench_scene(file, overrides, names), index, factory)


def _controllers(controllers):
    """(the settings' names, every name in order, {name: factory} of the Python ones)"""
    if controllers is None:
        return None, None, {}
    if isinstance(controllers, dict):
        pairs = list(controllers.items())
    else:
        pairs = [(c, c) for c in controllers]
    registered, names, factories = [], [], {}
    known = _twin.controller_names()
    for name, value in pairs:
        if not isinstance(name, str):
            raise TypeError(f"a bench controller is named by a string, not {name!r}")
        if isinstance(value, str):
            if value != name:
                raise ValueError(f"'{name}': a registered controller is listed under its own name ('{value}')")
            registered.append(name)
        elif callable(value):
            if name in known:
                raise ValueError(f"'{name}' is a registered controller's name: give yours another")
            factories[name] = value
        else:
            raise TypeError(f"'{name}': a registered name or a factory that makes a controller, not {value!r}")
        names.append(name)
    return registered, names, factories


def bench(scene, seeds=None, controllers=None, executor=None, progress=None):
    """The bench of `scene` (a Scene or a path): its results, equal to `twin bench`'s
    results.json for the same scene.

    seeds: the number of seeds instead of bench.seeds. controllers: registered names
    instead of bench.controllers, or a dict {name: "lqr" | factory} in which a factory
    (a class, say) makes a Python controller for each run (twin.run's kind, its
    reset(design) given that run's design: a sweep point redesigns it); a name's jobs
    are numbered as a registered controller's would be. executor: any object with
    submit(fn, *args) returning futures with result() — a concurrent.futures executor
    or a dask.distributed Client (the workers must be able to import twin, and the
    factories must pickle); None runs the jobs here, one by one. progress(done, total)
    is called as jobs finish."""
    if not isinstance(scene, Scene):
        scene = load_scene(scene)
    settings = []
    if seeds is not None:
        settings.append(f"bench.seeds={int(seeds)}")
    registered, names, factories = _controllers(controllers)
    if registered:
        settings.append("bench.controllers=" + json.dumps(registered))
    if names == registered:
        names = None  # the scene's own list, checked as the command line checks it
    file = os.path.abspath(scene.file)
    overrides = list(scene.overrides) + settings
    native = _bench_scene(file, overrides, names)
    jobs = _twin.bench_jobs(native)
    runs = []
    if executor is None:
        for index, kind, controller, seed in jobs:
            runs.append(_twin.run_bench_job(native, index, factories.get(controller)))
            if progress:
                progress(len(runs), len(jobs))
    else:
        futures = [executor.submit(_run_job, file, overrides, names, index, factories.get(controller))
                   for index, kind, controller, seed in jobs]
        for future in futures:
            runs.append(future.result())
            if progress:
                progress(len(runs), len(jobs))
    return json.loads(_twin.bench_results(native, runs))
