"""TorchRL's PettingZooWrapper over transport_v1: spec check, rollouts, batched serial envs.

TorchRL stacks every info entry into a tensor, so these tests fail if an info value is a dict or
a string (``RuntimeError: Could not infer dtype of dict``, issue 16).
"""

from __future__ import annotations

import numpy as np
import pytest
import torch
from torchrl.envs import PettingZooWrapper, SerialEnv
from torchrl.envs.utils import check_env_specs

from envs import transport_v1
from envs.transport.env import REWARD_INFO_KEYS

# TorchRL warns that it was tested with another PettingZoo version (1.24.3); ours is newer.
pytestmark = pytest.mark.filterwarnings("ignore:PettingZoo in TorchRL is tested:UserWarning")

AGENTS = ("robot_0", "robot_1", "robot_2")
GROUP = "robot"  # TorchRL groups agents by the name before the last underscore


def wrapped(**kwargs) -> PettingZooWrapper:
    kwargs.setdefault("scenario", "paper_concave")
    return PettingZooWrapper(transport_v1.parallel_env(**kwargs), use_mask=False, categorical_actions=False)


def test_spec_check_and_rollout_match_the_raw_env():
    env = wrapped(action_mode="velocity", max_cycles=30)
    check_env_specs(env, seed=0)
    assert env.full_action_spec[GROUP, "action"].shape == (3, 2)
    assert env.full_observation_spec[GROUP, "observation"].shape == (3, 71)
    info_keys = set(env.full_observation_spec[GROUP, "info"].keys())
    assert info_keys == {"is_success", "collisions", "contacts", *REWARD_INFO_KEYS}

    env.set_seed(0)
    td = env.rollout(40, break_when_any_done=True)  # max_cycles=30 truncates it
    assert td.batch_size == (30,)
    assert bool(td["next", "truncated"][-1]) and not td["next", "truncated"][:-1].any()
    actions = td[GROUP, "action"].numpy()

    # The same actions in the raw env give the same observations, rewards and reward terms.
    raw = transport_v1.parallel_env(scenario="paper_concave", action_mode="velocity", max_cycles=30)
    obs, _ = raw.reset(seed=0)
    np.testing.assert_array_equal(td[GROUP, "observation"][0].numpy(), np.stack([obs[a] for a in AGENTS]))
    for t in range(30):
        obs, rewards, _, _, infos = raw.step({a: actions[t, i] for i, a in enumerate(AGENTS)})
        nxt = td["next", GROUP]
        np.testing.assert_array_equal(nxt["observation"][t].numpy(), np.stack([obs[a] for a in AGENTS]))
        np.testing.assert_allclose(nxt["reward"][t, :, 0].numpy(), [rewards[a] for a in AGENTS], rtol=1e-6, atol=1e-7)
        for key in REWARD_INFO_KEYS:
            np.testing.assert_allclose(nxt["info", key][t].numpy(), [infos[a][key] for a in AGENTS],
                                       rtol=1e-6, atol=1e-7)
    assert raw.agents == []
    # Random actions cost effort on every step (so the terms are really carried, not zeros).
    assert bool((td["next", GROUP, "info", "reward_effort"] < 0).all())


def test_batched_serial_envs_on_random_scenarios():
    env = SerialEnv(2, lambda: wrapped(scenario="random", max_cycles=10))
    env.set_seed(0)
    td = env.rollout(5)
    assert td.batch_size == (2, 5)
    obs = td[GROUP, "observation"]
    assert obs.shape == (2, 5, 3, 71)
    # The two workers drew different random scenarios (distinct seeds), so their first
    # observations differ.
    assert not torch.equal(obs[0, 0], obs[1, 0])
    env.close()
