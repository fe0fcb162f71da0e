"""SB3 training throughput per wrapper and task: env steps per second of ``model.learn``.

    python -m benchmarks.bench_train [--steps 20000] [--scenario paper_convex] [--out FILE]

Each case trains from scratch with the built-in hyperparameters (``baselines/hyperparams``)
minus evaluations and checkpoints, on one thread (``torch.set_num_threads(1)``), and prints
timesteps / seconds of ``learn`` (what SB3 logs as ``time/fps``). A timestep is a team step on
the centralized wrapper and a robot step on the shared one, so the table also gives game steps
per second (a third of the shared figure). The env is reset and stepped once before ``learn``, so
numba's compilation of the kernel (on first use in a process) is not timed. Run it on an idle
machine: the figures are wall-clock.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys
import time

CASES = (("ppo", "central", "transport"), ("ppo", "shared", "transport"), ("ppo", "central", "track"),
         ("ppo", "shared", "track"), ("sac", "central", "transport"), ("td3", "central", "transport"))


def measure(algo: str, wrapper: str, task: str, steps: int, scenario: str, n_envs: int | None = None,
            n_steps: int | None = None) -> dict:
    """``learn``'s fps for one case; ``n_envs`` and PPO's ``n_steps`` override the built-in
    hyperparameters where given."""
    import numpy as np
    import torch

    from stable_baselines3.common.logger import Logger

    from baselines.train import TrainConfig, _new_model, load_hyperparams, make_vec_env

    torch.set_num_threads(1)
    hp = load_hyperparams(algo, task, wrapper)
    if n_envs is not None:
        hp["n_envs"] = n_envs
    if n_steps is not None:
        hp["model"]["n_steps"] = n_steps
    cfg = TrainConfig(algo, task, scenario, steps, 0, wrapper, "torque", hp)
    env = make_vec_env(cfg, hp["n_envs"], 0, None)
    env.reset()
    env.step(np.array([env.action_space.sample() for _ in range(env.num_envs)]))  # numba compiles on first use: not timed
    model = _new_model(cfg, hp, env)
    model.set_logger(Logger(None, []))  # no output (SB3's default makes an empty temporary folder per run)
    tic = time.perf_counter()
    model.learn(total_timesteps=steps)
    seconds = time.perf_counter() - tic
    env.close()
    fps = model.num_timesteps / seconds
    return {"algo": algo, "wrapper": wrapper, "task": task, "n_envs": hp["n_envs"], "vec_env": type(env.unwrapped).__name__,
            "n_steps": hp["model"].get("n_steps"), "timesteps": int(model.num_timesteps), "seconds": seconds,
            "fps": fps, "game_steps_per_s": fps / 3 if wrapper == "shared" else fps}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20000)
    parser.add_argument("--scenario", default="paper_convex")
    parser.add_argument("--out", type=pathlib.Path, default=None, help="also write the rows as JSON")
    args = parser.parse_args(argv)
    if args.steps < 1:
        parser.error("--steps must be >= 1")
    rows = []
    print(f"{'algo':<5} {'wrapper':<8} {'task':<10} {'timesteps':>9} {'s':>7} {'SB3 fps':>8} {'game steps/s':>12}")
    for algo, wrapper, task in CASES:
        r = measure(algo, wrapper, task, args.steps, args.scenario)
        rows.append(r)
        print(f"{algo:<5} {wrapper:<8} {task:<10} {r['timesteps']:>9} {r['seconds']:>7.1f} {r['fps']:>8.0f} "
              f"{r['game_steps_per_s']:>12.0f}", flush=True)
    if args.out is not None:
        args.out.write_text(json.dumps(rows, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
