"""A short demo: one scenario rolled out, a GIF of it written, and a summary printed.

    python -m experiments.demo [--scenario paper_concave] [--policy expert] [--steps 4000] [--seed 0] [--out results/demo]

Rolls out the scripted expert (the paper's method, torque mode) or a seeded random policy until
the episode ends or ``--steps`` control steps have passed, through the same episode loop as
``experiments.evaluate``. Writes ``OUT/rollout.gif`` (every 10th step, 722 px, with the time,
the expert's phase and a legend overlaid) and ``OUT/summary.json``, and prints the summary.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys

import numpy as np

from envs import transport_v1
from envs.transport.scenario_spec import resolve_scenario
from experiments.evaluate import FIXED_POLICIES, UsageError, make_policy, run_episode


def run(scenario: str, policy_name: str, steps: int, seed: int, out: pathlib.Path) -> dict:
    import imageio.v3 as iio

    spec = resolve_scenario(scenario)  # ScenarioSpecError (a ValueError) names a bad spec
    env = transport_v1.parallel_env(scenario=spec.spec, action_mode="torque", render_mode="rgb_array", max_cycles=steps)
    policy = make_policy(policy_name, env, seed, None)
    frames: list = []
    summary = {"policy": policy_name, **run_episode(env, policy, seed, frames)}
    env.close()
    out.mkdir(parents=True, exist_ok=True)
    iio.imwrite(out / "rollout.gif", np.stack(frames), duration=100, loop=0)
    summary["gif"] = str(out / "rollout.gif")
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    return summary


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="Roll out one scenario, write a GIF and a summary.")
    parser.add_argument("--scenario", default="paper_concave", help="built-in name, 'random', or a YAML path")
    parser.add_argument("--policy", default="expert", choices=FIXED_POLICIES)
    parser.add_argument("--steps", type=int, default=4000, help="at most this many control steps of 0.1 s")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("results/demo"))
    args = parser.parse_args(argv)
    if args.steps < 1:
        parser.error("--steps must be >= 1")
    try:
        summary = run(args.scenario, args.policy, args.steps, args.seed, args.out)
    except (ValueError, UsageError) as exc:
        print(f"error: {str(exc).splitlines()[0]}", file=sys.stderr)
        return 2
    width = max(len(k) for k in summary)
    for key, value in summary.items():
        print(f"{key:<{width}}  {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
