"""Reward terms, success termination, the snapshot interface."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from envs import transport_v1
from envs.transport.env import REWARD_INFO_KEYS, RewardWeights
from envs.transport.params import RobotParams
from envs.transport.snapshot import Snapshot
from tests.conftest import open_scenario

ZERO = {a: np.zeros(2) for a in ("robot_0", "robot_1", "robot_2")}


def test_progress_term_is_weight_times_distance_decrease():
    # Robot 0 drives straight into the object (square at 4.8-5.4) along y = 5.1 and pushes it
    # toward the goal at (2.0, 5.1)... from the other side: start right of it facing -x.
    sc = open_scenario(object={"vertices": [[3.0, 4.8], [3.6, 4.8], [3.6, 5.4], [3.0, 5.4]], "mass": 1.0},
                       robots=[[4.2, 5.1, math.pi], [1.0, 2.5, 0.0], [1.0, 1.0, 0.0]], goal=[1.5, 5.1])
    weights = RewardWeights(progress=7.0, effort=0.0)
    env = transport_v1.parallel_env(scenario=sc, action_mode="velocity", reward=weights)
    env.reset(seed=0)
    push = dict(ZERO, robot_0=np.array([1.0, 0.0]))
    total_progress = 0.0
    for _ in range(150):
        before = env.snapshot().object_pose[:2]
        _, rewards, *_, infos = env.step(push)
        after = env.snapshot().object_pose[:2]
        goal = np.array(sc["goal"])
        expected = 7.0 * (np.linalg.norm(goal - before) - np.linalg.norm(goal - after))
        info = infos["robot_0"]
        assert info["reward_progress"] == pytest.approx(expected, abs=1e-12)
        assert rewards["robot_0"] == rewards["robot_2"] == info["reward_total"]
        assert info["reward_total"] == pytest.approx(
            info["reward_progress"] + info["reward_success"] + info["reward_contact"] + info["reward_effort"], abs=1e-15)
        total_progress += info["reward_progress"]
    assert total_progress > 7.0 * 0.3  # the object really moved > 0.3 m toward the goal


def test_success_terminates_with_bonus():
    # Goal 0.15 m left of the object's centroid (4.8-5.4 square: centroid 5.1, 5.1), tolerance
    # 0.1 m: robot_0 pushes the object 5 cm left (a goal within tolerance at the start is an
    # invalid scenario, so success needs a push).
    robots = [[5.6, 5.1, math.pi], [1.0, 2.5, 0.0], [1.0, 4.0, 0.0]]
    env = transport_v1.parallel_env(scenario=open_scenario(goal=[4.95, 5.1], goal_tolerance=0.1, robots=robots),
                                    action_mode="velocity")
    env.reset(seed=0)
    push = dict(ZERO, robot_0=np.array([1.0, 0.0]))
    for _ in range(100):
        _, rewards, terminations, truncations, infos = env.step(push)
        if any(terminations.values()):
            break
        assert infos["robot_1"]["reward_success"] == 0.0 and env.agents
    assert np.hypot(*(env.world.object_state()[0][:2] - [4.95, 5.1])) <= 0.1
    assert all(terminations.values()) and not any(truncations.values())
    assert all(info["is_success"] for info in infos.values())
    assert infos["robot_1"]["reward_success"] == RewardWeights().success
    assert env.agents == []


def test_contact_and_effort_penalties():
    # Robot 0 faces the left wall 0.3 m away and drives into it.
    weights = RewardWeights(contact=0.25, effort=0.02)
    env = transport_v1.parallel_env(scenario=open_scenario(robots=[[0.3, 1.0, math.pi], [1.0, 2.5, 0.0], [1.0, 4.0, 0.0]]),
                                    action_mode="velocity", reward=weights)
    env.reset(seed=0)
    action = dict(ZERO, robot_0=np.array([1.0, 0.0]))
    seen_contact = False
    for _ in range(40):
        _, _, _, _, infos = env.step(action)
        info = infos["robot_0"]
        assert info["reward_effort"] == pytest.approx(-0.02 * 1.0 / 3)
        assert info["reward_contact"] == pytest.approx(-0.25 * info["contacts"])
        seen_contact |= infos["robot_0"]["contacts"] > 0
    assert seen_contact and infos["robot_0"]["collisions"] >= 1
    assert env.snapshot().collisions == infos["robot_0"]["collisions"]


def test_reward_weights_validated():
    with pytest.raises(ValueError, match="progress"):
        RewardWeights(progress=float("nan"))
    with pytest.raises(ValueError, match="radius"):
        RobotParams(radius=0.1)


def test_snapshot_is_read_only_world_state():
    env = transport_v1.parallel_env(scenario="paper_concave", action_mode="velocity")
    env.reset(seed=0)
    for _ in range(20):
        env.step({a: np.array([1.0, 0.3]) for a in env.agents})
    snap = env.snapshot()
    assert isinstance(snap, Snapshot)
    with pytest.raises(dataclasses.FrozenInstanceError):
        snap.time = 0.0
    with pytest.raises(ValueError):
        snap.robot_poses[0, 0] = 99.0
    assert snap.time == pytest.approx(2.0) and snap.step == 20
    assert snap.robot_poses.shape == (3, 3) and np.all(np.abs(snap.robot_poses[:, 2]) <= math.pi)
    # Velocity mode at v_max: the forward speeds are at the set-point.
    assert np.allclose(snap.robot_velocities[:, 0], env.robot.v_max, rtol=1e-3)
    assert np.allclose(snap.robot_velocities[:, 1], 0.3 * env.robot.omega_max, rtol=1e-3)
    assert snap.object_vertices.shape == (len(env.scenario.object_vertices), 2)
    assert snap.goal.tolist() == list(env.scenario.goal)
    assert snap.obstacles == env.scenario.obstacles
    # Nothing in it is a pymunk object.
    for field in dataclasses.fields(snap):
        value = getattr(snap, field.name)
        assert "pymunk" not in type(value).__module__
    # Its arrays are copies: the next steps (which rewrite the env's step arrays) leave it as it was.
    kept = {f.name: np.array(getattr(snap, f.name)) for f in dataclasses.fields(snap)
            if isinstance(getattr(snap, f.name), np.ndarray)}
    for _ in range(5):
        env.step({a: np.array([1.0, -0.3]) for a in env.agents})
    assert all(np.array_equal(getattr(snap, name), value) for name, value in kept.items())
    assert not np.array_equal(env.snapshot().robot_poses, snap.robot_poses)


def test_infos_are_flat_numbers_with_the_same_keys_at_reset_and_step():
    # Array-based wrappers (TorchRL's PettingZooWrapper) stack every info entry: no dicts or strings.
    env = transport_v1.parallel_env(scenario="paper_concave", action_mode="velocity")
    _, reset_infos = env.reset(seed=0)
    expected = {"is_success", "collisions", "contacts", *REWARD_INFO_KEYS}
    assert REWARD_INFO_KEYS == ("reward_progress", "reward_success", "reward_contact", "reward_effort", "reward_total")
    for info in reset_infos.values():
        assert set(info) == expected
        assert all(info[key] == 0.0 for key in REWARD_INFO_KEYS)
    _, rewards, _, _, infos = env.step(dict(ZERO, robot_0=np.array([1.0, 0.0])))
    for a, info in infos.items():
        assert set(info) == expected
        assert all(type(v) in (bool, int, float) for v in info.values()), info
        assert type(info["is_success"]) is bool and type(info["contacts"]) is int
        assert info["reward_total"] == rewards[a]
        assert info["reward_effort"] == pytest.approx(-RewardWeights().effort / 3)
