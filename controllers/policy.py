"""The one policy interface shared by the expert and learned policies.

Every policy answers ``predict(observation, state=None, episode_start=None, deterministic=True)``
in the shape Stable-Baselines3's evaluation uses: ``observation`` is the (3, obs_dim) float32
array of the three agents' observations in agent order (``robot_0`` first), and the answer is
``(actions, state)`` with ``actions`` a (3, 2) array in the env's action space ([-1, 1]^2 per
agent). ``episode_start`` (a bool or a (3,) bool array) tells a stateful policy that a new
episode began; ``state`` is passed back unchanged by policies that keep their own.
"""

from __future__ import annotations

from typing import Any, Protocol

import numpy as np


class Policy(Protocol):
    """Anything with SB3's ``predict`` signature."""

    def predict(self, observation: np.ndarray, state: Any = None, episode_start: Any = None,
                deterministic: bool = True) -> tuple[np.ndarray, Any]:
        ...


class RandomPolicy:
    """Uniform random actions in [-1, 1]^2 per agent, from a caller-seeded generator."""

    def __init__(self, rng: np.random.Generator, n_agents: int = 3):
        self.rng = rng
        self.n_agents = n_agents

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        return self.rng.uniform(-1.0, 1.0, size=(self.n_agents, 2)).astype(np.float32), state
