"""The one policy interface shared by the expert and learned policies.

Every policy answers ``predict(observation, state=None, episode_start=None, deterministic=True)``
in the shape Stable-Baselines3's evaluation uses: ``observation`` is the (3, obs_dim) float32
array of the three agents' observations in agent order (``robot_0`` first), and the answer is
``(actions, state)`` with ``actions`` a (3, 2) array in the env's action space ([-1, 1]^2 per
agent). ``episode_start`` (a bool or a (3,) bool array) tells a stateful policy that a new
episode began; ``state`` is passed back unchanged by policies that keep their own.

Besides the expert (``controllers.expert``) and the learned policies, three fixed anchors give a
result table its scale: ``RandomPolicy`` (uniform random actions), ``ForwardPolicy`` (every robot
full forward) and ``ZeroPolicy`` (every action zero).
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


FORWARD_ACTIONS = {"torque": (1.0, 1.0), "velocity": (1.0, 0.0)}
"""Per action mode (the keys are ``envs.transport.env.ACTION_MODES``; a test checks they agree),
one robot's full-forward action: torque mode's (right, left) wheel torques both at +tau_max, or
velocity mode's (v, omega) set-point at +v_max with no turning. Kept here rather than imported so
that this module loads no simulator (``envs.transport.env`` pulls in pymunk)."""


class ForwardPolicy:
    """Every robot full forward on every step, whatever it observes: ``FORWARD_ACTIONS[action_mode]``
    per agent (float32 (n_agents, 2)). An anchor for what blind pushing achieves."""

    def __init__(self, action_mode: str, n_agents: int = 3):
        if action_mode not in FORWARD_ACTIONS:
            raise ValueError(f"ForwardPolicy.action_mode must be one of {', '.join(FORWARD_ACTIONS)}, "
                             f"got {action_mode!r}")
        self.action_mode = action_mode
        self.n_agents = n_agents
        self._actions = np.tile(np.asarray(FORWARD_ACTIONS[action_mode], dtype=np.float32), (n_agents, 1))

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        return self._actions.copy(), state


class ZeroPolicy:
    """All-zero actions (float32 (n_agents, 2)): zero wheel torques in torque mode, a zero (v, omega)
    set-point in velocity mode; robots that start at rest stay (nearly) still. An anchor for what
    doing nothing scores."""

    def __init__(self, n_agents: int = 3):
        self.n_agents = n_agents

    def predict(self, observation, state=None, episode_start=None, deterministic=True):
        return np.zeros((self.n_agents, 2), dtype=np.float32), state
