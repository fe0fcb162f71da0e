"""Centralized control: one Gymnasium env for all three robots (joint observation in, joint
action out), so any single-agent SB3 algorithm (PPO, SAC, TD3) can drive the team."""

from __future__ import annotations

import gymnasium
import numpy as np
from gymnasium import spaces

from .tasks import make_parallel

TRACK_MEAN_KEYS = ("tracking_error_m", "heading_error_rad")
"""The ``track`` infos that the team's info holds as the three robots' means."""


def joint_spaces(agent_space: spaces.Box, n_agents: int) -> tuple[spaces.Box, spaces.Box]:
    """The team's observation Box (``n_agents`` copies of ``agent_space`` end to end) and
    action Box (``Box(-1, 1, (2 n_agents,))``)."""
    observation = spaces.Box(np.tile(agent_space.low, n_agents), np.tile(agent_space.high, n_agents), dtype=np.float32)
    return observation, spaces.Box(-1.0, 1.0, (2 * n_agents,), dtype=np.float32)


def team_mean(values):
    """The mean over the agents of per-agent ``values`` (a list, one entry per agent, of numbers
    or of equal-shape arrays): the team reward and the tracking means. One numpy reduction over
    the last axis, so a single env and a batch of worlds get the same bits."""
    return np.mean(np.stack(values, axis=-1), axis=-1)


class CentralTransportEnv(gymnasium.Env):
    """The team as one agent.

    ## Observation Space
    The three agents' observations concatenated in agent order (``robot_0`` first):
    ``Box(3 * D)`` float32, D = 71 for ``transport`` and 77 for ``track`` (the per-agent layouts
    of ``TransportEnv`` and ``TrackingParallelEnv``).

    ## Action Space
    ``Box(-1, 1, (6,), float32)``: robot_0's two action entries, then robot_1's, then robot_2's
    (torques or (v, omega) set-points per ``action_mode``; see ``TransportEnv``).

    ## Rewards
    The mean of the agents' rewards: the team reward for ``transport`` (every agent gets the
    same), plus the mean tracking penalty for ``track``.

    ## Episode End
    ``terminated`` when the object reaches the goal, ``truncated`` at ``max_cycles``.
    ``info["is_success"]`` as in the base env (SB3's EvalCallback and Monitor read it).

    ## Infos
    robot_0's info (the team's ``is_success``, ``collisions``, ``contacts`` and the reward terms
    ``reward_progress`` ... ``reward_total``, all flat numbers); for ``track``, ``tracking_error_m``
    and ``heading_error_rad`` are the three robots' means, and ``phase_index`` the planner's.

    ## Arguments
    ``task`` (``"transport"`` or ``"track"``), ``tracking`` (``TrackingWeights``, track only),
    and every keyword of ``transport_v1.parallel_env`` (scenario, action_mode, max_cycles,
    render_mode, robot, physics, observation, reward)::

        import gymnasium, baselines
        env = gymnasium.make("transport/CentralTransport-v0", scenario="paper_convex")
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 10}

    def __init__(self, task: str = "transport", **kwargs):
        self.task = task
        self.parallel = make_parallel(task, **kwargs)
        self.agents = tuple(self.parallel.possible_agents)
        self.render_mode = self.parallel.render_mode
        self.observation_space, self.action_space = joint_spaces(self.parallel.observation_space(self.agents[0]),
                                                                 len(self.agents))

    def _joint(self, obs: dict) -> np.ndarray:
        return np.concatenate([obs[a] for a in self.agents])

    def _info(self, infos: dict) -> dict:
        """robot_0's info; for ``track`` with the team's mean tracking errors (at reset too)."""
        info = dict(infos[self.agents[0]])
        if self.task == "track":
            for key in TRACK_MEAN_KEYS:
                info[key] = float(team_mean([infos[x][key] for x in self.agents]))
        return info

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        obs, infos = self.parallel.reset(seed=seed, options=options)
        return self._joint(obs), self._info(infos)

    def step(self, action):
        a = np.asarray(action, dtype=float)
        if a.shape != self.action_space.shape:
            raise ValueError(f"action has shape {a.shape}, expected {self.action_space.shape}")
        a = a.reshape(len(self.agents), 2)
        obs, rewards, terms, truncs, infos = self.parallel.step({name: a[i] for i, name in enumerate(self.agents)})
        first = self.agents[0]
        return (self._joint(obs), float(team_mean([rewards[x] for x in self.agents])), bool(terms[first]),
                bool(truncs[first]), self._info(infos))

    def render(self):
        return self.parallel.render()

    def close(self):
        self.parallel.close()
