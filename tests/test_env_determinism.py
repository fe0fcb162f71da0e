"""Determinism over whole episodes, and pickling (the kernels: tests/test_kernel.py)."""

from __future__ import annotations

import pickle
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from envs import transport_v1
from envs.transport.generator import DEFAULT_RANDOM_PARAMS, RandomScenarioParams, random_scenario
from tests.conftest import ACTION_MODES


def rollout(env, seed: int, steps: int, action_seed: int = 123):
    """Observations and rewards of ``steps`` steps with seeded random actions."""
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(action_seed)
    observations, rewards = [np.stack([obs[a] for a in env.possible_agents])], []
    for _ in range(steps):
        if not env.agents:
            break
        actions = {a: rng.uniform(-1, 1, 2) for a in env.agents}
        obs, rew, _, _, _ = env.step(actions)
        observations.append(np.stack([obs[a] for a in env.possible_agents]))
        rewards.append([rew[a] for a in env.possible_agents])
    return np.array(observations), np.array(rewards)


@pytest.mark.parametrize("mode", ACTION_MODES)
@pytest.mark.parametrize("scenario", ["paper_concave", "random"])
def test_same_seed_same_episode_bitwise(scenario, mode):
    a = rollout(transport_v1.parallel_env(scenario=scenario, action_mode=mode), seed=7, steps=600)
    b = rollout(transport_v1.parallel_env(scenario=scenario, action_mode=mode), seed=7, steps=600)
    assert len(a[1]) == 600
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    # And the robots did move (so equality is not trivial).
    assert np.abs(a[0][-1] - a[0][0]).max() > 0.1


def test_random_scenario_depends_on_seed_only():
    env = transport_v1.parallel_env(scenario="random")
    env.reset(seed=1)
    first = env.scenario
    env.reset(seed=2)
    assert env.scenario != first
    env.reset(seed=1)
    assert env.scenario == first
    env.reset()  # unseeded reset continues the generator: a new scenario
    assert env.scenario != first


def test_generator_params_shape_every_reset_and_survive_pickling():
    params = RandomScenarioParams(kinds=("L",), max_obstacles=0, arena=(5.0, 4.0))
    env = transport_v1.parallel_env(scenario="random", generator=params)
    assert env.generator_params is params
    for seed in range(3):
        env.reset(seed=seed)
        assert env.scenario.kind == "L" and env.scenario.obstacles == () and env.scenario.arena == (5.0, 4.0)
        assert env.scenario == random_scenario(np.random.default_rng(seed), robot_radius=env.robot.radius,
                                               params=params)
    clone = pickle.loads(pickle.dumps(env))
    assert clone.generator_params == params
    a = rollout(env, seed=4, steps=30)
    b = rollout(clone, seed=4, steps=30)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    # Without the argument the env draws from DEFAULT_RANDOM_PARAMS, as random_scenario does.
    default = transport_v1.parallel_env(scenario="random")
    assert default.generator_params == DEFAULT_RANDOM_PARAMS
    default.reset(seed=0)
    assert default.scenario == random_scenario(np.random.default_rng(0), robot_radius=default.robot.radius)


def test_reset_is_a_fresh_start():
    env = transport_v1.parallel_env(scenario="paper_convex")
    a = rollout(env, seed=0, steps=50)
    b = rollout(env, seed=0, steps=50)  # same env object, reset again
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_pickle_round_trip_in_process():
    env = transport_v1.parallel_env(scenario="random", action_mode="velocity")
    rollout(env, seed=3, steps=20)  # a used env pickles as its constructor arguments
    clone = pickle.loads(pickle.dumps(env))
    assert clone.action_mode == "velocity"
    a = rollout(env, seed=5, steps=200)
    b = rollout(clone, seed=5, steps=200)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_pickle_round_trip_through_subprocess(tmp_path):
    path = tmp_path / "env.pkl"
    script = textwrap.dedent(f"""
        import pickle, numpy as np
        from envs import transport_v1
        from tests.test_env_determinism import rollout
        env = transport_v1.parallel_env(scenario="random", action_mode="torque", max_cycles=500)
        with open({str(path)!r}, "wb") as f:
            pickle.dump(env, f)
        obs, rew = rollout(env, seed=11, steps=150)
        np.savez({str(tmp_path / "child.npz")!r}, obs=obs, rew=rew)
    """)
    subprocess.run([sys.executable, "-c", script], check=True, cwd=str(__import__("pathlib").Path(__file__).parents[1]))
    with open(path, "rb") as f:
        env = pickle.load(f)
    assert env.max_cycles == 500
    obs, rew = rollout(env, seed=11, steps=150)
    child = np.load(tmp_path / "child.npz")
    assert np.array_equal(obs, child["obs"]) and np.array_equal(rew, child["rew"])


