"""Trained SB3 models behind the one policy interface (``controllers.policy.Policy``), so that
``experiments.evaluate`` scores them with the same loop, seeds and metrics as the expert."""

from __future__ import annotations

import pathlib

import numpy as np

from .train import ALGOS, ConfigError, TrainConfig, read_config, sb3_class


def find_config(model_path: pathlib.Path) -> TrainConfig:
    """The ``TrainConfig`` of a saved model: ``config.yml`` next to it, or one folder up (for
    ``checkpoints/``)."""
    model_path = pathlib.Path(model_path)
    for folder in (model_path.parent, model_path.parent.parent):
        if (folder / "config.yml").is_file():
            return read_config(folder)
    raise ConfigError(f"no config.yml next to {str(model_path)!r} (or one folder up): "
                      "models are loaded from the folders baselines.train writes")


class LearnedPolicy:
    """A model trained by ``baselines.train``, acting on the base env's (3, D) observations.

    Args:
        model_path: ``final_model.zip``, ``best_model.zip`` or a checkpoint in a training folder.
        env: the ``transport_v0`` env it will act in (the ``track`` task reads its snapshot to
            run the planner, as during training).
        algo: if given, must match the model's algorithm (the evaluation's ``--policy``).

    ``predict`` builds the observation the model was trained on (the three rows concatenated
    for the centralized wrapper; one row per robot for the shared one; for ``track``, each row
    extended by its planner reference) and returns (3, 2) actions. For ``track`` the planner's
    per-step errors are in ``transport_errors`` and ``reference_errors``, as for the expert.
    """

    def __init__(self, model_path: pathlib.Path, env, algo: str | None = None):
        self.config = cfg = find_config(model_path)
        if algo is not None and algo != cfg.algo:
            raise ConfigError(f"{model_path} is a {cfg.algo} model, not {algo}")
        base = env.unwrapped
        if base.action_mode != cfg.action_mode:
            raise ConfigError(f"{model_path} was trained in {cfg.action_mode} mode; evaluate it with "
                              f"--action-mode {cfg.action_mode}")
        self.model = sb3_class(cfg.algo).load(model_path, device="cpu")
        self._env = env
        self.generator = None
        width = base.observation_layout.size
        if cfg.task == "track":
            from .tracking import REFERENCE_FIELDS, ReferenceGenerator

            self.generator = ReferenceGenerator(env)
            width += len(REFERENCE_FIELDS)
        expected = 3 * width if cfg.wrapper == "central" else width
        if self.model.observation_space.shape != (expected,):
            raise ConfigError(f"{model_path}: observation size {self.model.observation_space.shape} does not fit "
                              f"this env ({expected} for {cfg.task}/{cfg.wrapper})")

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
            action, _ = self.model.predict(obs.reshape(-1), deterministic=deterministic)
            action = np.asarray(action).reshape(3, 2)
        else:
            action, _ = self.model.predict(obs, deterministic=deterministic)
        return np.clip(action, -1.0, 1.0).astype(np.float32), state


__all__ = ["ALGOS", "LearnedPolicy", "find_config"]
