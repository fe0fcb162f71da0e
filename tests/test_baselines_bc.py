"""Behaviour cloning (``baselines.bc``): the demonstration dataset, the supervised fit, and a
cloned ``track`` controller that moves the object where a random policy does not.

Action mode: velocity. The expert's velocity set-points (the kinematic SMC's v, omega) are a
smooth function of the observation and clone well (validation MSE falls to about 0.07 of its
initial value on 3 paper_convex episodes, 30 epochs); its torque labels (the adaptive ISMC's
switching term) do not: on the same data the validation MSE only falls to about 0.6 of the
initial value (init seeds 0-2). On the ``transport`` task neither mode's clone reliably moves
the object toward the goal (goal progress over 1500 steps from -0.39 to +0.97 m across seeds
0-3); on ``track`` with the shared wrapper the clone reached the goal for seeds 0-4 (velocity)
and 0-2 (torque). Measured on the project's 2-core VM, 2026-12-12.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import torch

from baselines.bc import (DEMO_KEYS, BCParams, behaviour_clone, collect_demonstrations, discounted_returns,
                          load_demonstrations, save_demonstrations, training_rows)
from baselines.policies import LearnedPolicy
from baselines.tasks import make_parallel
from baselines.train import TrainConfig, load_hyperparams, train
from controllers.expert import ExpertPolicy
from controllers.policy import RandomPolicy
from envs import transport_v1
from experiments import evaluate
from tests.test_baselines_train import built_once  # trains the clone once for all xdist workers

AGENTS = ("robot_0", "robot_1", "robot_2")


def factory(task="transport", scenario="random", mode="torque"):
    return lambda: make_parallel(task, scenario=scenario, action_mode=mode)


# ------------------------------------------------------------------ the dataset
@pytest.mark.parametrize("task,dim", [("transport", 71), ("track", 77)])
def test_collected_dataset_has_the_documented_layout(task, dim):
    data = collect_demonstrations(factory(task), steps=50, seed=100, noise=0.3, max_episode_steps=20)
    assert set(data) == set(DEMO_KEYS)
    n = 60  # whole episodes: three of 20 steps for 50 requested
    assert data["observations"].shape == (n, 3, dim) and data["observations"].dtype == np.float32
    assert data["actions"].shape == (n, 3, 2) and data["actions"].dtype == np.float32
    assert np.all(np.abs(data["actions"]) <= 1.0)
    assert data["rewards"].shape == (n, 3) and data["rewards"].dtype == np.float32
    assert data["episode_starts"].dtype == bool and np.flatnonzero(data["episode_starts"]).tolist() == [0, 20, 40]
    assert data["scenario_seeds"].dtype == np.int64 and data["scenario_seeds"].tolist() == [100] * 20 + [101] * 20 + [102] * 20
    assert data["episode_seeds"].tolist() == [100, 101, 102] and data["episode_seeds"].dtype == np.int64
    assert data["episode_success"].tolist() == [False] * 3  # 20 steps do not reach the goal
    # The labels are the expert's clean actions on the recorded states (the executed ones had
    # noise): episode 1's first label is the expert's action after reset(seed=101).
    env = factory(task)()
    obs, _ = env.reset(seed=101)
    assert np.array_equal(data["observations"][20], np.stack([obs[a] for a in AGENTS]))
    snap = env.unwrapped.snapshot()
    if task == "track":
        clean = env.generator.smc_action(snap)
    else:
        clean = ExpertPolicy(env).act(snap)
    assert np.allclose(data["actions"][20], clean, atol=1e-6)


def test_noise_free_dataset_replays_in_the_env_and_noise_changes_the_states():
    clean = collect_demonstrations(factory(), steps=30, seed=7, max_episode_steps=30)
    noisy = collect_demonstrations(factory(), steps=30, seed=7, noise=0.3, max_episode_steps=30)
    env = factory()()
    obs, _ = env.reset(seed=7)
    for t in range(30):  # the stored actions were executed: replaying them gives the stored rows
        assert np.array_equal(clean["observations"][t], np.stack([obs[a] for a in AGENTS]))
        obs, rewards, *_ = env.step({a: clean["actions"][t, i] for i, a in enumerate(AGENTS)})
        assert np.array_equal(clean["rewards"][t], np.float32([rewards[a] for a in AGENTS]))
    assert np.array_equal(noisy["observations"][0], clean["observations"][0])  # same seed, same start
    assert not np.array_equal(noisy["observations"][5], clean["observations"][5])


def test_collect_rejects_bad_arguments():
    with pytest.raises(ValueError, match="steps"):
        collect_demonstrations(factory(), steps=0, seed=0)
    with pytest.raises(ValueError, match="noise"):
        collect_demonstrations(factory(), steps=5, seed=0, noise=math.inf)


def test_dataset_file_round_trip_and_rejections(tmp_path):
    data = collect_demonstrations(factory(), steps=10, seed=3, max_episode_steps=5)
    path = tmp_path / "demos.npz"
    save_demonstrations(data, path)
    assert [p.name for p in tmp_path.iterdir()] == ["demos.npz"]  # the temporary file was renamed
    back = load_demonstrations(path)
    assert set(back) == set(DEMO_KEYS)
    for key in DEMO_KEYS:
        assert back[key].dtype == data[key].dtype and np.array_equal(back[key], data[key]), key

    partial = {k: v for k, v in data.items() if k != "rewards"}
    np.savez(tmp_path / "partial.npz", **partial)
    with pytest.raises(ValueError, match="missing rewards"):
        load_demonstrations(tmp_path / "partial.npz")
    np.savez(tmp_path / "short.npz", **{**data, "actions": data["actions"][:-1]})
    with pytest.raises(ValueError, match="actions has 9 rows, observations 10"):
        load_demonstrations(tmp_path / "short.npz")
    np.savez(tmp_path / "cut.npz", **{k: (v[1:] if len(v) == 10 else v) for k, v in data.items()})
    with pytest.raises(ValueError, match="first row does not start an episode"):
        load_demonstrations(tmp_path / "cut.npz")


def test_discounted_returns_restart_at_each_episode():
    rewards = np.array([[1.0], [2.0], [3.0], [4.0], [5.0]])
    starts = np.array([True, False, False, True, False])
    # episode 1: 3; 2 + 0.5 * 3 = 3.5; 1 + 0.5 * 3.5 = 2.75. episode 2: 5; 4 + 0.5 * 5 = 6.5.
    assert discounted_returns(rewards, starts, 0.5).ravel().tolist() == [2.75, 3.5, 3.0, 6.5, 5.0]


def test_training_rows_per_wrapper():
    data = collect_demonstrations(factory(), steps=8, seed=1, max_episode_steps=4)
    n = len(data["observations"])
    obs, act, ret, episode = training_rows(data, "central", 0.9)
    assert obs.shape == (n, 3 * 71) and act.shape == (n, 6) and ret.shape == (n,)
    assert np.array_equal(obs[5], data["observations"][5].ravel()) and np.array_equal(act[5], data["actions"][5].ravel())
    assert episode.tolist() == [0] * 4 + [1] * 4
    full = discounted_returns(data["rewards"], data["episode_starts"], 0.9)
    assert np.allclose(ret, full.mean(axis=1))
    obs, act, ret, episode = training_rows(data, "shared", 0.9)
    assert obs.shape == (3 * n, 71) and act.shape == (3 * n, 2)
    assert np.array_equal(obs[3 * 5 + 2], data["observations"][5, 2]) and np.array_equal(ret, full.ravel())
    assert episode.tolist() == [0] * 12 + [1] * 12
    with pytest.raises(ValueError, match="wrapper"):
        training_rows(data, "joint", 0.9)


@pytest.mark.parametrize("bad", [{"epochs": 0}, {"batch_size": 1.5}, {"val_fraction": 1.0}, {"learning_rate": -1e-3},
                                 {"gamma": math.nan}])
def test_bc_params_are_validated(bad):
    with pytest.raises(ValueError, match="BCParams." + next(iter(bad))):
        BCParams(**bad)


# ------------------------------------------------------------------ the fit
def ppo_for(env_factory, seed=0):
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv

    return PPO("MlpPolicy", DummyVecEnv([env_factory]), seed=seed, device="cpu",
               policy_kwargs={"net_arch": [128, 128], "log_std_init": -1.5})


@pytest.mark.slow
def test_behaviour_clone_fits_expert_velocity_commands():
    """Three paper_convex episodes (2 to train, 1 held out), 30 epochs: the clone's validation
    MSE falls well below both its untrained value and the MSE of always answering the mean
    training action; the value head learns the discounted returns."""
    from baselines.centralized import CentralTransportEnv

    torch.set_num_threads(1)
    # Noise 0.1: with 0.2 the velocity-mode expert re-plans on object drift under the round-3
    # physics, and the clone then fits 0.32 of the initial loss instead of 0.06; with 0.1 it
    # needs no re-plan. 1700 steps: two 61 s episodes and most of a third (round 5's expert).
    data = collect_demonstrations(factory(scenario="paper_convex", mode="velocity"), steps=1700, seed=500, noise=0.1)
    episodes = len(data["episode_seeds"])
    assert episodes == 3 and data["episode_success"].all()
    model = ppo_for(lambda: CentralTransportEnv(scenario="paper_convex", action_mode="velocity"))
    obs, act, ret, episode = training_rows(data, "central", 0.99)
    val = episode == episodes - 1  # val_fraction 0.2 of 3 episodes: the last one
    as_t = torch.as_tensor
    with torch.no_grad():
        value_before = float(torch.mean((model.policy.predict_values(as_t(obs)).flatten() - as_t(ret)) ** 2))
    logged = []
    history = behaviour_clone(model.policy, data, "central", BCParams(epochs=30), seed=0,
                              log=lambda *row: logged.append(row))
    assert (history["train_rows"], history["val_rows"]) == (int((~val).sum()), int(val.sum()))
    assert len(history["train_loss"]) == len(history["val_loss"]) == len(logged) == 30
    assert [row[0] for row in logged] == list(range(30))
    constant = float(np.mean((act[val] - act[~val].mean(axis=0)) ** 2))  # the best input-blind answer
    final = history["val_loss"][-1]
    # Measured with init seeds 0-2: final / initial 0.056-0.060 (0.2 leaves a ~3x margin).
    assert final < 0.2 * history["initial_val_loss"] and final < 0.25 * constant
    assert history["train_loss"][-1] < 0.2 * history["train_loss"][0]
    with torch.no_grad():
        mean = model.policy.get_distribution(as_t(obs[val])).distribution.mean.numpy()
        value_after = float(torch.mean((model.policy.predict_values(as_t(obs)).flatten() - as_t(ret)) ** 2))
    assert np.mean((mean - act[val]) ** 2) == pytest.approx(final, rel=1e-5)  # val_loss is the action MSE
    # Returns have variance ~10 here; the fitted head explains > 90 % of it (measured > 99 %).
    assert value_after < 0.1 * float(np.var(ret)) and value_after < 0.1 * value_before


def test_behaviour_clone_rejects_another_tasks_dataset():
    from baselines.centralized import CentralTransportEnv

    data = collect_demonstrations(factory("track"), steps=4, seed=0, max_episode_steps=4)
    model = ppo_for(lambda: CentralTransportEnv(scenario="random"))
    with pytest.raises(ValueError, match="another task"):
        behaviour_clone(model.policy, data, "central")


# ------------------------------------------------------------------ a cloned track controller
HORIZON = 1500  # steps (150 s); the expert needs about 700 on paper_convex


@pytest.fixture(scope="module")
def track_clone(tmp_path_factory):
    """bc on the ``track`` task, shared wrapper, velocity mode: 3000 expert steps (3 noisy
    paper_convex episodes of 127-152 s, 4068 steps) and the built-in BC settings (30 epochs)."""
    hp = load_hyperparams("bc", "track", "shared")
    cfg = TrainConfig("bc", "track", "paper_convex", 3000, 0, "shared", "velocity", hp)
    out = built_once(tmp_path_factory, "baselines-bc-track", lambda folder: train(cfg, folder / "run", progress_bar=False))
    return cfg, out / "run", json.loads((out / "run" / "training.json").read_text())


def goal_progress(env, policy, horizon=HORIZON) -> float:
    """Initial minus final goal distance of the object's centroid [m] after ``horizon`` steps
    (or at the episode's end) from reset(seed=0)."""
    obs, _ = env.reset(seed=0)
    start = env.unwrapped.snapshot()
    episode_start = True
    for _ in range(horizon):
        if not env.agents:
            break
        actions, _ = policy.predict(np.stack([obs[a] for a in AGENTS]), episode_start=episode_start)
        episode_start = False
        obs, *_ = env.step({a: actions[i] for i, a in enumerate(AGENTS)})
    end = env.unwrapped.snapshot()
    return float(np.hypot(*(start.goal - start.object_pose[:2])) - np.hypot(*(end.goal - end.object_pose[:2])))


@pytest.mark.slow
def test_bc_run_records_a_falling_validation_loss(track_clone):
    cfg, out, result = track_clone
    bc = json.loads((out / "bc.json").read_text())
    assert bc["demo_episodes"] == 3 and bc["demo_success_rate"] == 1.0 and bc["demo_steps"] >= 3000
    assert len(bc["val_loss"]) == 30 and bc["train_rows"] + bc["val_rows"] == 3 * bc["demo_steps"]
    assert bc["val_rows"] > 0
    # Measured with seeds 0-4: final / initial 0.007-0.02 (0.1 leaves a 5x margin).
    assert bc["val_loss"][-1] < 0.1 * bc["initial_val_loss"]
    assert result["timesteps"] == bc["demo_steps"] and result["bc"]["final_val_loss"] == bc["val_loss"][-1]
    assert load_demonstrations(out / "demos.npz")["observations"].shape == (bc["demo_steps"], 3, 77)


@pytest.mark.slow
def test_cloned_controller_moves_the_object_and_random_does_not(track_clone):
    _, out, _ = track_clone
    env = transport_v1.parallel_env(scenario="paper_convex", action_mode="velocity")
    env.reset(seed=0)
    start = env.unwrapped.snapshot()
    distance = float(np.hypot(*(start.goal - start.object_pose[:2])))
    cloned = goal_progress(env, LearnedPolicy(out / "final_model.zip", env, algo="bc"))
    randoms = [goal_progress(env, RandomPolicy(np.random.default_rng(s))) for s in range(3)]
    # Random (v, omega) set-points make the robots jitter in place: they never reach the object.
    assert max(randoms) < 0.05
    # The clone (with the planner's references) brings the object most of the way (measured:
    # to the goal, within its tolerance, for seeds 0-4).
    assert cloned > 0.5 * distance and cloned > max(randoms) + 0.5


@pytest.mark.slow
def test_track_model_evaluates_with_tracking_figures(track_clone, tmp_path):
    """experiments.evaluate on a ``track`` model: the planner runs for its references and the
    JSON carries the transport tracking error like the expert's; the action mode must match."""
    _, out, _ = track_clone
    path = tmp_path / "r.json"
    args = ["--policy", "bc", "--model", str(out / "final_model.zip"), "--scenario", "paper_convex", "--episodes", "1",
            "--out", str(path), "--quiet"]
    assert evaluate.main([*args, "--action-mode", "velocity"]) == 0
    res = json.loads(path.read_text())
    assert res["task"] == "track" and res["policy"] == "bc" and res["model"] == str(out / "final_model.zip")
    assert res["mean_tracking_rmse_m"] is not None and 0 < res["mean_tracking_rmse_m"] < 0.1
    episode = res["per_episode"][0]
    assert episode["tracking_rmse_m"] == res["mean_tracking_rmse_m"] and episode["replans"] is not None
    assert episode["max_tracking_error_m"] >= episode["tracking_rmse_m"]


@pytest.mark.slow
def test_a_clone_of_the_reference_fields_alone_tracks_closer(track_clone, tmp_path_factory):
    """Causal confusion (baselines/features.py): fitted on the same demonstrations, a clone
    that reads only the six reference fields (``observe: reference``) tracks its references
    more closely than one that also reads the rest of the observation."""
    cfg, out, _ = track_clone
    hp = {**load_hyperparams("bc", "track", "shared"), "observe": "reference"}
    ref_cfg = TrainConfig("bc", "track", "paper_convex", 3000, 0, "shared", "velocity", hp, demos=str(out / "demos.npz"))
    ref_out = built_once(tmp_path_factory, "baselines-bc-track-reference",
                         lambda folder: train(ref_cfg, folder / "run", progress_bar=False)) / "run"
    env = transport_v1.parallel_env(scenario="paper_convex", action_mode="velocity")
    rmse = {}
    for name, folder in (("all", out), ("reference", ref_out)):
        episode = evaluate.run_episode(env, LearnedPolicy(folder / "final_model.zip", env), seed=0, max_steps=HORIZON)
        rmse[name] = episode["reference_rmse_m"]
    # Measured: 12.8 mm against 24.2 mm (reference RMSE over the episode, seed 0).
    assert rmse["reference"] < 0.75 * rmse["all"], rmse


@pytest.mark.slow
def test_velocity_model_in_torque_mode_is_an_error(track_clone, tmp_path, capsys):
    _, out, _ = track_clone
    code = evaluate.main(["--policy", "bc", "--model", str(out / "final_model.zip"), "--scenario", "paper_convex",
                          "--episodes", "1", "--out", str(tmp_path / "r.json"), "--quiet", "--action-mode", "torque"])
    err = capsys.readouterr().err
    assert code == 2 and not (tmp_path / "r.json").exists()
    assert err.count("\n") == 1 and "trained in velocity mode" in err and "--action-mode velocity" in err
