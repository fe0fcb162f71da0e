"""Decentralized control with parameter sharing: one policy drives every robot.

``SharedVecEnv`` is an SB3 ``VecEnv`` over ``n_games`` copies of a task's ParallelEnv, with one
row per (game, agent): ``num_envs = 3 * n_games``, row ``3 g + i`` being agent i of game g. All
agents have the same spaces and the role is in the observation (the one-hot ``role`` field of
the per-agent layout), so one network serves leader and followers.

Why not SuperSuit: ``supersuit.concat_vec_envs_v1(..., base_class="stable_baselines3")``
(SuperSuit 3.11) has no working ``seed()`` (``AttributeError: 'ConcatVecEnv' object has no
attribute 'seed'``), and SB3 calls ``env.seed(seed)`` when an algorithm is built with a seed;
with ``num_cpus > 1`` it also hits SuperSuit issue 259. This adapter is ~100 lines, seeds every
game from the caller's seed, and follows SB3's VecEnv contract (auto-reset, the
``terminal_observation`` and ``TimeLimit.truncated`` info keys).

Seeding: ``seed(s)`` (or SB3's ``set_random_seed``) makes the next reset of game g use seed
``s + g``; later auto-resets draw no new seed (a ``random`` scenario then continues from the
game's own generator), so a seeded run is reproducible bit for bit.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from .tasks import make_parallel


def game_seeds(seed: int | None, n_games: int, n_agents: int) -> list[int]:
    """The per-row seeds of a parameter-shared VecEnv (rows ``n_agents g + i``): every row of
    game g carries ``seed + g``; a None seed is drawn from numpy's global generator, as SB3's
    ``VecEnv.seed`` does."""
    if seed is None:
        seed = int(np.random.randint(0, 2**31 - 1))
    return [seed + g for g in range(n_games) for _ in range(n_agents)]


class SharedVecEnv(VecEnv):
    """``n_games`` copies of ``make_parallel(task, **kwargs)`` as one SB3 VecEnv (see the module
    docstring). ``make_env`` (no arguments, returns a ParallelEnv) replaces the task factory."""

    def __init__(self, n_games: int = 1, task: str = "transport", make_env: Callable | None = None, **kwargs):
        if isinstance(n_games, bool) or not (isinstance(n_games, int) and n_games >= 1):
            raise ValueError(f"n_games must be an integer >= 1, got {n_games!r}")
        factory = make_env if make_env is not None else (lambda: make_parallel(task, **kwargs))
        self.games = [factory() for _ in range(n_games)]
        self.task = task
        first = self.games[0]
        self.agents = list(first.possible_agents)
        obs0, act0 = first.observation_space(self.agents[0]), first.action_space(self.agents[0])
        if any(first.observation_space(a) != obs0 or first.action_space(a) != act0 for a in self.agents):
            raise ValueError("parameter sharing needs identical observation and action spaces for all agents")
        self.n_agents = len(self.agents)
        super().__init__(n_games * self.n_agents, first.observation_space(self.agents[0]), first.action_space(self.agents[0]))
        self.render_mode = getattr(first, "render_mode", None)
        self._actions: np.ndarray | None = None
        self._obs = np.zeros((self.num_envs, *self.observation_space.shape), dtype=np.float32)

    # ------------------------------------------------------------------ VecEnv
    def _rows(self, g: int) -> slice:
        return slice(g * self.n_agents, (g + 1) * self.n_agents)

    def _put(self, g: int, obs: dict) -> None:
        self._obs[self._rows(g)] = np.stack([obs[a] for a in self.agents])

    def reset(self):
        for g, game in enumerate(self.games):
            seed = self._seeds[g * self.n_agents]
            obs, infos = game.reset(seed=seed, options=self._options[g * self.n_agents] or None)
            self._put(g, obs)
            self.reset_infos[g * self.n_agents:(g + 1) * self.n_agents] = [dict(infos[a]) for a in self.agents]
        self._reset_seeds()
        self._reset_options()
        return self._obs.copy()

    def seed(self, seed: int | None = None):
        """Game g's next reset uses ``seed + g`` (every row of a game carries the same seed)."""
        self._seeds = game_seeds(seed, len(self.games), self.n_agents)
        return self._seeds

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions)

    def step_wait(self):
        if self._actions is None:
            raise RuntimeError("step_wait() without step_async()")
        actions = self._actions.reshape(len(self.games), self.n_agents, -1)
        rewards = np.zeros(self.num_envs, dtype=np.float32)
        dones = np.zeros(self.num_envs, dtype=bool)
        infos: list[dict] = [{} for _ in range(self.num_envs)]
        for g, game in enumerate(self.games):
            obs, rew, terms, truncs, inf = game.step({a: actions[g, i] for i, a in enumerate(self.agents)})
            rows = self._rows(g)
            self._put(g, obs)
            done = any(terms.values()) or any(truncs.values())
            for i, a in enumerate(self.agents):
                k = g * self.n_agents + i
                rewards[k] = rew[a]
                infos[k] = dict(inf[a])
                if done:
                    infos[k]["terminal_observation"] = self._obs[k].copy()
                    infos[k]["TimeLimit.truncated"] = bool(truncs[a] and not terms[a])
            if done:
                dones[rows] = True
                obs, reset_infos = game.reset()
                self._put(g, obs)
                self.reset_infos[rows] = [dict(reset_infos[a]) for a in self.agents]
        self._actions = None
        return self._obs.copy(), rewards, dones, infos

    def close(self) -> None:
        for game in self.games:
            game.close()

    def get_images(self):
        return [game.render() for game in self.games]

    def render(self, mode: str | None = None):
        return self.games[0].render()

    def _game_indices(self, indices) -> list[int]:
        rows = self._get_indices(indices)
        return sorted({r // self.n_agents for r in rows}) if rows else []

    def get_attr(self, attr_name: str, indices=None):
        return [getattr(self.games[r // self.n_agents], attr_name) for r in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value, indices=None) -> None:
        for g in self._game_indices(indices):
            setattr(self.games[g], attr_name, value)

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs):
        return [getattr(self.games[r // self.n_agents], method_name)(*method_args, **method_kwargs)
                for r in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False for _ in self._get_indices(indices)]
