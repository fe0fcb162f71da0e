"""Stable-Baselines3 baselines for ``transport_v1``: the centralized Gymnasium wrapper, the
parameter-shared VecEnv, the ``track`` task, behaviour cloning, and the training command.

Importing this package registers the Gymnasium ids (without importing torch):

* ``transport/CentralTransport-v0``: ``CentralTransportEnv(task="transport", ...)``;
* ``transport/CentralTrack-v0``: ``CentralTransportEnv(task="track", ...)``.

Both have a ``vector_entry_point``: ``gymnasium.make_vec(id, num_envs=N, ...)`` (Gymnasium's
default vectorization mode for such ids, or ``vectorization_mode="vector_entry_point"``)
builds the batched ``vector.CentralVectorEnv(N, task, ...)``, N worlds stepped together.
"""

from __future__ import annotations

import gymnasium

ENV_IDS = {"transport": "transport/CentralTransport-v0", "track": "transport/CentralTrack-v0"}

for _task, _id in ENV_IDS.items():
    if _id not in gymnasium.registry:
        gymnasium.register(id=_id, entry_point="baselines.centralized:CentralTransportEnv",
                           vector_entry_point="baselines.vector:CentralVectorEnv", kwargs={"task": _task})
