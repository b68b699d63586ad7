"""Scenes from Python: the command line's checks, errors and JSON."""

import json

import numpy as np
import pytest

import twin
from conftest import SCENES, cli


def test_every_shipped_scene_loads_and_equals_twin_validate():
    for path in SCENES:
        scene = twin.load_scene(path)
        assert scene.to_dict() == json.loads(cli("validate", path).stdout), path


def test_settings_apply_as_the_command_lines_do():
    delay = {"model": "constant", "value_s": 0.01}
    scene = twin.load_scene("scenes/paper_section6.yaml",
                            set={"network.sensor_to_controller.delay": delay, "simulation.seed": 7})
    p = cli("validate", "scenes/paper_section6.yaml", "--set",
            "network.sensor_to_controller.delay={model: constant, value_s: 0.01}", "--set", "simulation.seed=7")
    assert scene.to_dict() == json.loads(p.stdout)
    assert scene.seed == 7
    assert scene.to_dict()["network"]["sensor_to_controller"]["delay"]["value_s"] == 0.01


def test_a_bad_scene_raises_the_command_lines_message(tmp_path):
    bad = tmp_path / "bad.yaml"
    text = open("scenes/paper_section6.yaml").read().replace("period_s:", "period_z:", 1)
    bad.write_text(text)
    with pytest.raises(twin.SceneError) as e:
        twin.load_scene(bad)
    p = cli("validate", str(bad), check=False)
    assert p.returncode == 2
    assert str(e.value) in p.stderr
    line = next(i for i, t in enumerate(text.splitlines(), 1) if "period_z" in t)
    assert f"{bad}:{line}:" in str(e.value) and "period_z" in str(e.value)


def test_a_bad_setting_raises_a_scene_error_naming_the_key():
    with pytest.raises(twin.SceneError, match="simulation.sead"):
        twin.load_scene("scenes/paper_section6.yaml", set={"simulation.sead": 3})
    with pytest.raises(twin.SceneError, match="duration_s"):
        twin.load_scene("scenes/paper_section6.yaml", set={"simulation.duration_s": -1})
    with pytest.raises(twin.SceneError):
        twin.load_scene("scenes/no_such_scene.yaml")
    assert issubclass(twin.SceneError, twin.TwinError)


def test_the_design_is_twin_designs_as_numpy_arrays():
    for path in ("scenes/paper_section6.yaml", "scenes/bench_nipvss.yaml"):
        d = twin.load_scene(path).design()
        cli_d = json.loads(cli("design", path, "--json").stdout)
        n, m, H = len(cli_d["A"]), len(cli_d["B"][0]), cli_d["input_history"]
        assert d["Abar"].shape == (n, n) and d["B1"].shape == (n, m) and d["B2"].shape == (n, m)
        assert d["K"].shape == (m, n + H * m)
        assert len(d["K_d"]) == cli_d["N1"] + 1
        for key in ("Abar", "B1", "B2", "K"):
            np.testing.assert_array_equal(d[key], np.array(cli_d[key]))
        assert d["Theta"] == cli_d["Theta"] and d["mu_star"] == cli_d["mu_star"]
        assert ("K_lqr" in d) == ("K_lqr" in cli_d) == (path == "scenes/bench_nipvss.yaml")
