"""The ``track`` task's reward bonus and training options (``TrackingWeights``): early
termination of a lost robot's episode, the patient reference and its withheld bonus, and their
batched form."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from baselines.tasks import make_parallel
from baselines.tracking import TrackingWeights
from baselines.vector import make_vector

STILL = np.zeros(2, np.float32)


def test_weights_are_checked_and_the_bonus_is_a_gaussian_of_the_error():
    for kwargs, message in (({"scale": 0.0}, "scale must be finite and > 0"),
                            ({"bonus": -1.0}, "bonus must be finite and >= 0"),
                            ({"terminate_distance": 0.0}, "terminate_distance must be None or finite and > 0"),
                            ({"reference_hold": math.nan}, "reference_hold must be None or finite and > 0")):
        with pytest.raises(ValueError, match=f"TrackingWeights.{message}"):
            TrackingWeights(**kwargs)
    w = TrackingWeights(position=0.0, heading=0.0, bonus=1.0, scale=0.1)
    assert w.penalized(0.0, 0.0, 0.0) == 1.0
    assert w.penalized(0.0, 0.1, 0.0) == pytest.approx(math.exp(-1.0))
    assert w.penalized(0.5, np.array([0.0, 0.2]), np.zeros(2)) == pytest.approx([1.5, 0.5 + math.exp(-4.0)])
    assert TrackingWeights().penalized(1.0, 0.5, 0.1) == 1.0 - 2.0 * 0.5 - 0.2 * 0.1  # the default: no bonus
    train = TrackingWeights(bonus=1.0, terminate_distance=0.3, reference_hold=0.1)
    assert train.for_evaluation() == TrackingWeights(bonus=1.0)
    assert TrackingWeights(terminate_distance=0.3).lost(np.array([[0.1, 0.2, 0.31], [0.1, 0.2, 0.3]])).tolist() == \
        [True, False]


def test_the_bonus_can_be_withheld_on_the_steps_the_references_wait():
    with pytest.raises(ValueError, match="TrackingWeights.held_bonus must be a bool, got 0"):
        TrackingWeights(held_bonus=0)
    w = TrackingWeights(position=0.0, heading=0.0, bonus=1.0, scale=0.1, reference_hold=0.1, held_bonus=False)
    errors = np.array([[0.0, 0.05, 0.11], [0.0, 0.05, 0.1]])
    assert w.withheld(errors).tolist() == [True, False] and w.withheld(errors[0]) is True
    assert w.penalized(0.5, errors[:, 0], np.zeros(2), w.withheld(errors)).tolist() == [0.5, 1.5]
    assert w.penalized(0.5, 0.0, 0.0, True) == 0.5 and w.penalized(0.5, 0.0, 0.0, False) == 1.5
    paid = dataclasses.replace(w, held_bonus=True)  # the default, and without reference_hold: never withheld
    for other in (paid, dataclasses.replace(w, reference_hold=None)):
        assert other.withheld(errors).tolist() == [False, False] and other.withheld(errors[0]) is False
    assert w.for_evaluation() == TrackingWeights(position=0.0, heading=0.0, bonus=1.0, scale=0.1)


def test_a_waiting_step_pays_every_robot_the_penalties_only():
    common = dict(bonus=1.0, terminate_distance=0.3, reference_hold=0.1)
    envs = [make_parallel("track", scenario="random", tracking=TrackingWeights(**kwargs))
            for kwargs in (dict(common, held_bonus=False), common, dict(common, bonus=0.0))]
    for env in envs:
        env.reset(seed=1)
    waited = paid = 0
    for _ in range(300):
        (_, withheld, _, _, infos), (_, full, *_), (_, penalties, *_) = (
            env.step({a: STILL for a in env.possible_agents}) for env in envs)
        held = max(infos[a]["tracking_error_m"] for a in envs[0].possible_agents) > 0.1
        waited, paid = waited + held, paid + (not held)
        assert withheld == (penalties if held else full)
        assert all(full[a] > penalties[a] for a in full)  # the bonus is on, and paid on every step without the option
    assert waited > 100 and paid > 10  # still robots: on their references at first, then left behind


def test_a_robot_that_loses_its_reference_ends_the_episode_when_asked():
    env = make_parallel("track", scenario="random", tracking=TrackingWeights(terminate_distance=0.3))
    obs, infos = env.reset(seed=1)
    assert infos["robot_0"]["tracking_terminated"] is False
    for step in range(1, 4000):
        obs, rewards, term, trunc, infos = env.step({a: STILL for a in env.possible_agents})
        if term["robot_0"]:
            break
    assert term["robot_0"] and not trunc["robot_0"] and infos["robot_0"]["tracking_terminated"]
    assert not infos["robot_0"]["is_success"]
    assert max(infos[a]["tracking_error_m"] for a in env.possible_agents) > 0.3
    with pytest.raises(RuntimeError, match="lost its reference"):
        env.step({a: STILL for a in env.possible_agents})
    env.reset(seed=2)
    # without the option, the same still robots run on (the evaluation's task)
    plain = make_parallel("track", scenario="random")
    plain.reset(seed=1)
    for _ in range(step + 5):
        _, _, term, _, infos = plain.step({a: STILL for a in plain.possible_agents})
        assert not term["robot_0"] and "tracking_terminated" not in infos["robot_0"]


def test_the_patient_reference_keeps_a_still_robot_within_the_hold():
    env = make_parallel("track", scenario="random", tracking=TrackingWeights(terminate_distance=0.3, reference_hold=0.1))
    env.reset(seed=1)
    worst = 0.0
    for _ in range(300):
        _, _, term, _, infos = env.step({a: STILL for a in env.possible_agents})
        worst = max(worst, *(infos[a]["tracking_error_m"] for a in env.possible_agents))
        assert not term["robot_0"]
    assert 0.1 < worst < 0.3


@pytest.mark.parametrize("weights", [TrackingWeights(bonus=1.0, terminate_distance=0.25),
                                     TrackingWeights(bonus=1.0, terminate_distance=0.12, reference_hold=0.1),
                                     TrackingWeights(bonus=1.0, terminate_distance=0.12, reference_hold=0.1,
                                                     held_bonus=False)])
def test_batched_worlds_end_and_reset_as_single_envs_do(weights):
    n, steps = 3, 260
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (steps, n, 3, 2)).astype(np.float32) * 0.3
    vec = make_vector("track", n, tracking=weights, scenario="random", action_mode="velocity")
    vec.reset(seed=20)
    got, ends = [], 0
    for t in range(steps):
        obs, rewards, term, trunc, infos = vec.step({a: actions[t, :, i] for i, a in enumerate(vec.possible_agents)})
        got.append((obs["robot_1"].copy(), rewards["robot_1"].copy(), term["robot_1"].copy(),
                    infos["final_obs"]["robot_1"].copy(), infos["final_info"]["robot_1"]["tracking_terminated"].copy()))
        ends += int(infos["_final_obs"].sum())
    assert ends >= 2  # the test sees worlds end early and restart
    withheld = 0
    for k in range(n):
        env = make_parallel("track", tracking=weights, scenario="random", action_mode="velocity")
        obs, _ = env.reset(seed=20 + k)
        for t in range(steps):
            obs, rewards, term, trunc, infos = env.step({a: actions[t, k, i] for i, a in enumerate(env.possible_agents)})
            v_obs, v_reward, v_term, v_final, v_lost = (x[k] for x in got[t])
            assert rewards["robot_1"] == v_reward and term["robot_1"] == v_term
            withheld += bool(weights.withheld(np.array([infos[a]["tracking_error_m"] for a in env.possible_agents])))
            if term["robot_1"] or trunc["robot_1"]:  # the vector env's final_info and final_obs
                assert infos["robot_1"]["tracking_terminated"] == v_lost
                assert np.array_equal(obs["robot_1"], v_final)
                obs, _ = env.reset()
            assert np.array_equal(obs["robot_1"], v_obs)
    assert weights.held_bonus or withheld >= ends  # every early end (and more) withheld its bonus


def test_training_envs_get_the_options_and_evaluation_envs_the_reward_only(tmp_path):
    import yaml

    from baselines import train as T

    path = tmp_path / "ppo.yml"
    path.write_text(yaml.safe_dump({"track": {"tracking": {"bonus": 1.0, "terminate_distance": 0.3}}}))
    hp = T.load_hyperparams("ppo", "track", "central", path)
    cfg = T.TrainConfig("ppo", "track", "random", 64, 0, hyperparams=hp)
    for batched in (False, True):
        train_env = T.make_vec_env(cfg, 2 if batched else 1, 0, None, batched=batched)
        eval_env = T.make_vec_env(cfg, 1, 0, None, batched=batched, evaluation=True)
        track = (lambda e: e.venv.vector.parallel) if batched else (lambda e: e.envs[0].env.parallel)
        weights = [track(e).weights for e in (train_env, eval_env)]
        assert weights[0] == TrackingWeights(bonus=1.0, terminate_distance=0.3)
        assert weights[1] == TrackingWeights(bonus=1.0)
    path.write_text(yaml.safe_dump({"transport": {"tracking": {"bonus": 1.0}}}))
    with pytest.raises(T.ConfigError, match="transport.tracking is for the track task only"):
        T.load_hyperparams("ppo", "transport", "central", path)
    path.write_text(yaml.safe_dump({"track": {"tracking": {"bonuss": 1.0}}}))
    with pytest.raises(T.ConfigError, match="track.tracking: .*bonuss"):
        T.load_hyperparams("ppo", "track", "central", path)


def test_the_robot_reward_split_reaches_shared_training_only(tmp_path):
    import yaml

    from baselines import train as T

    path = tmp_path / "ppo.yml"
    path.write_text(yaml.safe_dump({"transport": {"reward_split": "robot"}}))
    hp = T.load_hyperparams("ppo", "transport", "shared", path)
    cfg = T.TrainConfig("ppo", "transport", "push", 64, 0, wrapper="shared", hyperparams=hp)
    assert cfg.env_kwargs()["reward_split"] == "robot"
    venv = T.make_vec_env(cfg, 2, 0, None)
    assert venv.venv.parallel.batch.per_robot
    with pytest.raises(T.ConfigError, match="reward_split 'robot' is for the shared wrapper"):
        T.load_hyperparams("ppo", "transport", "central", path)
    path.write_text(yaml.safe_dump({"transport": {"reward_split": "each"}}))
    with pytest.raises(T.ConfigError, match="reward_split must be one of"):
        T.load_hyperparams("ppo", "transport", "shared", path)
