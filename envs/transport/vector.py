"""Many worlds in one process: ``TransportVectorEnv``, the batched form of ``TransportEnv``.

``transport_v1.vector_env(num_envs, **kwargs)`` builds ``num_envs`` worlds from the keyword
arguments of ``transport_v1.parallel_env`` and steps them together: one call of the substep
kernel (``envs.transport.kernel``) advances every world, and the observations, rewards and
episode ends of all worlds are computed as arrays (``envs.transport.batch``). World k is
exactly a single ``parallel_env`` built with the same arguments: the single env is the batch
of one and runs the same code, so world k equals a single env reset with the same seed and
given the same actions, bit for bit, step by step and through its autoresets.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode

from .batch import StepBatch
from .env import REAL_ACTION_KINDS, REWARD_INFO_KEYS, TransportEnv

INFO_KEYS = ("is_success", *REWARD_INFO_KEYS, "contacts", "collisions")
"""The per-agent info keys of a step (the single env's)."""

SEED_LIMIT = 2**63
"""Seeds are non-negative integers below this (``reset(seed=...)``)."""


class TransportVectorEnv:
    """``num_envs`` transport worlds stepped as one batch (VMAS-style), with Gymnasium's
    same-step autoreset.

    ## Construction
    ``transport_v1.vector_env(num_envs, **kwargs)`` with every keyword of
    ``transport_v1.parallel_env`` (scenario, action_mode, max_cycles, robot, physics,
    observation, reward, generator, randomization, render_mode). Every world gets the same
    arguments; with ``scenario="random"`` each draws its own scenarios from its own generator.

    ## Spaces
    ``single_observation_space(agent)`` and ``single_action_space(agent)`` are the single env's
    per-agent spaces (``Box(71,)`` and ``Box(-1, 1, (2,))`` by default);
    ``observation_space(agent)`` and ``action_space(agent)`` the batched ones, with a leading
    ``num_envs`` axis. ``state_space`` is the batched global state's.

    ## reset(seed=None | int | list, options=None)
    World k is reset with ``seed + k`` (Gymnasium's convention for vector envs), with
    ``seeds[k]`` for a list of ``num_envs`` seeds (entries may be None), or unseeded for None
    (each world continues its own generator). Returns ``(observations, infos)``: observations
    ``{agent: (num_envs, obs_dim) float32}``, infos ``{agent: {key: (num_envs,) array}}`` with
    the single env's info keys.

    ## step(actions)
    ``actions``: ``{agent: (num_envs, 2)}`` for every agent (or one ``(num_envs, 3, 2)`` array,
    agents in ``possible_agents`` order), entries in [-1, 1] as in the single env (finite
    values outside are clipped). Returns ``observations``, then ``rewards``,
    ``terminations`` and ``truncations`` as ``{agent: (num_envs,)}`` (float64, bool, bool),
    then ``infos``.

    Same-step autoreset (Gymnasium's ``AutoresetMode.SAME_STEP``): a world whose episode ended
    on this step (terminated or truncated) is reset at once, without a seed (so its next
    episode continues its own generator, as a single env's ``reset()`` would), and the
    observations it returns are its next episode's first ones. Its last observation is in
    ``infos["final_obs"][agent]`` (``(num_envs, obs_dim)``, rows of worlds that did not end
    are zero) and its last infos in ``infos["final_info"][agent][key]``; the mask
    ``infos["_final_obs"]`` (``(num_envs,)`` bool; ``infos["_final_info"]`` a copy of it)
    says which worlds ended; ``infos["final_snapshot"]`` (a list of ``num_envs``) holds each
    ended world's last ``Snapshot`` (None for the others), for wrappers that read the world
    (the ``track`` task's planner). The reward, termination and truncation returned are those of the
    ended episode's last step.

    Bad actions (a missing or unknown agent, a wrong shape, NaN or inf, entries that are not
    real numbers) raise the single env's errors, naming the agent (and the world), before any
    world changes.

    ## Other methods
    ``state()`` ``(num_envs, state_dim)`` float32; ``snapshot(k)`` world k's ``Snapshot``;
    ``render(k=0)`` world k's frame, ``render_grid(columns=None)`` every world's frames tiled
    (``render_mode="rgb_array"``); ``envs[k]``-style access through ``world_env(k)`` (the
    single env that is world k; read it, do not step it).
    """

    metadata = {"name": "transport_v1_vector", "render_modes": ["rgb_array"], "autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(self, num_envs: int, **kwargs):
        if isinstance(num_envs, bool) or not (isinstance(num_envs, (int, np.integer)) and num_envs >= 1):
            raise ValueError(f"num_envs must be an integer >= 1, got {num_envs!r}")
        if kwargs.get("render_mode") == "human":
            raise ValueError("render_mode='human' is not supported for the vector env: use 'rgb_array' "
                             "and render(k) or render_grid()")
        self.num_envs = int(num_envs)
        self.batch = StepBatch(self.num_envs)
        self._envs = [TransportEnv(**kwargs, _batch=(self.batch, k)) for k in range(self.num_envs)]
        first = self._envs[0]
        self.possible_agents = list(first.possible_agents)
        self.agents = list(self.possible_agents)
        self.action_mode = first.action_mode
        self.render_mode = first.render_mode
        self.max_cycles = first.max_cycles
        self.observation_layout = first.observation_layout
        self.state_layout = first.state_layout
        n = self.num_envs
        single_obs = first.observation_space(self.possible_agents[0])
        self._observation_spaces = {a: spaces.Box(np.tile(single_obs.low, (n, 1)), np.tile(single_obs.high, (n, 1)),
                                                  dtype=np.float32) for a in self.possible_agents}
        self._action_spaces = {a: spaces.Box(-1.0, 1.0, (n, 2), dtype=np.float32) for a in self.possible_agents}
        self.state_space = spaces.Box(np.tile(first.state_space.low, (n, 1)), np.tile(first.state_space.high, (n, 1)),
                                      dtype=np.float32)
        self._info_dtypes = {key: bool if key == "is_success" else np.int64 if key in ("contacts", "collisions")
                             else np.float64 for key in INFO_KEYS}
        self._needs_reset = True

    # ------------------------------------------------------------------ spaces
    def single_observation_space(self, agent: str) -> spaces.Box:
        """One world's observation space of ``agent`` (the single env's)."""
        return self._envs[0].observation_space(agent)

    def single_action_space(self, agent: str) -> spaces.Box:
        """One world's action space of ``agent`` (the single env's)."""
        return self._envs[0].action_space(agent)

    def observation_space(self, agent: str) -> spaces.Box:
        """The batched observation space of ``agent``: ``(num_envs, obs_dim)``."""
        return self._observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Box:
        """The batched action space of ``agent``: ``(num_envs, 2)``."""
        return self._action_spaces[agent]

    def world_env(self, k: int) -> TransportEnv:
        """The single env that is world k (for reading: ``snapshot()``, ``scenario``, ...)."""
        return self._envs[self._index(k)]

    # ------------------------------------------------------------------ reset / step
    def _seeds(self, seed) -> list:
        n = self.num_envs
        if seed is None:
            return [None] * n
        if isinstance(seed, (int, np.integer)) and not isinstance(seed, bool):
            if not 0 <= seed <= SEED_LIMIT - n:
                raise ValueError(f"seed must be a non-negative integer with seed + num_envs - 1 < 2**63, got {seed!r}")
            return [int(seed) + k for k in range(n)]
        if isinstance(seed, Sequence) and not isinstance(seed, (str, bytes)):
            if len(seed) != n:
                raise ValueError(f"seed list has {len(seed)} entries, expected num_envs = {n}")
            out = []
            for k, s in enumerate(seed):
                if s is not None and (isinstance(s, bool) or not isinstance(s, (int, np.integer)) or not 0 <= s < SEED_LIMIT):
                    raise ValueError(f"seed[{k}] must be None or a non-negative integer below 2**63, got {s!r}")
                out.append(None if s is None else int(s))
            return out
        raise TypeError(f"seed must be None, an int or a list of num_envs ints, got {type(seed).__name__}")

    def reset(self, seed: int | Sequence | None = None, options: dict | None = None):
        """Reset every world (see the class docstring for the seeds)."""
        seeds = self._seeds(seed)
        obs, infos = self._reset_worlds(range(self.num_envs), seeds, options)
        self._needs_reset = False
        self.agents = list(self.possible_agents)
        return self._split(obs), infos

    def step(self, actions):
        """Advance every world one control step (see the class docstring)."""
        if self._needs_reset:
            raise RuntimeError("step() called before reset(): call env.reset() first")
        command = self._validate(actions)
        obs, rewards, terminated, truncated, info = self.batch.step(command)
        if self.render_mode is not None:
            for env in self._envs:
                env._trail.append(np.vstack([env._poses[:, :2], env._object_pose[:2]]))
        ended = np.flatnonzero(terminated | truncated)
        infos = {a: {key: value.copy() for key, value in info.items()} for a in self.possible_agents}
        infos["_final_obs"] = np.zeros(self.num_envs, dtype=bool)
        infos["final_snapshot"] = [None] * self.num_envs
        infos["final_obs"] = {a: np.zeros_like(obs[:, i]) for i, a in enumerate(self.possible_agents)}
        infos["final_info"] = {a: {key: np.zeros_like(value) for key, value in info.items()} for a in self.possible_agents}
        if ended.size:
            infos["_final_obs"][ended] = True
            for k in ended.tolist():
                infos["final_snapshot"][k] = self._envs[k].snapshot()
            for i, a in enumerate(self.possible_agents):
                infos["final_obs"][a][ended] = obs[ended, i]
                for key, value in info.items():
                    infos["final_info"][a][key][ended] = value[ended]
            # No seed: each world's next episode continues its own generator.
            fresh, reset_info = self._reset_worlds(ended.tolist(), [None] * ended.size, None)
            obs[ended] = fresh[ended]
            for a in self.possible_agents:
                for key, value in reset_info[a].items():
                    infos[a][key][ended] = value[ended]
        infos["_final_info"] = infos["_final_obs"].copy()
        split = self._split(obs)
        per_agent = lambda x: {a: x.copy() if i else x for i, a in enumerate(self.possible_agents)}
        if self.batch.per_robot:
            agent_rewards = {a: self.batch.robot_rewards[:, i].copy() for i, a in enumerate(self.possible_agents)}
        else:
            agent_rewards = per_agent(rewards)
        return split, agent_rewards, per_agent(terminated), per_agent(truncated), infos

    def _reset_worlds(self, worlds, seeds, options) -> tuple[np.ndarray, dict]:
        """Reset the given worlds (each through its single env's ``reset``, which draws its
        scenario and its first observation noise). Returns (num_envs, 3, D) observations and
        {agent: {key: (num_envs,) array}} infos, filled in the reset worlds' rows (zero elsewhere)."""
        obs = np.zeros((self.num_envs, len(self.possible_agents), self.observation_layout.size), dtype=np.float32)
        infos = {a: {key: np.zeros(self.num_envs, dtype=self._info_dtypes[key]) for key in self._info_dtypes}
                 for a in self.possible_agents}
        for k, s in zip(worlds, seeds):
            o, inf = self._envs[k].reset(seed=s, options=options)
            for i, a in enumerate(self.possible_agents):
                obs[k, i] = o[a]
                for key, value in inf[a].items():
                    infos[a][key][k] = value
        return obs, infos

    def _split(self, obs: np.ndarray) -> dict:
        return {a: obs[:, i] for i, a in enumerate(self.possible_agents)}

    def _index(self, k) -> int:
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not -self.num_envs <= k < self.num_envs:
            raise IndexError(f"world index must be an integer in [0, {self.num_envs}), got {k!r}")
        return int(k) % self.num_envs

    def _validate(self, actions) -> np.ndarray:
        """(num_envs, 3, 2) float64 actions clipped to [-1, 1], or the single env's error naming
        the agent and the world."""
        n = self.num_envs
        if isinstance(actions, np.ndarray):
            if actions.dtype.kind not in REAL_ACTION_KINDS:
                raise ValueError(f"actions array has dtype {actions.dtype} (int, float or bool expected)")
            if actions.shape != (n, 3, 2):
                raise ValueError(f"actions array has shape {actions.shape}, expected (num_envs, 3, 2) = {(n, 3, 2)}")
            command = np.array(actions, dtype=float)
        elif isinstance(actions, Mapping):
            for agent in actions:
                if agent not in self.possible_agents:
                    raise KeyError(f"unknown agent {agent!r}; agents are {self.possible_agents}")
            command = np.empty((n, 3, 2))
            for i, agent in enumerate(self.possible_agents):
                if agent not in actions:
                    raise KeyError(f"no action for live agent {agent!r}: every agent must act in every world each step")
                try:
                    a = np.asarray(actions[agent])
                except (TypeError, ValueError) as exc:
                    raise ValueError(f"{agent}: actions are not a numeric array ({exc})") from None
                if a.dtype.kind not in REAL_ACTION_KINDS:
                    raise ValueError(f"{agent}: actions are not a numeric array of real numbers: dtype {a.dtype} "
                                     "(int, float or bool expected; str, bytes and complex are rejected)")
                if a.shape != (n, 2):
                    raise ValueError(f"{agent}: actions have shape {a.shape}, expected (num_envs, 2) = {(n, 2)}")
                command[:, i] = a
        else:
            raise TypeError(f"actions must be a dict agent -> (num_envs, 2) array or a (num_envs, 3, 2) array, "
                            f"got {type(actions).__name__}")
        bad = ~np.isfinite(command)
        if bad.any():
            k, i, _ = np.argwhere(bad)[0]
            raise ValueError(f"{self.possible_agents[i]}: action {command[k, i].tolist()} has NaN or inf entries "
                             f"(world {k})")
        return np.minimum(np.maximum(command, -1.0, out=command), 1.0, out=command)

    # ------------------------------------------------------------------ reading
    def state(self) -> np.ndarray:
        """Every world's global state, (num_envs, state_dim) float32 (the single env's layout)."""
        if self._needs_reset:
            raise RuntimeError("state() called before reset()")
        return self.batch.states()

    def snapshot(self, k: int):
        """World k's ``Snapshot`` (the expert's privileged view)."""
        if self._needs_reset:
            raise RuntimeError("snapshot() called before reset()")
        return self._envs[self._index(k)].snapshot()

    def render(self, k: int = 0):
        """World k's frame (``render_mode="rgb_array"``), or None without a render mode."""
        if self.render_mode is None:
            return None
        return self._envs[self._index(k)].render()

    def render_grid(self, columns: int | None = None, worlds: Sequence[int] | None = None) -> np.ndarray | None:
        """The frames of ``worlds`` (default: all) tiled in a grid of ``columns`` columns (default:
        about square), black where the grid has no world; None without a render mode."""
        if self.render_mode is None:
            return None
        worlds = list(range(self.num_envs)) if worlds is None else [self._index(k) for k in worlds]
        frames = [self.render(k) for k in worlds]
        cols = int(np.ceil(np.sqrt(len(frames)))) if columns is None else int(columns)
        if cols < 1:
            raise ValueError(f"columns must be >= 1, got {columns!r}")
        rows = -(-len(frames) // cols)
        h = max(f.shape[0] for f in frames)
        w = max(f.shape[1] for f in frames)
        grid = np.zeros((rows * h, cols * w, 3), dtype=np.uint8)
        for j, frame in enumerate(frames):
            r, c = divmod(j, cols)
            grid[r * h:r * h + frame.shape[0], c * w:c * w + frame.shape[1]] = frame
        return grid

    def close(self) -> None:
        for env in self._envs:
            env.close()
