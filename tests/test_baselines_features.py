"""What a policy network reads (``baselines.features``): the ``observe: reference``
hyperparameter makes a ``track`` model read its six reference fields per robot and nothing
else, and ``observe: reference_own_velocity`` those and the robot's own velocity, through
training, saving and evaluation."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import yaml
from gymnasium import spaces

from baselines import train as T
from baselines.features import OWN_VELOCITY, ReferenceFeatures, policy_kwargs
from baselines.policies import LearnedPolicy
from baselines.tracking import REFERENCE_FIELDS
from envs import transport_v1
from envs.transport.observation import ObservationParams, agent_layout
from tests.test_baselines_train import tiny

K = len(REFERENCE_FIELDS)


@pytest.mark.parametrize("rows", [1, 3])
def test_reference_features_are_the_last_six_entries_of_every_row(rows):
    row = 77
    extractor = ReferenceFeatures(spaces.Box(-1, 1, (rows * row,)), rows=rows)
    assert extractor.features_dim == rows * K and not list(extractor.parameters())
    obs = torch.arange(2 * rows * row, dtype=torch.float32).reshape(2, rows * row)
    expected = torch.cat([obs[:, r * row + row - K:(r + 1) * row] for r in range(rows)], dim=1)
    assert torch.equal(extractor(obs), expected)


@pytest.mark.parametrize("rows", [1, 3])
def test_reference_own_velocity_features_are_each_rows_velocity_then_its_six_fields(rows):
    row = 77
    extractor = ReferenceFeatures(spaces.Box(-1, 1, (rows * row,)), rows=rows, own_velocity=True)
    assert extractor.features_dim == rows * (K + 2) and not list(extractor.parameters())
    obs = torch.arange(2 * rows * row, dtype=torch.float32).reshape(2, rows * row)
    expected = torch.cat([torch.cat([obs[:, r * row:r * row + 2], obs[:, r * row + row - K:(r + 1) * row]], dim=1)
                          for r in range(rows)], dim=1)
    assert torch.equal(extractor(obs), expected)


def test_own_velocity_is_where_the_base_observation_holds_it():
    layout = agent_layout(ObservationParams())
    assert layout["own_velocity"] == OWN_VELOCITY and layout.fields[0].name == "own_velocity"
    env = transport_v1.parallel_env(scenario="paper_convex", action_mode="velocity")
    obs, _ = env.reset(seed=0)
    for _ in range(20):
        obs, *_ = env.step({a: np.array([0.5, 0.3], dtype=np.float32) for a in env.agents})
    snap = env.unwrapped.snapshot()
    for i, a in enumerate(env.possible_agents):  # the entries are the robot's own v and omega
        assert obs[a][OWN_VELOCITY] == pytest.approx(snap.robot_velocities[i], abs=1e-6)


def test_reference_features_reject_observations_that_are_not_track_rows():
    with pytest.raises(ValueError, match=r"shape \(230,\) is not 3 rows ending in the 6 reference fields"):
        ReferenceFeatures(spaces.Box(-1, 1, (230,)), rows=3)
    with pytest.raises(ValueError, match="is not 1 rows"):
        ReferenceFeatures(spaces.Box(-1, 1, (6,)), rows=1)  # no base observation before the fields
    with pytest.raises(ValueError, match="observe must be one of all, reference, reference_own_velocity, got 'ref'"):
        policy_kwargs("ref", "shared")
    assert policy_kwargs("all", "central") == {}
    assert policy_kwargs("reference_own_velocity", "central")["features_extractor_kwargs"] == {
        "rows": 3, "own_velocity": True}


def test_observe_is_checked_in_hyperparameter_files(tmp_path):
    path = tmp_path / "h.yml"
    path.write_text(yaml.safe_dump({"transport": {"observe": "reference"}}))
    with pytest.raises(T.ConfigError, match="transport.observe 'reference' is for the track task only"):
        T.load_hyperparams("ppo", "transport", "central", path)
    path.write_text(yaml.safe_dump({"transport": {"observe": "reference_own_velocity"}}))
    with pytest.raises(T.ConfigError, match="transport.observe 'reference_own_velocity' is for the track task only"):
        T.load_hyperparams("ppo", "transport", "shared", path)
    path.write_text(yaml.safe_dump({"track": {"observe": "velocity"}}))
    with pytest.raises(T.ConfigError, match="track.observe must be one of all, reference, reference_own_velocity, "
                                            "got 'velocity'"):
        T.load_hyperparams("ppo", "track", "central", path)
    path.write_text(yaml.safe_dump({"track": {"observe": "reference"}}))
    assert T.load_hyperparams("ppo", "track", "central", path)["observe"] == "reference"


@pytest.mark.parametrize("observe,mode", [("reference", "velocity"), ("reference_own_velocity", "torque")])
@pytest.mark.parametrize("wrapper", ["central", "shared"])
def test_a_reference_model_ignores_the_base_observation_after_saving_and_loading(wrapper, observe, mode, tmp_path):
    """Only the read columns move the action, after a save and a load: each row's six reference
    fields, and with ``reference_own_velocity`` (torque mode) its own v and omega as well."""
    hp = tiny("ppo", "track", wrapper)
    hp["observe"] = observe
    cfg = T.TrainConfig("ppo", "track", "paper_convex", 64, 0, wrapper, mode, hp)
    T.train(cfg, tmp_path / "run", progress_bar=False)
    env = transport_v1.parallel_env(scenario="paper_convex", action_mode=mode)
    policy = LearnedPolicy(tmp_path / "run" / "final_model.zip", env)
    model = policy.model
    assert isinstance(model.policy.features_extractor, ReferenceFeatures)
    assert model.policy.features_extractor.own_velocity == (observe == "reference_own_velocity")
    rows = 3 if wrapper == "central" else 1
    obs = np.random.default_rng(0).uniform(-0.5, 0.5, (4, model.observation_space.shape[0])).astype(np.float32)
    read = np.zeros(obs.shape[1], dtype=bool)
    for r in range(rows):  # the columns the network reads, per row
        read[(r + 1) * 77 - K:(r + 1) * 77] = True
        if observe == "reference_own_velocity":
            read[r * 77 + OWN_VELOCITY.start:r * 77 + OWN_VELOCITY.stop] = True
    other = obs.copy()
    other[:, ~read] = np.random.default_rng(1).uniform(-5, 5, (4, int((~read).sum())))
    act = lambda o: model.predict(o, deterministic=True)[0]
    assert np.array_equal(act(obs), act(other))  # the rest of the observation is not read ...
    for r in range(rows):
        for columns in ([(r + 1) * 77 - K + j for j in range(K)],
                        [r * 77 + j for j in range(OWN_VELOCITY.start, OWN_VELOCITY.stop)]):
            moved = obs.copy()
            moved[:, columns] += 0.3
            if observe == "reference" and columns[0] == r * 77:
                assert np.array_equal(act(obs), act(moved))  # ... nor, without the option, the velocity
            else:
                assert not np.allclose(act(obs), act(moved))  # ... the fields are
