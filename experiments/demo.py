"""A short demo: one scenario rolled out, a GIF of it written, and a summary printed.

    python -m experiments.demo [--scenario paper_concave] [--steps 300] [--seed 0] [--out results/demo]

The policy is a seeded random velocity policy (the scripted expert arrives with a later issue).
Writes ``OUT/rollout.gif`` (one frame every 5 steps) and ``OUT/summary.json``.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys

import numpy as np

from envs import transport_v0


def run(scenario: str, steps: int, seed: int, out: pathlib.Path) -> dict:
    import imageio.v3 as iio

    env = transport_v0.parallel_env(scenario=scenario, action_mode="velocity", render_mode="rgb_array")
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    start = env.snapshot()
    frames, total_reward, taken = [env.render()], 0.0, 0
    for k in range(steps):
        if not env.agents:
            break
        # Smooth random exploration: forward-biased speeds, slowly varying turn rates.
        actions = {a: np.array([rng.uniform(0.2, 1.0), rng.uniform(-1.0, 1.0)]) for a in env.agents}
        _, rewards, _, _, infos = env.step(actions)
        total_reward += rewards["robot_0"]
        taken += 1
        if k % 5 == 4:
            frames.append(env.render())
    end = env.snapshot()
    env.close()
    out.mkdir(parents=True, exist_ok=True)
    iio.imwrite(out / "rollout.gif", np.stack(frames), duration=500, loop=0)
    summary = {
        "scenario": scenario,
        "seed": seed,
        "steps": taken,
        "simulated_time_s": end.time,
        "team_return": total_reward,
        "object_displacement_m": float(np.linalg.norm(end.object_pose[:2] - start.object_pose[:2])),
        "goal_distance_m": float(np.linalg.norm(end.goal - end.object_pose[:2])),
        "robot_travel_m": [float(d) for d in np.linalg.norm(end.robot_poses[:, :2] - start.robot_poses[:, :2], axis=1)],
        "collisions": end.collisions,
        "success": bool(infos["robot_0"]["is_success"]),
        "gif": str(out / "rollout.gif"),
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    return summary


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="Roll out one scenario, write a GIF and a summary.")
    parser.add_argument("--scenario", default="paper_concave", help="built-in name, 'random', or a YAML path")
    parser.add_argument("--steps", type=int, default=300, help="control steps of 0.1 s")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("results/demo"))
    args = parser.parse_args(argv)
    if args.steps < 1:
        parser.error("--steps must be >= 1")
    try:
        summary = run(args.scenario, args.steps, args.seed, args.out)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    width = max(len(k) for k in summary)
    for key, value in summary.items():
        print(f"{key:<{width}}  {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
