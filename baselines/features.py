"""What a policy network reads of its observation: SB3 features extractors.

``ReferenceFeatures`` (the ``observe: reference`` hyperparameter of ``baselines.train``, for
the ``track`` task): the network reads only each robot's ``tracking.REFERENCE_FIELDS``, the six
numbers the sliding-mode controller it replaces acts on (its reference relative to the robot,
and the reference speeds), and none of the base env's 71 entries.

Why: a clone that reads the whole observation also leans on inputs the SMC does not use (its
own velocity, the object, the other robots: shuffling any of these groups across the
demonstration states raises its label error by 30-55 %), inputs that can drift in closed loop
away from what the demonstrations showed (causal confusion, de Haan et al. 2019). On the ``track`` task
its median episode was 18 mm off the references where the SMC's is 3 mm, and a robot that
collided could lose its reference for good. Fitted on the same demonstrations and reading only
these six fields, the clone's median episode is 9 mm off, and 3.5 mm after PPO fine-tuning
(docs/results.md#the-track-tier).

``observe: reference_own_velocity`` adds each robot's own velocity (the base observation's
``own_velocity`` field: v [m/s], omega [rad/s], its first two entries) to those six fields, for
the ``track`` task in torque mode. There the action is a wheel torque, and the controller it
replaces, the adaptive ISMC (Eqs. 37-44), acts on the robot's velocity error to the kinematic
SMC's set-point; the six reference fields alone do not tell how fast the robot moves.
"""

from __future__ import annotations

import gymnasium
import torch
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor

from .tracking import REFERENCE_FIELDS

OBSERVE = ("all", "reference", "reference_own_velocity")
"""The ``observe`` hyperparameter's values: the whole observation (SB3's default flattening),
``reference`` (``ReferenceFeatures``) or ``reference_own_velocity`` (``ReferenceFeatures`` with
``own_velocity``); both of the latter for the ``track`` task only."""

OWN_VELOCITY = slice(0, 2)
"""Where the base observation row holds the robot's own (v, omega): the ``own_velocity`` field
of ``envs.transport.observation.agent_layout`` (a test checks the two agree)."""


class ReferenceFeatures(BaseFeaturesExtractor):
    """The last ``len(REFERENCE_FIELDS)`` (6) entries of each of ``rows`` equal observation rows,
    concatenated in row order: (..., rows x (D + 6)) -> (..., rows x 6). With ``own_velocity``,
    each row's ``OWN_VELOCITY`` entries (the robot's v, omega) come first: (..., rows x 8). No
    parameters.

    Args:
        observation_space: the model's flat Box, ``rows`` track observation rows end to end.
        rows: 1 for the shared wrapper (one robot's row), 3 for the centralized one.
        own_velocity: also read each robot's own velocity (``observe: reference_own_velocity``).
    """

    def __init__(self, observation_space: gymnasium.spaces.Box, rows: int = 1, own_velocity: bool = False):
        size = int(observation_space.shape[0])
        k = len(REFERENCE_FIELDS)
        if not (isinstance(rows, int) and rows >= 1) or len(observation_space.shape) != 1 or size % rows \
                or size // rows < k + OWN_VELOCITY.stop:
            raise ValueError(f"ReferenceFeatures: an observation of shape {observation_space.shape} is not {rows} "
                             f"rows ending in the {k} reference fields")
        per_row = k + (OWN_VELOCITY.stop - OWN_VELOCITY.start if own_velocity else 0)
        super().__init__(observation_space, features_dim=rows * per_row)
        self.rows, self.row, self.own_velocity = rows, size // rows, bool(own_velocity)

    def forward(self, observations: torch.Tensor) -> torch.Tensor:
        k = len(REFERENCE_FIELDS)
        rows = observations.reshape(*observations.shape[:-1], self.rows, self.row)
        picked = rows[..., -k:]
        if self.own_velocity:
            picked = torch.cat([rows[..., OWN_VELOCITY], picked], dim=-1)
        return picked.reshape(*observations.shape[:-1], self.features_dim)


def policy_kwargs(observe: str, wrapper: str) -> dict:
    """The SB3 ``policy_kwargs`` entries that make the network read ``observe`` of a model on
    ``wrapper``'s observations: none for ``all``, ``ReferenceFeatures`` with the wrapper's rows
    for ``reference``, and with ``own_velocity`` for ``reference_own_velocity``."""
    if observe not in OBSERVE:
        raise ValueError(f"observe must be one of {', '.join(OBSERVE)}, got {observe!r}")
    if observe == "all":
        return {}
    kwargs = {"rows": 3 if wrapper == "central" else 1}
    if observe == "reference_own_velocity":
        kwargs["own_velocity"] = True
    return {"features_extractor_class": ReferenceFeatures, "features_extractor_kwargs": kwargs}
