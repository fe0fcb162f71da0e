"""The baselines over the batched env (``transport_v1.vector_env``): many worlds per process,
stepped together, for Gymnasium and Stable-Baselines3.

* ``make_vector(task, num_envs, ...)``: the batched form of ``tasks.make_parallel``: the
  ``TransportVectorEnv`` itself for ``transport``, a ``TrackingVectorEnv`` over it for ``track``.
* ``CentralVectorEnv``: a ``gymnasium.vector.VectorEnv`` of the centralized task (the batched
  ``centralized.CentralTransportEnv``; ``gymnasium.make_vec("transport/CentralTransport-v0",
  num_envs=N)`` builds it).
* ``CentralSB3VecEnv`` and ``SharedSB3VecEnv``: SB3 ``VecEnv`` adapters, the batched forms of
  ``DummyVecEnv([CentralTransportEnv] * n)`` and ``shared.SharedVecEnv(n)``.

Each equals its per-env counterpart bit for bit (observations, rewards, episode ends, infos,
through autoresets) when seeded alike: world k is reset first with ``seed + k`` and later
continues its own generator, as a single env reset with ``seed + k`` and then ``reset()`` does.

Importing this module does not import torch; the SB3 adapters (which need SB3's ``VecEnv``
base class, and so torch) are built on first access of their names.
"""

from __future__ import annotations

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from controllers.expert import ExpertParams
from envs import transport_v1

from .centralized import TRACK_MEAN_KEYS, joint_spaces, team_mean
from .tasks import TASKS
from .tracking import ReferenceGenerator, TrackingWeights, tracking_space

__all__ = ["make_vector", "TrackingVectorEnv", "CentralVectorEnv", "CentralSB3VecEnv", "SharedSB3VecEnv"]


def make_vector(task: str, num_envs: int, *, tracking: TrackingWeights | None = None, **env_kwargs):
    """The batched env of ``task`` (see ``tasks.TASKS``): ``num_envs`` worlds, each built with
    ``env_kwargs`` (the keywords of ``transport_v1.parallel_env``); ``tracking`` (a
    ``TrackingWeights``) for ``track``. Same API as ``TransportVectorEnv``."""
    if task not in TASKS:
        raise ValueError(f"task must be one of {TASKS}, got {task!r}")
    venv = transport_v1.vector_env(num_envs, **env_kwargs)
    if task == "transport":
        if tracking is not None:
            raise TypeError("tracking weights are only for task='track'")
        return venv
    return TrackingVectorEnv(venv, tracking if tracking is not None else TrackingWeights())


class TrackingVectorEnv:
    """The ``track`` task over a ``TransportVectorEnv``: world k is exactly a
    ``tracking.TrackingParallelEnv`` over the single env that world k is.

    Each world has its own ``ReferenceGenerator`` on ``venv.world_env(k)`` (the planner runs per
    world, in Python), and ``ReferenceGenerator.track`` augments each world's observations and
    gives the errors of the ``TrackingWeights.penalized`` reward, as in ``TrackingParallelEnv``.
    The API is ``TransportVectorEnv``'s, with the per-agent observation ``Box(D + 6)``
    (``tracking.REFERENCE_FIELDS`` appended) and the infos ``tracking_error_m`` [m],
    ``heading_error_rad`` [rad] and ``phase_index`` added (in ``final_info`` too).

    Same-step autoreset: the final step of an ended world is augmented with that world's last
    snapshot (``infos["final_snapshot"][k]`` of the vector env, taken before its autoreset).
    Its final observations and infos are in ``final_obs`` and
    ``final_info``, its reward carries the final step's penalty, and its new first observation
    the new episode's reference.
    """

    def __init__(self, venv, weights: TrackingWeights = TrackingWeights(), expert: ExpertParams = ExpertParams()):
        if not isinstance(weights, TrackingWeights):
            raise TypeError(f"weights must be a TrackingWeights, got {type(weights).__name__}")
        self.venv = venv
        self.weights = weights
        self.num_envs = venv.num_envs
        self.possible_agents = list(venv.possible_agents)
        self.render_mode = venv.render_mode
        self.max_cycles = venv.max_cycles
        self.generators = [ReferenceGenerator(venv.world_env(k), weights.expert(expert)) for k in range(self.num_envs)]
        self._space = tracking_space(venv.observation_layout, self.generators[0].bounds)

    # ------------------------------------------------------------------ spaces
    def single_observation_space(self, agent: str):
        """One world's observation space of ``agent``: ``TrackingParallelEnv``'s."""
        return self._space

    def single_action_space(self, agent: str):
        return self.venv.single_action_space(agent)

    def world_env(self, k: int):
        """The single env that is world k (read it, do not step it)."""
        return self.venv.world_env(k)

    # ------------------------------------------------------------------ reset / step
    def _track(self, k: int, snap, observation: np.ndarray, out: np.ndarray, errors: np.ndarray,
               phase: np.ndarray) -> None:
        """World k's step of the planner into row k of ``out`` (N, 3, D + 6), ``errors``
        (2, N, 3) (position [m], heading [rad]) and ``phase`` (N,)."""
        generator = self.generators[k]
        out[k], errors[0, k], errors[1, k] = generator.track(snap, observation)
        phase[k] = generator.phase_index

    def _empty(self):
        n = self.num_envs
        return (np.zeros((n, len(self.possible_agents), self._space.shape[0]), dtype=np.float32),
                np.zeros((2, n, len(self.possible_agents))), np.zeros(n, dtype=np.int64))

    def _add_infos(self, infos: dict, errors: np.ndarray, phase: np.ndarray) -> None:
        for i, a in enumerate(self.possible_agents):
            infos[a].update(tracking_error_m=errors[0, :, i].copy(), heading_error_rad=errors[1, :, i].copy(),
                            phase_index=phase.copy())

    def _split(self, obs: np.ndarray) -> dict:
        return {a: obs[:, i] for i, a in enumerate(self.possible_agents)}

    def reset(self, seed=None, options: dict | None = None):
        """Reset every world (seeds as ``TransportVectorEnv.reset``) and its planner."""
        obs, infos = self.venv.reset(seed=seed, options=options)
        base = np.stack([obs[a] for a in self.possible_agents], axis=1)
        out, errors, phase = self._empty()
        for k, generator in enumerate(self.generators):
            generator.reset()
            self._track(k, self.venv.world_env(k).snapshot(), base[k], out, errors, phase)
        self._add_infos(infos, errors, phase)
        if self.weights.terminate_distance is not None:
            for a in self.possible_agents:
                infos[a]["tracking_terminated"] = np.zeros(self.num_envs, dtype=bool)
        return self._split(out), infos

    def step(self, actions):
        """Step every world (see ``TransportVectorEnv.step``), then every world's planner."""
        obs, rewards, terminations, truncations, infos = self.venv.step(actions)
        agents = self.possible_agents
        base = np.stack([obs[a] for a in agents], axis=1)
        final_base = np.stack([infos["final_obs"][a] for a in agents], axis=1)
        ended = infos["_final_obs"]
        out, errors, phase = self._empty()
        final_out, final_errors, final_phase = self._empty()
        for k in range(self.num_envs):
            if ended[k]:
                self._track(k, infos["final_snapshot"][k], final_base[k], final_out, final_errors, final_phase)
                self.generators[k].reset()
            self._track(k, self.venv.world_env(k).snapshot(), base[k], out, errors, phase)
        step_errors = np.where(ended[None, :, None], final_errors, errors)  # the errors of the step just taken
        withheld = self.weights.withheld(step_errors[0])
        rewards = {a: self.weights.penalized(rewards[a], step_errors[0, :, i], step_errors[1, :, i], withheld)
                   for i, a in enumerate(agents)}
        self._add_infos(infos, errors, phase)
        self._add_infos(infos["final_info"], final_errors, final_phase)
        if self.weights.terminate_distance is not None:
            self._end_lost(~ended & self.weights.lost(errors[0]), infos, terminations, out, errors, phase, final_out)
        infos["final_obs"] = self._split(final_out)
        return self._split(out), rewards, terminations, truncations, infos

    def _end_lost(self, lost: np.ndarray, infos: dict, terminations: dict, out: np.ndarray, errors: np.ndarray,
                  phase: np.ndarray, final_out: np.ndarray) -> None:
        """End the worlds ``lost`` (N,) bool (a robot off its reference by more than
        ``terminate_distance``) as their base env ends an episode: terminated, this step as the
        final one (``final_obs``, ``final_info``, ``final_snapshot``), then reset at once
        (``TransportVectorEnv``'s autoreset: each world's own next scenario) with a fresh planner."""
        for a in self.possible_agents:
            infos[a]["tracking_terminated"] = lost.copy()
            infos["final_info"][a]["tracking_terminated"] = lost.copy()
        worlds = np.flatnonzero(lost).tolist()
        if not worlds:
            return
        for k in worlds:
            infos["final_snapshot"][k] = self.venv.world_env(k).snapshot()
            final_out[k] = out[k]
            for a in self.possible_agents:
                terminations[a][k] = True
                for key, value in infos[a].items():
                    infos["final_info"][a][key][k] = value[k]
        infos["_final_obs"][lost] = True
        infos["_final_info"][lost] = True
        fresh, reset_info = self.venv._reset_worlds(worlds, [None] * len(worlds), None)
        for k in worlds:
            self.generators[k].reset()
            self._track(k, self.venv.world_env(k).snapshot(), fresh[k], out, errors, phase)
            for a in self.possible_agents:
                for key, value in reset_info[a].items():
                    infos[a][key][k] = value[k]
                infos[a]["tracking_terminated"][k] = False
        self._add_infos(infos, errors, phase)

    # ------------------------------------------------------------------ reading
    def state(self) -> np.ndarray:
        return self.venv.state()

    def snapshot(self, k: int):
        return self.venv.snapshot(k)

    def render(self, k: int = 0):
        return self.venv.render(k)

    def render_grid(self, columns: int | None = None, worlds=None):
        return self.venv.render_grid(columns, worlds)

    def close(self) -> None:
        self.venv.close()


class CentralVectorEnv(VectorEnv):
    """``num_envs`` copies of ``centralized.CentralTransportEnv`` as one Gymnasium
    ``VectorEnv``, stepped as a batch (``make_vector``).

    ## Spaces
    ``single_observation_space``: ``Box(3 D)`` float32, the three agents' observations end to end
    (D = 71 for ``transport``, 77 for ``track``); ``single_action_space``: ``Box(-1, 1, (6,))``;
    ``observation_space`` and ``action_space`` are their ``batch_space`` (leading ``num_envs``).

    ## reset(seed=None | int | list, options=None)
    World k is reset with ``seed + k``, ``seed[k]``, or unseeded (``TransportVectorEnv.reset``).
    Returns ``(observations (num_envs, 3 D), infos)``.

    ## step(actions (num_envs, 6))
    Returns observations, rewards ``(num_envs,)`` float64 (the mean of the agents' rewards),
    terminations and truncations ``(num_envs,)`` bool, and infos. Gymnasium's
    ``AutoresetMode.SAME_STEP`` (``metadata["autoreset_mode"]``): an ended world is reset at once
    and its new first observation returned.

    ## Infos
    As ``gymnasium.vector.SyncVectorEnv`` builds them from ``CentralTransportEnv``'s infos:
    ``infos[key]`` a ``(num_envs,)`` array per key of robot_0's info (``is_success``,
    ``reward_*``, ``contacts``, ``collisions``; for ``track`` also the mean ``tracking_error_m``
    [m] and ``heading_error_rad`` [rad] and ``phase_index``) with its mask ``infos["_" + key]``;
    for ended worlds these are the new episode's reset infos. After a step,
    ``infos["final_obs"]`` is an object array (the ended worlds' last joint observations, None
    elsewhere), ``infos["final_info"]`` the last infos (arrays, with their own masks) and
    ``infos["_final_obs"]`` = ``infos["_final_info"]`` the ended worlds.

    ## Arguments
    ``num_envs``, ``task`` (``"transport"`` or ``"track"``), ``tracking`` (``TrackingWeights``,
    track only) and every keyword of ``transport_v1.parallel_env``::

        import gymnasium, baselines
        envs = gymnasium.make_vec("transport/CentralTransport-v0", num_envs=16, scenario="random")
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, num_envs: int = 1, task: str = "transport", tracking: TrackingWeights | None = None,
                 **env_kwargs):
        self.task = task
        self.parallel = make_vector(task, num_envs, tracking=tracking, **env_kwargs)
        self.num_envs = self.parallel.num_envs
        self.agents = tuple(self.parallel.possible_agents)
        self.render_mode = self.parallel.render_mode
        self.single_observation_space, self.single_action_space = joint_spaces(
            self.parallel.single_observation_space(self.agents[0]), len(self.agents))
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)

    def _joint(self, obs: dict) -> np.ndarray:
        return np.concatenate([obs[a] for a in self.agents], axis=-1)

    def _team_info(self, infos: dict) -> dict:
        """robot_0's info arrays (for ``track`` with the agents' means, as
        ``CentralTransportEnv._info``), each with its all-True mask."""
        info = {key: np.array(value) for key, value in infos[self.agents[0]].items()}
        if self.task == "track":
            for key in TRACK_MEAN_KEYS:
                info[key] = team_mean([infos[a][key] for a in self.agents])
        mask = np.ones(self.num_envs, dtype=bool)
        return {**info, **{f"_{key}": mask.copy() for key in info}}

    def reset(self, *, seed=None, options: dict | None = None):
        obs, infos = self.parallel.reset(seed=seed, options=options)
        return self._joint(obs), self._team_info(infos)

    def step(self, actions):
        a = np.asarray(actions, dtype=float)
        if a.shape != self.action_space.shape:
            raise ValueError(f"actions have shape {a.shape}, expected (num_envs, 6) = {self.action_space.shape}")
        obs, rewards, terminations, truncations, infos = self.parallel.step(a.reshape(self.num_envs, len(self.agents), 2))
        first = self.agents[0]
        out = self._team_info(infos)
        ended = infos["_final_obs"].copy()
        if ended.any():
            final_obs = self._joint(infos["final_obs"])
            out["final_obs"] = np.full(self.num_envs, None, dtype=object)
            for k in np.flatnonzero(ended).tolist():
                out["final_obs"][k] = final_obs[k].copy()
            final_info = self._team_info(infos["final_info"])
            for key, value in final_info.items():
                if key.startswith("_"):
                    final_info[key] = ended.copy()
                else:
                    value[~ended] = 0
            out["final_info"] = final_info
            out["_final_obs"], out["_final_info"] = ended, ended.copy()
        return (self._joint(obs), team_mean([rewards[a] for a in self.agents]), terminations[first].copy(),
                truncations[first].copy(), out)

    def render(self):
        """Every world's frame (``render_mode="rgb_array"``), as ``SyncVectorEnv.render``."""
        if self.render_mode is None:
            return None
        return tuple(self.parallel.render(k) for k in range(self.num_envs))

    def close_extras(self, **kwargs) -> None:
        self.parallel.close()


def info_rows(infos: dict, n: int) -> list[dict]:
    """Per-world info dicts of plain Python numbers from Gymnasium-style vector infos (the
    masks ``_key`` and ``final_*`` entries left out)."""
    columns = {key: value.tolist() for key, value in infos.items()
               if not key.startswith("_") and key not in ("final_obs", "final_info")}
    return [{key: column[k] for key, column in columns.items()} for k in range(n)]


def _sb3_adapters() -> dict:
    """Build the SB3 adapter classes (imports SB3, and so torch)."""
    from stable_baselines3.common.vec_env.base_vec_env import VecEnv

    from .shared import game_seeds

    class _BatchedVecEnv(VecEnv):
        """What both adapters share: the worlds of ``self.parallel`` (a ``make_vector`` env)."""

        parallel = None

        def _world_options(self, rows: list[int]):
            options = [self._options[r] for r in rows]
            if any(o != options[0] for o in options):
                raise ValueError("the batched env resets every world with the same options: set_options() "
                                 "with one dict for all, not a list of different ones")
            return options[0] or None

        def step_async(self, actions: np.ndarray) -> None:
            self._actions = actions

        def _pending_actions(self) -> np.ndarray:
            if getattr(self, "_actions", None) is None:
                raise RuntimeError("step_wait() without step_async()")
            actions, self._actions = self._actions, None
            return actions

        def _worlds(self, indices) -> list[int]:
            return [self._world_of(r) for r in self._get_indices(indices)]

        def close(self) -> None:
            self.parallel.close()

        def get_images(self):
            """Every world's frame (``render_mode="rgb_array"``)."""
            return [self.parallel.render(k) for k in range(self.parallel.num_envs)]

        def get_attr(self, attr_name: str, indices=None):
            """The attribute of the single env (``TransportEnv``) that each row's world is."""
            return [getattr(self.parallel.world_env(k), attr_name) for k in self._worlds(indices)]

        def set_attr(self, attr_name: str, value, indices=None) -> None:
            for k in sorted(set(self._worlds(indices))):
                setattr(self.parallel.world_env(k), attr_name, value)

        def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs):
            """A method of each row's world env (for reading: ``snapshot``, ``state``; never step it)."""
            return [getattr(self.parallel.world_env(k), method_name)(*method_args, **method_kwargs)
                    for k in self._worlds(indices)]

        def env_is_wrapped(self, wrapper_class, indices=None):
            return [False for _ in self._get_indices(indices)]

    class CentralSB3VecEnv(_BatchedVecEnv):
        """``n_envs`` centralized worlds as one SB3 ``VecEnv`` (a ``CentralVectorEnv`` inside): the
        batched ``DummyVecEnv([lambda: CentralTransportEnv(task, **kwargs)] * n_envs)``, equal to
        it bit for bit. Row k is world k: joint observation ``(3 D,)``, joint action ``(6,)``.

        SB3's conventions: ``reset()`` returns the observations (and fills ``reset_infos``);
        ``seed(s)`` makes the next reset use ``s + k`` for world k; ``step_wait`` returns
        observations, float32 rewards, dones and a list of info dicts, each with
        ``TimeLimit.truncated`` (truncated and not terminated) and, where the episode ended,
        ``terminal_observation`` (the new episode's observation is returned, its reset infos
        are in ``reset_infos``)."""

        def __init__(self, n_envs: int = 1, task: str = "transport", **kwargs):
            self.vector = CentralVectorEnv(n_envs, task, **kwargs)
            self.parallel = self.vector.parallel
            self.task = task
            super().__init__(self.vector.num_envs, self.vector.single_observation_space,
                             self.vector.single_action_space)

        def _world_of(self, row: int) -> int:
            return row

        def reset(self):
            obs, infos = self.vector.reset(seed=list(self._seeds), options=self._world_options(list(range(self.num_envs))))
            self.reset_infos = info_rows(infos, self.num_envs)
            self._reset_seeds()
            self._reset_options()
            return obs

        def step_wait(self):
            obs, rewards, terminated, truncated, infos = self.vector.step(self._pending_actions())
            rows = info_rows(infos, self.num_envs)
            if "final_obs" in infos:
                final = info_rows(infos["final_info"], self.num_envs)
                for k in np.flatnonzero(infos["_final_obs"]).tolist():
                    self.reset_infos[k] = rows[k]
                    rows[k] = final[k]
                    rows[k]["terminal_observation"] = infos["final_obs"][k]
            for k, row in enumerate(rows):
                row["TimeLimit.truncated"] = bool(truncated[k] and not terminated[k])
            return obs, rewards.astype(np.float32), terminated | truncated, rows

    class SharedSB3VecEnv(_BatchedVecEnv):
        """``n_games`` worlds as one parameter-shared SB3 ``VecEnv``, rows ``3 g + i`` (world g,
        agent i): the batched ``shared.SharedVecEnv(n_games, task, **kwargs)``, equal to it bit
        for bit (same seeds per row via ``seed``, same info keys: ``terminal_observation`` and
        ``TimeLimit.truncated`` on the rows of an ended game)."""

        def __init__(self, n_games: int = 1, task: str = "transport", **kwargs):
            self.parallel = make_vector(task, n_games, **kwargs)
            self.task = task
            self.agents = list(self.parallel.possible_agents)
            self.n_agents = len(self.agents)
            self.n_games = self.parallel.num_envs
            first = self.agents[0]
            super().__init__(self.n_games * self.n_agents, self.parallel.single_observation_space(first),
                             self.parallel.single_action_space(first))

        def _world_of(self, row: int) -> int:
            return row // self.n_agents

        def seed(self, seed: int | None = None):
            """Game g's next reset uses ``seed + g`` (``shared.game_seeds``)."""
            self._seeds = game_seeds(seed, self.n_games, self.n_agents)
            return self._seeds

        def _rows(self, obs: dict) -> np.ndarray:
            return np.stack([obs[a] for a in self.agents], axis=1).reshape(self.num_envs, -1)

        def _info_rows(self, infos: dict) -> list[dict]:
            per_agent = [info_rows(infos[a], self.n_games) for a in self.agents]
            return [per_agent[i][g] for g in range(self.n_games) for i in range(self.n_agents)]

        def reset(self):
            games = range(0, self.num_envs, self.n_agents)
            obs, infos = self.parallel.reset(seed=[self._seeds[r] for r in games],
                                             options=self._world_options(list(games)))
            self.reset_infos = self._info_rows(infos)
            self._reset_seeds()
            self._reset_options()
            return self._rows(obs)

        def step_wait(self):
            actions = np.asarray(self._pending_actions())
            if actions.shape != (self.num_envs, 2):
                raise ValueError(f"actions have shape {actions.shape}, expected (num_envs, 2) = {(self.num_envs, 2)}")
            obs, rew, terms, truncs, infos = self.parallel.step(actions.reshape(self.n_games, self.n_agents, 2))
            rewards = np.stack([rew[a] for a in self.agents], axis=1).reshape(-1).astype(np.float32)
            ended = infos["_final_obs"]
            dones = np.repeat(ended, self.n_agents)
            rows = self._info_rows(infos)
            if ended.any():
                final = self._info_rows(infos["final_info"])
                final_obs = self._rows(infos["final_obs"])
                for g in np.flatnonzero(ended).tolist():
                    for i, a in enumerate(self.agents):
                        r = g * self.n_agents + i
                        self.reset_infos[r] = rows[r]
                        rows[r] = final[r]
                        rows[r]["terminal_observation"] = final_obs[r].copy()
                        rows[r]["TimeLimit.truncated"] = bool(truncs[a][g] and not terms[a][g])
            return self._rows(obs), rewards, dones, rows

    classes = {"CentralSB3VecEnv": CentralSB3VecEnv, "SharedSB3VecEnv": SharedSB3VecEnv}
    for name, cls in classes.items():
        cls.__module__, cls.__qualname__ = __name__, name
    return classes


def __getattr__(name: str):
    """``CentralSB3VecEnv`` and ``SharedSB3VecEnv``, built (importing SB3) on first access."""
    if name in ("CentralSB3VecEnv", "SharedSB3VecEnv"):
        classes = _sb3_adapters()
        globals().update(classes)
        return classes[name]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
