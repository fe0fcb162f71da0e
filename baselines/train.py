"""Train a Stable-Baselines3 agent on ``transport_v1``.

    python -m baselines.train --algo ppo|sac|td3|bc|bc_ppo --task transport|track \\
        --scenario NAME|PATH --timesteps N --seed S --out DIR [--wrapper central|shared] \\
        [--action-mode torque|velocity] [--hyperparams FILE] [--n-envs N] [--demos FILE] \\
        [--randomization default] [--no-progress]
    python -m baselines.train --resume DIR

What ``--timesteps`` counts: env steps of RL training for ppo, sac, td3 (on the centralized
wrapper one step moves all three robots; on the shared one it is one robot-step, i.e. a third
of a game step); for ``bc`` the expert steps recorded as demonstrations; for ``bc_ppo`` the PPO
fine-tuning steps (its demonstrations are ``demo_steps`` of the hyperparameters).

Hyperparameters come from ``baselines/hyperparams/<algo>.yml``, keyed by task (rl-baselines3-zoo
style; ``--hyperparams`` names another file of the same form). Each task's entry holds
``n_envs``, ``eval_freq`` and ``checkpoint_freq`` (in timesteps), ``eval_episodes``, ``model``
(the SB3 constructor's keyword arguments), ``bc`` (``bc.BCParams`` fields) and
``demo_steps``/``demo_noise`` for the cloning algorithms, ``normalize`` (below) and ``shared``
(overrides for ``--wrapper shared``, merged on top of the entry as an entry is on its ``base``:
below). Unknown keys are errors. ``--n-envs N`` overrides ``n_envs`` (the training games; the
resolved value is saved in config.yml). ``eval_episodes`` defaults to ``EVAL_EPISODES`` (10,
the value of every built-in file); smaller values are accepted (quick configurations and tests
use 1 or 2).

``base`` (a path, relative to the file that names it): the entry extends the same task's entry
of that file, its own keys merged on top. Mappings merge key by key, at any depth (``model``,
``bc``, ``tracking``, ``shared`` and their ``policy_kwargs``); any other value replaces the
base's. The base may have a base of its own; a cycle is an error. So a file that changes one
setting of another (``observe: reference_own_velocity`` over ``tiers_track_bc_ppo.yml``) says
only that, and cannot drift from it.

``normalize``: ``false`` (the default: no normalization, the runs of earlier versions bit for
bit) or SB3 ``VecNormalize`` keyword arguments, a mapping of ``norm_obs``, ``norm_reward``,
``clip_obs``, ``clip_reward``, ``gamma`` (another key is an error); ``true`` is the empty
mapping, i.e. SB3's defaults. ``gamma`` defaults to the model's ``gamma`` (its SB3 default
where ``model`` does not set it). The resolved mapping (all five keys) is saved in config.yml.
When on, the training VecEnv is wrapped in ``VecNormalize`` over its VecMonitor (the Monitor
files log raw rewards); the eval env in ``VecNormalize(training=False, norm_reward=False)``,
into which SB3's EvalCallback copies the training statistics before every evaluation. Every
saved model ``X.zip`` then has its statistics beside it, ``X_vecnormalize.pkl``
(``VecNormalize.save``; ``vecnormalize_path``): ``final_model``, ``best_model`` (saved when
the EvalCallback saves a new best, so they are the statistics of that moment) and each
checkpoint (written atomically before its zip, as the replay buffer and the checkpoint's json
are); ``--resume`` reloads the checkpoint's (``VecNormalize.load``), so the running statistics
carry on.
``baselines.policies.LearnedPolicy`` applies the observation normalization at evaluation.
Not for bc and bc_ppo (the clone is fitted on raw observations).

``tracking`` (track only; default: none, ``TrackingWeights()``): a mapping of
``baselines.tracking.TrackingWeights`` fields, the task's reward (``position``, ``heading``,
``bonus``, ``scale``) and training options (``terminate_distance``: end an episode when a robot
strays that far from its reference; ``reference_hold``: a reference that waits for a lagging
robot; ``held_bonus``: false withholds the bonus while it waits). The training envs get all
of it; the evaluation env the reward only, so training-time evaluations, like
``experiments.evaluate``, run the task as it is defined.

``reward_split`` (default ``team``): the env's ``reward_split``; ``robot`` (the shared wrapper
only) gives each robot's row its own share of the reward (``TransportEnv``'s Rewards).

``observe`` (default ``all``): what the policy network reads of its observation; ``reference``
(track only) reads each robot's six reference fields and nothing else
(``baselines.features.ReferenceFeatures``: a clone then cannot lean on inputs the SMC does not
use); ``reference_own_velocity`` (track only, for torque mode) reads those six and the robot's
own v and omega. The observation itself, and so the env and the saved model's spaces, are
unchanged.

``critic_warmup`` (bc_ppo only; default 0): the first that many of the ``--timesteps`` PPO
steps update the value network alone, the actor frozen as cloned (``frozen_actor``), so that
the fine-tuning starts from a critic fitted to the clone's own returns instead of moving the
actor along the advantages of an untrained one (which undid the clone).

Training envs: with ``n_envs > 1`` the games run batched, stepped together in one
``transport_v1.vector_env`` (``baselines.vector.CentralSB3VecEnv`` / ``SharedSB3VecEnv``,
equal bit for bit to a DummyVecEnv of ``CentralTransportEnv`` / to ``SharedVecEnv``); with
``n_envs == 1`` (and for the eval env) the single env (DummyVecEnv / ``SharedVecEnv(1)``).

Written to DIR:

* ``config.yml`` (the resolved configuration: everything needed to resume or load the model)
  and ``command.txt``;
* ``final_model.zip``; ``best_model.zip`` and ``eval/evaluations.npz`` (SB3's EvalCallback on
  a separate eval env, reseeded before every evaluation so evaluations are comparable: each
  evaluation plays the same ``eval_episodes`` episodes; on a ``random`` scenario these are
  ``eval_episodes`` different scenarios, the env's own generator drawing a new one at each
  auto-reset after the seeded first);
* ``checkpoints/rl_model_<N>_steps.zip`` (and ``..._replay_buffer.pkl`` for SAC/TD3), each
  written atomically (to a temporary name, then renamed); only the newest checkpoint keeps its
  replay buffer (the one ``--resume`` reloads): SB3 pickles the whole preallocated buffer at
  any fill (636 MB for the 1M transitions of tiers_track_sac_shared.yml), so keeping them all
  would take tens of GB in a long run;
* with ``normalize`` on, ``<model>_vecnormalize.pkl`` beside each model zip (above);
* ``monitor/*.monitor.csv`` (SB3 Monitor files, one set per training session: for the
  centralized wrapper with one game ``train_s<k>_0.monitor.csv``, else one VecMonitor file
  ``train_s<k>.monitor.csv`` for all games) and
  ``logs/session_<k>/`` (SB3's progress.csv and TensorBoard events);
* ``demos.npz`` and ``bc.json`` (losses) for bc and bc_ppo;
* ``training.json``: timesteps, wall time, SB3 fps (env steps per second of learning, over all
  sessions), per-session figures (``sessions``: each session's timesteps and learning time that
  the final model builds on; a session that was stopped is there up to its newest checkpoint,
  which the next session resumed from, and one stopped before its first checkpoint is not
  there). Each checkpoint's ``rl_model_<N>_steps.json`` holds the wall time and the sessions up
  to it.

Seeds: ``--seed S`` seeds SB3 (torch, numpy, random: ``set_random_seed``); training game g is
reset first with ``1_000_000 + 1000 S + g``, the eval env with ``2_000_000 + 1000 S``
(``EVAL_SEED``; its later episodes continue that env's generator), and demonstration episode k
with ``3_000_000 + 1000 S + k``, so the three pools are disjoint and neither training nor its
evaluation starts from the scenarios ``experiments.evaluate`` uses (seeds below 1,000,000).

``--resume DIR`` reads DIR/config.yml and continues from the newest checkpoint (the timestep
count carries on); a finished run is left as it is. Bad arguments print one line and exit 2.
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import dataclasses
import json
import math
import os
import pathlib
import re
import shlex
import sys
import time

import numpy as np
import yaml

from envs.files import atomic_save, atomic_write, read_yaml, write_json
from envs.transport.env import ACTION_MODES, REWARD_SPLITS
from envs.transport.scenario_spec import ScenarioSpecError, resolve_scenario

from .tasks import TASKS

ALGOS = ("ppo", "sac", "td3", "bc", "bc_ppo")
"""The algorithms ``baselines.train`` trains."""
SB3_ALGOS = ("ppo", "a2c", "sac", "td3", "ddpg")
"""SB3's algorithms whose saved zips ``baselines.policies.LearnedPolicy`` loads (``sb3_class``)."""
WRAPPERS = ("central", "shared")
OFF_POLICY = ("sac", "td3")
HYPERPARAMS_DIR = pathlib.Path(__file__).resolve().parent / "hyperparams"
TRAIN_SEED, EVAL_SEED, DEMO_SEED = 1_000_000, 2_000_000, 3_000_000
SEED_STRIDE = 1000
ENTRY_KEYS = {"n_envs", "eval_freq", "eval_episodes", "checkpoint_freq", "model", "bc", "demo_steps", "demo_noise",
              "action_noise_std", "normalize", "critic_warmup", "tracking", "reward_split", "observe", "shared", "base"}
EVAL_EPISODES = 10
"""The default ``eval_episodes``: episodes per training-time evaluation (games, for the shared wrapper)."""
NORMALIZE_KEYS = ("norm_obs", "norm_reward", "clip_obs", "clip_reward", "gamma")
"""The SB3 ``VecNormalize`` keyword arguments a ``normalize`` mapping may set."""
VECNORMALIZE_SUFFIX = "_vecnormalize.pkl"
_CHECKPOINT = re.compile(r"rl_model_(\d+)_steps\.zip$")
_BUFFER = re.compile(r"rl_model_(\d+)_steps_replay_buffer\.pkl")


class ConfigError(ValueError):
    """A bad command-line argument or hyperparameter file."""


def sb3_class(algo: str):
    """The SB3 algorithm class that holds a model of ``algo``: one of ``ALGOS`` (bc and bc_ppo
    are PPO models) or of ``SB3_ALGOS`` (a2c and ddpg are loaded and evaluated, not trained here)."""
    from stable_baselines3 import A2C, DDPG, PPO, SAC, TD3

    return {"ppo": PPO, "bc": PPO, "bc_ppo": PPO, "sac": SAC, "td3": TD3, "a2c": A2C, "ddpg": DDPG}[algo]


def _merged(base: dict, over: dict) -> dict:
    """``over`` on top of ``base``: mappings merged key by key at any depth, other values replaced."""
    out = dict(base)
    for key, value in over.items():
        out[key] = _merged(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def _raw_entry(path: pathlib.Path, task: str, seen: tuple) -> dict:
    """``task``'s entry of the file ``path``, checked for unknown keys, with its ``base`` chain
    resolved (``seen``: the files of the chain so far, for the cycle check)."""
    table = read_yaml(path, "hyperparameter file", ConfigError)
    if not isinstance(table, dict) or task not in table:
        raise ConfigError(f"hyperparameter file {str(path)!r} has no entry for task {task!r}")
    entry = copy.deepcopy(table[task])
    if not isinstance(entry, dict):
        raise ConfigError(f"{path}: entry {task!r} must be a mapping")
    unknown = set(entry) - ENTRY_KEYS
    if unknown:
        raise ConfigError(f"{path}: unknown key {sorted(unknown)[0]!r} in {task!r} (allowed: {', '.join(sorted(ENTRY_KEYS))})")
    if "base" not in entry:
        return entry
    name = entry.pop("base")
    if not isinstance(name, str) or not name:
        raise ConfigError(f"{path}: {task}.base must be the path of a hyperparameter file, got {name!r}")
    base = (path.parent / name).resolve()
    chain = seen + (path.resolve(),)
    if base in chain:
        raise ConfigError(f"{path}: {task}.base {name!r} makes a cycle: {' -> '.join(str(p) for p in chain + (base,))}")
    if not base.is_file():
        raise ConfigError(f"{path}: {task}.base {name!r} is not a file ({base})")
    return _merged(_raw_entry(base, task, chain), entry)


def load_hyperparams(algo: str, task: str, wrapper: str, path: os.PathLike | None = None) -> dict:
    """The resolved hyperparameters of ``algo`` for ``task`` and ``wrapper`` (see the module
    docstring); raises ``ConfigError`` naming a missing task or an unknown key."""
    path = pathlib.Path(path) if path is not None else HYPERPARAMS_DIR / f"{algo}.yml"
    entry = _raw_entry(path, task, ())
    shared = entry.pop("shared", None) or {}
    if wrapper == "shared":
        unknown = set(shared) - (ENTRY_KEYS - {"base", "shared"})
        if unknown:
            raise ConfigError(f"{path}: unknown key {sorted(unknown)[0]!r} in {task}.shared (base and shared belong "
                              "in the task's entry)")
        entry = _merged(entry, shared)
    entry.setdefault("model", {})
    entry.setdefault("n_envs", 1)
    entry.setdefault("eval_episodes", EVAL_EPISODES)
    for key in ("n_envs", "eval_freq", "eval_episodes", "checkpoint_freq"):
        value = entry.get(key)
        if key in entry and not (isinstance(value, int) and not isinstance(value, bool) and value >= 1):
            raise ConfigError(f"{path}: {task}.{key} must be an integer >= 1, got {value!r}")
    if "tracking" in entry:
        if task != "track":
            raise ConfigError(f"{path}: {task}.tracking is for the track task only")
        try:
            tracking_weights(entry)
        except (TypeError, ValueError) as exc:
            raise ConfigError(f"{path}: {task}.tracking: {exc}") from None
    if "reward_split" in entry:
        if entry["reward_split"] not in REWARD_SPLITS:
            raise ConfigError(f"{path}: {task}.reward_split must be one of {REWARD_SPLITS}, got {entry['reward_split']!r}")
        if entry["reward_split"] == "robot" and wrapper != "shared":
            raise ConfigError(f"{path}: {task}.reward_split 'robot' is for the shared wrapper (one robot per row); "
                              "the centralized wrapper learns the team reward")
    if "observe" in entry:
        from .features import OBSERVE

        if entry["observe"] not in OBSERVE:
            raise ConfigError(f"{path}: {task}.observe must be one of {', '.join(OBSERVE)}, got {entry['observe']!r}")
        if entry["observe"] != "all" and task != "track":
            raise ConfigError(f"{path}: {task}.observe {entry['observe']!r} is for the track task only (its "
                              "observation holds the planner's reference)")
    if "critic_warmup" in entry:
        value = entry["critic_warmup"]
        if algo != "bc_ppo":
            raise ConfigError(f"{path}: {task}.critic_warmup is for bc_ppo only, not {algo}")
        if isinstance(value, bool) or not (isinstance(value, int) and value >= 0):
            raise ConfigError(f"{path}: {task}.critic_warmup must be an integer >= 0 [timesteps], got {value!r}")
    if not isinstance(entry["model"], dict):
        raise ConfigError(f"{path}: {task}.model must be a mapping of SB3 constructor arguments")
    import inspect

    accepted = set(inspect.signature(sb3_class(algo).__init__).parameters) - {"self", "env", "seed", "verbose", "device"}
    unknown = set(entry["model"]) - accepted
    if unknown:
        raise ConfigError(f"{path}: unknown key {sorted(unknown)[0]!r} in {task}.model (not an argument of "
                          f"{sb3_class(algo).__name__})")
    if algo in ("bc", "bc_ppo"):
        from .bc import BCParams

        try:
            BCParams(**entry.get("bc", {}))
        except (TypeError, ValueError) as exc:
            raise ConfigError(f"{path}: {task}.bc: {exc}") from None
    if "normalize" in entry:
        try:
            entry["normalize"] = normalize_kwargs(algo, entry)
        except ConfigError as exc:
            raise ConfigError(f"{path}: {task}.{exc}") from None
    return entry


def normalize_kwargs(algo: str, hp: dict) -> dict | bool:
    """``hp["normalize"]`` resolved (module docstring): False (absent or false) or the five
    ``NORMALIZE_KEYS`` of SB3's ``VecNormalize``, the missing ones SB3's defaults and ``gamma``
    the model's. ``ConfigError`` (its message starting ``normalize``) naming an unknown key, a
    value of the wrong type, or a cloning algorithm."""
    value = hp.get("normalize", False)
    if value is False:
        return False
    if value is True:
        value = {}
    if not isinstance(value, dict):
        raise ConfigError(f"normalize must be false, true or a mapping of {', '.join(NORMALIZE_KEYS)}, got {value!r}")
    unknown = set(value) - set(NORMALIZE_KEYS)
    if unknown:
        raise ConfigError(f"normalize: unknown key {sorted(unknown)[0]!r} (allowed: {', '.join(NORMALIZE_KEYS)})")
    if algo in ("bc", "bc_ppo"):
        raise ConfigError(f"normalize is not supported for {algo} (the clone is fitted on raw observations)")
    import inspect

    from stable_baselines3.common.vec_env import VecNormalize

    defaults = {k: p.default for k, p in inspect.signature(VecNormalize.__init__).parameters.items()}
    model_gamma = hp.get("model", {}).get("gamma", inspect.signature(sb3_class(algo).__init__).parameters["gamma"].default)
    resolved = {k: value.get(k, model_gamma if k == "gamma" else defaults[k]) for k in NORMALIZE_KEYS}
    for key in ("norm_obs", "norm_reward"):
        if not isinstance(resolved[key], bool):
            raise ConfigError(f"normalize: {key} must be true or false, got {resolved[key]!r}")
    for key in ("clip_obs", "clip_reward", "gamma"):
        if isinstance(resolved[key], bool) or not isinstance(resolved[key], (int, float)) or resolved[key] <= 0:
            raise ConfigError(f"normalize: {key} must be a number > 0, got {resolved[key]!r}")
        resolved[key] = float(resolved[key])
    return resolved


def vecnormalize_path(model_path: os.PathLike) -> pathlib.Path:
    """The ``VecNormalize`` statistics saved beside the model zip ``X.zip``: ``X_vecnormalize.pkl``."""
    model_path = pathlib.Path(model_path)
    return model_path.with_name(model_path.stem + VECNORMALIZE_SUFFIX)


def check_choices(algo: str, task: str, wrapper: str, randomization: str | None = None) -> None:
    """``ConfigError`` naming the first of algo, task, wrapper and (unless None) randomization
    (a preset name of ``envs.transport.randomization.RANDOMIZATION_PRESETS``) that is not a
    known choice."""
    from envs.transport.randomization import RANDOMIZATION_PRESETS

    checks = [("--algo", algo, ALGOS), ("--task", task, TASKS), ("--wrapper", wrapper, WRAPPERS)]
    if randomization is not None:
        checks.append(("--randomization", randomization, tuple(RANDOMIZATION_PRESETS)))
    for flag, value, choices in checks:
        if value not in choices:
            raise ConfigError(f"{flag} must be one of {', '.join(choices)}, got {value!r}")


def parse_n_envs(text: str) -> int:
    """The ``--n-envs`` value: an integer >= 1, else ``ConfigError``."""
    try:
        value = int(text)
    except ValueError:
        value = None
    if value is None or value < 1:
        raise ConfigError(f"--n-envs must be an integer >= 1, got {text!r}")
    return value


@dataclasses.dataclass(frozen=True)
class TrainConfig:
    """One training run (written to DIR/config.yml)."""

    algo: str
    task: str
    scenario: str
    timesteps: int
    seed: int
    wrapper: str = "central"
    action_mode: str = "torque"
    hyperparams: dict = dataclasses.field(default_factory=dict)
    demos: str | None = None
    """An existing demonstration dataset for bc/bc_ppo (else one is collected)."""
    randomization: str | None = None
    """Domain randomization of the training, demonstration and training-time evaluation envs:
    a preset name of ``envs.transport.randomization.RANDOMIZATION_PRESETS`` (docs/method.md
    #domain-randomization), or None (off; config.yml then has no such key, as before)."""

    def __post_init__(self) -> None:
        check_choices(self.algo, self.task, self.wrapper, self.randomization)
        if self.action_mode not in ACTION_MODES:
            raise ConfigError(f"--action-mode must be {' or '.join(ACTION_MODES)}, got {self.action_mode!r}")
        if isinstance(self.timesteps, bool) or not (isinstance(self.timesteps, int) and self.timesteps >= 1):
            raise ConfigError(f"--timesteps must be an integer >= 1, got {self.timesteps!r}")
        if isinstance(self.seed, bool) or not (isinstance(self.seed, int) and 0 <= self.seed < SEED_STRIDE):
            raise ConfigError(f"--seed must be an integer in [0, {SEED_STRIDE}), got {self.seed!r}")
        try:
            spec = resolve_scenario(self.scenario)
        except ScenarioSpecError as exc:
            raise ConfigError(f"--scenario {exc}") from None
        # A YAML path is kept absolute, so that config.yml still loads from any other folder.
        object.__setattr__(self, "scenario", spec.spec)
        if self.demos is not None and self.algo not in ("bc", "bc_ppo"):
            raise ConfigError(f"--demos is for bc and bc_ppo, not {self.algo}")
        if "normalize" in self.hyperparams:  # resolved, so that config.yml says every setting
            try:
                normalize = normalize_kwargs(self.algo, self.hyperparams)
            except ConfigError as exc:
                raise ConfigError(f"hyperparameters of {self.algo}/{self.task}: {exc}") from None
            object.__setattr__(self, "hyperparams", {**self.hyperparams, "normalize": normalize})

    def env_kwargs(self) -> dict:
        kwargs = {"scenario": self.scenario, "action_mode": self.action_mode}
        if self.hyperparams.get("reward_split", "team") != "team":
            kwargs["reward_split"] = self.hyperparams["reward_split"]
        if self.randomization is not None:
            kwargs["randomization"] = self.randomization
        return kwargs

    def to_dict(self) -> dict:
        data = dataclasses.asdict(self)
        if data["randomization"] is None:  # the config.yml of a run without it reads as before
            del data["randomization"]
        return data


# ---------------------------------------------------------------------- envs
def tracking_weights(hp: dict):
    """The ``TrackingWeights`` of the hyperparameters' ``tracking`` entry (a mapping of its
    fields: the ``track`` task's reward and training options), or None without one."""
    if hp.get("tracking") is None:
        return None
    from .tracking import TrackingWeights

    if not isinstance(hp["tracking"], dict):
        raise TypeError(f"must be a mapping of TrackingWeights fields, got {hp['tracking']!r}")
    return TrackingWeights(**hp["tracking"])


def make_vec_env(cfg: TrainConfig, n: int, seed: int, monitor: pathlib.Path | None, batched: bool | None = None,
                 evaluation: bool = False):
    """The training or evaluation VecEnv of ``cfg``'s wrapper, seeded with ``seed`` (game g
    with ``seed + g``). Batched (``batched``, default ``n > 1``): the adapters of
    ``baselines.vector`` (the n games stepped together in one ``transport_v1.vector_env``) under
    a VecMonitor, ``CentralSB3VecEnv(n)`` or ``SharedSB3VecEnv(n)``; a batched training's
    evaluation env is batched too, so that SB3's EvalCallback sees the training env's type.
    Else: a Monitor-wrapped ``CentralTransportEnv`` in a DummyVecEnv, or a VecMonitor over
    ``SharedVecEnv(n)``. Both forms give the same episodes
    bit for bit (``tests/test_baselines_vector.py``); only the Monitor files differ (one per
    game for a DummyVecEnv, one per VecMonitor). For ``track`` with a ``tracking`` entry in the
    hyperparameters, the envs get those ``TrackingWeights``, without the training options for
    the ``evaluation`` env."""
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import DummyVecEnv, VecMonitor

    filename = None if monitor is None else str(monitor)
    kwargs = cfg.env_kwargs()
    weights = tracking_weights(cfg.hyperparams)
    if weights is not None:
        kwargs["tracking"] = weights.for_evaluation() if evaluation else weights
    if n > 1 if batched is None else batched:
        from .vector import CentralSB3VecEnv, SharedSB3VecEnv

        adapter = CentralSB3VecEnv if cfg.wrapper == "central" else SharedSB3VecEnv
        venv = VecMonitor(adapter(n, task=cfg.task, **kwargs), filename=filename, info_keywords=("is_success",))
    elif cfg.wrapper == "central":
        from .centralized import CentralTransportEnv

        venv = DummyVecEnv([lambda: Monitor(CentralTransportEnv(task=cfg.task, **kwargs),
                                            filename=None if monitor is None else f"{filename}_0",
                                            info_keywords=("is_success",))])
    else:
        from .shared import SharedVecEnv

        venv = VecMonitor(SharedVecEnv(n, task=cfg.task, **kwargs), filename=filename,
                          info_keywords=("is_success",))
    venv.seed(seed)
    return venv


# ---------------------------------------------------------------------- callbacks
def _callbacks(cfg: TrainConfig, hp: dict, out: pathlib.Path, eval_env, session: dict):
    from stable_baselines3.common.callbacks import BaseCallback, EvalCallback

    class SeededEvalCallback(EvalCallback):
        """EvalCallback whose eval env is reseeded before every evaluation (the same episodes
        each time, so evaluations compare across timesteps)."""

        def _on_step(self) -> bool:
            if self.eval_freq > 0 and self.n_calls % self.eval_freq == 0:
                self.eval_env.seed(EVAL_SEED + SEED_STRIDE * cfg.seed)
            return super()._on_step()

    class SaveNormalization(BaseCallback):
        """The training env's ``VecNormalize`` statistics beside ``best_model.zip`` (the
        EvalCallback's ``callback_on_new_best``: run right after it saves the new best)."""

        def _on_step(self) -> bool:
            save_normalization(self.model, out / "best_model.zip")
            return True

    class AtomicCheckpoint(BaseCallback):
        """Every ``freq`` timesteps: the replay buffer (off-policy), the ``VecNormalize``
        statistics (``normalize``) and ``rl_model_<N>_steps.json`` (wall time and the sessions
        so far, ``_sessions_to``), then the model, each atomically, so that a checkpoint's zip
        (``latest_checkpoint``) comes with all of them; then the older checkpoints' replay
        buffers are deleted (a resume reloads the newest only)."""

        def __init__(self, freq: int):
            super().__init__()
            self.freq = freq
            self.last = None

        def _on_training_start(self) -> None:
            self.last = self.num_timesteps

        def _on_step(self) -> bool:
            if self.num_timesteps - self.last >= self.freq:
                self.last = self.num_timesteps
                folder = out / "checkpoints"
                folder.mkdir(exist_ok=True)
                n = self.num_timesteps
                if hasattr(self.model, "replay_buffer") and self.model.replay_buffer is not None:
                    atomic_save(self.model.save_replay_buffer, folder / f"rl_model_{n}_steps_replay_buffer.pkl")
                save_normalization(self.model, folder / f"rl_model_{n}_steps.zip")
                state = {"timesteps": n, "wall_time_s": session["prior_wall_s"] + time.perf_counter() - session["start"],
                         "sessions": _sessions_to(session, n)}
                write_json(folder / f"rl_model_{n}_steps.json", state)
                atomic_save(self.model.save, folder / f"rl_model_{n}_steps.zip")
                for path in folder.glob("rl_model_*_steps_replay_buffer.pkl"):
                    m = _BUFFER.fullmatch(path.name)
                    if m and int(m.group(1)) < n:
                        path.unlink()
            return True

    n_envs = hp["n_envs"] * (3 if cfg.wrapper == "shared" else 1)  # VecEnv rows per training step
    callbacks = []
    if hp.get("checkpoint_freq"):
        callbacks.append(AtomicCheckpoint(hp["checkpoint_freq"]))
    if hp.get("eval_freq"):
        eval_cb = SeededEvalCallback(eval_env, n_eval_episodes=hp["eval_episodes"] * (3 if cfg.wrapper == "shared" else 1),
                                     eval_freq=max(hp["eval_freq"] // n_envs, 1), log_path=str(out / "eval"),
                                     best_model_save_path=str(out), deterministic=True, verbose=0,
                                     callback_on_new_best=SaveNormalization() if normalize_kwargs(cfg.algo, hp) else None)
        _restore_evaluations(eval_cb, out / "eval" / "evaluations.npz", session["start_timesteps"])
        callbacks.append(eval_cb)
    return callbacks


def _sessions_to(session: dict, timesteps: int, now: float | None = None) -> list[dict]:
    """The sessions before this one (``session["prior"]``) and this one up to ``timesteps``:
    ``session`` (its index), ``start_timesteps``, ``end_timesteps``, ``learn_s`` (seconds in
    SB3's ``learn`` from ``session["learn_start"]`` to ``now``, ``time.perf_counter()``
    readings; ``now`` None: the present; 0 when it did not learn) and ``fps`` (its env steps
    per second of learning; None for none)."""
    now = time.perf_counter() if now is None else now
    learn_s = now - session["learn_start"] if "learn_start" in session else 0.0
    learned = timesteps - session["start_timesteps"]
    return session["prior"] + [{"session": session["index"], "start_timesteps": session["start_timesteps"],
                                "end_timesteps": int(timesteps), "learn_s": learn_s,
                                "fps": learned / learn_s if learn_s > 0 else None}]


def save_normalization(model, model_path: pathlib.Path) -> None:
    """The ``VecNormalize`` statistics of ``model``'s training env, atomically, to
    ``vecnormalize_path(model_path)``; nothing when the env is not normalized."""
    venv = model.get_vec_normalize_env()
    if venv is not None:
        atomic_save(venv.save, vecnormalize_path(model_path))


def _normalized(venv, kwargs: dict | bool, training: bool = True):
    """``venv`` in SB3's ``VecNormalize(**kwargs)`` (``normalize_kwargs``); as it is for False.
    An eval env (``training`` False) normalizes no reward and never updates its statistics:
    the EvalCallback copies the training env's in before each evaluation."""
    if not kwargs:
        return venv
    from stable_baselines3.common.vec_env import VecNormalize

    if training:
        return VecNormalize(venv, **kwargs)
    return VecNormalize(venv, training=False, **{**kwargs, "norm_reward": False})


def _restore_evaluations(cb, path: pathlib.Path, upto: int) -> None:
    """On resume, reload the evaluations up to the checkpoint (later ones were made by the
    killed session past the checkpoint and are dropped) and the best mean reward."""
    if upto == 0 or not path.is_file():
        return
    try:
        with np.load(path) as f:
            keep = np.asarray(f["timesteps"]) <= upto
            cb.evaluations_timesteps = [int(t) for t in np.asarray(f["timesteps"])[keep]]
            cb.evaluations_results = [list(r) for r in np.asarray(f["results"])[keep]]
            cb.evaluations_length = [list(r) for r in np.asarray(f["ep_lengths"])[keep]]
            if "successes" in f.files:
                cb.evaluations_successes = [list(r) for r in np.asarray(f["successes"])[keep]]
    except (OSError, ValueError, KeyError):
        return  # a torn file: start the record afresh
    if cb.evaluations_results:
        cb.best_mean_reward = float(max(np.mean(r) for r in cb.evaluations_results))


# ---------------------------------------------------------------------- files
def finished(out: pathlib.Path) -> bool:
    """Whether DIR holds a finished training: its ``training.json`` and ``final_model.zip``
    (``train`` writes them last, so a killed run never has both)."""
    return (out / "training.json").is_file() and (out / "final_model.zip").is_file()


def latest_checkpoint(out: pathlib.Path) -> tuple[int, pathlib.Path] | None:
    """The newest complete checkpoint in DIR/checkpoints: (timesteps, path), or None."""
    found = []
    for path in (out / "checkpoints").glob("rl_model_*_steps.zip"):
        m = _CHECKPOINT.search(path.name)
        if m:
            found.append((int(m.group(1)), path))
    return max(found) if found else None


def read_config(out: pathlib.Path) -> TrainConfig:
    """The ``TrainConfig`` saved in DIR/config.yml."""
    path = out / "config.yml"
    if not path.is_file():
        raise ConfigError(f"{str(out)!r} has no config.yml: not a training folder")
    data = read_yaml(path, "training config", ConfigError)
    try:
        return TrainConfig(**data)
    except TypeError as exc:
        raise ConfigError(f"{path}: {exc}") from None


# ---------------------------------------------------------------------- training
def _new_model(cfg: TrainConfig, hp: dict, env):
    kwargs = copy.deepcopy(hp["model"])  # SB3 writes into policy_kwargs (SAC/TD3 add use_sde)
    policy = kwargs.pop("policy", "MlpPolicy")
    if hp.get("action_noise_std"):
        from stable_baselines3.common.noise import NormalActionNoise

        n = env.action_space.shape[0]
        kwargs["action_noise"] = NormalActionNoise(np.zeros(n), float(hp["action_noise_std"]) * np.ones(n))
    if hp.get("observe", "all") != "all":
        from .features import policy_kwargs

        kwargs["policy_kwargs"] = {**kwargs.get("policy_kwargs", {}), **policy_kwargs(hp["observe"], cfg.wrapper)}
    try:
        return sb3_class(cfg.algo)(policy, env, seed=cfg.seed, verbose=0, device="cpu", **kwargs)
    except TypeError as exc:
        raise ConfigError(f"hyperparameters of {cfg.algo}/{cfg.task}: {exc}") from None


@contextlib.contextmanager
def frozen_actor(policy):
    """Inside: the actor of an SB3 ``ActorCriticPolicy`` (its policy network, action head and
    log-std) takes no gradient, so PPO's updates train the value network alone (the optimizer
    skips parameters without a gradient); afterwards every parameter trains again."""
    import torch

    actor = [*policy.mlp_extractor.policy_net.parameters(), *policy.action_net.parameters()]
    if isinstance(getattr(policy, "log_std", None), torch.nn.Parameter):
        actor.append(policy.log_std)
    if policy.share_features_extractor:
        actor += list(policy.features_extractor.parameters())  # shared: the critic may not move it either
    flags = [p.requires_grad for p in actor]
    for p in actor:
        p.requires_grad_(False)
        p.grad = None
    try:
        yield
    finally:
        for p, flag in zip(actor, flags):
            p.requires_grad_(flag)


def _clone(cfg: TrainConfig, hp: dict, env, out: pathlib.Path):
    """Demonstrations (collected or loaded) and a BC-trained PPO model."""
    from .bc import BCParams, behaviour_clone, collect_demonstrations, load_demonstrations, save_demonstrations
    from .tasks import make_parallel

    demo_path = out / "demos.npz"
    tic = time.perf_counter()
    if cfg.demos is not None:
        data = load_demonstrations(cfg.demos)
        collect_s = 0.0
    elif demo_path.is_file():
        data = load_demonstrations(demo_path)  # a resumed run: the finished collection is kept
        collect_s = 0.0
    else:
        steps = cfg.timesteps if cfg.algo == "bc" else int(hp.get("demo_steps", 20000))
        data = collect_demonstrations(lambda: make_parallel(cfg.task, **cfg.env_kwargs()), steps,
                                      DEMO_SEED + SEED_STRIDE * cfg.seed, float(hp.get("demo_noise", 0.0)))
        save_demonstrations(data, demo_path)
        collect_s = time.perf_counter() - tic
    model = _new_model(cfg, hp, env)
    tic = time.perf_counter()
    history = behaviour_clone(model.policy, data, cfg.wrapper, BCParams(**hp.get("bc", {})), seed=cfg.seed)
    history.update(demo_steps=int(len(data["observations"])), demo_episodes=int(len(data["episode_seeds"])),
                   demo_success_rate=float(np.mean(data["episode_success"])), collect_s=collect_s,
                   fit_s=time.perf_counter() - tic)
    # JSON has no NaN: the losses of a missing validation split (a single episode) become null
    nan_to_none = lambda v: None if isinstance(v, float) and math.isnan(v) else v
    history = {k: [nan_to_none(x) for x in v] if isinstance(v, list) else nan_to_none(v) for k, v in history.items()}
    write_json(out / "bc.json", history)
    return model, history


def train(cfg: TrainConfig, out: os.PathLike, progress_bar: bool = True, resume: bool = False,
          command: str | None = None) -> dict:
    """Run (or, with ``resume``, continue) the training of ``cfg`` into ``out``; returns the
    ``training.json`` dict. See the module docstring for what is written."""
    import torch
    from stable_baselines3.common.logger import configure

    out = pathlib.Path(out)
    hp = cfg.hyperparams
    if finished(out):
        return json.loads((out / "training.json").read_text())  # nothing to do
    out.mkdir(parents=True, exist_ok=True)
    if not resume:
        atomic_write(out / "config.yml", yaml.safe_dump(cfg.to_dict(), sort_keys=False))
        if command:
            (out / "command.txt").write_text(command + "\n")
    torch.set_num_threads(1)
    sessions = [s for s in (out / "logs").glob("session_*")] if (out / "logs").is_dir() else []
    k = len(sessions)
    found = latest_checkpoint(out) if resume else None
    start_timesteps = found[0] if found else 0
    prior_wall, prior = 0.0, []
    if found:
        state_file = found[1].with_suffix(".json")
        if state_file.is_file():
            state = json.loads(state_file.read_text())
            # a checkpoint written before the json recorded its sessions: those are not known
            prior_wall, prior = float(state["wall_time_s"]), state.get("sessions", [])
    session = {"start": time.perf_counter(), "prior_wall_s": prior_wall, "start_timesteps": start_timesteps,
               "index": k, "prior": prior}
    normalize = normalize_kwargs(cfg.algo, hp)
    stats = vecnormalize_path(found[1]) if found and normalize else None
    if stats is not None and not stats.is_file():
        raise ConfigError(f"cannot resume: {str(stats)!r} (the VecNormalize statistics of {found[1].name}) is missing")
    env = make_vec_env(cfg, hp["n_envs"], TRAIN_SEED + SEED_STRIDE * cfg.seed, out / "monitor" / f"train_s{k}")
    bc_history = None
    if stats is not None:
        from stable_baselines3.common.vec_env import VecNormalize

        env = VecNormalize.load(str(stats), env)  # the running statistics carry on
    else:
        env = _normalized(env, normalize)
    if found:
        model = sb3_class(cfg.algo).load(found[1], env=env, device="cpu")
        buffer = found[1].with_name(found[1].stem + "_replay_buffer.pkl")
        if cfg.algo in OFF_POLICY and buffer.is_file():
            model.load_replay_buffer(buffer)
        env.seed(TRAIN_SEED + SEED_STRIDE * cfg.seed + 100 * k)  # fresh episodes, not a replay of session 0
    elif cfg.algo in ("bc", "bc_ppo"):
        model, bc_history = _clone(cfg, hp, env, out)
        if cfg.algo == "bc":
            model.save(out / "bc_model.zip")
    else:
        model = _new_model(cfg, hp, env)
    model.set_logger(configure(str(out / "logs" / f"session_{k}"), ["csv", "tensorboard"]))
    rl_steps = 0 if cfg.algo == "bc" else cfg.timesteps
    learn_end = None
    if rl_steps > model.num_timesteps:
        eval_env = _normalized(make_vec_env(cfg, 1, EVAL_SEED + SEED_STRIDE * cfg.seed, out / "monitor" / f"eval_s{k}",
                                            batched=hp["n_envs"] > 1, evaluation=True), normalize, training=False)
        callbacks = _callbacks(cfg, hp, out, eval_env, session)
        session["learn_start"] = time.perf_counter()
        warmup = min(int(hp.get("critic_warmup", 0)), rl_steps) if cfg.algo == "bc_ppo" else 0
        fresh = not found
        if model.num_timesteps < warmup:  # the clone's critic learns its returns; the actor stays the clone
            with frozen_actor(model.policy):
                model.learn(total_timesteps=warmup - model.num_timesteps, callback=callbacks, progress_bar=progress_bar,
                            reset_num_timesteps=fresh, tb_log_name="tb")
            fresh = False  # the fine-tuning continues the count
        if rl_steps > model.num_timesteps:
            model.learn(total_timesteps=rl_steps - model.num_timesteps, callback=callbacks, progress_bar=progress_bar,
                        reset_num_timesteps=fresh, tb_log_name="tb")
        learn_end = time.perf_counter()
        eval_env.close()
    save_normalization(model, out / "final_model.zip")
    atomic_save(model.save, out / "final_model.zip")
    if not (out / "best_model.zip").is_file():
        save_normalization(model, out / "best_model.zip")
        atomic_save(model.save, out / "best_model.zip")  # no evaluation ran: the final model
    env.close()
    model.logger.close()  # SB3 leaves progress.csv and the TensorBoard writer open otherwise
    previous = _sessions_to(session, model.num_timesteps, learn_end)
    wall = prior_wall + time.perf_counter() - session["start"]
    bc = bc_history if bc_history is not None else (json.loads((out / "bc.json").read_text()) if (out / "bc.json").is_file() else None)
    bc_steps = bc["demo_steps"] if bc is not None else 0
    rl_total = sum(s["end_timesteps"] - s["start_timesteps"] for s in previous)
    rl_time = sum(s["learn_s"] for s in previous)
    result = {"algo": cfg.algo, "task": cfg.task, "wrapper": cfg.wrapper, "scenario": cfg.scenario,
              "action_mode": cfg.action_mode, "seed": cfg.seed,
              # bc's budget is its demonstration steps; the others' the RL steps
              "timesteps": int(bc_steps) if cfg.algo == "bc" else int(model.num_timesteps),
              "wall_time_s": wall, "fps": rl_total / rl_time if rl_time > 0 else None, "sessions": previous,
              "resumed": bool(found)}
    if bc is not None:
        result["bc"] = {k: bc[k] for k in ("initial_val_loss", "demo_steps", "demo_episodes", "demo_success_rate",
                                         "collect_s", "fit_s")}
        result["bc"]["final_val_loss"] = bc["val_loss"][-1] if bc["val_loss"] else None
    write_json(out / "training.json", result)
    return result


# ---------------------------------------------------------------------- command line
class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise ConfigError(message)


def main(argv=None) -> int:
    parser = _Parser(description="Train an SB3 agent on transport_v1 (see the module docstring).")
    parser.add_argument("--algo", help=f"one of {', '.join(ALGOS)}")
    parser.add_argument("--task", default="transport", help=f"one of {', '.join(TASKS)}")
    parser.add_argument("--scenario", default="paper_convex", help="built-in name or scenario YAML path")
    parser.add_argument("--timesteps", type=int, help="training budget (see the module docstring)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=pathlib.Path, help="output folder")
    parser.add_argument("--wrapper", default="central", help="central (joint action) or shared (one policy per robot)")
    parser.add_argument("--action-mode", default="torque")
    parser.add_argument("--hyperparams", type=pathlib.Path, default=None, help="hyperparameter YAML (default: the built-in)")
    parser.add_argument("--n-envs", default=None, help="training games, overriding the hyperparameters' n_envs")
    parser.add_argument("--demos", default=None, help="an existing demonstration dataset (bc, bc_ppo)")
    parser.add_argument("--randomization", default=None,
                        help="domain randomization preset of the training envs (default: off); see "
                             "docs/method.md#domain-randomization")
    parser.add_argument("--resume", type=pathlib.Path, default=None, help="continue the run in this folder")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    raw = sys.argv[1:] if argv is None else list(argv)
    import warnings

    warnings.filterwarnings("ignore", message="rich is experimental/alpha")  # tqdm's notice on SB3's progress bar
    try:
        args = parser.parse_args(raw)
        if args.resume is not None:
            given = [a for a in raw if a.startswith("--") and a.split("=")[0] not in ("--resume", "--no-progress")]
            if given:
                raise ConfigError(f"--resume takes no other options (got {given[0]}): the run's config.yml says it all")
            cfg, out, resume = read_config(args.resume), args.resume, True
        else:
            missing = [name for name in ("algo", "timesteps", "out") if getattr(args, name) is None]
            if missing:
                raise ConfigError(f"--{missing[0]} is required")
            if args.out.exists() and not args.out.is_dir():
                raise ConfigError(f"--out {str(args.out)!r} is a file")
            if (args.out / "config.yml").is_file():
                raise ConfigError(f"--out {str(args.out)!r} already holds a run: use --resume {args.out} or another folder")
            if args.demos is not None and not pathlib.Path(args.demos).is_file():
                raise ConfigError(f"--demos {args.demos!r} is not a file")
            check_choices(args.algo, args.task, args.wrapper, args.randomization)  # before the hyperparameter file is read
            hp = load_hyperparams(args.algo, args.task, args.wrapper, args.hyperparams)
            if args.n_envs is not None:
                hp["n_envs"] = parse_n_envs(args.n_envs)
            cfg = TrainConfig(args.algo, args.task, args.scenario, args.timesteps, args.seed, args.wrapper,
                              args.action_mode, hp, None if args.demos is None else str(pathlib.Path(args.demos).resolve()),
                              args.randomization)
            out, resume = args.out, False
        command = "python -m baselines.train " + shlex.join(raw)
        result = train(cfg, out, progress_bar=not args.no_progress, resume=resume, command=command)
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    fps = f"{result['fps']:.0f}" if result.get("fps") else "-"
    print(f"{cfg.algo}/{cfg.task}/{cfg.wrapper} on {cfg.scenario}: {result['timesteps']} timesteps in "
          f"{result['wall_time_s']:.1f} s (SB3 fps {fps}); models in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
