"""Observations and states stay inside their declared spaces, and mean what the layout says."""

from __future__ import annotations

import math

import numpy as np
import pytest

from envs import transport_v1
from tests.conftest import ACTION_MODES, open_scenario


def check_inside(env, obs):
    space = env.observation_space("robot_0")
    for agent, o in obs.items():
        assert o.dtype == np.float32 and o.shape == space.shape
        assert np.all(np.isfinite(o)), agent
        assert space.contains(o), (agent, np.flatnonzero((o < space.low) | (o > space.high)))
    state = env.state()
    assert env.state_space.contains(state)


@pytest.mark.parametrize("mode", ACTION_MODES)
@pytest.mark.parametrize("scenario", ["paper_convex", "paper_concave", "random"])
def test_observations_inside_space_for_1000_random_steps(scenario, mode):
    env = transport_v1.parallel_env(scenario=scenario, action_mode=mode, max_cycles=250)
    obs, _ = env.reset(seed=4)
    check_inside(env, obs)
    for a in env.possible_agents:
        env.action_space(a).seed(9)
    kinds = set()
    for _ in range(1000):
        if not env.agents:
            obs, _ = env.reset()
            kinds.add(env.scenario.kind)
        # Bang-bang actions most of the time: they drive robots into walls and to high speed.
        actions = {a: np.sign(env.action_space(a).sample()) * 1.5 for a in env.agents}
        obs, *_ = env.step(actions)
        check_inside(env, obs)
    if scenario == "random":
        assert len(kinds) >= 2  # four episodes over different random scenario kinds


def test_layout_fields_mean_what_they_say():
    env = transport_v1.parallel_env(scenario=open_scenario(
        robots=[[1.0, 1.0, math.pi / 2], [3.0, 1.0, 0.0], [1.0, 4.0, 0.0]], goal=[3.0, 5.0]))
    obs, _ = env.reset(seed=0)
    L = env.observation_layout
    o0 = obs["robot_0"]
    # Robot 0 at (1, 1) facing +y: the object centroid (5.1, 5.1) is 4.1 ahead and 4.1 to the right.
    assert np.allclose(L.get(o0, "object_position"), [4.1, -4.1], atol=1e-5)
    assert np.allclose(L.get(o0, "goal_from_object"), [-0.1, 2.1], atol=1e-5)
    # Robot 1 (i+1) at (3, 1): 2 m to the robot's right; relative heading -pi/2.
    others = L.get(o0, "other_robots")
    assert np.allclose(others[:4], [0.0, -2.0, 0.0, -1.0], atol=1e-5)
    assert np.array_equal(L.get(o0, "role"), [1, 0, 0]) and np.array_equal(L.get(obs["robot_2"], "role"), [0, 0, 1])
    # Ranges: robot 0 faces the top wall 5 m away (beyond reach), its ray 6 of 12 points at -y:
    # the wall at y = 0 is 1 - 0.15 = 0.85 m from the body's edge.
    ranges = L.get(o0, "ranges")
    assert ranges[0] == pytest.approx(1.0) and ranges[6] == pytest.approx(0.85, abs=1e-5)
    # Ray 3 points at -x: the left wall 1 m away, also 0.85 from the edge.
    assert ranges[3] == pytest.approx(0.85, abs=1e-5)
    shape = L.get(o0, "object_shape").reshape(-1, 2)
    assert shape.shape == (16, 2) and np.allclose(shape[0], [3.8, -3.8], atol=1e-5)
    assert L.get(o0, "time_fraction")[0] == 0.0


def test_ranges_see_obstacles():
    env = transport_v1.parallel_env(scenario=open_scenario(
        robots=[[1.0, 1.0, 0.0], [3.0, 1.0, 0.0], [1.0, 4.0, 0.0]],
        obstacles=[{"center": [1.8, 1.0], "radius": 0.2}, {"vertices": [[0.9, 4.5], [1.1, 4.5], [1.1, 4.7], [0.9, 4.7]]}]))
    obs, _ = env.reset(seed=0)
    L = env.observation_layout
    # Disc 0.8 m ahead of robot 0 with radius 0.2: 0.8 - 0.2 - 0.15 = 0.45 m free.
    assert L.get(obs["robot_0"], "ranges")[0] == pytest.approx(0.45, abs=1e-5)
    # Square 0.5 m above robot 2 (its ray 3 at +90 deg): 0.5 - 0.15 = 0.35 m free.
    assert L.get(obs["robot_2"], "ranges")[3] == pytest.approx(0.35, abs=1e-5)


def test_unknown_field_name_is_a_clear_error():
    env = transport_v1.parallel_env()
    with pytest.raises(KeyError, match="unknown observation field 'speed'"):
        env.observation_layout["speed"]
    assert "| 0-1 | own_velocity |" in env.observation_layout.table()
