"""transport_v1: three differential-drive robots transport a convex or concave object.

The versioned face of the environment (see ``envs.transport.env.TransportEnv`` for the full
contract)::

    from envs import transport_v1
    from envs.transport.generator import RandomScenarioParams
    env = transport_v1.parallel_env(scenario="paper_concave", action_mode="torque")
    aec = transport_v1.env(scenario="random")
    batch = transport_v1.vector_env(256, scenario="random")  # 256 worlds, stepped together
    few = transport_v1.parallel_env(scenario="random", generator=RandomScenarioParams(max_obstacles=1))
"""

from __future__ import annotations

from pettingzoo.utils import wrappers

from .transport.aec import TransportAEC
from .transport.env import TransportEnv
from .transport.vector import TransportVectorEnv

__all__ = ["env", "parallel_env", "raw_env", "vector_env", "TransportEnv", "TransportVectorEnv"]


def raw_env(**kwargs) -> TransportEnv:
    """The unwrapped parallel env (``TransportEnv``)."""
    return TransportEnv(**kwargs)


def parallel_env(**kwargs) -> TransportEnv:
    """The PettingZoo ParallelEnv (the native form of this environment)."""
    return raw_env(**kwargs)


def env(**kwargs):
    """The AEC form: ``parallel_to_aec`` of the parallel env (``TransportAEC``, which checks
    each action on its own turn: a bad one raises naming the agent and changes nothing), with
    PettingZoo's order-enforcing wrapper (errors on step before reset, etc.)."""
    return wrappers.OrderEnforcingWrapper(TransportAEC(raw_env(**kwargs)))


def vector_env(num_envs: int, **kwargs) -> TransportVectorEnv:
    """``num_envs`` worlds in one process, stepped together (``TransportVectorEnv``), each built
    with ``kwargs`` (the keywords of ``parallel_env``); world k equals a single ``parallel_env``
    reset with seed + k, bit for bit."""
    return TransportVectorEnv(num_envs, **kwargs)
