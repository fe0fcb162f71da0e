"""Compute cost of the scripted expert per control step, planning apart (not a pytest file).

    python -m benchmarks.bench_expert [--seeds 10] [--action-mode torque]

Runs ``ExpertPolicy`` for whole episodes on ``paper_convex``, ``paper_concave`` and ``random``
with reset seeds 0..N-1 (seed 0 for the paper scenarios) and times every ``predict`` call with
``time.perf_counter``. A step is a planning step when the expert's planner (``_make_plan``,
wrapped from outside with a timer in this script only) ran inside that call; every other step is
a control step (snapshot, reference sampling, kinematic SMC and, in torque mode, the adaptive
ISMC for all three robots). The issue's goal is at most 1 ms per control step. Prints the
control-step statistics (mean, p50, p99, max), the planning calls (count, mean, max) and the
split of steps and time between the two, plus the cost of ``snapshot()`` alone (the env's part
of ``predict``), the machine and the date.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import time

import numpy as np

from controllers.expert import ExpertPolicy
from controllers.rollout import RolloutObserver, rollout
from envs import transport_v1
from envs.transport.env import ACTION_MODES


class PlanTimer:
    """Wraps ``policy._make_plan`` of one policy instance and records each call's wall time [s]."""

    def __init__(self, policy: ExpertPolicy):
        self.durations: list[float] = []
        inner = policy._make_plan

        def timed(snap):
            tic = time.perf_counter()
            try:
                return inner(snap)
            finally:
                self.durations.append(time.perf_counter() - tic)

        policy._make_plan = timed


class _StepTimer(RolloutObserver):
    """Per step: whether the expert planned inside ``predict`` (``PlanTimer`` grew), and the time
    of one extra ``snapshot()`` call between ``predict`` and the step [s]."""

    def __init__(self, timer: PlanTimer):
        self.timer = timer
        self.planned: list[bool] = []
        self.snapshot_s: list[float] = []
        self._calls = 0

    def on_action(self, env, observation, actions):
        self.planned.append(len(self.timer.durations) > self._calls)
        self._calls = len(self.timer.durations)
        tic = time.perf_counter()
        env.unwrapped.snapshot()
        self.snapshot_s.append(time.perf_counter() - tic)
        return actions


def time_episode(scenario: str, seed: int, action_mode: str) -> dict:
    """One episode (``controllers.rollout.rollout``): per-step predict times [s], which steps
    planned, planning-call times [s], snapshot() times [s], success and step count."""
    env = transport_v1.parallel_env(scenario=scenario, action_mode=action_mode)
    policy = ExpertPolicy(env)
    timer = PlanTimer(policy)
    steps = _StepTimer(timer)
    run = rollout(env, policy, seed, [steps])
    env.close()
    return {"scenario": scenario, "seed": seed, "steps": run.steps, "success": run.success,
            "step_s": np.array(run.predict_s), "planned": np.array(steps.planned), "plan_s": np.array(timer.durations),
            "snapshot_s": np.array(steps.snapshot_s)}


def ms_stats(seconds: np.ndarray) -> str:
    """'mean .. p50 .. p99 .. max ..' in ms."""
    ms = 1e3 * seconds
    return (f"mean {ms.mean():.3f}  p50 {np.percentile(ms, 50):.3f}  p99 {np.percentile(ms, 99):.3f}  "
            f"max {ms.max():.3f} ms")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10, help="random scenarios (reset seeds 0..N-1)")
    parser.add_argument("--action-mode", choices=ACTION_MODES, default="torque")
    args = parser.parse_args(argv)
    if args.seeds < 0:
        parser.error(f"--seeds must be >= 0, got {args.seeds}")
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, "
          f"{platform.python_implementation()} {platform.python_version()}, {platform.system()} {platform.release()}")
    print(f"date: {datetime.datetime.now().astimezone().isoformat(timespec='seconds')}")
    print(f"action mode: {args.action_mode}")
    runs = [("paper_convex", 0), ("paper_concave", 0)] + [("random", s) for s in range(args.seeds)]
    episodes = []
    for scenario, seed in runs:
        ep = time_episode(scenario, seed, args.action_mode)
        episodes.append(ep)
        control = ep["step_s"][~ep["planned"]]
        print(f"  {scenario:13s} seed {seed:3d}: {ep['steps']:5d} steps, success {ep['success']!s:5s}, "
              f"{len(ep['plan_s'])} planning calls, control step {ms_stats(control)}")
    step_s = np.concatenate([e["step_s"] for e in episodes])
    planned = np.concatenate([e["planned"] for e in episodes])
    plan_s = np.concatenate([e["plan_s"] for e in episodes])
    snapshot_s = np.concatenate([e["snapshot_s"] for e in episodes])
    control = step_s[~planned]
    print(f"episodes: {len(episodes)}, successes {sum(e['success'] for e in episodes)}")
    print(f"control steps (no planning): {control.size} of {step_s.size} steps; {ms_stats(control)}; "
          f"share over 1 ms: {np.mean(control > 1e-3):.4f}")
    print(f"  of which snapshot() alone (timed separately, the env's part): {ms_stats(snapshot_s)}")
    print(f"planning calls: {plan_s.size}, mean {1e3 * plan_s.mean():.1f} ms, max {1e3 * plan_s.max():.1f} ms; "
          f"steps with planning: {int(planned.sum())}, {ms_stats(step_s[planned])}")
    print(f"predict time split: control steps {control.sum():.2f} s, planning steps {step_s[planned].sum():.2f} s "
          f"({100 * step_s[planned].sum() / step_s.sum():.1f} % of {step_s.sum():.2f} s)")


if __name__ == "__main__":
    main()
