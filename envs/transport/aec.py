"""The AEC form's turn-by-turn action check (``envs.transport_v1.env``).

PettingZoo's ``parallel_to_aec`` stores each agent's action and hands the joint action to the
parallel env on the last agent's turn, so a bad action (NaN, a string, a wrong shape) was
accepted on its own turn and raised later, naming the agent and on every retry, losing the
episode. ``TransportAEC`` checks each action on the turn it is given, with the parallel env's
own per-agent check (``TransportEnv.validate_action``), before anything changes: on error the
selected agent, the stored actions and the world are as they were, and the same agent may act
again.
"""

from __future__ import annotations

import numpy as np
from pettingzoo.utils.conversions import parallel_to_aec_wrapper

from .env import TransportEnv


class TransportAEC(parallel_to_aec_wrapper):
    """``parallel_to_aec`` of a ``TransportEnv`` that validates each action on its own turn.

    ``step(action)`` raises ``ValueError`` naming the selected agent (see
    ``TransportEnv.validate_action``) and changes nothing when a live agent's action is bad. A
    dead agent's ``step(None)`` goes to PettingZoo unchecked, as before.
    """

    def __init__(self, parallel_env: TransportEnv):
        if not isinstance(parallel_env, TransportEnv):
            raise TypeError(f"TransportAEC wraps a TransportEnv, got {type(parallel_env).__name__}")
        super().__init__(parallel_env)

    def step(self, action) -> None:
        agent = self.agent_selection
        if not (self.terminations[agent] or self.truncations[agent]):
            # Stored as a float copy of the checked values (bitwise the same joint action), so
            # that changing the caller's array afterwards cannot make the last turn fail.
            action = np.array(TransportEnv.validate_action(agent, action))
        super().step(action)
