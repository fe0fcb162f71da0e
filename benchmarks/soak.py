"""Soak: many random steps over random scenarios in both action modes, checking that the
physics stays finite, shallow and inside the arena.

    python -m benchmarks.soak [--steps 1000000] [--seed 0] [--max-cycles 1000] [--jobs 2]
                              [--out docs/results/soak.json]

``--steps`` are split evenly over the two action modes (one process each with ``--jobs 2``).
Every env step draws uniform random actions in [-1, 1] from a generator seeded with ``--seed``
(torque mode) or ``--seed + 1`` (velocity mode); episodes are ``--max-cycles`` long and every
reset draws a new random scenario. Per mode it reports: steps, episodes, steps with a
non-finite observation, reward or state, the deepest contact overlap [m]
(``World.max_penetration`` after every step), how many steps had a robot centre or the object's
centroid outside the arena, the fastest forward speed [m/s] and yaw rate [rad/s] of a robot that
touches nothing (what the wheels and the servo drive alone) and the fastest speed over the ground
of any robot (which another robot's shove adds to), and steps/s. The goals: no NaN, no exits,
overlap under 2 cm, and (velocity mode) free forward speed and yaw rate within 1.02 of the
paper's limits.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import math
import sys
import time

import numpy as np

from envs import transport_v1
from envs.files import write_json
from envs.transport.env import ACTION_MODES


def soak(action_mode: str, steps: int, seed: int, max_cycles: int = 1000) -> dict:
    """One mode's soak (see the module docstring); a dict of plain numbers."""
    env = transport_v1.parallel_env(scenario="random", action_mode=action_mode, max_cycles=max_cycles)
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    agents = env.possible_agents
    episodes, non_finite, exits, deepest, fastest, forward, fastest_turn = 1, 0, 0, 0.0, 0.0, 0.0, 0.0
    start = time.perf_counter()
    for k in range(steps):
        actions = rng.uniform(-1.0, 1.0, (3, 2)).astype(np.float32)
        observations, rewards, _, _, _ = env.step({a: actions[i] for i, a in enumerate(agents)})
        world = env.world
        poses, velocities, rates = world.robot_state()
        obj, _ = world.object_state()
        if not (all(np.isfinite(o).all() for o in observations.values()) and np.isfinite(env.state()).all()
                and all(math.isfinite(r) for r in rewards.values()) and np.isfinite(poses).all()):
            non_finite += 1
        width, height = env.scenario.arena
        centres = np.vstack([poses[:, :2], obj[:2]])
        if np.any(centres < 0.0) or np.any(centres[:, 0] > width) or np.any(centres[:, 1] > height):
            exits += 1
        deepest = max(deepest, world.max_penetration())
        fastest = max(fastest, float(np.hypot(velocities[:, 0], velocities[:, 1]).max()))
        heading_speed = velocities[:, 0] * np.cos(poses[:, 2]) + velocities[:, 1] * np.sin(poses[:, 2])
        for i, body in enumerate(world.robot_bodies):
            touching = []
            body.each_arbiter(touching.append)
            if not touching:
                forward = max(forward, abs(float(heading_speed[i])))
                fastest_turn = max(fastest_turn, abs(float(rates[i])))
        if not env.agents and k < steps - 1:
            env.reset()
            episodes += 1
    elapsed = time.perf_counter() - start
    robot = env.robot
    return {"action_mode": action_mode, "steps": steps, "episodes": episodes, "seed": seed,
            "non_finite_steps": non_finite, "exit_steps": exits, "max_penetration_m": deepest,
            "max_free_forward_speed_m_s": forward, "max_ground_speed_m_s": fastest, "max_free_yaw_rate_rad_s": fastest_turn,
            "max_free_forward_speed_over_v_max": forward / robot.v_max,
            "max_free_yaw_rate_over_omega_max": fastest_turn / robot.omega_max,
            "steps_per_s": steps / elapsed}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.soak", description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=1_000_000, help="env steps in all, split over the two modes")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--max-cycles", type=int, default=1000, help="episode length [steps]")
    parser.add_argument("--jobs", type=int, default=2, help="processes (1 or 2)")
    parser.add_argument("--out", default=None, help="JSON result file")
    args = parser.parse_args(argv)
    if args.steps < 2 or args.max_cycles < 1 or args.jobs not in (1, 2):
        parser.error("--steps must be >= 2, --max-cycles >= 1 and --jobs 1 or 2")
    per_mode = args.steps // 2
    jobs = [(mode, per_mode, args.seed + k, args.max_cycles) for k, mode in enumerate(ACTION_MODES)]
    if args.jobs == 2:
        with concurrent.futures.ProcessPoolExecutor(2) as pool:
            results = list(pool.map(soak, *zip(*jobs)))
    else:
        results = [soak(*job) for job in jobs]
    for r in results:
        print(f"{r['action_mode']:8s} {r['steps']} steps, {r['episodes']} episodes: non-finite {r['non_finite_steps']}, "
              f"exits {r['exit_steps']}, deepest overlap {r['max_penetration_m'] * 1000:.2f} mm, "
              f"free robots: forward {r['max_free_forward_speed_m_s']:.4f} m/s ({r['max_free_forward_speed_over_v_max']:.3f} v_max), "
              f"yaw {r['max_free_yaw_rate_rad_s']:.3f} rad/s ({r['max_free_yaw_rate_over_omega_max']:.3f} omega_max); "
              f"any robot over the ground {r['max_ground_speed_m_s']:.4f} m/s, "
              f"{r['steps_per_s']:.0f} steps/s")
    if args.out:
        write_json(args.out, {"command": "python -m benchmarks.soak " + " ".join(sys.argv[1:] if argv is None else argv),
                              "modes": results})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
