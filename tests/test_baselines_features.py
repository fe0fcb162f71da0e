"""What a policy network reads (``baselines.features``): the ``observe: reference``
hyperparameter makes a ``track`` model read its six reference fields per robot and nothing
else, through training, saving and evaluation."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import yaml
from gymnasium import spaces

from baselines import train as T
from baselines.features import ReferenceFeatures, policy_kwargs
from baselines.policies import LearnedPolicy
from baselines.tracking import REFERENCE_FIELDS
from envs import transport_v1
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


def test_reference_features_reject_observations_that_are_not_track_rows():
    with pytest.raises(ValueError, match=r"shape \(230,\) is not 3 rows ending in the 6 reference fields"):
        ReferenceFeatures(spaces.Box(-1, 1, (230,)), rows=3)
    with pytest.raises(ValueError, match="is not 1 rows"):
        ReferenceFeatures(spaces.Box(-1, 1, (6,)), rows=1)  # no base observation before the fields
    with pytest.raises(ValueError, match="observe must be one of all, reference, got 'ref'"):
        policy_kwargs("ref", "shared")
    assert policy_kwargs("all", "central") == {}


def test_observe_is_checked_in_hyperparameter_files(tmp_path):
    path = tmp_path / "h.yml"
    path.write_text(yaml.safe_dump({"transport": {"observe": "reference"}}))
    with pytest.raises(T.ConfigError, match="transport.observe 'reference' is for the track task only"):
        T.load_hyperparams("ppo", "transport", "central", path)
    path.write_text(yaml.safe_dump({"track": {"observe": "velocity"}}))
    with pytest.raises(T.ConfigError, match="track.observe must be one of all, reference, got 'velocity'"):
        T.load_hyperparams("ppo", "track", "central", path)
    path.write_text(yaml.safe_dump({"track": {"observe": "reference"}}))
    assert T.load_hyperparams("ppo", "track", "central", path)["observe"] == "reference"


@pytest.mark.parametrize("wrapper", ["central", "shared"])
def test_a_reference_model_ignores_the_base_observation_after_saving_and_loading(wrapper, tmp_path):
    hp = tiny("ppo", "track", wrapper)
    hp["observe"] = "reference"
    cfg = T.TrainConfig("ppo", "track", "paper_convex", 64, 0, wrapper, "velocity", hp)
    T.train(cfg, tmp_path / "run", progress_bar=False)
    env = transport_v1.parallel_env(scenario="paper_convex", action_mode="velocity")
    policy = LearnedPolicy(tmp_path / "run" / "final_model.zip", env)
    model = policy.model
    assert isinstance(model.policy.features_extractor, ReferenceFeatures)
    rows = 3 if wrapper == "central" else 1
    obs = np.random.default_rng(0).uniform(-0.5, 0.5, (4, model.observation_space.shape[0])).astype(np.float32)
    base = np.ones(obs.shape[1], dtype=bool)
    for r in range(rows):  # the columns of every row's base observation
        base[(r + 1) * 77 - K:(r + 1) * 77] = False
    other = obs.copy()
    other[:, base] = np.random.default_rng(1).uniform(-5, 5, (4, int(base.sum())))
    act = lambda o: model.predict(o, deterministic=True)[0]
    assert np.array_equal(act(obs), act(other))  # the base observation is not read ...
    moved = obs.copy()
    moved[:, ~base] += 0.3
    assert not np.allclose(act(obs), act(moved))  # ... the reference fields are
