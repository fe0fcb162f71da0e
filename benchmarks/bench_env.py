"""Benchmark: env steps per second against a raw pymunk loop over the same scene.

    python -m benchmarks.bench_env [--scenario paper_concave] [--steps 20000] [--repeats 3]

Prints env steps/s with random actions (drawn beforehand from a seeded generator, so the
sampling is not timed) and, in the same run, the rate of a raw pymunk loop over the same scene
(the same World: walls, obstacles, object with its friction joints, three robots), where each
10 ms substep only sets each robot's velocity through pymunk's public API and steps the space.
Their ratio is the figure of merit (goal >= 0.5). Each measurement is the best of ``--repeats``
runs, interleaved, pinned to one core where the OS allows it.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from envs import transport_v1
from envs.transport.env import ACTION_MODES
from envs.transport.scenario_spec import ScenarioSpecError, resolve_scenario
from envs.transport.world import World


def time_env(scenario: str, action_mode: str, steps: int, seed: int) -> float:
    """Env steps per second (auto-resetting on episode end)."""
    env = transport_v1.parallel_env(scenario=scenario, action_mode=action_mode)
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    actions = rng.uniform(-1.0, 1.0, size=(steps, 3, 2)).astype(np.float32)
    agents = env.possible_agents
    env.step({a: actions[0, i] for i, a in enumerate(agents)})  # compiles the kernel on first use (not timed)
    start = time.perf_counter()
    for k in range(steps):
        env.step({agents[0]: actions[k, 0], agents[1]: actions[k, 1], agents[2]: actions[k, 2]})
        if not env.agents:
            env.reset()
    return steps / (time.perf_counter() - start)


def time_raw(scenario: str, steps: int, seed: int) -> float:
    """Control periods per second of the raw loop (velocity set per robot per substep + step)."""
    env = transport_v1.parallel_env(scenario=scenario)
    env.reset(seed=seed)
    world = World(env.scenario, env.robot, env.physics)
    rng = np.random.default_rng(seed)
    velocities = rng.uniform(-0.08, 0.08, size=(steps, 3, 2))
    bodies, space = world.robot_bodies, world.space
    substeps, dt = env.physics.substeps, env.physics.substep_dt
    start = time.perf_counter()
    for k in range(steps):
        vk = velocities[k].tolist()
        for _ in range(substeps):
            for body, v in zip(bodies, vk):
                body.velocity = v
            space.step(dt)
    return steps / (time.perf_counter() - start)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="paper_concave", help="built-in name or scenario YAML path")
    parser.add_argument("--steps", type=int, default=20000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    if args.steps < 1 or args.repeats < 1:
        parser.error("--steps and --repeats must be >= 1")
    try:
        scenario = resolve_scenario(args.scenario).spec
    except ScenarioSpecError as exc:
        parser.error(f"--scenario {exc}")
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    best = dict.fromkeys((*ACTION_MODES, "raw"), 0.0)
    for _ in range(args.repeats):
        best["raw"] = max(best["raw"], time_raw(scenario, args.steps, args.seed))
        for mode in ACTION_MODES:
            best[mode] = max(best[mode], time_env(scenario, mode, args.steps, args.seed))
    print(f"scenario {args.scenario}, {args.steps} steps x best of {args.repeats}, one core")
    print(f"raw pymunk loop        {best['raw']:9.0f} control periods/s (10 substeps each)")
    for mode in ACTION_MODES:
        print(f"env, {mode:8s} mode   {best[mode]:9.0f} steps/s   ratio to raw {best[mode] / best['raw']:.2f}")


if __name__ == "__main__":
    main()
