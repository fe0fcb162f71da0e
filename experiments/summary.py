"""The rows of an experiment's ``summary.json``: one per (scenario, task, policy).

Each row (``SUMMARY_KEYS``; times in seconds, lengths in metres):

* ``policy`` (the config's label), ``algo``, ``wrapper`` (null for the fixed policies),
  ``scenario``, ``task``;
* ``success_rate``: for a learned policy the mean over training seeds of each seed's success
  rate over the evaluation episodes; for a fixed policy (expert, random, forward, zero) the rate
  over the episodes;
* ``success_ci95`` [low, high]: with two or more training seeds, Student's t interval of the
  seed means (clipped to [0, 1]); otherwise (one seed, or a fixed policy) the Wilson score
  interval of the pooled episodes. When every seed has the same rate the t interval collapses
  to that point, which would claim a certainty that a handful of episodes cannot give: the
  Wilson interval of the pooled episodes is given instead;
* ``mean_goal_distance_covered``: the mean of the episodes' ``goal_distance_covered`` (the
  fraction (d0 - d_end) / d0 of the object centroid's start distance to the goal that it came,
  ``experiments.evaluate``), for a learned policy the mean over training seeds of each seed's mean;
  null when an evaluation file predates the figure;
* ``goal_distance_covered_ci95`` [low, high]: the success interval's treatment with Student's t
  in place of Wilson: with two or more training seeds whose means differ, the t interval of the
  seed means; otherwise the t interval of the pooled episodes' values (episodes as the samples;
  null with a single episode). Clipped above at 1 (no episode can cover more), not below (an
  object pushed away covers a negative fraction);
* ``mean_episode_time_s``, ``tracking_rmse_m`` (mean of the units' mean transport-phase
  tracking RMSE; null when the policy has no reference or never reached transport),
  ``reference_rmse_m`` (the same over every step with a planner reference, approach included:
  the ``track`` task's figure, comparable between the SMC and a learned controller),
  ``collisions`` (total over all episodes);
* ``training_steps`` (per seed; null for the fixed policies), ``training_wall_s`` (mean per seed);
* ``seeds`` (training seeds), ``episodes`` (evaluated episodes, all seeds together), ``units``.

Everything but ``training_wall_s`` is deterministic for a fixed config.
"""

from __future__ import annotations

import json
import math
import pathlib

import numpy as np

from .config import unit_id

SUMMARY_KEYS = ("policy", "algo", "wrapper", "scenario", "task", "success_rate", "success_ci95",
                "mean_goal_distance_covered", "goal_distance_covered_ci95", "mean_episode_time_s", "tracking_rmse_m",
                "reference_rmse_m", "collisions", "training_steps", "training_wall_s", "seeds", "episodes", "units")
_T975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
         2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042)
"""Student's t 0.975 quantiles for 1..30 degrees of freedom (1.96 beyond)."""


def wilson_interval(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """The Wilson score interval of a binomial proportion (95 % for z = 1.96)."""
    if n == 0:
        return (0.0, 1.0)
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, centre - half), min(1.0, centre + half))


def t_interval(values: list[float], low: float = 0.0, high: float = 1.0) -> tuple[float, float]:
    """Student's t 95 % interval of the mean of ``values`` (>= 2 of them), clipped to [low, high]
    (default [0, 1], a rate's range)."""
    n = len(values)
    mean = float(np.mean(values))
    sd = float(np.std(values, ddof=1))
    t = _T975[n - 2] if n - 1 <= len(_T975) else 1.96
    half = t * sd / math.sqrt(n)
    return (max(low, mean - half), min(high, mean + half))


def _covered(units: list[dict], pooled: bool) -> tuple[float | None, list[float] | None]:
    """``mean_goal_distance_covered`` and its interval (see the module docstring) of ``units``
    (the evaluations of one row; ``pooled``: a fixed policy or a single training seed); (None,
    None) when an episode lacks ``goal_distance_covered`` (an evaluation written before it)."""
    per_unit = [[e.get("goal_distance_covered") for e in u["per_episode"]] for u in units]
    episodes = [c for values in per_unit for c in values]
    if any(c is None for c in episodes):
        return None, None
    seed_means = [float(np.mean(values)) for values in per_unit]
    mean = float(np.mean(episodes)) if pooled else float(np.mean(seed_means))
    if not pooled and len(set(seed_means)) > 1:
        return mean, list(t_interval(seed_means, low=-math.inf))
    return mean, list(t_interval(episodes, low=-math.inf)) if len(episodes) >= 2 else None


def summary_rows(exp, run_dir: pathlib.Path, results: dict[str, dict]) -> list[dict]:
    """The summary rows of experiment ``exp`` from its evaluation ``results`` (unit id ->
    evaluation dict, as in ``evals/*.json``) and the training folders under ``run_dir``."""
    rows = []
    for sc in exp.scenarios:
        for task in exp.tasks:
            for p in exp.policies:
                fixed = p.fixed
                if not fixed and task not in p.tasks:
                    continue
                ids = [unit_id(p.label, sc.label)] if fixed else [unit_id(p.label, sc.label, task, s) for s in exp.training_seeds]
                units = [results[i] for i in ids if i in results]
                if len(units) < len(ids):
                    continue  # not evaluated (yet)
                episodes = [e for u in units for e in u["per_episode"]]
                wins = sum(bool(e["success"]) for e in episodes)
                per_seed = [u["success_rate"] for u in units]
                if fixed or len(units) < 2 or len(set(per_seed)) == 1:
                    rate = wins / len(episodes) if fixed or len(units) < 2 else float(np.mean(per_seed))
                    ci = wilson_interval(wins, len(episodes))
                else:
                    rate = float(np.mean(per_seed))
                    ci = t_interval(per_seed)
                covered, covered_ci = _covered(units, fixed or len(units) < 2)
                rmse = [u["mean_tracking_rmse_m"] for u in units if u["mean_tracking_rmse_m"] is not None]
                ref = [u["mean_reference_rmse_m"] for u in units if u["mean_reference_rmse_m"] is not None]
                steps = wall = None
                if not fixed:
                    training = [json.loads((run_dir / "models" / i / "training.json").read_text()) for i in ids]
                    steps = int(round(np.mean([t["timesteps"] for t in training])))
                    wall = float(np.mean([t["wall_time_s"] for t in training]))
                rows.append({
                    "policy": p.label, "algo": p.name, "wrapper": None if fixed else p.wrapper,
                    "scenario": sc.label, "task": task, "success_rate": rate, "success_ci95": [ci[0], ci[1]],
                    "mean_goal_distance_covered": covered, "goal_distance_covered_ci95": covered_ci,
                    "mean_episode_time_s": float(np.mean([e["episode_time_s"] for e in episodes])),
                    "tracking_rmse_m": float(np.mean(rmse)) if rmse else None,
                    "reference_rmse_m": float(np.mean(ref)) if ref else None,
                    "collisions": int(sum(e["collisions"] for e in episodes)),
                    "training_steps": steps, "training_wall_s": wall,
                    "seeds": [] if fixed else list(exp.training_seeds), "episodes": len(episodes), "units": ids,
                })
    return rows
