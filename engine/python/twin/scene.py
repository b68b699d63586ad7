"""Scenes: loaded with the command line's checks; as `twin validate`'s and `twin design`'s JSON."""

import json

import numpy as np

from . import _twin


def _setting(key, value):
    # a value as YAML: JSON is YAML, and Python's float repr reads back exactly
    if isinstance(value, str):
        return f"{key}={value}"
    return f"{key}={json.dumps(value)}"


def _settings(set):
    if set is None:
        return []
    if isinstance(set, dict):
        return [_setting(k, v) for k, v in set.items()]
    if isinstance(set, str):
        return [set]
    return list(set)


class Scene:
    """A loaded scene. Its attributes: file, overrides, period_s, duration_s, seed,
    controller, state_size (n), input_size (m), cart_pendulum, vision."""

    def __init__(self, native):
        self._native = native

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        return getattr(self._native, name)

    def __repr__(self):
        return f"twin.Scene({self.file!r}, overrides={self.overrides!r})"

    def with_settings(self, set):
        """The same scene file loaded again with more `key: value` settings."""
        return load_scene(self.file, set=list(self.overrides) + _settings(set))

    def to_dict(self):
        """The resolved configuration, equal to `twin validate`'s JSON."""
        return json.loads(self._native.to_json())

    def design(self):
        """The control design (`twin design --json`) with its matrices as numpy arrays:
        Abar, B1, B2 (Ā, B̄1, B̄2 of (9)), K of (42), K_d (the d-step gains (88)/(94),
        d = 0..N1), K_lqr (96) where the scene has a baseline, Theta and mu_star of
        Theorem 1, and period_s, N1, N2, input_history (H)."""
        return design_arrays(self._native.design_json())


def design_arrays(text):
    """`twin design --json`'s text as a dict with numpy matrices (Scene.design)."""
    d = json.loads(text)
    for key, value in list(d.items()):
        if key == "K_d":
            d[key] = [np.array(k, dtype=float) for k in value]
        elif key.endswith("_complex") or key == "lqr_closed_loop_eigenvalues_s":
            d[key] = np.array([complex(re, im) for re, im in value])
        elif isinstance(value, list):
            d[key] = np.array(value, dtype=float)
    return d


def load_scene(path, set=None):
    """The scene in `path`, checked as the command line checks it. `set` overrides keys:
    a dict {"network.sensor_to_controller.delay": {"model": "constant", "value_s": 0.01}}
    or a list of "key=value" strings (`--set`'s). Raises twin.SceneError naming
    file:line:col and the key path."""
    return Scene(_twin.load_scene(str(path), _settings(set)))
