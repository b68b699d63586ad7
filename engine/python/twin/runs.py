"""Closed-loop runs: the engine's loop with a registered or a Python controller."""

import json

from . import _twin
from .scene import Scene, load_scene

# summary.json's fields that read the wall clock, as key paths
WALL_CLOCK_FIELDS = (("wall_s",), ("realtime_factor",), ("vision", "measured_compute_s"))


def split_wall_clock(summary):
    """summary.json less its wall-clock fields, and those fields ({"a.b": value})."""
    clock = {}
    for path in WALL_CLOCK_FIELDS:
        parent = summary
        for key in path[:-1]:
            parent = parent.get(key) if isinstance(parent, dict) else None
        if isinstance(parent, dict) and path[-1] in parent:
            clock[".".join(path)] = parent.pop(path[-1])
    return summary, clock


class RunResult:
    """A finished run.

    samples: {column: numpy array} in samples.csv's column order, with its names and
        values (k, used_k and d int64; the six flags bool; an empty field NaN)
    summary: summary.json as a dict, less its wall-clock fields (WALL_CLOCK_FIELDS)
    wall_clock: those fields, {"wall_s": ..., "vision.measured_compute_s": ...}
    status: "ok", "fell", "rail_end", "diverged" or "interrupted"
    warnings: the run's warnings (delay bounds beyond the design's, ...)
    video: the video file written, or None
    """

    def __init__(self, raw):
        self.samples = raw["samples"]
        self.summary, self.wall_clock = split_wall_clock(json.loads(raw["summary"]))
        self.status = raw["status"]
        self.warnings = list(raw["warnings"])
        self.video = raw.get("video")

    def __repr__(self):
        rows = len(self.samples["k"])
        return f"twin.RunResult(status={self.status!r}, samples={rows} rows)"


def _scene(scene, seed=None):
    if not isinstance(scene, Scene):
        scene = load_scene(scene)
    if seed is not None:
        scene = scene.with_settings({"simulation.seed": int(seed)})
    return scene


def run(scene, controller=None, seed=None, estimator=None, frames=None, frames_y12=False, video=None,
        on_sample=None, video_panel=False, video_speed=1.0):
    """One closed-loop run of `scene` (a Scene or a path).

    controller: a registered name ("predictor", "lqr", ...; default: the scene's) or an
        object with update(k, t_s, measurement, j) -> u, called at every update
        s_k = kΔ with the newest accepted x(s_j) (a numpy array), or None and j = -1
        before the first has arrived; u is a number or m of them. Its optional
        reset(design) is called first with the run's design, as scene.design()
        gives it. It runs where a
        registered controller runs: the same instants, delays, rejection and loss.
    seed: the run's seed instead of the scene's.
    estimator: with the camera in the loop, a callable (image, info) -> (alpha_m,
        theta_rad) or None in the OpenCV estimator's place: image is the frame (uint8,
        494 × 659), info {"k", "t_s"} its trigger s_k. Its wall time is the compute time
        that enters τsc where vision.compute_time's mode is `measured`, as the built-in
        estimator's is; the velocities follow from its positions as sensing.velocity says.
    frames: a callable (image, info) called with every camera frame as the sensor gave
        it (uint8, 494 × 659, no overlay) once its update is made; info holds k, t_s,
        the true pose at the trigger s_k (alpha_m, theta_rad), at mid-exposure
        (mid_alpha_m, mid_theta_rad: the mean of the sub-frames' poses) and the
        estimator's detection (alpha_m, theta_rad) or None. With ground-truth sensing
        the frames are rendered for it, which changes nothing of the run.
    frames_y12: info also holds y12, the sensor's 12-bit codes (uint16, 0..4095; the
        image's pixels are these // 16).
    video: a file to write the rollout's video to (H.264/MP4, MJPG/AVI without H.264).
    on_sample: called with each sample as {column: value} once it is settled.

    Raises twin.ControllerError (naming k and t, the cause chained) when a Python
    controller raises or returns a wrong shape or a value that is not a number,
    twin.EstimatorError likewise for an estimator, and
    KeyboardInterrupt on Ctrl-C (the run stops at its next event)."""
    scene = _scene(scene, seed)
    if controller is None:
        controller = scene.controller
    if hasattr(estimator, "reset"):
        estimator.reset()
    raw = _twin.run(scene._native, controller, estimator, on_sample, frames, frames_y12, video or "", video_panel,
                    video_speed)
    return RunResult(raw)


def frame(scene, t_s, controller=None, seed=None, y12=False):
    """The camera frame of the update nearest t_s (a run to it): (image, info) as run's
    `frames` gives them (with y12, info["y12"] too). Raises twin.TwinError when the run
    ends before it."""
    scene = _scene(scene, seed)
    k = round(t_s / scene.period_s)
    scene = scene.with_settings({"simulation.duration_s": (k + 1) * scene.period_s})
    got = []
    result = run(scene, controller, frames=lambda image, info: got.append((image, info)) if info["k"] == k else None,
                 frames_y12=y12)
    if not got:
        raise _twin.TwinError(f"the run ended ({result.status} at t = {result.summary['end_time_s']} s) before the "
                              f"frame at t = {k * scene.period_s} s")
    return got[0]
