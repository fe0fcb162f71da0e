"""The learning wrappers of ``baselines``: the Gymnasium ids and the centralized env (both
checkers), the parameter-shared VecEnv, and the ``track`` task's reference wrapper."""

from __future__ import annotations

import functools
import math
import pathlib
import subprocess
import sys
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium import spaces
from gymnasium.utils.env_checker import check_env as gymnasium_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

with warnings.catch_warnings():  # pettingzoo.test imports deprecated classic envs
    warnings.simplefilter("ignore", DeprecationWarning)
    from pettingzoo.test import parallel_api_test, parallel_seed_test

import baselines
from baselines.centralized import CentralTransportEnv
from baselines.shared import SharedVecEnv
from baselines.tasks import make_parallel
from baselines.tracking import REFERENCE_FIELDS, TrackingParallelEnv, TrackingWeights
from controllers.expert import PHASES, ExpertPolicy
from envs import transport_v1
from envs.transport.env import ACTION_MODES, REWARD_INFO_KEYS

BASE_DIM = 71  # the per-agent observation of transport_v1 (the TransportEnv docstring's table)
AGENTS = ("robot_0", "robot_1", "robot_2")


def wrap(angle):
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi


# ------------------------------------------------------------------ gymnasium ids, checkers
def test_import_registers_both_ids_without_torch():
    code = ("import sys, gymnasium, baselines\n"
            "for task, id_ in baselines.ENV_IDS.items():\n"
            "    env = gymnasium.make(id_, scenario='paper_convex')\n"
            "    assert env.unwrapped.task == task, (env.unwrapped.task, task)\n"
            "    env.reset(seed=0); env.step(env.action_space.sample())\n"
            "print(sorted(m for m in ('torch', 'stable_baselines3') if m in sys.modules))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60,
                         cwd=pathlib.Path(__file__).resolve().parents[1])
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"  # registering (and making) the envs pulls in no learning stack
    assert baselines.ENV_IDS == {"transport": "transport/CentralTransport-v0", "track": "transport/CentralTrack-v0"}


@pytest.mark.parametrize("env_id,scenario,mode", [
    ("transport/CentralTransport-v0", "random", "torque"),
    ("transport/CentralTransport-v0", "paper_concave", "velocity"),
    ("transport/CentralTrack-v0", "random", "velocity"),
    ("transport/CentralTrack-v0", "paper_convex", "torque"),
])
def test_gymnasium_and_sb3_checkers_pass(env_id, scenario, mode):
    # filterwarnings=error (pyproject.toml): any checker warning fails the test. Gymnasium's
    # checker gets the raw env, as it asks (on the make()'d env its one warning is "We
    # recommend using the raw environment for `check_env` using `env.unwrapped`"); SB3's
    # takes the make()'d env without a warning. With a random scenario the reset-seed checks
    # compare drawn scenarios.
    env = gymnasium.make(env_id, scenario=scenario, action_mode=mode, render_mode="rgb_array")
    gymnasium_check_env(env.unwrapped, skip_render_check=False)
    sb3_check_env(env, warn=True)
    # The make()'d env with Gymnasium's passive checker also steps without a warning.
    obs, info = env.reset(seed=3)
    assert env.observation_space.contains(obs)
    for _ in range(3):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs) and isinstance(reward, float)
    env.close()


@pytest.mark.parametrize("task,dim", [("transport", BASE_DIM), ("track", BASE_DIM + len(REFERENCE_FIELDS))])
def test_central_spaces_tile_the_agent_spaces(task, dim):
    env = CentralTransportEnv(task=task, scenario="paper_convex")
    agent_space = env.parallel.observation_space("robot_0")
    assert agent_space.shape == (dim,)
    assert env.observation_space.shape == (3 * dim,) and env.observation_space.dtype == np.float32
    assert np.array_equal(env.observation_space.low, np.tile(agent_space.low, 3))
    assert np.array_equal(env.observation_space.high, np.tile(agent_space.high, 3))
    assert env.action_space == spaces.Box(-1.0, 1.0, (6,), dtype=np.float32)


@pytest.mark.parametrize("task", ["transport", "track"])
def test_central_env_is_the_parallel_env_with_joint_vectors(task):
    """Same seed and actions: the joint observation is the agents' in order, the action's pairs
    go to robot_0, robot_1, robot_2, the reward is the agents' mean, the info robot_0's."""
    central = CentralTransportEnv(task=task, scenario="random", action_mode="torque")
    parallel = make_parallel(task, scenario="random", action_mode="torque")
    obs_c, info_c = central.reset(seed=11)
    obs_p, infos_p = parallel.reset(seed=11)
    assert np.array_equal(obs_c, np.concatenate([obs_p[a] for a in AGENTS]))

    def expected_info(infos):  # robot_0's, with the team's mean tracking errors for track
        info = dict(infos["robot_0"])
        if task == "track":
            for key in ("tracking_error_m", "heading_error_rad"):
                info[key] = pytest.approx(np.mean([infos[a][key] for a in AGENTS]), abs=1e-12)
        return info

    assert info_c == expected_info(infos_p)
    rng = np.random.default_rng(0)
    for _ in range(25):
        action = rng.uniform(-1, 1, 6).astype(np.float32)
        obs_c, reward, terminated, truncated, info = central.step(action)
        obs_p, rewards, terms, truncs, infos = parallel.step({a: action[2 * i:2 * i + 2] for i, a in enumerate(AGENTS)})
        assert np.array_equal(obs_c, np.concatenate([obs_p[a] for a in AGENTS]))
        assert reward == pytest.approx(np.mean([rewards[a] for a in AGENTS]), abs=1e-12)
        assert (terminated, truncated) == (terms["robot_0"], truncs["robot_0"]) == (False, False)
        assert info == expected_info(infos)
    if task == "track":  # the per-agent penalties differ, so the mean is not robot_0's reward
        assert len({rewards[a] for a in AGENTS}) > 1


def test_central_env_truncates_and_rejects_bad_actions():
    env = CentralTransportEnv(scenario="paper_convex", max_cycles=3)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(2,\)"):
        env.step(np.zeros(2))
    flags = [env.step(np.zeros(6))[2:4] for _ in range(3)]
    assert flags == [(False, False), (False, False), (False, True)]
    with pytest.raises(ValueError, match="task"):
        CentralTransportEnv(task="carry")


# ------------------------------------------------------------------ SharedVecEnv
def test_shared_rows_are_the_agents_of_each_game():
    games = 2
    venv = SharedVecEnv(games, scenario="random", action_mode="velocity")
    refs = [transport_v1.parallel_env(scenario="random", action_mode="velocity") for _ in range(games)]
    assert venv.num_envs == 3 * games
    assert venv.observation_space == refs[0].observation_space("robot_0")
    assert venv.action_space == refs[0].action_space("robot_0")
    venv.seed(40)
    obs = venv.reset()
    ref_obs = [ref.reset(seed=40 + g)[0] for g, ref in enumerate(refs)]  # game g: seed + g
    layout = refs[0].observation_layout
    rng = np.random.default_rng(1)
    for step in range(20):
        assert obs.shape == (3 * games, BASE_DIM) and obs.dtype == np.float32
        for g in range(games):
            for i, a in enumerate(AGENTS):
                assert np.array_equal(obs[3 * g + i], ref_obs[g][a])
                assert np.array_equal(layout.get(obs[3 * g + i], "role"), np.eye(3)[i])  # leader, follower 1, 2
        actions = rng.uniform(-1, 1, (3 * games, 2)).astype(np.float32)
        obs, rewards, dones, infos = venv.step(actions)
        for g, ref in enumerate(refs):
            ref_obs[g], ref_rew, _, _, _ = ref.step({a: actions[3 * g + i] for i, a in enumerate(AGENTS)})
            assert np.array_equal(rewards[3 * g:3 * g + 3], np.float32([ref_rew[a] for a in AGENTS]))
        assert not dones.any()
    assert not np.array_equal(obs[0], obs[3])  # the two games drew different scenarios (seeds 40, 41)


def test_shared_auto_reset_on_truncation_keeps_the_terminal_observation():
    venv = SharedVecEnv(1, scenario="random", max_cycles=4)
    ref = transport_v1.parallel_env(scenario="random", max_cycles=4)
    venv.seed(5)
    first = venv.reset()
    ref.reset(seed=5)
    zeros = np.zeros((3, 2), dtype=np.float32)
    for step in range(1, 5):
        obs, rewards, dones, infos = venv.step(zeros)
        ref_obs, *_ = ref.step({a: zeros[i] for i, a in enumerate(AGENTS)})
        if step < 4:
            assert not dones.any() and all("terminal_observation" not in info for info in infos)
    assert dones.all()
    for i, a in enumerate(AGENTS):
        assert np.array_equal(infos[i]["terminal_observation"], ref_obs[a])
        assert infos[i]["TimeLimit.truncated"] is True
    # The returned rows are the next episode's first observations: the game's own generator
    # draws the next random scenario (no new seed), as a seedless reset of the reference does.
    ref_next, _ = ref.reset()
    assert np.array_equal(obs, np.stack([ref_next[a] for a in AGENTS]))
    assert not np.array_equal(obs, first)
    assert venv.reset_infos[0]["collisions"] == 0


def test_shared_termination_is_not_a_time_limit():
    """The expert drives game 0 to the goal; the done step reports success, not truncation."""
    venv = SharedVecEnv(1, scenario="paper_convex", action_mode="velocity")
    game = venv.games[0]
    expert = ExpertPolicy(game)
    venv.seed(0)
    venv.reset()
    for _ in range(game.max_cycles):
        obs, rewards, dones, infos = venv.step(expert.act(game.unwrapped.snapshot()))
        if dones.any():
            break
    assert dones.all() and len(expert.transport_errors) > 0
    for info in infos:
        assert info["is_success"] is True and info["TimeLimit.truncated"] is False
        assert info["terminal_observation"].shape == (BASE_DIM,)
    layout = game.observation_layout
    assert np.all(layout.get(obs, "time_fraction") == 0.0)  # auto-reset: a new episode's rows


def test_shared_seeding_is_reproducible_over_auto_resets():
    def rollout(seed, steps=60):
        venv = SharedVecEnv(2, scenario="random", max_cycles=25)
        venv.seed(seed)
        rng = np.random.default_rng(123)  # the same actions for every run
        frames = [venv.reset()]
        for _ in range(steps):  # two auto-resets per game on the way
            obs, rewards, dones, _ = venv.step(rng.uniform(-1, 1, (6, 2)).astype(np.float32))
            frames += [obs, rewards, dones]
        return frames

    a, b, c = rollout(9), rollout(9), rollout(10)
    assert sum(f.dtype == bool and f.all() for f in a) == 2  # two episode ends
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not np.array_equal(a[0], c[0])  # another seed draws other scenarios
    assert not all(np.array_equal(x, y) for x, y in zip(a, c))


def test_shared_rejects_agents_with_different_spaces():
    def odd(kind):
        env = transport_v1.parallel_env(scenario="paper_convex")
        own = getattr(env, kind)
        setattr(env, kind, lambda agent: spaces.Box(-1.0, 1.0, (5,), dtype=np.float32) if agent == "robot_2" else own(agent))
        return env

    for kind in ("observation_space", "action_space"):
        with pytest.raises(ValueError, match="identical observation and action spaces"):
            SharedVecEnv(1, make_env=functools.partial(odd, kind))
    for bad in (0, 1.5, True):
        with pytest.raises(ValueError, match="n_games"):
            SharedVecEnv(bad, scenario="paper_convex")


def test_shared_vecenv_attribute_access_is_per_row():
    venv = SharedVecEnv(2, scenario="paper_convex", max_cycles=7)
    assert venv.get_attr("max_cycles") == [7] * 6
    venv.set_attr("max_cycles", 9, indices=[4])  # row 4 is game 1
    assert venv.get_attr("max_cycles") == [7, 7, 7, 9, 9, 9]
    assert venv.env_method("observation_space", "robot_0", indices=[0])[0] == venv.observation_space
    assert venv.env_is_wrapped(gymnasium.Wrapper) == [False] * 6


# ------------------------------------------------------------------ the track task
@pytest.mark.slow
def test_tracking_env_passes_the_pettingzoo_checks():
    parallel_api_test(make_parallel("track", scenario="random"), num_cycles=200)
    parallel_seed_test(functools.partial(make_parallel, "track", scenario="random"))


def test_make_parallel_arguments():
    assert isinstance(make_parallel("track", scenario="paper_convex"), TrackingParallelEnv)
    assert not isinstance(make_parallel("transport", scenario="paper_convex"), TrackingParallelEnv)
    with pytest.raises(ValueError, match="task must be one of"):
        make_parallel("carry")
    with pytest.raises(TypeError, match="only for task='track'"):
        make_parallel("transport", tracking=TrackingWeights())
    with pytest.raises(TypeError, match="TrackingWeights"):
        TrackingParallelEnv(transport_v1.parallel_env(), weights={"position": 1.0})
    for bad in ({"position": -1.0}, {"heading": math.nan}):
        with pytest.raises(ValueError, match="TrackingWeights"):
            TrackingWeights(**bad)


def test_tracking_observation_is_the_base_one_plus_the_reference():
    track = make_parallel("track", scenario="random", action_mode="torque")
    base = transport_v1.parallel_env(scenario="random", action_mode="torque")
    space = track.observation_space("robot_0")
    assert space.shape == (BASE_DIM + 6,) and len(REFERENCE_FIELDS) == 6
    assert np.array_equal(space.low[:BASE_DIM], base.observation_space("robot_0").low)
    assert np.array_equal(space.high[:BASE_DIM], base.observation_space("robot_0").high)
    obs, infos = track.reset(seed=21)
    obs_b, _ = base.reset(seed=21)
    rng = np.random.default_rng(2)
    bounds = space.high[BASE_DIM:]
    for step in range(40):
        snap, rows = track.unwrapped.snapshot(), track.generator.rows
        for i, a in enumerate(AGENTS):
            assert space.contains(obs[a])
            assert np.array_equal(obs[a][:BASE_DIM], obs_b[a])
            ref_x, ref_y, ref_cos, ref_sin, ref_v, ref_omega = obs[a][BASE_DIM:]
            # Independently of the wrapper's code: the reference in the robot frame has the
            # robot-to-reference distance as its norm, and angle = the wrapped heading error.
            dx, dy = rows[i, :2] - snap.robot_poses[i, :2]
            assert math.hypot(ref_x, ref_y) == pytest.approx(math.hypot(dx, dy), abs=1e-5)
            bearing = math.atan2(dy, dx) - snap.robot_poses[i, 2]  # world bearing seen from the robot
            if math.hypot(dx, dy) > 1e-3:
                assert wrap(math.atan2(ref_y, ref_x) - bearing) == pytest.approx(0.0, abs=1e-3)
            assert math.atan2(ref_sin, ref_cos) == pytest.approx(wrap(rows[i, 2] - snap.robot_poses[i, 2]), abs=1e-5)
            assert (ref_v, ref_omega) == pytest.approx(np.clip(rows[i, 3:5], -bounds[4:], bounds[4:]), abs=1e-6)
        actions = {a: rng.uniform(-1, 1, 2).astype(np.float32) for a in AGENTS}
        obs, *_ = track.step(actions)
        obs_b, *_ = base.step(actions)


def test_tracking_reward_is_the_team_reward_minus_the_penalty():
    weights = TrackingWeights(position=3.0, heading=0.5)  # not the defaults: the weights are used
    track = make_parallel("track", tracking=weights, scenario="paper_concave", action_mode="velocity")
    base = transport_v1.parallel_env(scenario="paper_concave", action_mode="velocity")
    track.reset(seed=0)
    base.reset(seed=0)
    rng = np.random.default_rng(3)
    total_penalty = 0.0
    for _ in range(30):
        actions = {a: rng.uniform(-1, 1, 2).astype(np.float32) for a in AGENTS}
        _, rewards, _, _, infos = track.step(actions)
        _, base_rewards, _, _, base_infos = base.step(actions)
        snap, rows = track.unwrapped.snapshot(), track.generator.rows  # the new step's reference
        for i, a in enumerate(AGENTS):
            position = math.hypot(*(rows[i, :2] - snap.robot_poses[i, :2]))
            heading = abs(wrap(rows[i, 2] - snap.robot_poses[i, 2]))
            assert infos[a]["tracking_error_m"] == pytest.approx(position, abs=1e-12)
            assert infos[a]["heading_error_rad"] == pytest.approx(heading, abs=1e-12)
            assert infos[a]["phase_index"] == PHASES.index(track.generator.phase)
            for key in REWARD_INFO_KEYS:
                assert infos[a][key] == base_infos[a][key]
            penalty = 3.0 * position + 0.5 * heading
            assert rewards[a] == pytest.approx(base_rewards[a] - penalty, abs=1e-9)
            total_penalty += penalty
    assert total_penalty > 0.1  # random actions leave the robots off their references


@pytest.mark.slow
@pytest.mark.parametrize("mode", ACTION_MODES)
def test_smc_on_the_references_is_the_expert_and_reaches_the_goal(mode):
    """The paper's controllers on the generator's rows follow the references (the README's peak
    transport error is 36 mm, torque mode) and bring paper_convex home within max_cycles; the
    same references with zero action leave the robots far behind."""
    def run(smc: bool, steps: int):
        env = make_parallel("track", scenario="paper_convex", action_mode=mode)
        _, infos = env.reset(seed=0)
        errors = [[infos[a]["tracking_error_m"] for a in AGENTS]]
        for _ in range(steps):
            if not env.agents:
                break
            action = env.generator.smc_action(env.unwrapped.snapshot()) if smc else np.zeros((3, 2))
            _, _, terms, truncs, infos = env.step({a: action[i] for i, a in enumerate(AGENTS)})
            errors.append([infos[a]["tracking_error_m"] for a in AGENTS])
        return env, np.array(errors), terms, truncs, infos

    env, errors, terms, truncs, infos = run(True, 4000)
    steps = len(errors) - 1
    assert all(terms.values()) and not any(truncs.values()) and infos["robot_0"]["is_success"]
    assert steps < env.unwrapped.max_cycles
    assert infos["robot_0"]["phase_index"] == PHASES.index("transport") == 2 and len(env.generator.transport_errors) > 0
    assert errors.max() < 0.05 and errors.mean() < 0.01
    _, idle, *_ = run(False, steps)
    assert idle.mean() > 0.3 and idle.mean() > 30 * errors.mean()


def test_smc_action_needs_a_reference():
    env = make_parallel("track", scenario="paper_convex")
    env.reset(seed=0)
    env.generator.reset()
    with pytest.raises(RuntimeError, match="before update"):
        env.generator.smc_action(env.unwrapped.snapshot())
