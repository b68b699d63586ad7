"""Your own controller in the loop: the continuous LQR gain (96) on a state whose
velocities a numpy observer estimates from the measured positions alone, against the
built-in predictor and LQR on the same scene and seed (common random numbers).

    PYTHONPATH=build/python python3 engine/python/examples/own_lqr.py [DURATION_S]
"""

import sys

import numpy as np

import twin


class ObserverLqr:
    """u_k = K_lqr x̂, x̂ = [α, θ, α̇, θ̇] with the velocities from the positions of the
    two newest measurements (a backward difference over their sampling instants)."""

    name = "observer_lqr"

    def reset(self, design):
        self.K = design["K_lqr"]
        self.period_s = design["period_s"]
        self.last = None  # (j, positions) of the newest measurement seen

    def update(self, k, t_s, measurement, j):
        if measurement is None:
            return 0.0
        positions = measurement[:2]
        if self.last is None:
            velocities = np.zeros(2)
        elif j == self.last[0]:
            velocities = self.velocities
        else:
            velocities = (positions - self.last[1]) / ((j - self.last[0]) * self.period_s)
        if self.last is None or j != self.last[0]:
            self.last, self.velocities = (j, positions), velocities
        return self.K @ np.concatenate([positions, velocities])


def main():
    duration_s = float(sys.argv[1]) if len(sys.argv) > 1 else 20.0
    scene = twin.load_scene("scenes/bench_nipvss.yaml", set={"simulation.duration_s": duration_s})
    print(f"{'controller':<14} {'status':<8} {'SCP (m)':>10} {'SPA (rad)':>10}")
    for controller in ("predictor", "lqr", ObserverLqr()):
        r = twin.run(scene, controller=controller, seed=1)
        m = r.summary["metrics"]
        name = controller if isinstance(controller, str) else controller.name
        print(f"{name:<14} {r.status:<8} {m['SCP_m']:>10.5f} {m['SPA_rad']:>10.5f}")


if __name__ == "__main__":
    main()
