"""Bad input to step() raises, names the agent and the problem, and changes nothing."""

from __future__ import annotations

import numpy as np
import pytest

from envs import transport_v0
from envs.transport.generator import DEFAULT_RANDOM_PARAMS, RandomScenarioParams
from tests.conftest import open_scenario

GOOD = {"robot_0": np.array([0.3, -0.2]), "robot_1": np.array([0.5, 0.5]), "robot_2": np.array([-0.1, 0.4])}


def with_action(agent, action):
    actions = dict(GOOD)
    actions[agent] = action
    return actions


BAD = [
    ("nan", with_action("robot_1", np.array([np.nan, 0.0])), ValueError, "robot_1.*NaN or inf"),
    ("inf", with_action("robot_2", np.array([0.0, np.inf])), ValueError, "robot_2.*NaN or inf"),
    ("shape", with_action("robot_0", np.zeros(3)), ValueError, r"robot_0.*shape \(3,\)"),
    ("scalar", with_action("robot_0", 0.5), ValueError, r"robot_0.*shape \(\)"),
    ("text", with_action("robot_2", "fast"), ValueError, "robot_2.*not a numeric"),
    ("unknown", {**GOOD, "robot_9": np.zeros(2)}, KeyError, "unknown agent 'robot_9'"),
    ("missing", {k: v for k, v in GOOD.items() if k != "robot_1"}, KeyError, "robot_1"),
]


@pytest.mark.parametrize("mode", ["torque", "velocity"])
@pytest.mark.parametrize("name,actions,error,match", BAD, ids=[b[0] for b in BAD])
def test_bad_action_raises_and_leaves_state_untouched(name, actions, error, match, mode):
    env = transport_v0.parallel_env(scenario="paper_concave", action_mode=mode)
    twin = transport_v0.parallel_env(scenario="paper_concave", action_mode=mode)
    for e in (env, twin):
        e.reset(seed=0)
        e.step(GOOD)
    with pytest.raises(error, match=match):
        env.step(actions)
    # The next valid step gives exactly what it would have given.
    a = env.step(GOOD)
    b = twin.step(GOOD)
    for x, y in zip(a[0].values(), b[0].values()):
        assert np.array_equal(x, y)
    assert a[1] == b[1]
    assert env.snapshot().step == 2


def test_step_before_reset_raises():
    env = transport_v0.parallel_env()
    with pytest.raises(RuntimeError, match="before reset"):
        env.step(GOOD)
    with pytest.raises(RuntimeError, match="before reset"):
        env.snapshot()


def test_step_after_episode_end_raises():
    env = transport_v0.parallel_env(scenario="paper_convex", max_cycles=3)
    env.reset(seed=0)
    for _ in range(3):
        _, _, _, truncations, _ = env.step(GOOD)
    assert all(truncations.values()) and env.agents == []
    with pytest.raises(RuntimeError, match="episode ended"):
        env.step(GOOD)
    env.reset()
    assert env.agents == ["robot_0", "robot_1", "robot_2"]


def test_non_dict_actions_rejected():
    env = transport_v0.parallel_env()
    env.reset(seed=0)
    with pytest.raises(TypeError, match="dict"):
        env.step([GOOD["robot_0"]] * 3)


def test_invalid_scenario_raises_at_construction():
    with pytest.raises(ValueError, match="robots"):
        transport_v0.parallel_env(scenario=open_scenario(robots=[[1.0, 1.0, 0.0], [1.1, 1.0, 0.0], [1.0, 4.0, 0.0]]))
    with pytest.raises(ValueError, match="unknown key"):
        transport_v0.parallel_env(scenario={**open_scenario(), "wind": 3})
    with pytest.raises(ValueError):
        transport_v0.parallel_env(scenario="no_such_scenario")


def test_generator_params_are_checked_and_need_the_random_scenario():
    with pytest.raises(TypeError, match="generator must be a RandomScenarioParams or None, got dict"):
        transport_v0.parallel_env(scenario="random", generator={"max_obstacles": 0})
    # Given with a fixed scenario they would be silently unused: an error instead.
    with pytest.raises(ValueError, match="generator params apply only to scenario='random'.*'paper_convex'"):
        transport_v0.parallel_env(scenario="paper_convex", generator=RandomScenarioParams())
    with pytest.raises(ValueError, match="generator params apply only.*a dict"):
        transport_v0.parallel_env(scenario=open_scenario(), generator=DEFAULT_RANDOM_PARAMS)
    # Bad params fail in their own dataclass, naming the field.
    with pytest.raises(ValueError, match="RandomScenarioParams.max_obstacles"):
        transport_v0.parallel_env(scenario="random", generator=RandomScenarioParams(max_obstacles=-1))
