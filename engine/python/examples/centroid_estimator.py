"""Your own estimator in the loop: a threshold-and-centroid estimator in numpy (no
OpenCV), its pixel-to-world maps fitted on frames labelled with the true state, then run
in the camera's loop in the OpenCV estimator's place. Its wall time enters τsc as the
built-in estimator's does where the compute time is `measured`.

    PYTHONPATH=build/python python3 engine/python/examples/centroid_estimator.py [DURATION_S]
"""

import sys

import numpy as np

import twin

CART_ROWS, CART_BELOW = slice(354, 370), 55  # the cart's band (the rail below it is lighter)
ROD_ROWS, ROD_BELOW = slice(160, 331), 30  # the rod's rows below the picture frame
ROD_WINDOW_PX = 60  # rod pixels within this of the cart's column (the cable on the wall is not)


def features(image):
    """(the cart's centroid column, the slope dx/dy of the rod's pixels), or None."""
    cart = image[CART_ROWS, 80:580] < CART_BELOW
    columns = np.nonzero(cart.sum(axis=0) >= 10)[0]
    if columns.size < 10:
        return None
    cart_px = 80 + columns.mean()
    lo = int(max(cart_px - ROD_WINDOW_PX, 0))
    rows, cols = np.nonzero(image[ROD_ROWS, lo:int(cart_px + ROD_WINDOW_PX)] < ROD_BELOW)
    if rows.size < 20:
        return None
    slope = np.polyfit(rows.astype(float), cols.astype(float), 1)[0]
    return cart_px, slope


def regressors(cart_px, slope):
    # the camera looks down on the rail: a rod off the optical axis looks tilted, so the
    # angle's map takes the cart's column too
    return np.array([1.0, cart_px, np.arctan(slope)])


class CentroidEstimator:
    """(α, θ) as least-squares linear maps of the features, fitted on labelled frames."""

    def fit(self, feature_rows, alpha_m, theta_rad):
        X = np.array([regressors(*f) for f in feature_rows])
        self.alpha_map = np.linalg.lstsq(X[:, :2], alpha_m, rcond=None)[0]
        self.theta_map = np.linalg.lstsq(X, theta_rad, rcond=None)[0]

    def __call__(self, image, info):
        f = features(image)
        if f is None:
            return None
        x = regressors(*f)
        return float(self.alpha_map @ x[:2]), float(self.theta_map @ x)


def main():
    duration_s = float(sys.argv[1]) if len(sys.argv) > 1 else 5.0
    scene = twin.load_scene("scenes/bench_nipvss.yaml", set={"simulation.duration_s": duration_s})
    # labelled frames: the built-in estimator closes the loop while the features are taken
    built_in, seen = twin.Estimator(scene), {}

    def labelling(image, info):
        seen[info["k"]] = features(image)
        return built_in(image, info)

    reference = twin.run(scene, estimator=labelling, seed=2)
    ks = [k for k, f in seen.items() if f is not None]
    mine = CentroidEstimator()
    mine.fit([seen[k] for k in ks], reference.samples["alpha_m"][ks], reference.samples["theta_rad"][ks])
    for name, estimator in (("OpenCV (built in)", None), ("numpy centroid", mine)):
        r = twin.run(scene, estimator=estimator, seed=1)
        e = r.summary["vision"]["measurement_error"]
        print(f"{name:<18} {r.status:<6} θ error rms {e['theta_rad']['rms']:.5f} rad, "
              f"α error rms {e['alpha_m']['rms']:.5f} m, SPA {r.summary['metrics']['SPA_rad']:.5f} rad")


if __name__ == "__main__":
    main()
