"""One evaluation command for every policy (expert, random, and learned ones with --model).

    python -m experiments.evaluate --policy expert --scenario paper_concave --episodes 20 --seed 0 \\
        --out results.json [--render run.gif] [--action-mode torque]
    python -m experiments.evaluate --policy ppo --model DIR/final_model.zip --scenario paper_convex \\
        --episodes 20 --seed 0 --out r.json

Episode i is reset with seed ``--seed + i`` (with ``--scenario random`` that draws scenario i).
Every policy goes through the project's one episode loop (``controllers.rollout``) and answers
``predict(observation, state, episode_start, deterministic)`` (``controllers.policy``).

The JSON written to ``--out`` (all times in seconds, lengths in metres):

* ``episodes``, ``success_rate``, ``mean_episode_time_s``;
* ``mean_tracking_rmse_m``: the mean over episodes of each episode's RMS position error of all
  robots to their reference during the transport phase (null for policies with no
  reference, or none that reached transport), ``max_tracking_error_m`` (the largest such
  error; null too), ``mean_reference_rmse_m`` (the same RMS over every step with a reference,
  approach included: the ``track`` task's tracking figure, filled once the planner has planned);
* ``collisions``: new robot/object contacts with obstacles and walls, summed over episodes
  (counted per pair of pymunk shapes: see ``World.collision_count``);
* ``mean_control_ms``: wall-clock time per ``predict`` call over all steps, planning included
  (the only non-deterministic figure);
* ``per_episode``: the same fields per episode plus ``seed``, ``scenario``, ``kind`` (object
  family), ``obstacles`` (count), ``bends`` (of the random generator's corridor: 1 = a turning
  case), ``steps``, ``final_goal_distance_m``, ``replans`` (expert), and ``phase`` (expert, at
  the end);
* ``policy``, ``scenario``, ``action_mode``, ``seed``, ``command``, ``model`` (the ``--model``
  path or null) and ``task`` (a learned model's training task, ``transport`` or ``track``;
  null for expert and random).

Learned policies (``ppo``, ``sac``, ``td3``, ``bc``, ``bc_ppo``) need ``--model``, a model
written by ``baselines.train`` (its folder's config.yml says the wrapper, task and action mode;
a mismatched ``--policy`` or ``--action-mode`` is an error). A ``track`` model runs the paper's
planner for its references, and its tracking figures are filled like the expert's.

Bad arguments (unknown policy, missing file, invalid scenario, negative seed, a ``--render``
path that is not a .gif, ``--model`` for a policy that takes none) print one line and exit 2,
before any episode runs. ``--render`` stores every 10th frame of the first episode at half size.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys

import numpy as np

from controllers.rollout import FrameRecorder, PoseRecorder, rollout
from baselines.train import ALGOS
from envs import transport_v0
from envs.files import progress_bar
from envs.transport.env import ACTION_MODES
from envs.transport.scenario import BUILTIN_NAMES as BUILTIN_SCENARIOS

FIXED_POLICIES = ("expert", "random")
"""Policies that do not learn (no model, no task): the paper's expert and uniform random actions."""
LEARNED_POLICIES = ALGOS
"""Policies that load a ``--model`` trained by ``baselines.train`` (``baselines.policies``): its ``ALGOS``."""
POLICIES = (*FIXED_POLICIES, *LEARNED_POLICIES)


class UsageError(Exception):
    """A bad command-line argument."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, not usage + traceback
        raise UsageError(message)


def make_policy(name: str, env, seed: int, model: pathlib.Path | None):
    """The policy called ``name`` for ``env`` (see ``POLICIES``)."""
    if name == "expert":
        from controllers.expert import ExpertPolicy

        return ExpertPolicy(env)
    if name == "random":
        from controllers.policy import RandomPolicy

        return RandomPolicy(np.random.default_rng(seed))  # reseeded per episode by run_episode
    if name in LEARNED_POLICIES:
        from baselines.policies import LearnedPolicy
        from baselines.train import ConfigError

        try:
            return LearnedPolicy(model, env, algo=name)
        except (ConfigError, ValueError, OSError) as exc:
            raise UsageError(f"--model {str(model)!r}: {exc}") from None
    raise UsageError(f"unknown policy {name!r}; choose one of {', '.join(POLICIES)}")


def run_episode(env, policy, seed: int, frames: list | None = None, frame_every: int = 10,
                trajectory: dict | None = None) -> dict:
    """One episode reset with ``seed`` (``controllers.rollout.rollout``: a policy with its own
    generator is reseeded with ``seed`` too, so each episode is reproducible on its own); returns
    its metrics (see the module docstring). With ``frames``, every ``frame_every``-th rendered
    frame is appended at half size. With ``trajectory`` (a dict), it is filled with numpy arrays:
    ``time`` (T,) [s], ``robot_poses`` (T, 3, 3) and ``object_pose`` (T, 3) [m, m, rad] from the
    reset on, ``goal`` (2,), ``goal_tolerance``, ``arena`` (2,), ``object_vertices`` (N, 2) at
    the reset, and ``tracking_errors`` (K, 3) [m] (the policy's ``reference_errors``: per step
    with a planner reference, approach and transport, the robots' position errors to it, 0.1 s
    apart while the reference runs; (0, 3) for policies with none)."""
    observers = []
    if frames is not None:
        observers.append(FrameRecorder(frames, frame_every))
    if trajectory is not None:
        poses = PoseRecorder()
        observers.append(poses)
    run = rollout(env, policy, seed, observers)
    start, end, steps = run.start, run.end, run.steps
    errors = getattr(policy, "transport_errors", None)
    ref_errors = getattr(policy, "reference_errors", None)
    if trajectory is not None:
        trajectory.update(time=np.arange(len(poses.robot_poses)) * end.control_dt, robot_poses=np.array(poses.robot_poses),
                          object_pose=np.array(poses.object_pose), goal=np.array(end.goal), goal_tolerance=end.goal_tolerance,
                          arena=np.array(end.arena, dtype=float), object_vertices=np.array(start.object_vertices),
                          tracking_errors=np.array(ref_errors, dtype=float).reshape(-1, 3) if ref_errors else np.zeros((0, 3)))
    tracked = errors is not None and len(errors) > 0
    errors = np.asarray(errors) if tracked else None
    ref_errors = np.asarray(ref_errors) if ref_errors else None
    sc = env.unwrapped.scenario
    return {
        "seed": seed,
        "scenario": sc.name,
        "kind": sc.kind,
        "obstacles": len(sc.obstacles),
        "bends": max(len(sc.corridor) - 2, 0),
        "success": run.success,
        "episode_time_s": end.time,
        "steps": steps,
        "final_goal_distance_m": float(np.hypot(*(end.goal - end.object_pose[:2]))),
        "tracking_rmse_m": float(np.sqrt(np.mean(errors**2))) if tracked else None,
        "max_tracking_error_m": float(errors.max()) if tracked else None,
        "reference_rmse_m": float(np.sqrt(np.mean(ref_errors**2))) if ref_errors is not None else None,
        "collisions": end.collisions - start.collisions,
        "mean_control_ms": 1e3 * sum(run.predict_s) / max(steps, 1),
        "replans": getattr(policy, "replans", None),
        "phase": getattr(policy, "phase", None),
    }


def summarise(per_episode: list[dict]) -> dict:
    """Aggregate figures over episodes (tracking figures over the episodes that have them)."""
    rmse = [e["tracking_rmse_m"] for e in per_episode if e["tracking_rmse_m"] is not None]
    peak = [e["max_tracking_error_m"] for e in per_episode if e["max_tracking_error_m"] is not None]
    ref = [e["reference_rmse_m"] for e in per_episode if e["reference_rmse_m"] is not None]
    return {
        "episodes": len(per_episode),
        "success_rate": float(np.mean([e["success"] for e in per_episode])),
        "mean_episode_time_s": float(np.mean([e["episode_time_s"] for e in per_episode])),
        "mean_tracking_rmse_m": float(np.mean(rmse)) if rmse else None,
        "mean_reference_rmse_m": float(np.mean(ref)) if ref else None,
        "max_tracking_error_m": float(np.max(peak)) if peak else None,
        "collisions": int(sum(e["collisions"] for e in per_episode)),
        "mean_control_ms": sum(e["mean_control_ms"] * e["steps"] for e in per_episode)
        / max(sum(e["steps"] for e in per_episode), 1),  # per call, pooled over all steps
    }


def evaluate(policy_name: str, scenario: str, episodes: int, seed: int, action_mode: str = "torque",
             render: pathlib.Path | None = None, model: pathlib.Path | None = None, progress: bool = True,
             trajectory: dict | None = None) -> dict:
    """Run ``episodes`` episodes and return the results dict (see the module docstring). With
    ``trajectory`` (a dict), the first episode's trajectory is recorded into it (``run_episode``)."""
    if policy_name not in POLICIES:
        raise UsageError(f"unknown policy {policy_name!r}; choose one of {', '.join(POLICIES)}")
    if seed < 0:
        raise UsageError(f"--seed must be >= 0, got {seed}")
    if model is not None and policy_name not in LEARNED_POLICIES:
        raise UsageError(f"--model is for learned policies; policy {policy_name!r} takes none")
    if model is None and policy_name in LEARNED_POLICIES:
        raise UsageError(f"--policy {policy_name} needs --model (a .zip written by baselines.train)")
    if render is not None and render.suffix.lower() != ".gif":
        raise UsageError(f"--render must be a .gif path, got {str(render)!r}")
    if scenario not in BUILTIN_SCENARIOS and not pathlib.Path(scenario).is_file():
        raise UsageError(f"scenario {scenario!r} is neither a built-in ({', '.join(BUILTIN_SCENARIOS)}) nor a file")
    try:
        env = transport_v0.parallel_env(scenario=scenario, action_mode=action_mode,
                                        render_mode="rgb_array" if render else None)
    except ValueError as exc:
        raise UsageError(f"invalid scenario {scenario!r}: {str(exc).splitlines()[0]}") from None
    policy = make_policy(policy_name, env, seed, model)
    per_episode = []
    bar = progress_bar(episodes, progress and episodes >= 3, "episodes", "ep")
    for i in range(episodes):
        frames = [] if (render and i == 0) else None
        per_episode.append(run_episode(env, policy, seed + i, frames, trajectory=trajectory if i == 0 else None))
        if frames is not None:
            import imageio.v3 as iio

            render.parent.mkdir(parents=True, exist_ok=True)
            iio.imwrite(render, np.stack(frames), duration=100, loop=0)
        bar.update(1)
    bar.close()
    env.close()
    results = {"policy": policy_name, "scenario": scenario, "action_mode": action_mode, "seed": seed,
               "model": None if model is None else str(model),
               "task": getattr(getattr(policy, "config", None), "task", None)}
    results.update(summarise(per_episode))
    results["per_episode"] = per_episode
    return results


def format_table(results: dict) -> str:
    """A readable per-episode table and the summary line."""
    head = f"{'ep':>3} {'seed':>5} {'kind':<8} {'ok':<3} {'time_s':>7} {'rmse_mm':>8} {'max_mm':>7} {'coll':>4} {'ctl_ms':>6}"
    lines = [head, "-" * len(head)]
    mm = lambda x: "-" if x is None else f"{1e3 * x:.1f}"
    for i, e in enumerate(results["per_episode"]):
        lines.append(f"{i:>3} {e['seed']:>5} {e['kind']:<8} {'yes' if e['success'] else 'no':<3} {e['episode_time_s']:>7.1f} "
                     f"{mm(e['tracking_rmse_m']):>8} {mm(e['max_tracking_error_m']):>7} {e['collisions']:>4} {e['mean_control_ms']:>6.2f}")
    lines.append("-" * len(head))
    lines.append(f"{results['policy']} on {results['scenario']} ({results['action_mode']}): success "
                 f"{results['success_rate']:.2f} over {results['episodes']} episodes, mean time {results['mean_episode_time_s']:.1f} s, "
                 f"tracking RMSE {mm(results['mean_tracking_rmse_m'])} mm, collisions {results['collisions']}, "
                 f"control {results['mean_control_ms']:.2f} ms/step")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = _Parser(description="Evaluate a policy on a scenario and write results JSON.")
    parser.add_argument("--policy", required=True, help=f"one of {', '.join(POLICIES)}")
    parser.add_argument("--scenario", default="paper_concave", help="built-in name or a scenario YAML path")
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0, help="episode i is reset with seed + i")
    parser.add_argument("--out", type=pathlib.Path, required=True, help="results JSON path")
    parser.add_argument("--render", type=pathlib.Path, default=None, help="write a GIF of the first episode")
    parser.add_argument("--action-mode", default="torque", choices=ACTION_MODES)
    parser.add_argument("--model", type=pathlib.Path, default=None, help="a learned policy's saved model")
    parser.add_argument("--quiet", action="store_true", help="no progress bar and no table")
    try:
        args = parser.parse_args(argv)
        if args.episodes < 1:
            raise UsageError("--episodes must be >= 1")
        if args.model is not None and not args.model.is_file():
            raise UsageError(f"--model {str(args.model)!r} is not a file")
        if args.out.is_dir():
            raise UsageError(f"--out {str(args.out)!r} is a directory; give a file path")
        try:
            args.out.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise UsageError(f"--out {str(args.out)!r}: cannot create its folder ({exc.strerror})") from None
        results = evaluate(args.policy, args.scenario, args.episodes, args.seed, args.action_mode, args.render,
                           args.model, progress=not args.quiet)
    except UsageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    results["command"] = "python -m experiments.evaluate " + " ".join(sys.argv[1:] if argv is None else argv)
    args.out.write_text(json.dumps(results, indent=2, allow_nan=False))
    if not args.quiet:
        print(format_table(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
