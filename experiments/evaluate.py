"""One evaluation command for every policy: the fixed ones (``FIXED_POLICIES``: expert, random,
forward, zero) and learned ones with --model.

    python -m experiments.evaluate --policy expert --scenario paper_concave --episodes 20 --seed 0 \\
        --out results.json [--render run.gif] [--action-mode torque]
    python -m experiments.evaluate --policy ppo --model DIR/final_model.zip --scenario paper_convex \\
        --episodes 20 --seed 0 --out r.json
    python -m experiments.evaluate --model my_sb3_model.zip [--task transport] [--wrapper central] \\
        [--action-mode torque] [--max-steps 500] --out r.json
    python -m experiments.evaluate --policy expert --scenario random --episodes 50 \\
        --randomization default --out dr.json
    python -m experiments.evaluate --policy forward --scenario paper_convex --episodes 1 \\
        --action-mode velocity --out anchor.json

Episode i is reset with seed ``--seed + i`` (with ``--scenario random`` that draws scenario i).
Every policy goes through the project's one episode loop (``controllers.rollout``) and answers
``predict(observation, state, episode_start, deterministic)`` (``controllers.policy``).

The JSON written to ``--out`` (all times in seconds, lengths in metres):

* ``episodes``, ``success_rate``, ``mean_goal_distance_covered`` (the mean over episodes of
  ``goal_distance_covered``, below), ``mean_episode_time_s``;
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
  case), ``steps``, ``initial_goal_distance_m`` and ``final_goal_distance_m`` (d0 and d_end: the
  object centroid's distance to the goal at the reset and at the episode's end),
  ``goal_distance_covered`` = (d0 - d_end) / d0 (the fraction of the way to the goal the object
  came: at least 1 - goal_tolerance / d0 on success, 0 where it did not move, negative where
  it ended farther away than it started), ``replans`` (expert), ``phase`` (expert, at the end)
  and ``phase_time_s`` (policies with phases: the expert, a ``track`` model's planner; the time
  spent in each phase, ``controllers.rollout.PhaseTimer``; null for the others);
* ``mean_phase_time_s``: per phase, the mean of ``phase_time_s`` over episodes (0 for an
  episode that never entered it; null without phases);
* ``policy``, ``scenario``, ``action_mode``, ``seed``, ``command``, ``model`` (the ``--model``
  path or null) and ``task`` (a learned model's training task, ``transport`` or ``track``;
  null for the fixed policies);
* ``machine``: what the episodes were computed on (``experiments.machine.machine_record``):
  ``cpu`` (the CPU's model name), ``cpus`` and ``cpu_features`` (the CPU numba compiles for,
  torch's CPU capability and numpy's dispatch target). Results are bit for bit the same only
  where these agree (docs/results.md#determinism-across-cpus);
* with ``--randomization NAME`` only (domain randomization, a preset of
  ``envs.transport.randomization.RANDOMIZATION_PRESETS``: ``default``): ``randomization`` (the
  name) at the top, and per episode ``randomization``, the episode's drawn true values (the
  env's ``snapshot().randomization``: object_mass, object_friction, ..., a dict of floats).
  Without it neither key is written (the JSON is as before).

Learned policies (``ppo``, ``a2c``, ``sac``, ``td3``, ``ddpg``, ``bc``, ``bc_ppo``) need
``--model``, a .zip (``baselines.policies.LearnedPolicy``):

* written by ``baselines.train``: its folder's config.yml says the algorithm, task, wrapper and
  action mode; a ``--policy``, ``--task``, ``--wrapper`` or ``--action-mode`` that contradicts
  it is an error;
* any other SB3 zip (``PPO(...).save("my_ppo.zip")``): its algorithm from the zip's metadata
  (or ``--policy``), and ``--task`` (default ``transport``), ``--wrapper`` (default ``central``,
  the ``transport/CentralTransport-v0`` id; ``shared``: one robot's row per call) and
  ``--action-mode`` (default ``torque``) say what it was trained on. A model whose observation
  or action shape does not fit them is an error naming the shapes expected.

Without ``--policy``, ``--model``'s own algorithm is used (``python -m experiments.evaluate
--model my_ppo.zip --out r.json``). A ``track`` model runs the paper's planner for its
references, and its tracking figures are filled like the expert's. ``--max-steps N`` ends each
episode after N control steps (an early stop; the env's ``max_cycles``, which the observation's
``time_fraction`` counts against, stays 4000).

``--scenario`` is resolved by ``envs.transport.scenario_spec.resolve_scenario`` (a built-in
name or a YAML path; the shared resolver of every command).

Bad arguments (unknown policy, missing file, invalid scenario, negative seed, a ``--render``
path that is not a .gif, ``--model`` for a policy that takes none) print one line and exit 2,
before any episode runs. ``--render`` stores every 10th frame of the first episode (722 px on the
arena's longer side, with the time, the policy's phase and a legend overlaid).
"""

from __future__ import annotations

import argparse
import json
import pathlib
import sys

import numpy as np

from controllers.rollout import FrameRecorder, PhaseTimer, PoseRecorder, RenderText, StepLimit, rollout
from baselines.policies import LOADABLE_ALGOS
from baselines.tasks import TASKS
from baselines.train import WRAPPERS
from envs import transport_v1
from envs.files import progress_bar
from envs.transport.env import ACTION_MODES
from envs.transport.randomization import RANDOMIZATION_PRESETS
from envs.transport.scenario_spec import ScenarioSpecError, resolve_scenario

from .machine import machine_record

FIXED_POLICIES = ("expert", "random", "forward", "zero")
"""Policies that do not learn (no model, no task): the paper's expert and the anchors of
``controllers.policy``: uniform random actions, every robot full forward (``ForwardPolicy``, in
the env's action mode) and all-zero actions (``ZeroPolicy``)."""
LEARNED_POLICIES = LOADABLE_ALGOS
"""Policies that load a ``--model`` (``baselines.policies.LearnedPolicy``): ``baselines.train``'s
``ALGOS`` and SB3's algorithms (``SB3_ALGOS``: ppo, a2c, sac, td3, ddpg)."""
POLICIES = (*FIXED_POLICIES, *LEARNED_POLICIES)


class UsageError(Exception):
    """A bad command-line argument."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, not usage + traceback
        raise UsageError(message)


def make_policy(name: str | None, env, seed: int, model: pathlib.Path | None, task: str | None = None,
                wrapper: str | None = None):
    """The policy called ``name`` for ``env`` (see ``POLICIES``). A learned one loads ``model``
    (``name`` None: the algorithm its config.yml or zip says), checked against ``task`` and
    ``wrapper`` (``baselines.policies.LearnedPolicy``)."""
    if name == "expert":
        from controllers.expert import ExpertPolicy

        return ExpertPolicy(env)
    if name == "random":
        from controllers.policy import RandomPolicy

        return RandomPolicy(np.random.default_rng(seed))  # reseeded per episode by run_episode
    if name == "forward":
        from controllers.policy import ForwardPolicy

        return ForwardPolicy(env.unwrapped.action_mode)
    if name == "zero":
        from controllers.policy import ZeroPolicy

        return ZeroPolicy()
    if name in LEARNED_POLICIES or (name is None and model is not None):
        from baselines.policies import LearnedPolicy
        from baselines.train import ConfigError

        try:
            return LearnedPolicy(model, env, algo=name, task=task, wrapper=wrapper)
        except (ConfigError, ValueError, OSError) as exc:
            raise UsageError(f"--model {str(model)!r}: {exc}") from None
    raise UsageError(f"unknown policy {name!r}; choose one of {', '.join(POLICIES)}")


def run_episode(env, policy, seed: int, frames: list | None = None, frame_every: int = 10,
                trajectory: dict | None = None, max_steps: int | None = None,
                randomization: bool = False) -> dict:
    """One episode reset with ``seed`` (``controllers.rollout.rollout``: a policy with its own
    generator is reseeded with ``seed`` too, so each episode is reproducible on its own); returns
    its metrics (see the module docstring). With ``frames``, every ``frame_every``-th rendered
    frame is appended (full size, the policy's phase overlaid: ``RenderText``). With
    ``trajectory`` (a dict), it is filled with numpy arrays: ``time`` (T,) [s], ``robot_poses`` (T, 3, 3) and ``object_pose`` (T, 3) [m, m, rad] from the
    reset on, ``goal`` (2,), ``goal_tolerance``, ``arena`` (2,), ``object_vertices`` (N, 2) at
    the reset, and ``tracking_errors`` (K, 3) [m] (the policy's ``reference_errors``: per step
    with a planner reference, approach and transport, the robots' position errors to it, 0.1 s
    apart while the reference runs; (0, 3) for policies with none). With ``max_steps``, the
    episode ends after that many steps (``controllers.rollout.StepLimit``). With
    ``randomization``, the metrics add the episode's drawn values (``Snapshot.randomization``)."""
    timer = PhaseTimer(policy)
    observers = [timer] if max_steps is None else [timer, StepLimit(max_steps)]
    if frames is not None:
        observers += [RenderText(policy), FrameRecorder(frames, frame_every)]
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
    drawn = {"randomization": dict(start.randomization)} if randomization else {}
    initial, final = goal_distance(start), goal_distance(end)  # initial > goal_tolerance > 0 (scenario check)
    return {
        "seed": seed,
        "scenario": sc.name,
        "kind": sc.kind,
        "obstacles": len(sc.obstacles),
        "bends": max(len(sc.corridor) - 2, 0),
        "success": run.success,
        "episode_time_s": end.time,
        "steps": steps,
        "initial_goal_distance_m": initial,
        "final_goal_distance_m": final,
        "goal_distance_covered": (initial - final) / initial,
        "tracking_rmse_m": float(np.sqrt(np.mean(errors**2))) if tracked else None,
        "max_tracking_error_m": float(errors.max()) if tracked else None,
        "reference_rmse_m": float(np.sqrt(np.mean(ref_errors**2))) if ref_errors is not None else None,
        "collisions": end.collisions - start.collisions,
        "mean_control_ms": 1e3 * sum(run.predict_s) / max(steps, 1),
        "replans": getattr(policy, "replans", None),
        "phase": getattr(policy, "phase", None),
        "phase_time_s": timer.seconds if timer.steps else None,
        **drawn,
    }


def goal_distance(snapshot) -> float:
    """The distance from the object's centroid to the goal in ``snapshot`` [m]."""
    return float(np.hypot(*(snapshot.goal - snapshot.object_pose[:2])))


def summarise(per_episode: list[dict]) -> dict:
    """Aggregate figures over episodes (tracking figures over the episodes that have them)."""
    rmse = [e["tracking_rmse_m"] for e in per_episode if e["tracking_rmse_m"] is not None]
    peak = [e["max_tracking_error_m"] for e in per_episode if e["max_tracking_error_m"] is not None]
    ref = [e["reference_rmse_m"] for e in per_episode if e["reference_rmse_m"] is not None]
    return {
        "episodes": len(per_episode),
        "success_rate": float(np.mean([e["success"] for e in per_episode])),
        "mean_goal_distance_covered": float(np.mean([e["goal_distance_covered"] for e in per_episode])),
        "mean_episode_time_s": float(np.mean([e["episode_time_s"] for e in per_episode])),
        "mean_tracking_rmse_m": float(np.mean(rmse)) if rmse else None,
        "mean_reference_rmse_m": float(np.mean(ref)) if ref else None,
        "max_tracking_error_m": float(np.max(peak)) if peak else None,
        "collisions": int(sum(e["collisions"] for e in per_episode)),
        "mean_control_ms": sum(e["mean_control_ms"] * e["steps"] for e in per_episode)
        / max(sum(e["steps"] for e in per_episode), 1),  # per call, pooled over all steps
        "mean_phase_time_s": _mean_phase_times(per_episode),
    }


def _mean_phase_times(per_episode: list[dict]) -> dict[str, float] | None:
    """Per phase, the mean over episodes of the time spent in it [s] (0 where an episode never
    entered it); None for policies without phases."""
    timed = [e.get("phase_time_s") for e in per_episode if e.get("phase_time_s")]
    if not timed:
        return None
    phases = sorted({p for t in timed for p in t})
    return {p: float(np.mean([t.get(p, 0.0) for t in timed])) for p in phases}


def evaluate(policy_name: str | None, scenario: str, episodes: int, seed: int, action_mode: str | None = "torque",
             render: pathlib.Path | None = None, model: pathlib.Path | None = None, progress: bool = True,
             trajectory: dict | None = None, task: str | None = None, wrapper: str | None = None,
             max_steps: int | None = None, randomization: str | None = None) -> dict:
    """Run ``episodes`` episodes and return the results dict (see the module docstring). With
    ``trajectory`` (a dict), the first episode's trajectory is recorded into it (``run_episode``).
    ``policy_name`` None (with ``model``): the model's own algorithm. ``action_mode`` None: the
    model's config.yml's, else torque. ``task``/``wrapper``: a learned model's (see
    ``make_policy``). ``max_steps``: end each episode after that many steps (default: at the
    env's end). ``randomization``: None (off) or a preset name of ``RANDOMIZATION_PRESETS``
    (the env's domain randomization)."""
    if policy_name is None and model is None:
        raise UsageError("the following arguments are required: --policy (or --model, whose algorithm it reads)")
    if policy_name is not None and policy_name not in POLICIES:
        raise UsageError(f"unknown policy {policy_name!r}; choose one of {', '.join(POLICIES)}")
    if seed < 0:
        raise UsageError(f"--seed must be >= 0, got {seed}")
    if model is not None and policy_name is not None and policy_name not in LEARNED_POLICIES:
        raise UsageError(f"--model is for learned policies; policy {policy_name!r} takes none")
    if model is None and policy_name in LEARNED_POLICIES:
        raise UsageError(f"--policy {policy_name} needs --model (a .zip written by baselines.train, or any SB3 zip)")
    if model is None and (task is not None or wrapper is not None):
        raise UsageError(f"--task and --wrapper are for learned models (--model); policy {policy_name!r} takes none")
    if max_steps is not None and max_steps < 1:
        raise UsageError(f"--max-steps must be >= 1, got {max_steps}")
    if render is not None and render.suffix.lower() != ".gif":
        raise UsageError(f"--render must be a .gif path, got {str(render)!r}")
    if randomization is not None and randomization not in RANDOMIZATION_PRESETS:
        raise UsageError(f"--randomization must be one of {', '.join(RANDOMIZATION_PRESETS)}, got {randomization!r}")
    try:
        spec = resolve_scenario(scenario)
    except ScenarioSpecError as exc:
        raise UsageError(f"scenario {exc}") from None
    if action_mode is None:
        action_mode = _model_action_mode(model)
    env = transport_v1.parallel_env(scenario=spec.spec, action_mode=action_mode,
                                    render_mode="rgb_array" if render else None, randomization=randomization)
    policy = make_policy(policy_name, env, seed, model, task, wrapper)
    if policy_name is None:
        policy_name = policy.config.algo
    per_episode = []
    bar = progress_bar(episodes, progress and episodes >= 3, "episodes", "ep")
    for i in range(episodes):
        frames = [] if (render and i == 0) else None
        per_episode.append(run_episode(env, policy, seed + i, frames, trajectory=trajectory if i == 0 else None,
                                       max_steps=max_steps, randomization=randomization is not None))
        if frames is not None:
            import imageio.v3 as iio

            render.parent.mkdir(parents=True, exist_ok=True)
            iio.imwrite(render, np.stack(frames), duration=100, loop=0)
        bar.update(1)
    bar.close()
    env.close()
    results = {"policy": policy_name, "scenario": scenario, "action_mode": action_mode, "seed": seed,
               "model": None if model is None else str(model),
               "task": getattr(getattr(policy, "config", None), "task", None), "machine": machine_record()}
    if randomization is not None:
        results["randomization"] = randomization
    results.update(summarise(per_episode))
    results["per_episode"] = per_episode
    return results


def _model_action_mode(model: pathlib.Path | None) -> str:
    """The action mode a model's config.yml gives, else torque (the default for a plain zip)."""
    if model is not None:
        from baselines.policies import config_beside
        from baselines.train import ConfigError

        try:
            config = config_beside(model)
        except ConfigError as exc:
            raise UsageError(f"--model {str(model)!r}: {exc}") from None
        if config is not None:
            return config.action_mode
    return "torque"


def format_table(results: dict) -> str:
    """A readable per-episode table and the summary line."""
    head = (f"{'ep':>3} {'seed':>5} {'kind':<8} {'ok':<3} {'cover':>6} {'time_s':>7} {'rmse_mm':>8} {'max_mm':>7} "
            f"{'coll':>4} {'ctl_ms':>6}")
    lines = [head, "-" * len(head)]
    mm = lambda x: "-" if x is None else f"{1e3 * x:.1f}"
    for i, e in enumerate(results["per_episode"]):
        lines.append(f"{i:>3} {e['seed']:>5} {e['kind']:<8} {'yes' if e['success'] else 'no':<3} "
                     f"{e['goal_distance_covered']:>6.2f} {e['episode_time_s']:>7.1f} {mm(e['tracking_rmse_m']):>8} "
                     f"{mm(e['max_tracking_error_m']):>7} {e['collisions']:>4} {e['mean_control_ms']:>6.2f}")
    lines.append("-" * len(head))
    lines.append(f"{results['policy']} on {results['scenario']} ({results['action_mode']}): success "
                 f"{results['success_rate']:.2f} over {results['episodes']} episodes, goal distance covered "
                 f"{results['mean_goal_distance_covered']:.2f}, mean time {results['mean_episode_time_s']:.1f} s, "
                 f"tracking RMSE {mm(results['mean_tracking_rmse_m'])} mm, collisions {results['collisions']}, "
                 f"control {results['mean_control_ms']:.2f} ms/step")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = _Parser(description="Evaluate a policy on a scenario and write results JSON.")
    parser.add_argument("--policy", default=None, help=f"one of {', '.join(POLICIES)} (with --model, default: "
                        "the algorithm its config.yml or zip says)")
    parser.add_argument("--scenario", default="paper_concave", help="built-in name (paper_convex, paper_concave, "
                        "random) or a scenario YAML path")
    parser.add_argument("--episodes", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0, help="episode i is reset with seed + i")
    parser.add_argument("--out", type=pathlib.Path, required=True, help="results JSON path")
    parser.add_argument("--render", type=pathlib.Path, default=None, help="write a GIF of the first episode")
    parser.add_argument("--action-mode", default=None, choices=ACTION_MODES,
                        help="default: the model's config.yml's, else torque")
    parser.add_argument("--model", type=pathlib.Path, default=None, help="a learned policy's saved model (a .zip)")
    parser.add_argument("--task", default=None, choices=TASKS,
                        help="a --model's task: checked against its config.yml, or given for a plain zip (default transport)")
    parser.add_argument("--wrapper", default=None, choices=WRAPPERS,
                        help="a --model's wrapper: checked against its config.yml, or given for a plain zip (default central)")
    parser.add_argument("--max-steps", type=int, default=None, help="end each episode after this many control steps")
    parser.add_argument("--randomization", default=None, choices=tuple(RANDOMIZATION_PRESETS),
                        help="domain randomization preset (default: off); see docs/method.md#domain-randomization")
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
                           args.model, progress=not args.quiet, task=args.task, wrapper=args.wrapper,
                           max_steps=args.max_steps, randomization=args.randomization)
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
