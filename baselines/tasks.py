"""The two benchmark tasks as PettingZoo ParallelEnvs (the wrappers in ``centralized`` and
``shared`` build on these).

* ``transport``: the full task from the goal alone (``transport_v1`` as it is).
* ``track``: the learned-controller benchmark (``tracking.TrackingParallelEnv``): the paper's
  planner supplies each robot's reference in its observation, and the reward adds a tracking
  penalty.
"""

from __future__ import annotations

from envs import transport_v1

TASKS = ("transport", "track")


def make_parallel(task: str = "transport", *, tracking=None, **env_kwargs):
    """The ParallelEnv of ``task`` (see ``TASKS``); ``env_kwargs`` go to
    ``transport_v1.parallel_env`` (scenario, action_mode, max_cycles, render_mode, ...), and
    ``tracking`` (a ``TrackingWeights``) to the ``track`` wrapper."""
    if task not in TASKS:
        raise ValueError(f"task must be one of {TASKS}, got {task!r}")
    env = transport_v1.parallel_env(**env_kwargs)
    if task == "transport":
        if tracking is not None:
            raise TypeError("tracking weights are only for task='track'")
        return env
    from .tracking import TrackingParallelEnv, TrackingWeights

    return TrackingParallelEnv(env, tracking if tracking is not None else TrackingWeights())
