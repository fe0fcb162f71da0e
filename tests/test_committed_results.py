"""The committed result files under docs/results/ still come out of the code as it is.

The cheap deterministic rows are re-run through ``experiments.evaluate.evaluate`` (the API behind
``python -m experiments.evaluate``, with the command each file records) and compared field by
field with the committed JSONs: the expert on the paper runs (torque and velocity mode), the
expert on the first random scenarios, on the first of the wider generator's (``random_wide``)
and of the never-developed-on seeds 1000-1099, and the random policy on paper_convex seeds 0-9
and on the first random scenarios. Every number compared is a simulation result (episode
lengths, times [s], distances [m], tracking errors [m], collision and re-plan counts): counts,
flags and names exactly, floats to the last bit on the kind of CPU that wrote the files
(``WRITTEN_ON``) and to a relative 1e-6 on another (``OTHER_CPU_RTOL``); only
``mean_control_ms`` (wall clock) is left out. A change to the physics, the scenarios, the
planner, the expert or the random policy's draws fails here; a change that is meant to alter
them regenerates the files with their recorded commands (docs/results.md).

Episode i of an evaluation is reset with seed ``seed + i`` and the random policy's generator runs
on across episodes, so the first n episodes of a longer committed run are an n-episode run with
the same seed: that lets the test re-run a prefix of a 100-episode file.
"""

from __future__ import annotations

import json
import math
import pathlib

import pytest

from experiments.evaluate import evaluate
from experiments.machine import cpu_name

ROOT = pathlib.Path(__file__).resolve().parents[1]
RESULTS = ROOT / "docs" / "results"

EPISODE_FIELDS = ("seed", "scenario", "kind", "obstacles", "bends", "success", "steps", "episode_time_s",
                  "final_goal_distance_m", "tracking_rmse_m", "max_tracking_error_m", "reference_rmse_m",
                  "collisions", "replans", "phase")
"""Per-episode fields compared exactly (every one a committed file has)."""

NEWER_FIELDS = ("initial_goal_distance_m", "goal_distance_covered")
"""Compared exactly where the committed file has them (the 100-episode expert files predate them)."""


WRITTEN_ON = "Intel(R) Xeon(R) Processor"
"""The CPU every JSON compared here was written on (docs/results.md's machine). On that kind of
CPU the re-run must match to the last bit."""

OTHER_CPU_RTOL = 1e-6
"""Elsewhere floats agree to this relative tolerance, counts and flags exactly: on another kind
of CPU (an AMD EPYC, measured) the same code differs in the last bits, and the expert's
closed loop keeps that small (up to 3e-9 relative on these episodes;
docs/results.md#determinism-across-cpus). A change to the physics, the planner or the
controllers moves them by far more."""


def _same(new, old) -> bool:
    if isinstance(new, float) and isinstance(old, float) and cpu_name() != WRITTEN_ON:
        return math.isclose(new, old, rel_tol=OTHER_CPU_RTOL, abs_tol=0.0)
    return new == old


def _committed(relpath: str) -> dict:
    with open(RESULTS / relpath) as f:
        return json.load(f)


def _assert_same_episodes(fresh: list[dict], committed: list[dict], what: str) -> None:
    """Each fresh episode equals its committed counterpart in every simulated field."""
    assert len(committed) >= len(fresh), f"{what}: the committed file has only {len(committed)} episodes"
    for i, (new, old) in enumerate(zip(fresh, committed)):
        fields = EPISODE_FIELDS + tuple(k for k in NEWER_FIELDS if k in old)
        diffs = {k: (old.get(k), new.get(k)) for k in fields if not _same(new.get(k), old.get(k))}
        assert not diffs, f"{what}, episode {i} (seed {old.get('seed')}): committed -> now {diffs}"


def _run(policy: str, scenario: str, episodes: int, action_mode: str = "torque", seed: int = 0) -> dict:
    return evaluate(policy, scenario, episodes, seed, action_mode=action_mode, progress=False)


@pytest.mark.slow
@pytest.mark.parametrize("action_mode", ["torque", "velocity"])
@pytest.mark.parametrize("paper_run", ["convex", "concave"])
def test_the_expert_on_the_paper_runs_reproduces(paper_run, action_mode):
    """docs/results/expert_paper_RUN_MODE.json (3 seeds of a scenario without randomness: the
    same episode thrice) and, in torque mode on paper_convex, the full_fixed run's expert row."""
    scenario = f"paper_{paper_run}"
    committed = _committed(f"expert_{scenario}_{action_mode}.json")
    assert (committed["scenario"], committed["action_mode"], committed["seed"]) == (scenario, action_mode, 0)
    fresh = _run("expert", scenario, 1, action_mode)["per_episode"]
    assert fresh[0]["success"] and fresh[0]["replans"] == 0
    for i, old in enumerate(committed["per_episode"]):
        _assert_same_episodes(fresh, [{**old, "seed": 0}], f"expert_{scenario}_{action_mode}.json [{i}]")
    if (scenario, action_mode) == ("paper_convex", "torque"):
        for i, old in enumerate(_committed("full_fixed/evals/expert-paper_convex.json")["per_episode"]):
            _assert_same_episodes(fresh, [{**old, "seed": 0}], f"full_fixed expert-paper_convex [{i}]")


@pytest.mark.slow
def test_the_expert_on_the_first_random_scenarios_reproduces():
    """The first 3 episodes of docs/results/expert_random_torque_seed0.json (100 episodes) and of
    the full_fixed run's expert row on random scenarios 0-19."""
    fresh = _run("expert", "random", 3)["per_episode"]
    assert [e["success"] for e in fresh] == [True, True, True]
    _assert_same_episodes(fresh, _committed("expert_random_torque_seed0.json")["per_episode"],
                          "expert_random_torque_seed0.json")
    _assert_same_episodes(fresh, _committed("full_fixed/evals/expert-random.json")["per_episode"],
                          "full_fixed expert-random")


@pytest.mark.slow
@pytest.mark.parametrize("scenario,seed", [("random_wide", 0), ("random", 1000)])
def test_the_expert_off_its_development_seeds_reproduces(scenario, seed):
    """The first 2 episodes of docs/results/expert_random_wide_torque_seed0.json (the wider
    generator) and of expert_random_torque_seed1000.json (the seeds first run after round 5)."""
    name = f"expert_{scenario}_torque_seed{seed}.json"
    committed = _committed(name)
    assert (committed["scenario"], committed["seed"]) == (scenario, seed)
    fresh = _run("expert", scenario, 2, seed=seed)["per_episode"]
    _assert_same_episodes(fresh, committed["per_episode"], name)


@pytest.mark.slow
def test_the_random_policy_on_paper_convex_seeds_0_to_9_reproduces():
    """docs/results/random_paper_convex_torque.json in full (the README's and docs/results.md's
    "0 of 10"), and its first two episodes as the full_fixed run's random row."""
    committed = _committed("random_paper_convex_torque.json")
    fresh = _run("random", "paper_convex", 10)
    _assert_same_episodes(fresh["per_episode"], committed["per_episode"], "random_paper_convex_torque.json")
    assert len(fresh["per_episode"]) == len(committed["per_episode"]) == 10
    for key in ("success_rate", "mean_episode_time_s", "collisions", "mean_goal_distance_covered"):
        assert _same(fresh[key], committed[key]), key
    _assert_same_episodes(fresh["per_episode"][:2],
                          _committed("full_fixed/evals/random-paper_convex.json")["per_episode"],
                          "full_fixed random-paper_convex")


@pytest.mark.slow
def test_the_random_policy_on_the_first_random_scenarios_reproduces():
    """The first 3 episodes of docs/results/random_random_torque.json (20 episodes) and of the
    full_fixed run's random row on random scenarios 0-19."""
    fresh = _run("random", "random", 3)["per_episode"]
    _assert_same_episodes(fresh, _committed("random_random_torque.json")["per_episode"], "random_random_torque.json")
    _assert_same_episodes(fresh, _committed("full_fixed/evals/random-random.json")["per_episode"],
                          "full_fixed random-random")
