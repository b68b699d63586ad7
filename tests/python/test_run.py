"""Runs from Python against the command line's files."""

import csv
import json
import math

import numpy as np
import pytest

import twin
from conftest import MODEL_COMPUTE, SCENES, cli


def deterministic(path, duration_s):
    settings = {"simulation.duration_s": duration_s}
    scene = twin.load_scene(path)
    if scene.vision and scene.to_dict()["vision"]["compute_time"]["mode"] == "measured":
        settings["vision.compute_time"] = MODEL_COMPUTE
    return settings


def cli_run(path, settings, out, controller=None):
    args = ["run", path, "--out", str(out), "--force"]
    for key, value in settings.items():
        args += ["--set", f"{key}={json.dumps(value)}"]
    if controller:
        args += ["--controller", controller]
    cli(*args)
    with open(out / "samples.csv") as f:
        rows = list(csv.reader(f))
    return rows, json.load(open(out / "summary.json"))


def as_csv_text(value):
    if isinstance(value, (bool, np.bool_)):
        return "1" if value else "0"
    if isinstance(value, (int, np.integer)):
        return str(value)
    return "" if math.isnan(value) else "%.9g" % value


def assert_samples_equal_csv(samples, rows):
    header, body = rows[0], rows[1:]
    assert list(samples) == header
    assert len(samples["k"]) == len(body)
    for c, name in enumerate(header):
        column = samples[name].tolist()
        texts = [as_csv_text(v) for v in column]
        assert texts == [r[c] for r in body], name


@pytest.mark.parametrize("path", SCENES)
def test_samples_and_summary_equal_the_command_lines(path, tmp_path):
    settings = deterministic(path, 1.0)
    rows, summary = cli_run(path, settings, tmp_path)
    result = twin.run(twin.load_scene(path, set=settings))
    assert_samples_equal_csv(result.samples, rows)
    summary, clock = twin.runs.split_wall_clock(summary)
    assert "wall_s" in clock and set(clock) == set(result.wall_clock)
    assert result.summary == summary
    assert result.status == summary["status"]


def test_a_seed_repeats_its_run_and_another_differs():
    scene = twin.load_scene("scenes/bench_nipvss.yaml", set={"simulation.duration_s": 2.0})
    r = twin.run(scene, seed=3)
    assert r.samples["k"].dtype == np.int64 and r.samples["sc_lost"].dtype == np.bool_
    assert r.samples["t_s"].dtype == np.float64
    assert r.summary["seed"] == 3
    again = twin.run(scene, seed=3)
    for name in r.samples:
        np.testing.assert_array_equal(r.samples[name], again.samples[name])
    other = twin.run(scene, seed=4)
    assert not np.array_equal(other.samples["tau_sc_s"], r.samples["tau_sc_s"], equal_nan=True)


def test_on_sample_streams_every_settled_sample_in_order():
    seen = []
    r = twin.run("scenes/paper_section6.yaml", on_sample=seen.append)
    assert [s["k"] for s in seen] == r.samples["k"].tolist()
    assert seen[5]["u"] == r.samples["u"][5]


def test_a_video_is_written(tmp_path):
    video = tmp_path / "run.mp4"
    scene = twin.load_scene("scenes/nipvss.yaml", set={"simulation.duration_s": 0.5})
    r = twin.run(scene, video=str(video))
    assert r.video and video.exists() and video.stat().st_size > 1000


def test_an_unknown_controller_name_raises():
    with pytest.raises(ValueError, match="known: predictor"):
        twin.run("scenes/paper_section6.yaml", controller="pid")


def test_ctrl_c_stops_a_run_at_its_next_event_with_keyboard_interrupt(tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    script = tmp_path / "long_run.py"
    script.write_text(
        "import time, twin\n"
        "scene = twin.load_scene('scenes/paper_section6.yaml', set={'simulation.duration_s': 1e9})\n"
        "print('running', flush=True)\n"
        "start = time.monotonic()\n"
        "try:\n"
        "    twin.run(scene)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted after %.1f s' % (time.monotonic() - start), flush=True)\n"
        "print('the interpreter goes on:', twin.run('scenes/paper_section6.yaml').status)\n")
    p = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True, env=os.environ)
    try:
        assert p.stdout.readline().strip() == "running"
        time.sleep(1.0)
        p.send_signal(signal.SIGINT)
        out, _ = p.communicate(timeout=60)
    finally:
        if p.poll() is None:
            p.kill()
    assert p.returncode == 0
    assert "interrupted after" in out and "the interpreter goes on: ok" in out


def test_frames_are_the_command_lines_labelled_image_set(tmp_path):
    import matplotlib.image

    scene_settings = {"simulation.duration_s": 0.3}
    out = tmp_path / "run"
    cli("run", "scenes/bench_nipvss.yaml", "--out", str(out), "--frames", str(tmp_path / "set"),
        "--set", "simulation.duration_s=0.3")
    with open(tmp_path / "set" / "frames.csv") as f:
        rows = list(csv.DictReader(f))
    seen = []
    result = twin.run(twin.load_scene("scenes/bench_nipvss.yaml", set=scene_settings),
                      frames=lambda image, info: seen.append((image, info)))
    assert len(seen) == len(rows) == len(result.samples["k"]) - 1
    for (image, info), row in zip(seen, rows):
        png = np.round(matplotlib.image.imread(tmp_path / "set" / row["file"]) * 255).astype(np.uint8)
        np.testing.assert_array_equal(image, png)
        k = int(row["k"])
        assert info["k"] == k and info["t_s"] == float(row["t_s"])
        for key in ("alpha_m", "theta_rad", "mid_alpha_m", "mid_theta_rad"):
            assert info[key] == float(row[key]), key
        assert info["detection"] == (float(row["est_alpha_m"]), float(row["est_theta_rad"]))
        # the truth at the trigger is the sample's state
        assert info["theta_rad"] == result.samples["theta_rad"][k]
        assert abs(info["mid_theta_rad"] - info["theta_rad"]) < 0.01


def test_frame_gives_the_frame_nearest_a_time():
    image, info = twin.frame("scenes/nipvss.yaml", 0.41)
    assert image.shape == (494, 659) and info["k"] == 20 and info["t_s"] == 0.4
    with pytest.raises(twin.TwinError, match="cart-pendulum"):
        twin.run("scenes/paper_section6.yaml", frames=lambda image, info: None)


@pytest.mark.parametrize("path", ["scenes/bench_nipvss.yaml", "scenes/bench_nipvss_fast.yaml"])
def test_frames_y12_are_the_sensors_codes_of_the_mono8_frames(path, tmp_path):
    import matplotlib.image

    cli("run", path, "--out", str(tmp_path / "run"), "--frames", str(tmp_path / "set"), "--frames-y12",
        "--set", "simulation.duration_s=0.2")
    with open(tmp_path / "set" / "frames.csv") as f:
        rows = list(csv.DictReader(f))
    seen = []
    twin.run(twin.load_scene(path, set={"simulation.duration_s": 0.2}), frames=lambda image, info: seen.append(
        (image, info)), frames_y12=True)
    assert len(seen) == len(rows) > 5
    for (image, info), row in zip(seen, rows):
        y12 = info["y12"]
        assert y12.dtype == np.uint16 and y12.shape == image.shape and y12.max() <= 4095
        np.testing.assert_array_equal(y12 >> 4, image)
        assert (y12 % 16 != 0).mean() > 0.5  # the four bits Mono8 drops are there
        png = np.round(matplotlib.image.imread(tmp_path / "set" / row["file_y12"]) * 65535).astype(np.uint16)
        np.testing.assert_array_equal(png, y12)
    _, info = twin.frame(path, 0.1, y12=True)
    assert "y12" in info
    _, info = twin.frame(path, 0.1)
    assert "y12" not in info


@pytest.mark.parametrize("path", ["scenes/bench_nipvss_fast.yaml", "scenes/faults/loss_20.yaml"])
def test_the_summarys_delay_statistics_are_those_of_the_samples(path):
    result = twin.run(twin.load_scene(path, set={"simulation.duration_s": 5.0}))
    for name, column in (("tau_sc", "tau_sc_s"), ("tau_ca", "tau_ca_s")):
        values = np.sort(result.samples[column][~np.isnan(result.samples[column])])
        stats = result.summary["network"][name]
        assert stats["packets"] == len(values) > 100
        q = lambda f: values[int(f * (len(values) - 1))]  # noqa: E731
        assert [stats["min_s"], stats["median_s"], stats["p90_s"], stats["p99_s"], stats["max_s"]] == \
            [values[0], q(0.5), q(0.9), q(0.99), values[-1]]
    link = result.summary["network"]["sensor_to_controller"]
    assert result.summary["network"]["tau_sc"]["packets"] == link["sent"] - link["lost"]
