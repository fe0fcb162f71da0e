"""Benchmark: time to draw a random scenario and to load the built-ins (not a test).

The env calls ``random_scenario`` on every reset of ``scenario="random"``, so it must stay well
under ~50 ms. Run from the repository root::

    .venv/bin/python -m benchmarks.bench_random_scenario [--seeds 200]

Prints the median, 95th percentile and maximum over the seeds, and how the draws split by
object kind and obstacle count.
"""

from __future__ import annotations

import argparse
import time
from collections import Counter

import numpy as np

from envs.transport.generator import random_scenario
from envs.transport.params import PAPER_ROBOT
from envs.transport.scenario import load_scenario


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=200, help="seeds 0..N-1 to draw")
    args = parser.parse_args()
    radius = PAPER_ROBOT.radius
    times, kinds, counts = [], Counter(), Counter()
    for seed in range(args.seeds):
        start = time.perf_counter()
        scenario = random_scenario(np.random.default_rng(seed), robot_radius=radius)
        times.append(time.perf_counter() - start)
        kinds[scenario.kind] += 1
        counts[len(scenario.obstacles)] += 1
    ms = 1e3 * np.array(times)
    print(f"random_scenario over {args.seeds} seeds: median {np.median(ms):.2f} ms, "
          f"p95 {np.percentile(ms, 95):.2f} ms, max {ms.max():.2f} ms")
    print("kinds:", dict(sorted(kinds.items())))
    print("obstacle counts:", dict(sorted(counts.items())))
    for name in ("paper_convex", "paper_concave"):
        start = time.perf_counter()
        repeats = 50
        for _ in range(repeats):
            load_scenario(name, robot_radius=radius)
        print(f"load_scenario({name!r}): {1e3 * (time.perf_counter() - start) / repeats:.2f} ms")


if __name__ == "__main__":
    main()
