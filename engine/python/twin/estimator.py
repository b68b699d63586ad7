"""The twin's own OpenCV estimator, for Python to call on frames."""

from . import _twin
from .runs import _scene


class Estimator:
    """Estimator(scene): the edge/Hough estimator configured as the scene's (its
    calibration, geometry and thresholds). estimate(image) -> (alpha_m, theta_rad) or
    None; it tracks the angle from frame to frame (reset() forgets it). Called as
    estimator(image, info) it is an estimator twin.run takes."""

    def __init__(self, scene):
        self._native = _twin.Estimator(_scene(scene)._native)

    def estimate(self, image):
        """(alpha_m, theta_rad) from a mono8 frame (494 × 659), or None."""
        return self._native.estimate(image)

    def reset(self):
        """Forget the last angle (twin.run calls it before a run)."""
        self._native.reset()

    def __call__(self, image, info=None):
        """estimate(image): the form twin.run's estimator= takes."""
        return self._native.estimate(image)
