#!/usr/bin/env python3
"""The Python package's costs, medians of repeated runs in one process:

  controller  the ground-truth loop (bench_nipvss_fast, 30 s) with a numpy controller
              that gives the built-in predictor's u, against the built-in predictor
  env_step    Env.step's cost per step beyond the loop's own work: a rollout of the LQR
              gain (96) on the observed measurement, against twin.run with the same law as
              a Python controller and with the built-in lqr, per update
  env_image   Env with image observations of the camera scene, in real-time factor
  episodes    RSS after every 100 of 1000 short Env episodes

    PYTHONPATH=build/python taskset -c 1 python3 tests/benchmarks/python_benchmark.py [WHAT ...]
"""

import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

import twin

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "python"))
from conftest import NumpyPredictor  # noqa: E402


def median_time(fn, repeats=7):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


class Lqr:
    """(96)'s gain on the newest measurement, 0 before the first: the built-in lqr's u."""

    def __init__(self, scene):
        self.K = scene.design()["K_lqr"]

    def update(self, k, t_s, x, j):
        return 0.0 if x is None else self.K @ x


def controller():
    scene = twin.load_scene(ROOT / "scenes/bench_nipvss_fast.yaml")
    built_in = median_time(lambda: twin.run(scene, controller="predictor"))
    numpy_law = median_time(lambda: twin.run(scene, controller=NumpyPredictor()))
    print(f"controller: built-in predictor {built_in:.3f} s, numpy predictor {numpy_law:.3f} s, "
          f"ratio {numpy_law / built_in:.3f} ({scene.duration_s:g} s simulated)")


def rollout(env, law):
    x, info = env.reset()
    while True:
        x, _, terminated, truncated, info = env.step(law.update(info["k"], info["t_s"], None if info["j"] < 0 else x,
                                                                info["j"]))
        if terminated or truncated:
            return


def env_step():
    scene = twin.load_scene(ROOT / "scenes/bench_nipvss_fast.yaml")
    steps = int(scene.duration_s / scene.period_s) + 1
    env, law = twin.Env(scene), Lqr(scene)
    rollout(env, law)
    assert env.result().status == "ok"
    stepped = median_time(lambda: rollout(env, law))
    python_law = median_time(lambda: twin.run(scene, controller=law))
    built_in = median_time(lambda: twin.run(scene, controller="lqr"))
    print(f"env_step: {steps} steps; Env {stepped / steps * 1e6:.1f} µs a step, twin.run with a Python "
          f"controller {python_law / steps * 1e6:.1f} µs, built-in {built_in / steps * 1e6:.1f} µs; "
          f"Env beyond the loop: {(stepped - built_in) / steps * 1e6:.1f} µs a step "
          f"({(stepped - python_law) / steps * 1e6:.1f} µs beyond a Python controller's run)")


def env_image():
    scene = twin.load_scene(ROOT / "scenes/nipvss.yaml", set={"simulation.duration_s": 10.0})
    env, law = twin.Env(scene, observe="both"), Lqr(scene)

    def episode():
        (x, image), info = env.reset()
        while True:
            u = law.update(info["k"], info["t_s"], None if info["j"] < 0 else x, info["j"])
            (x, image), _, terminated, truncated, info = env.step(u)
            if terminated or truncated:
                assert env.result().status == "ok"
                return

    wall = median_time(episode, repeats=3)
    print(f"env_image: {scene.duration_s:g} s of the camera scene with image observations in {wall:.3f} s, "
          f"{scene.duration_s / wall:.1f}× real time")


def rss_mib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024


def episodes():
    scene = twin.load_scene(ROOT / "scenes/bench_nipvss_fast.yaml", set={"simulation.duration_s": 1.0})
    env, law = twin.Env(scene), Lqr(scene)
    marks = []
    for i in range(1000):
        rollout(env, law)
        if (i + 1) % 100 == 0:
            marks.append(rss_mib())
    print("episodes: RSS after each 100 of 1000 episodes, MiB: " + ", ".join(f"{m:.1f}" for m in marks))


def main():
    what = sys.argv[1:] or ["controller", "env_step", "env_image", "episodes"]
    print(f"python {sys.version.split()[0]}, twin {twin.__version__}, pid {os.getpid()}")
    for name in what:
        globals()[name]()


if __name__ == "__main__":
    main()
