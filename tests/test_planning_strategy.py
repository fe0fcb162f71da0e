"""The expert's planning strategy (controllers/planning/strategy.py): a pure function of the snapshot."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys

import numpy as np
import pytest

from controllers.planning import ApproachPlan, Formation, TransportReference, ranked_formations
from controllers.planning.strategy import Plan, PlanningError, StrategyParams, formation_cost, formation_key, make_plan
from envs import transport_v1
from envs.transport.params import PAPER_ROBOT, RobotParams


def snapshot(scenario: str, robot: RobotParams = PAPER_ROBOT):
    env = transport_v1.parallel_env(scenario=scenario, action_mode="velocity", robot=robot)
    env.reset(seed=0)
    return env.snapshot()


def test_make_plan_on_the_paper_runs():
    for scenario, kind in (("paper_convex", "same_edge"), ("paper_concave", "notch")):
        snap = snapshot(scenario)
        plan = make_plan(snap, StrategyParams(), {})
        assert isinstance(plan, Plan) and plan.kind == kind and plan.final
        assert isinstance(plan.approach, ApproachPlan) and isinstance(plan.transport, TransportReference)
        assert plan.roles[0] == 0 and sorted(plan.roles) == [0, 1, 2]
        # the transport rows are in robot order: robot i starts at its proper point
        np.testing.assert_allclose(plan.transport.rows[0, :, :2], plan.proper_points, atol=1e-9)
        assert plan.key[0] == kind
        # a pure function: the same snapshot gives the same plan
        again = make_plan(snap)
        assert np.array_equal(again.proper_points, plan.proper_points) and again.key == plan.key
        assert again.transport.duration == plan.transport.duration


def test_the_limits_come_from_the_snapshot():
    # Doubled speed limits: the same formation, references at most 0.8 of the doubled limits, and
    # shorter references (the acceleration bounds, 0.02 m/s^2 in transport, 0.05 m/s^2 and
    # 0.5 rad/s^2 in the approach, keep them from halving: measured 0.77 for the approach).
    slow, fast = snapshot("paper_convex"), snapshot("paper_convex", RobotParams(v_max=0.16, omega_max=1.24))
    a, b = make_plan(slow), make_plan(fast)
    assert a.key == b.key
    for plan, rp in ((a, slow.robot_params), (b, fast.robot_params)):
        assert np.abs(plan.transport.rows[:, :, 3]).max() == pytest.approx(0.8 * rp.v_max, rel=1e-6)
    assert b.transport.duration < 0.75 * a.transport.duration
    assert b.approach.duration < 0.85 * a.approach.duration


def test_failures_raise_the_cost_and_bad_input_is_rejected():
    snap = snapshot("paper_convex")
    params = StrategyParams()
    direction = snap.goal - snap.object_pose[:2]
    formations = ranked_formations(snap.object_vertices, snap.robot_params.radius, direction,
                                   obstacles=snap.obstacles, arena=snap.arena)
    assert len(formations) >= 2
    f, g = formations[:2]
    key = formation_key(f, snap.object_pose)
    base = formation_cost(f, direction, snap, params, {})
    assert formation_cost(f, direction, snap, params, {key: 3}) == pytest.approx(base + 3 * params.retry_cost)
    assert formation_cost(g, direction, snap, params, {key: 3}) == formation_cost(g, direction, snap, params, {})
    with pytest.raises(ValueError, match="max_candidates"):
        StrategyParams(max_candidates=0)
    with pytest.raises(ValueError, match="stage_turns"):
        StrategyParams(stage_turns=(4.0,))
    with pytest.raises(ValueError, match="walk_cost"):
        StrategyParams(walk_cost=math.nan)


def test_formation_key_is_the_formation_in_the_objects_frame():
    followers = np.array([[0.5, -0.3], [1.5, -0.3]])
    f = Formation(np.array([1.0, 1.2]), followers, np.array([0.0, 1.0]), "same_edge", (0, 0))
    key = formation_key(f, np.array([1.0, 0.0, 0.0]))
    assert key == ("same_edge", (-25, -15), (25, -15))  # (dx, dy) / 2 cm, sorted
    # the object moved by (2, 1) and turned by 90 deg, the formation with it: the same key
    turned = np.column_stack([-(followers[:, 1] - 0.0), followers[:, 0] - 1.0]) + [3.0, 1.0]
    moved = dataclasses.replace(f, followers=turned)
    assert formation_key(moved, np.array([3.0, 1.0, math.pi / 2])) == key
    assert formation_key(moved, np.array([3.0, 1.0, 0.0])) != key


def test_the_object_at_its_goal_is_a_planning_error():
    snap = snapshot("paper_convex")
    with pytest.raises(PlanningError, match="at the goal"):
        make_plan(dataclasses.replace(snap, goal=snap.object_pose[:2].copy()))


def test_strategy_imports_no_simulator():
    code = ("import sys, controllers.planning.strategy; "
            "assert 'pymunk' not in sys.modules and 'pygame' not in sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True)
