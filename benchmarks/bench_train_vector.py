"""PPO training throughput with one game against many batched games, and what the ``track``
task's planner costs a batch.

    python -m benchmarks.bench_train_vector [--steps 20000] [--envs 64] [--rollout 2048] \\
        [--scenario paper_convex] [--worlds 16] [--env-steps 16000] [--out FILE]

1. ``model.learn`` fps (timesteps / seconds, what SB3 logs as ``time/fps``) of PPO on the
   centralized ``transport`` task, through ``baselines.train.make_vec_env``: with 1 game (a
   DummyVecEnv of ``CentralTransportEnv``) and with ``--envs`` games (``CentralSB3VecEnv``, the
   batched adapter), in the same process, one torch thread. The built-in hyperparameters
   (``baselines/hyperparams/ppo.yml``) but ``n_steps = rollout / n_envs``, so both collect the
   same ``--rollout`` steps per update and do the same gradient work per timestep.
2. Env steps per second (world-steps: one world advanced one control step) of
   ``CentralVectorEnv(--worlds)`` under uniform random actions, ``transport`` against
   ``track``: the batched physics against the per-world planner (``ReferenceGenerator``, in
   Python) of ``track``.

A short warm-up (a few steps of each env) runs first, so numba's compilation of the substep
kernel is in no figure. Wall-clock figures: run it on an idle machine.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys
import time

from benchmarks.bench_train import measure


def learn_fps(n_envs: int, steps: int, rollout: int, scenario: str) -> dict:
    """PPO ``learn`` fps on the centralized ``transport`` task with ``n_envs`` games, each
    update collecting ``rollout`` timesteps (``bench_train.measure``)."""
    r = measure("ppo", "central", "transport", steps, scenario, n_envs=n_envs, n_steps=max(rollout // n_envs, 1))
    return {"case": "ppo_learn", **{key: r[key] for key in ("n_envs", "vec_env", "n_steps", "timesteps", "seconds", "fps")}}


def env_steps_per_s(task: str, worlds: int, steps: int, scenario: str) -> dict:
    import numpy as np

    from baselines.vector import CentralVectorEnv

    env = CentralVectorEnv(worlds, task, scenario=scenario)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    calls = max(steps // worlds, 1)
    batch = rng.uniform(-1, 1, (calls, worlds, 6))
    tic = time.perf_counter()
    for a in batch:
        env.step(a)
    seconds = time.perf_counter() - tic
    env.close()
    return {"case": "env_steps", "task": task, "worlds": worlds, "world_steps": calls * worlds, "seconds": seconds,
            "steps_per_s": calls * worlds / seconds}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20000, help="PPO timesteps per case")
    parser.add_argument("--envs", type=int, default=64, help="batched games of the second PPO case")
    parser.add_argument("--rollout", type=int, default=2048, help="timesteps per PPO update (n_steps x n_envs)")
    parser.add_argument("--scenario", default="paper_convex")
    parser.add_argument("--worlds", type=int, default=16, help="worlds of the transport/track env-step case")
    parser.add_argument("--env-steps", type=int, default=16000, help="world-steps per env-step case")
    parser.add_argument("--out", type=pathlib.Path, default=None, help="also write the rows as JSON")
    args = parser.parse_args(argv)
    for name in ("steps", "envs", "rollout", "worlds", "env_steps"):
        if getattr(args, name) < 1:
            parser.error(f"--{name.replace('_', '-')} must be >= 1")
    env_steps_per_s("transport", 2, 40, args.scenario)  # warm-up: the kernel's compilation is not timed
    env_steps_per_s("track", 2, 40, args.scenario)
    rows = []
    print(f"{'PPO (transport, central)':<26} {'VecEnv':<18} {'n_steps':>7} {'timesteps':>9} {'s':>7} {'fps':>7}")
    for n in (1, args.envs):
        r = learn_fps(n, args.steps, args.rollout, args.scenario)
        rows.append(r)
        print(f"{f'{n} game(s)':<26} {r['vec_env']:<18} {r['n_steps']:>7} {r['timesteps']:>9} {r['seconds']:>7.1f} "
              f"{r['fps']:>7.0f}", flush=True)
    print(f"fps ratio {args.envs} games / 1 game: {rows[1]['fps'] / rows[0]['fps']:.2f}")
    print(f"\n{'CentralVectorEnv':<26} {'worlds':>6} {'world-steps':>11} {'s':>7} {'steps/s':>8}")
    env_rows = []
    for task in ("transport", "track"):
        r = env_steps_per_s(task, args.worlds, args.env_steps, args.scenario)
        env_rows.append(r)
        print(f"{task:<26} {r['worlds']:>6} {r['world_steps']:>11} {r['seconds']:>7.2f} {r['steps_per_s']:>8.0f}",
              flush=True)
    print(f"track / transport: {env_rows[1]['steps_per_s'] / env_rows[0]['steps_per_s']:.3f} "
          f"(the planner's share of a track step: {1 - env_rows[1]['steps_per_s'] / env_rows[0]['steps_per_s']:.0%})")
    if args.out is not None:
        args.out.write_text(json.dumps(rows + env_rows, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
