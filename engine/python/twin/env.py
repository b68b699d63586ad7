"""twin.Env: the closed loop one control update at a time, with Gymnasium's API.

Each step is one update s_k = kΔ of the loop of twin.run: the action is u_k, applied
where a registered controller's would be (its packet crosses controller→actuator
with that link's delay, rejection and loss). An observation at s_k is what a
controller at s_k has: the newest accepted measurement x(s_j) (NaN before the first
has arrived), the camera's last frame, or both.
"""

import numpy as np

from . import _twin, spaces
from .runs import RunResult, _scene

try:
    import gymnasium as _gym

    _Base = _gym.Env
except ImportError:
    _Base = object

FRAME_SHAPE = (494, 659)  # the acA640-120gm's rows × columns, mono8


class Env(_Base):
    """Env(scene, observe="measurement" | "image" | "both", reward=None)

    reset(seed=None, options=None) -> (obs, info); step(action) -> (obs, reward,
    terminated, truncated, info). `reward(obs, action, info) -> float` (default: 0).
    info: k and t_s of the update the observation is for (the next action's), j (the
    observation's measurement x(s_j), -1 before one), x_true (the plant's state at
    s_k); after a step also d, tau_sc_s and tau_ca_s of the update just made (its
    measurement's age k-1-j; τsc of its sample and τca of its command, NaN while
    unknown or when lost). terminated: the run's status left "ok" (fell, rail end,
    diverged); truncated: the scene's duration was reached. After either, result()
    gives the run as twin.run would (samples, summary)."""

    metadata = {"render_modes": []}

    def __init__(self, scene, observe="measurement", reward=None):
        if observe not in ("measurement", "image", "both"):
            raise ValueError(f"observe is 'measurement', 'image' or 'both', not {observe!r}")
        self.scene = _scene(scene)
        if observe != "measurement" and not self.scene.cart_pendulum:
            raise _twin.TwinError("image observations need the cart-pendulum plant (the camera's bench)")
        self.observe = observe
        self.reward_fn = reward
        n, m = self.scene.state_size, self.scene.input_size
        measurement = spaces.Box(-np.inf, np.inf, shape=(n,), dtype=np.float64)
        image = spaces.Box(0, 255, shape=FRAME_SHAPE, dtype=np.uint8)
        self.observation_space = {"measurement": measurement, "image": image,
                                  "both": spaces.Tuple((measurement, image))}[observe]
        self.action_space = spaces.Box(-np.inf, np.inf, shape=(m,), dtype=np.float64)
        self._loop = None
        self._result = None
        self._nan = np.full(n, np.nan)

    def _observation(self, x=None):
        obs = []
        if self.observe != "image":
            obs.append(self._nan.copy() if x is None else x)
        if self.observe != "measurement":
            frame = self._loop.frame()
            obs.append(np.zeros(FRAME_SHAPE, np.uint8) if frame is None else frame)
        return obs[0] if len(obs) == 1 else tuple(obs)

    def reset(self, seed=None, options=None):
        """A new run of the scene (with `seed` instead of the scene's), paused at s_0."""
        if _Base is not object:
            super().reset(seed=seed)
        scene = self.scene if seed is None else self.scene.with_settings({"simulation.seed": int(seed)})
        self._scene_now = scene
        self._loop = _twin.SteppedLoop(scene._native, self.observe != "measurement")
        self._result = None
        if not self._loop.advance():
            self._end()
        newest = self._loop.measurement()
        info = {"k": self._loop.k, "t_s": self._loop.t_s, "j": -1 if newest is None else newest[0],
                "x_true": self._loop.true_state()}
        return self._observation(None if newest is None else newest[1]), info

    def _end(self):
        self._result = RunResult(self._loop.finish("env"))

    def step(self, action):
        """u_k = action (a number or m of them) at the paused update; the loop runs to the
        next one: (obs, reward, terminated, truncated, info)."""
        if self._loop is None:
            raise RuntimeError("reset() before step()")
        alive, k, t_s, j, x, x_true, d, tau_sc_s, tau_ca_s = self._loop.step_and_advance(action)
        info = {"k": k, "t_s": t_s, "j": j, "x_true": x_true, "d": d, "tau_sc_s": tau_sc_s, "tau_ca_s": tau_ca_s}
        obs = self._observation(x)
        terminated = truncated = False
        if not alive:
            self._end()
            terminated = self._result.status != "ok"
            truncated = not terminated
            info["status"] = self._result.status
        reward = 0.0 if self.reward_fn is None else float(self.reward_fn(obs, action, info))
        return obs, reward, terminated, truncated, info

    def result(self):
        """The run as twin.run gives it, once it has ended (None before)."""
        return self._result

    def close(self):
        """Ends the run and frees its renderer."""
        self._loop = None
