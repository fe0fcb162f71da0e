"""A short demo: one scenario rolled out, a GIF of it written, and a summary printed.

    python -m experiments.demo [--scenario paper_concave] [--policy expert] [--steps 4000] [--seed 0] [--out results/demo]

Rolls out the scripted expert (the paper's method, torque mode) or a seeded random policy until
the episode ends or ``--steps`` control steps have passed. Writes ``OUT/rollout.gif`` (one frame
every 10 steps) and ``OUT/summary.json``, and prints the summary.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys

import numpy as np

from envs import transport_v0


def run(scenario: str, policy_name: str, steps: int, seed: int, out: pathlib.Path) -> dict:
    import imageio.v3 as iio

    from controllers.expert import ExpertPolicy
    from controllers.policy import RandomPolicy

    env = transport_v0.parallel_env(scenario=scenario, action_mode="torque", render_mode="rgb_array")
    env.reset(seed=seed)
    policy = ExpertPolicy(env) if policy_name == "expert" else RandomPolicy(np.random.default_rng(seed))
    start = env.snapshot()
    frames, total_reward, taken, infos = [env.render()], 0.0, 0, {"robot_0": {}}
    for k in range(steps):
        if not env.agents:
            break
        actions, _ = policy.predict(None)
        _, rewards, _, _, infos = env.step({a: actions[i] for i, a in enumerate(env.possible_agents)})
        total_reward += rewards["robot_0"]
        taken += 1
        if k % 10 == 9:
            frames.append(env.render())
    frames.append(env.render())
    end = env.snapshot()
    env.close()
    out.mkdir(parents=True, exist_ok=True)
    iio.imwrite(out / "rollout.gif", np.stack(frames), duration=100, loop=0)
    errors = np.asarray(getattr(policy, "transport_errors", []))
    summary = {
        "scenario": scenario,
        "policy": policy_name,
        "seed": seed,
        "steps": taken,
        "simulated_time_s": round(end.time, 3),
        "success": bool(infos["robot_0"].get("is_success", False)),
        "team_return": round(total_reward, 4),
        "object_displacement_m": round(float(np.linalg.norm(end.object_pose[:2] - start.object_pose[:2])), 4),
        "goal_distance_m": round(float(np.linalg.norm(end.goal - end.object_pose[:2])), 4),
        "transport_tracking_rmse_m": round(float(np.sqrt(np.mean(errors**2))), 5) if errors.size else None,
        "collisions": end.collisions,
        "gif": str(out / "rollout.gif"),
    }
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    return summary


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="Roll out one scenario, write a GIF and a summary.")
    parser.add_argument("--scenario", default="paper_concave", help="built-in name, 'random', or a YAML path")
    parser.add_argument("--policy", default="expert", choices=("expert", "random"))
    parser.add_argument("--steps", type=int, default=4000, help="at most this many control steps of 0.1 s")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("results/demo"))
    args = parser.parse_args(argv)
    if args.steps < 1:
        parser.error("--steps must be >= 1")
    try:
        summary = run(args.scenario, args.policy, args.steps, args.seed, args.out)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    width = max(len(k) for k in summary)
    for key, value in summary.items():
        print(f"{key:<{width}}  {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
