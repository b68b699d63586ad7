"""twin from Python: scenes, closed-loop runs with your own controller or estimator,
a step-by-step environment with Gymnasium's API, and benches over any executor.

    import twin
    scene = twin.load_scene("scenes/paper_section6.yaml")
    result = twin.run(scene, controller="predictor")
    result.samples["theta_rad"]      # numpy columns, as samples.csv's
    result.summary["metrics"]        # summary.json's, less its wall-clock fields

The simulation is the engine's (the C++ libraries this package binds); nothing of it
is written again here. See docs/python.md for the whole reference.
"""

import os as _os
from pathlib import Path as _Path


def _find_modules():
    # the renderer's and the video codec's shared objects (engine/core/module.h): in the
    # build tree build/lib/twin beside build/python/twin, installed PREFIX/lib/twin
    here = _Path(__file__).resolve().parent
    for folder in (here.parent.parent / "lib" / "twin", here.parent.parent.parent / "twin"):
        if (folder / "libtwin_gl.so").exists():
            _os.environ.setdefault("TWIN_MODULE_DIR", str(folder))
            return


_find_modules()

from . import _twin  # noqa: E402
from ._twin import ControllerError, EstimatorError, SceneError, TwinError, controller_names  # noqa: E402,F401
from .scene import Scene, load_scene  # noqa: E402,F401
from .runs import RunResult, frame, run  # noqa: E402,F401
from .estimator import Estimator  # noqa: E402,F401
from .env import Env  # noqa: E402,F401
from .bench import bench  # noqa: E402,F401
from . import spaces  # noqa: E402,F401

__version__ = _twin.__version__
__all__ = ["load_scene", "Scene", "run", "RunResult", "frame", "Estimator", "Env", "bench", "spaces", "controller_names",
           "TwinError", "SceneError", "ControllerError", "EstimatorError"]
