"""Per-step compute time of the paper's controllers for three robots (not a pytest file).

    python -m benchmarks.bench_controllers [--steps 20000]

Prints the mean wall time per call of ``kinematic_smc`` and ``AdaptiveISMC.step`` for N = 3
robots with the tuned preset (the fuzzy maps and boundary layers on), best of 5 repeats.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from controllers.dynamic import AdaptiveISMC
from controllers.kinematic import kinematic_smc
from controllers.presets import PRESETS
from envs.transport.params import PAPER_ROBOT


def best_time_per_call(fn, steps: int, repeats: int = 5) -> float:
    """Smallest mean seconds per call of ``fn()`` over ``repeats`` loops of ``steps`` calls."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(steps):
            fn()
        best = min(best, (time.perf_counter() - start) / steps)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20000, help="calls per timing loop")
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    pose = rng.uniform(-0.1, 0.1, (3, 3))
    ref = pose + rng.uniform(-0.05, 0.05, (3, 3))
    v_ref, omega_ref, vdot_ref = np.full(3, 0.05), np.zeros(3), np.zeros(3)
    v_d, vel = rng.uniform(-0.05, 0.05, (3, 2)), rng.uniform(-0.05, 0.05, (3, 2))
    for preset in PRESETS.values():
        ctrl = AdaptiveISMC(preset.dynamic, robot=PAPER_ROBOT, n_robots=3)
        t_kin = best_time_per_call(lambda: kinematic_smc(pose, ref, v_ref, omega_ref, vdot_ref, preset.kinematic,
                                                                       v_max=PAPER_ROBOT.v_max, omega_max=PAPER_ROBOT.omega_max), args.steps)
        t_dyn = best_time_per_call(lambda: ctrl.step(v_d, vel, 0.1), args.steps)
        print(f"{preset.name:6s} N=3  kinematic_smc {t_kin * 1e6:6.1f} us   AdaptiveISMC.step {t_dyn * 1e6:6.1f} us")


if __name__ == "__main__":
    main()
