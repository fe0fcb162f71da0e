"""The hard suite of hand-written scenarios (experiments/scenarios/hard/, issue 15): every file
loads, the config runs every one of them, and its committed results match a re-run of one."""

from __future__ import annotations

import csv
import pathlib

import pytest
import yaml

from controllers.expert import ExpertPolicy
from controllers.rollout import rollout
from envs import transport_v1
from envs.transport.params import PAPER_ROBOT
from envs.transport.scenario import load_scenario
from experiments.config import load_config

ROOT = pathlib.Path(__file__).resolve().parents[1]
SUITE = sorted((ROOT / "experiments" / "scenarios" / "hard").glob("*.yaml"))
CONFIG = ROOT / "experiments" / "configs" / "hard_suite.yaml"


def suite_env(name: str):
    """The env on the suite's scenario ``name``."""
    return transport_v1.parallel_env(scenario=str(ROOT / "experiments" / "scenarios" / "hard" / f"{name}.yaml"))


def solve(name: str) -> ExpertPolicy:
    """The expert's first episode on ``name``, asserted a success without collisions."""
    env = suite_env(name)
    policy = ExpertPolicy(env)
    run = rollout(env, policy, seed=0)
    assert run.success and env.unwrapped.snapshot().collisions == 0
    return policy


def test_the_suite_has_24_valid_scenarios_each_saying_what_it_tests():
    assert len(SUITE) == 24
    for path in SUITE:
        assert path.read_text().startswith("# Hard suite (issue 15): ")
        scenario = load_scenario(path, robot_radius=PAPER_ROBOT.radius)  # raises naming the problem
        assert scenario.name == path.stem and yaml.safe_load(path.read_text())["name"] == path.stem
    kinds = {load_scenario(p, robot_radius=PAPER_ROBOT.radius).kind for p in SUITE}
    assert {"convex", "concave"} <= kinds


def test_the_config_evaluates_every_scenario_of_the_suite():
    experiment = load_config(CONFIG)
    assert sorted(s.label for s in experiment.scenarios) == sorted(p.stem for p in SUITE)


@pytest.mark.slow
def test_a_committed_result_reproduces():
    """The expert on bar_broadside (one of the suite's successes) gives the committed episode."""
    with open(ROOT / "docs" / "results" / "hard_suite" / "episodes.csv", newline="") as f:
        committed = {r["unit"]: r for r in csv.DictReader(f)}
    row = committed["expert-bar_broadside"]
    env = suite_env("bar_broadside")
    run = rollout(env, ExpertPolicy(env), seed=0)
    assert run.success == (row["success"] == "True") and run.steps == int(row["steps"])


@pytest.mark.slow
@pytest.mark.parametrize("name", ["small_square", "goal_in_corner", "clutter_4"])
def test_the_expert_solves_the_cases_round_4_could_not_plan(name):
    """Round 4's expert never left the start on these (no formation on a 0.3 m square; a goal
    nearer an obstacle or a wall than the footprint's circumradius): the corner formations and
    the straight final leg solve them, and the episodes are deterministic, so the outcome is exact."""
    policy = solve(name)
    assert not any("planning failed" in why for _, why in policy.replan_reasons)


@pytest.mark.slow
def test_the_expert_takes_the_hexagon_through_a_gap_too_tight_for_its_footprint_circle():
    """hexagon_clutter: no path of the footprint's circle passes between the obstacles, so round 5's
    first expert turned the hexagon in re-orienting stages and ran out of time after a drift. The
    transport planned with the footprint's half-width and checked with the turning footprint
    (TransportParams.corridor, docs/method.md section 4f) takes it through, without a collision."""
    assert solve("hexagon_clutter").plans[0].final  # the first plan goes for the goal, not a re-orienting stage
