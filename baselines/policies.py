"""Trained SB3 models behind the one policy interface (``controllers.policy.Policy``), so that
``experiments.evaluate`` scores them with the same loop, seeds and metrics as the expert.

A model written by ``baselines.train`` has a ``config.yml`` beside it (``config_beside``) that
says its algorithm, task, wrapper and action mode. Any other SB3 zip (``PPO(...).save(...)``)
of one of ``SB3_ALGOS`` is loaded too: its algorithm from the zip's own metadata
(``zip_algo``) or as the caller names it, and its task, wrapper and action mode as the caller
says (``ModelSpec``; defaults transport, central, torque), checked against the model's
observation and action spaces.

Observation normalization: a model trained with ``normalize`` on (its config.yml) acts on
observations normalized by the SB3 ``VecNormalize`` statistics saved beside its zip ``X.zip``,
``X_vecnormalize.pkl`` (``baselines.train.vecnormalize_path``; a missing file is a
``ConfigError`` naming it). A zip with no config.yml but such a file beside it (an SB3
``VecNormalize.save`` under that name) is normalized by it too; with a config.yml that says
``normalize`` is off, a file beside the zip is ignored."""

from __future__ import annotations

import dataclasses
import json
import pathlib
import pickle
import zipfile

import numpy as np

from envs.transport.env import ACTION_MODES

from .tasks import TASKS
from .train import (ALGOS, SB3_ALGOS, WRAPPERS, ConfigError, TrainConfig, normalize_kwargs, read_config, sb3_class,
                    vecnormalize_path)

LOADABLE_ALGOS = tuple(dict.fromkeys(ALGOS + SB3_ALGOS))
"""Every algorithm name a model may be loaded as: the trained ones and SB3's."""


def config_beside(model_path: pathlib.Path) -> TrainConfig | None:
    """The ``TrainConfig`` of a model saved by ``baselines.train``: ``config.yml`` next to it, or
    one folder up (for ``checkpoints/``); None where neither folder has one."""
    model_path = pathlib.Path(model_path)
    for folder in (model_path.parent, model_path.parent.parent):
        if (folder / "config.yml").is_file():
            return read_config(folder)
    return None


def load_normalization(model_path: pathlib.Path, required: bool):
    """The SB3 ``VecNormalize`` saved beside ``model_path`` (``vecnormalize_path``), unpickled
    as ``VecNormalize.load`` does but with no VecEnv under it (only its ``normalize_obs`` is
    used); None where the file is absent and not ``required``, else ``ConfigError`` naming it."""
    path = vecnormalize_path(model_path)
    if not path.is_file():
        if required:
            raise ConfigError(f"{model_path} was trained with normalize on (its config.yml) but its VecNormalize "
                              f"statistics {str(path)!r} are missing")
        return None
    from stable_baselines3.common.vec_env import VecNormalize

    try:
        with open(path, "rb") as fh:
            stats = pickle.load(fh)
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError) as exc:
        raise ConfigError(f"{str(path)!r} is not a readable VecNormalize file ({exc})") from None
    if not isinstance(stats, VecNormalize):
        raise ConfigError(f"{str(path)!r} holds a {type(stats).__name__}, not an SB3 VecNormalize")
    return stats


def zip_algo(model_path: pathlib.Path) -> str:
    """The ``SB3_ALGOS`` name of the SB3 zip at ``model_path``, from its ``data`` metadata: the
    policy class's module tells SAC and TD3/DDPG from the actor-critic ones; PPO's clipping
    (``clip_range``) tells it from A2C, and DDPG is a TD3 with ``policy_delay`` 1 and no target
    noise clip. ``ConfigError`` when the file is not an SB3 zip or the algorithm is none of these."""
    try:
        with zipfile.ZipFile(model_path) as archive:
            data = json.loads(archive.read("data"))
        module = data["policy_class"]["__module__"]
    except (OSError, KeyError, TypeError, ValueError, zipfile.BadZipFile):
        raise ConfigError(f"{str(model_path)!r} is not a Stable-Baselines3 model zip (no readable 'data' "
                          "with a policy_class)") from None
    if module == "stable_baselines3.sac.policies":
        return "sac"
    if module == "stable_baselines3.td3.policies":
        return "ddpg" if data.get("policy_delay") == 1 and data.get("target_noise_clip") == 0.0 else "td3"
    if module == "stable_baselines3.common.policies":
        return "ppo" if "clip_range" in data else "a2c"
    raise ConfigError(f"{str(model_path)!r}: cannot tell its algorithm from policy class module {module!r}; "
                      f"name it with --policy (one of {', '.join(SB3_ALGOS)})")


@dataclasses.dataclass(frozen=True)
class ModelSpec:
    """How to evaluate a model that has no ``config.yml`` (``experiments.evaluate``'s
    ``--policy``, ``--task``, ``--wrapper`` and ``--action-mode``)."""

    algo: str
    """Its algorithm, one of ``LOADABLE_ALGOS`` (bc and bc_ppo load as PPO)."""
    task: str = "transport"
    """The task it was trained on, one of ``baselines.tasks.TASKS``."""
    wrapper: str = "central"
    """``central`` (one (3 D,) observation, (6,) action) or ``shared`` (one (D,) row, (2,) action per robot)."""
    action_mode: str = "torque"
    """The env's action mode it was trained in, one of ``ACTION_MODES``."""

    def __post_init__(self) -> None:
        for field, value, choices in (("algo", self.algo, LOADABLE_ALGOS), ("task", self.task, TASKS),
                                      ("wrapper", self.wrapper, WRAPPERS), ("action_mode", self.action_mode, ACTION_MODES)):
            if value not in choices:
                raise ValueError(f"ModelSpec.{field} must be one of {', '.join(choices)}, got {value!r}")


def _spaces(row: int, task: str, wrapper: str) -> tuple[tuple[int], tuple[int]]:
    """The (observation, action) shapes a model of ``task`` and ``wrapper`` acts on, for env
    observation rows of ``row`` numbers (``track`` adds the planner reference's fields)."""
    if task == "track":
        from .tracking import REFERENCE_FIELDS

        row += len(REFERENCE_FIELDS)
    return ((3 * row,), (6,)) if wrapper == "central" else ((row,), (2,))


class LearnedPolicy:
    """A model trained by ``baselines.train``, acting on the base env's (3, D) observations.

    Args:
        model_path: ``final_model.zip``, ``best_model.zip`` or a checkpoint in a training folder,
            or any SB3 zip of one of ``SB3_ALGOS`` (with no config.yml beside it).
        env: the ``transport_v1`` env it will act in (the ``track`` task reads its snapshot to
            run the planner, as during training); its action mode must be the model's.
        algo: if given, must match the model's algorithm (the evaluation's ``--policy``; for a
            plain zip, the one ``zip_algo`` reads, up to the SB3 class: bc loads a PPO zip).
        task, wrapper: if given, must match the config.yml; for a plain zip, what it was trained
            on (default transport, central).

    A mismatch with config.yml, or observation/action spaces that do not fit the env for the
    task and wrapper, is a ``ConfigError`` naming what was expected.

    ``predict`` builds the observation the model was trained on (the three rows concatenated
    for the centralized wrapper; one row per robot for the shared one; for ``track``, each row
    extended by its planner reference; then, for a normalized model, ``normalization``'s
    ``normalize_obs``: (x - mean) / sqrt(var + epsilon) clipped to +-clip_obs) and returns
    (3, 2) actions. For ``track`` the planner's
    per-step errors are in ``transport_errors`` and ``reference_errors``, as for the expert.
    """

    def __init__(self, model_path: pathlib.Path, env, algo: str | None = None, task: str | None = None,
                 wrapper: str | None = None):
        cfg = config_beside(model_path)
        if cfg is not None:
            if algo is not None and algo != cfg.algo:
                raise ConfigError(f"{model_path} is a {cfg.algo} model, not {algo}")
            for flag, given, saved in (("--task", task, cfg.task), ("--wrapper", wrapper, cfg.wrapper)):
                if given is not None and given != saved:
                    raise ConfigError(f"{model_path} was trained with {flag} {saved} (its config.yml), not {given}")
        else:
            found = zip_algo(model_path)
            if algo is not None and sb3_class(algo) is not sb3_class(found) \
                    and {algo, found} != {"td3", "ddpg"}:  # a DDPG zip is a TD3 one with other settings
                raise ConfigError(f"{model_path} is a {found} model, not {algo}")
            cfg = ModelSpec(algo or found, task or "transport", wrapper or "central", env.unwrapped.action_mode)
        self.config = cfg
        """The model's ``TrainConfig`` (its config.yml) or, for a plain SB3 zip, its ``ModelSpec``."""
        base = env.unwrapped
        if base.action_mode != cfg.action_mode:
            raise ConfigError(f"{model_path} was trained in {cfg.action_mode} mode; evaluate it with "
                              f"--action-mode {cfg.action_mode}")
        self.model = sb3_class(cfg.algo).load(model_path, device="cpu")
        if isinstance(cfg, TrainConfig):  # its config.yml says whether the statistics must be there
            normalized = bool(normalize_kwargs(cfg.algo, cfg.hyperparams))
            self.normalization = load_normalization(model_path, required=True) if normalized else None
        else:
            self.normalization = load_normalization(model_path, required=False)
        """The SB3 ``VecNormalize`` whose observation statistics the model acts on, or None."""
        if self.normalization is not None and self.normalization.observation_space.shape != self.model.observation_space.shape:
            raise ConfigError(f"{vecnormalize_path(model_path)}: statistics of observations of shape "
                              f"{self.normalization.observation_space.shape}, the model's are {self.model.observation_space.shape}")
        self._env = env
        self.generator = None
        if cfg.task == "track":
            from .tracking import ReferenceGenerator

            self.generator = ReferenceGenerator(env)
        fits = {(t, w): _spaces(base.observation_layout.size, t, w) for t in TASKS for w in WRAPPERS}
        got = (self.model.observation_space.shape, self.model.action_space.shape)
        if got != fits[cfg.task, cfg.wrapper]:
            others = [f"--task {t} --wrapper {w}" for (t, w), shapes in fits.items() if shapes == got]
            raise ConfigError(f"{model_path}: observation/action shapes {got[0]}/{got[1]} do not fit this env: "
                              f"--task {cfg.task} --wrapper {cfg.wrapper} expects {fits[cfg.task, cfg.wrapper][0]}/"
                              f"{fits[cfg.task, cfg.wrapper][1]}"
                              + (f" (they fit {' or '.join(others)})" if others else ""))

    @property
    def transport_errors(self):
        return self.generator.transport_errors if self.generator is not None else None

    @property
    def reference_errors(self):
        return self.generator.reference_errors if self.generator is not None else None

    @property
    def replans(self):
        return self.generator.replans if self.generator is not None else None

    @property
    def phase(self):
        return self.generator.phase if self.generator is not None else None

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        obs = np.asarray(observation, dtype=np.float32)
        if self.generator is not None:
            if episode_start is not None and bool(np.any(episode_start)):
                self.generator.reset()
            obs = self.generator.observe(self._env.unwrapped.snapshot(), obs)
        if self.config.wrapper == "central":
            obs = obs.reshape(-1)
        if self.normalization is not None:
            obs = self.normalization.normalize_obs(obs)
        action, _ = self.model.predict(obs, deterministic=deterministic)
        if self.config.wrapper == "central":
            action = np.asarray(action).reshape(3, 2)
        return np.clip(action, -1.0, 1.0).astype(np.float32), state


__all__ = ["ALGOS", "LOADABLE_ALGOS", "LearnedPolicy", "ModelSpec", "SB3_ALGOS", "config_beside",
           "load_normalization", "zip_algo"]
