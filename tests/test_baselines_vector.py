"""The baselines over the batched env (``baselines.vector``): each adapter equals its per-env
reference bit for bit through autoresets (``CentralVectorEnv`` = Gymnasium's SyncVectorEnv of
``CentralTransportEnv`` in same-step mode, ``CentralSB3VecEnv`` = a DummyVecEnv of them,
``SharedSB3VecEnv`` = ``SharedVecEnv``), seeding, ``gymnasium.make_vec``, SB3's VecEnv
conventions and wrappers, bad actions, a PPO run, and ``baselines.train --n-envs``.

``PUSH`` is a scenario in which robot_0 starts against the object with the goal 0.15 m
ahead: under the forward-biased random actions of ``actions`` some worlds reach the goal
(terminated) within a few steps, others run into ``max_cycles`` (truncated), at different
steps, so every run below mixes both kinds of autoreset with worlds that go on.
"""

from __future__ import annotations

import json
import pathlib
import subprocess
import sys

import gymnasium
import numpy as np
import pytest
import torch
import yaml
from gymnasium.vector import AutoresetMode, SyncVectorEnv
from stable_baselines3 import PPO, SAC
from stable_baselines3.common.vec_env import DummyVecEnv, VecCheckNan, VecEnvWrapper, VecMonitor

import baselines
from baselines import train as T
from baselines.centralized import CentralTransportEnv
from baselines.shared import SharedVecEnv
from baselines.vector import CentralSB3VecEnv, CentralVectorEnv, SharedSB3VecEnv, TrackingVectorEnv, make_vector
from tests.conftest import open_scenario

ROOT = pathlib.Path(__file__).resolve().parents[1]
PUSH = open_scenario(robots=[[4.62, 5.1, 0.0], [1.0, 2.5, 0.0], [1.0, 4.0, 0.0]], goal=[5.25, 5.1])
MAX_CYCLES = 20
DIM = {"transport": 71, "track": 77}


def actions(rng, n: int, width: int) -> np.ndarray:
    """Forward-biased random actions (robot_0 pushes the object in ``PUSH``)."""
    return rng.uniform(-0.2, 1.0, (n, width)).astype(np.float32)


def same(a, b, path="") -> None:
    """a and b equal bit for bit, recursively: dict keys, list lengths, Python types of
    scalars, array dtypes, shapes and bytes (object arrays element by element)."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and set(a) == set(b), (path, set(a) ^ set(b))
        for key in a:
            same(a[key], b[key], f"{path}/{key}")
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{path}[{i}]")
    elif isinstance(a, np.ndarray) and a.dtype == object:
        assert isinstance(b, np.ndarray) and b.dtype == object and a.shape == b.shape, path
        for i, (x, y) in enumerate(zip(a, b)):
            assert (x is None) == (y is None), f"{path}[{i}]"
            if x is not None:
                same(x, y, f"{path}[{i}]")
    elif a is None:
        assert b is None, path
    else:
        assert type(a) is type(b) or (isinstance(a, np.ndarray) and isinstance(b, np.ndarray)), (path, type(a), type(b))
        a, b = np.asarray(a), np.asarray(b)
        assert a.dtype == b.dtype and a.shape == b.shape, (path, a.dtype, b.dtype, a.shape, b.shape)
        assert a.tobytes() == b.tobytes(), (path, a, b)


def central_envs(task: str, n: int, scenario=PUSH):
    return [lambda: CentralTransportEnv(task=task, scenario=scenario, max_cycles=MAX_CYCLES) for _ in range(n)]


# ------------------------------------------------------------------ Gymnasium VectorEnv
@pytest.mark.parametrize("task,scenario,steps", [("transport", PUSH, 45), ("transport", "random", 45),
                                                 ("track", PUSH, 45)])
def test_central_vector_env_equals_sync_vector_env_of_central_envs(task, scenario, steps):
    n = 4
    ref = SyncVectorEnv(central_envs(task, n, scenario), autoreset_mode=AutoresetMode.SAME_STEP)
    vec = CentralVectorEnv(n, task, scenario=scenario, max_cycles=MAX_CYCLES)
    assert vec.metadata["autoreset_mode"] is AutoresetMode.SAME_STEP
    assert vec.single_observation_space == ref.single_observation_space
    assert vec.single_observation_space.shape == (3 * DIM[task],)
    assert vec.single_action_space == ref.single_action_space and vec.single_action_space.shape == (6,)
    assert vec.observation_space == ref.observation_space and vec.action_space == ref.action_space
    same(ref.reset(seed=7), vec.reset(seed=7), "reset")
    rng = np.random.default_rng(1)
    kinds = set()
    for t in range(steps):
        a = actions(rng, n, 6)
        expected, got = ref.step(a), vec.step(a)
        same(expected, got, f"step {t}")
        _, _, term, trunc, info = got
        ended = info.get("_final_obs", np.zeros(n, bool))
        assert np.array_equal(ended, term | trunc)
        if term.any():
            kinds.add("terminated")
        if trunc.any():
            kinds.add("truncated")
        if 0 < ended.sum() < n:
            kinds.add("mixed")
    if scenario is PUSH:
        assert kinds == {"terminated", "truncated", "mixed"}  # the run exercised every autoreset case
    else:
        assert kinds == {"truncated"}
    same(ref.reset(), vec.reset(), "unseeded reset")  # each world continues its own generator
    same(ref.reset(seed=[3, None, 5, 9]), vec.reset(seed=[3, None, 5, 9]), "reset with a seed list")
    a = actions(rng, n, 6)
    same(ref.step(a), vec.step(a), "after the seed list")


def test_track_worlds_equal_tracking_parallel_envs_and_carry_the_final_reference():
    """The batched track task per agent: world k is TrackingParallelEnv k (observations with
    the reference, penalized rewards, tracking infos), its final step augmented with the
    ended episode's last snapshot (not the new episode's)."""
    from baselines.tasks import make_parallel

    n = 3
    vec = make_vector("track", n, scenario=PUSH, max_cycles=MAX_CYCLES)
    assert isinstance(vec, TrackingVectorEnv)
    singles = [make_parallel("track", scenario=PUSH, max_cycles=MAX_CYCLES) for _ in range(n)]
    obs, infos = vec.reset(seed=11)
    for k, env in enumerate(singles):
        o, i = env.reset(seed=11 + k)
        for a in env.possible_agents:
            assert obs[a][k].tobytes() == o[a].tobytes() and obs[a].shape == (n, 77)
            assert all(infos[a][key][k] == value for key, value in i[a].items())
    rng = np.random.default_rng(2)
    ended_once = 0
    for t in range(30):
        a = rng.uniform(-0.2, 1.0, (n, 3, 2))
        obs, rew, term, trunc, infos = vec.step(a)
        for k, env in enumerate(singles):
            o, r, te, tr, i = env.step({x: a[k, j] for j, x in enumerate(env.possible_agents)})
            done = te["robot_0"] or tr["robot_0"]
            source_obs = infos["final_obs"] if done else obs
            source_info = infos["final_info"] if done else infos
            for x in env.possible_agents:
                assert source_obs[x][k].tobytes() == o[x].tobytes(), (t, k, x)
                assert rew[x][k] == r[x] and term[x][k] == te[x] and trunc[x][k] == tr[x]
                assert {key: source_info[x][key][k].item() for key in i[x]} == i[x]
            if done:
                ended_once += 1
                o, i = env.reset()
                for x in env.possible_agents:
                    assert obs[x][k].tobytes() == o[x].tobytes()
                    assert infos[x]["phase_index"][k] == i[x]["phase_index"]  # the new episode's planner
    assert ended_once >= 3


# ------------------------------------------------------------------ SB3 adapters
def sb3_pair(kind: str, task: str, n: int, scenario=PUSH):
    kwargs = dict(scenario=scenario, max_cycles=MAX_CYCLES)
    if kind == "central":
        return DummyVecEnv([lambda: CentralTransportEnv(task=task, **kwargs)] * n), CentralSB3VecEnv(n, task, **kwargs)
    return SharedVecEnv(n, task, **kwargs), SharedSB3VecEnv(n, task, **kwargs)


@pytest.mark.parametrize("kind,task", [("central", "transport"), ("central", "track"), ("shared", "transport")])
def test_sb3_adapters_equal_their_per_env_references(kind, task):
    n = 3
    ref, vec = sb3_pair(kind, task, n)
    width = 6 if kind == "central" else 2
    rows = n if kind == "central" else 3 * n
    assert vec.num_envs == ref.num_envs == rows
    assert vec.observation_space == ref.observation_space and vec.action_space == ref.action_space
    assert ref.seed(40) == vec.seed(40)
    same(ref.reset(), vec.reset(), "reset")
    same(ref.reset_infos, vec.reset_infos, "reset_infos")
    rng = np.random.default_rng(3)
    seen = {"terminal": 0, "truncated": 0}
    for t in range(40):
        a = actions(rng, rows, width)
        expected, got = ref.step(a), vec.step(a)
        same(list(expected), list(got), f"step {t}")
        same(ref.reset_infos, vec.reset_infos, f"reset_infos {t}")
        obs, rewards, dones, infos = got
        assert obs.dtype == np.float32 and rewards.dtype == np.float32 and dones.dtype == bool
        for k in np.flatnonzero(dones):
            assert infos[k]["terminal_observation"].shape == vec.observation_space.shape
            seen["truncated" if infos[k]["TimeLimit.truncated"] else "terminal"] += 1
            assert infos[k]["TimeLimit.truncated"] == (not infos[k]["is_success"])
    assert seen["terminal"] > 0 and seen["truncated"] > 0
    same(ref.reset(), vec.reset(), "unseeded reset")  # autoresets and resets continue each world's generator


def test_seeding_is_deterministic_and_seed_g_is_world_g():
    def rollout(seed, n=3):
        env = SharedSB3VecEnv(n, scenario="random", max_cycles=MAX_CYCLES)
        env.seed(seed)
        out = [env.reset()]
        rng = np.random.default_rng(0)
        for _ in range(25):
            out.append(env.step(rng.uniform(-1, 1, (3 * n, 2)).astype(np.float32))[0])
        return np.stack(out)

    first = rollout(5)
    assert np.array_equal(first, rollout(5))
    assert not np.array_equal(first[0], rollout(6)[0])
    # game g is seeded 5 + g: the run seeded 6 has game 0 where the run seeded 5 has game 1
    assert np.array_equal(rollout(6, n=2)[0, :3], first[0, 3:6])
    central = CentralSB3VecEnv(2, scenario="random")
    assert central.seed(9) == [9, 10]
    assert np.array_equal(central.reset()[1], CentralTransportEnv(scenario="random").reset(seed=10)[0])


# ------------------------------------------------------------------ gymnasium.make_vec
def test_make_vec_builds_the_batched_env_without_torch():
    code = ("import sys, gymnasium, numpy as np, baselines\n"
            "from baselines.vector import CentralVectorEnv\n"
            "for task, id_ in baselines.ENV_IDS.items():\n"
            "    for mode in ('vector_entry_point', None):\n"
            "        envs = gymnasium.make_vec(id_, num_envs=3, vectorization_mode=mode, scenario='paper_convex', max_cycles=4)\n"
            "        assert type(envs) is CentralVectorEnv and envs.task == task and envs.num_envs == 3, envs\n"
            "        obs, _ = envs.reset(seed=0)\n"
            "        assert obs.shape == (3, 3 * {'transport': 71, 'track': 77}[task]), obs.shape\n"
            "        for _ in range(4):\n"
            "            obs, r, term, trunc, info = envs.step(envs.action_space.sample())\n"
            "        assert trunc.all() and info['_final_obs'].all() and r.shape == (3,)\n"
            "print(sorted(m for m in ('torch', 'stable_baselines3') if m in sys.modules))\n")
    # the timeout guards against a hang only: alone this takes about 40 s (a fresh process
    # compiles the batched kernel), several times that on a loaded machine
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"
    spec = gymnasium.spec(baselines.ENV_IDS["track"])
    assert spec.vector_entry_point == "baselines.vector:CentralVectorEnv" and spec.kwargs == {"task": "track"}


# ------------------------------------------------------------------ SB3 conventions
def test_sb3_wrappers_attributes_and_rendering():
    n = 2
    env = CentralSB3VecEnv(n, scenario=PUSH, max_cycles=5, render_mode="rgb_array")
    assert env.render_mode == "rgb_array" and env.metadata["render_modes"] == ["human", "rgb_array"]
    checked = VecCheckNan(env, raise_exception=True)
    assert isinstance(checked, VecEnvWrapper) and checked.unwrapped is env
    monitored = VecMonitor(checked, info_keywords=("is_success",))
    monitored.seed(0)
    obs = monitored.reset()
    assert obs.shape == (n, 213) and obs.dtype == np.float32 and env.observation_space.contains(obs[0])
    total = np.zeros(n, dtype=np.float32)
    for t in range(5):
        obs, rewards, dones, infos = monitored.step(np.full((n, 6), -0.5, dtype=np.float32))  # away from the object
        total += rewards
    assert dones.all() and all(not info["is_success"] and info["TimeLimit.truncated"] for info in infos)
    for k, info in enumerate(infos):  # VecMonitor's episode statistics
        assert info["episode"]["l"] == 5 and info["episode"]["r"] == total[k] and total[k] != 0
    assert env.get_attr("max_cycles") == [5, 5] and env.get_attr("render_mode", indices=[1]) == ["rgb_array"]
    snap = env.env_method("snapshot", indices=1)[0]
    assert snap.step == 0 and np.array_equal(snap.robot_poses, env.parallel.world_env(1).snapshot().robot_poses)
    env.set_attr("note", "x", indices=[0])
    assert env.get_attr("note", indices=0) == ["x"] and env.env_is_wrapped(VecMonitor) == [False, False]
    images = env.get_images()
    assert len(images) == n and images[0].ndim == 3 and images[0].dtype == np.uint8
    assert env.render().shape[2] == 3  # tiled by SB3's VecEnv.render
    shared = SharedSB3VecEnv(2, scenario=PUSH)
    assert shared.get_attr("scenario", indices=[2, 3]) == [shared.parallel.world_env(0).scenario,
                                                            shared.parallel.world_env(1).scenario]
    monitored.close()


@pytest.mark.parametrize("kind,task", [("central", "transport"), ("central", "track"), ("shared", "transport"),
                                       ("gym", "track")])
def test_bad_actions_raise_and_leave_every_world_untouched(kind, task):
    n = 2
    if kind == "gym":
        ref = SyncVectorEnv(central_envs(task, n), autoreset_mode=AutoresetMode.SAME_STEP)
        vec = CentralVectorEnv(n, task, scenario=PUSH, max_cycles=MAX_CYCLES)
        same(ref.reset(seed=1), vec.reset(seed=1))
        width, rows = 6, n
    else:
        ref, vec = sb3_pair(kind, task, n)
        ref.seed(1), vec.seed(1)
        same(ref.reset(), vec.reset())
        width, rows = (6, n) if kind == "central" else (2, 3 * n)
    rng = np.random.default_rng(4)
    for _ in range(3):
        a = actions(rng, rows, width)
        same(list(ref.step(a)), list(vec.step(a)))
    before = vec.parallel.state().copy()
    bad = actions(rng, rows, width)
    bad[rows - 1, 1] = np.nan  # only the last world's action is bad
    with pytest.raises(ValueError, match="NaN or inf"):
        vec.step(bad)
    with pytest.raises(ValueError, match="shape"):
        vec.step(actions(rng, rows, width + 1))
    with pytest.raises(ValueError, match="shape"):
        vec.step(actions(rng, rows + 1, width))
    assert np.array_equal(vec.parallel.state(), before)
    for _ in range(3):  # every world, and every planner, is as if the bad calls never happened
        a = actions(rng, rows, width)
        same(list(ref.step(a)), list(vec.step(a)))


# ------------------------------------------------------------------ training
def test_ppo_trains_through_the_batched_env_as_through_a_dummy_vec_env():
    def trained(env):
        env.seed(0)
        model = PPO("MlpPolicy", env, n_steps=64, batch_size=64, n_epochs=1, seed=0, device="cpu",
                    policy_kwargs={"net_arch": [16, 16]})
        model.learn(256)
        return model

    torch.set_num_threads(1)
    ref, vec = sb3_pair("central", "transport", 4)
    a, b = trained(ref), trained(vec)
    assert a.num_timesteps == b.num_timesteps == 256
    pa, pb = a.policy.state_dict(), b.policy.state_dict()
    assert all(torch.equal(pa[k], pb[k]) for k in pa)
    assert not torch.equal(pb["action_net.weight"], PPO("MlpPolicy", CentralSB3VecEnv(1), seed=0, device="cpu",
                                                        policy_kwargs={"net_arch": [16, 16]}).policy.state_dict()["action_net.weight"])


def test_sac_trains_on_the_shared_wrapper_batched_as_unbatched():
    """SAC (off-policy: a replay buffer with one column per VecEnv row) on two games of the
    shared wrapper, one robot per row: the batched adapter and SharedVecEnv give the same replay
    buffer, episode ends and terminal observations included, and the same networks bit for bit."""
    def trained(env):
        env.seed(0)
        model = SAC("MlpPolicy", env, learning_starts=30, batch_size=32, buffer_size=1000, train_freq=1,
                    gradient_steps=2, seed=0, device="cpu", policy_kwargs={"net_arch": [16, 16]})
        model.learn(240)  # 40 game steps: every game ends twice (MAX_CYCLES 20)
        return model

    torch.set_num_threads(1)
    ref, vec = sb3_pair("shared", "transport", 2)
    a, b = trained(ref), trained(vec)
    assert a.num_timesteps == b.num_timesteps == 240 and a.replay_buffer.n_envs == 6
    ra, rb = a.replay_buffer, b.replay_buffer
    assert ra.pos == rb.pos == 40  # game steps stored, one row per robot
    ends = [t for t in range(40) if ra.dones[t].any()]
    assert ends == [19, 39] and ra.dones[ends].all() and ra.timeouts[ends].all()  # max_cycles: truncations
    for field in ("observations", "next_observations", "actions", "rewards", "dones", "timeouts"):
        assert np.array_equal(getattr(ra, field), getattr(rb, field)), field
    pa, pb = a.policy.state_dict(), b.policy.state_dict()
    assert all(torch.equal(pa[k], pb[k]) for k in pa)
    # the stored next observation at an episode's end is its terminal one, not the reset's
    assert not np.array_equal(ra.next_observations[19], ra.observations[20])


def test_make_vec_env_is_batched_for_several_games(tmp_path):
    cfg = T.TrainConfig("ppo", "transport", "paper_convex", 64, 0, "central", "torque", {"n_envs": 4, "model": {}})
    env = T.make_vec_env(cfg, 4, 100, tmp_path / "train")
    assert isinstance(env, VecMonitor) and type(env.venv).__name__ == "CentralSB3VecEnv" and env.num_envs == 4
    assert env.venv._seeds == [100, 101, 102, 103]
    env.close()
    shared = T.make_vec_env(dataclass_replace(cfg, wrapper="shared"), 2, 7, None)
    assert type(shared.venv).__name__ == "SharedSB3VecEnv" and shared.num_envs == 6
    assert shared.venv._seeds == [7, 7, 7, 8, 8, 8]
    single = T.make_vec_env(cfg, 1, 0, None)
    assert isinstance(single, DummyVecEnv)


def dataclass_replace(cfg, **changes):
    import dataclasses

    return dataclasses.replace(cfg, **changes)


def test_train_command_with_n_envs(tmp_path, capsys):
    hp = tmp_path / "hp.yml"
    hp.write_text(yaml.safe_dump({"transport": {"n_envs": 1, "eval_freq": 64, "eval_episodes": 1,
                                                "model": {"n_steps": 16, "batch_size": 64, "n_epochs": 1,
                                                          "policy_kwargs": {"net_arch": [16]}}}}))
    out = tmp_path / "run"
    args = ["--algo", "ppo", "--timesteps", "64", "--hyperparams", str(hp), "--no-progress"]
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert T.main([*args, "--out", str(out), "--n-envs", "4"]) == 0
    # The evaluation env of a batched training is batched too: SB3's EvalCallback sees one type.
    assert not [w for w in caught if "not of the same type" in str(w.message)]
    assert (out / "monitor" / "eval_s0.monitor.csv").is_file()
    capsys.readouterr()
    assert yaml.safe_load((out / "config.yml").read_text())["hyperparams"]["n_envs"] == 4
    assert json.loads((out / "training.json").read_text())["timesteps"] == 64  # one rollout of 16 steps x 4 games
    assert (out / "monitor" / "train_s0.monitor.csv").is_file()
    for value in ("0", "-2", "two", "1.5"):
        assert T.main([*args, "--out", str(tmp_path / f"bad{value}"), "--n-envs", value]) == 2
        err = capsys.readouterr().err
        assert err == f"error: --n-envs must be an integer >= 1, got {value!r}\n"
        assert not (tmp_path / f"bad{value}").exists()
    assert T.main(["--resume", str(out), "--n-envs", "2"]) == 2
    assert "--resume takes no other options (got --n-envs)" in capsys.readouterr().err
