"""Behaviour cloning from the expert: demonstration datasets and a small supervised trainer.

``collect_demonstrations`` runs the expert (for ``transport``) or the paper's sliding-mode
controllers on the planner's references (for ``track``) and stores every step in an npz file;
``behaviour_clone`` fits an SB3 actor-critic policy to it. (The ``imitation`` library is not
used: it pins gymnasium 0.29 and SB3 2.2.)

The dataset (``DEMO_KEYS``; N steps, D per-agent observation entries):

* ``observations`` (N, 3, D) float32: each agent's observation before the step;
* ``actions`` (N, 3, 2) float32: the expert's (noise-free) action, in [-1, 1];
* ``rewards`` (N, 3) float32: each agent's reward for the step;
* ``episode_starts`` (N,) bool: true on each episode's first step;
* ``scenario_seeds`` (N,) int64: the reset seed of the step's episode;
* ``episode_success`` (E,) bool and ``episode_seeds`` (E,) int64, per episode.

State diversity (DART, Laskey et al. 2017): with ``noise > 0`` the executed action is the
expert's plus Gaussian noise of that standard deviation (clipped to [-1, 1]) while the stored
label is the clean action, so the data covers the states the clone drifts into. On a fixed
scenario (paper_convex) it is also what makes the episodes differ.
"""

from __future__ import annotations

import dataclasses
import math
import os
import pathlib

import numpy as np

from controllers.rollout import RolloutObserver, StepLimit, rollout
from envs.files import atomic_save

DEMO_KEYS = ("observations", "actions", "rewards", "episode_starts", "scenario_seeds", "episode_success", "episode_seeds")


def collect_demonstrations(make_env, steps: int, seed: int, noise: float = 0.0, max_episode_steps: int | None = None) -> dict:
    """Expert episodes until at least ``steps`` steps are recorded (whole episodes).

    Args:
        make_env: no-argument factory of the task's ParallelEnv (``tasks.make_parallel``).
        steps: the number of steps to record (the last episode is completed).
        seed: episode k is reset with ``seed + k``; the action noise comes from
            ``np.random.default_rng(seed)``.
        noise: standard deviation of the executed-action noise (see the module docstring).
        max_episode_steps: stop an episode after this many steps (None: the env's own end).

    Returns the dataset dict (``DEMO_KEYS``).
    """
    if not (isinstance(steps, int) and steps >= 1):
        raise ValueError(f"steps must be an integer >= 1, got {steps!r}")
    if not (math.isfinite(noise) and noise >= 0):
        raise ValueError(f"noise must be finite and >= 0, got {noise!r}")
    from controllers.expert import ExpertPolicy

    env = make_env()
    generator = getattr(env, "generator", None)  # the track task's reference generator
    demonstrator = ExpertPolicy(env) if generator is None else _SMCDemonstrator(env, generator)
    recorder = _DemonstrationRecorder(noise, np.random.default_rng(seed))
    observers = [recorder] if max_episode_steps is None else [recorder, StepLimit(max_episode_steps)]
    k = 0
    while len(recorder.observations) < steps:
        recorder.seed = seed + k
        run = rollout(env, demonstrator, seed + k, observers)
        recorder.episode_success.append(run.success)
        recorder.episode_seeds.append(seed + k)
        k += 1
    env.close()
    r = recorder
    return {
        "observations": np.asarray(r.observations, dtype=np.float32),
        "actions": np.asarray(r.actions, dtype=np.float32),
        "rewards": np.asarray(r.rewards, dtype=np.float32),
        "episode_starts": np.asarray(r.episode_starts, dtype=bool),
        "scenario_seeds": np.asarray(r.scenario_seeds, dtype=np.int64),
        "episode_success": np.asarray(r.episode_success, dtype=bool),
        "episode_seeds": np.asarray(r.episode_seeds, dtype=np.int64),
    }


class _SMCDemonstrator:
    """The ``track`` task's demonstrator behind the policy interface: the paper's controllers on
    the reference rows the tracking env's generator computed for this step (``smc_action``)."""

    def __init__(self, env, generator):
        self._source = env.unwrapped
        self.generator = generator

    def predict(self, observation, state=None, episode_start=None, deterministic: bool = True):
        return self.generator.smc_action(self._source.snapshot()), state


class _DemonstrationRecorder(RolloutObserver):
    """The dataset rows of ``collect_demonstrations`` (``DEMO_KEYS``) as lists; executes the
    demonstrator's action plus clipped Gaussian ``noise`` from ``rng`` (DART). Set ``seed`` before
    each episode; ``collect_demonstrations`` adds a ``StepLimit`` for ``max_episode_steps``."""

    def __init__(self, noise: float, rng: np.random.Generator):
        self.noise, self.rng = noise, rng
        self.seed = 0
        self.observations, self.actions, self.rewards, self.episode_starts, self.scenario_seeds = [], [], [], [], []
        self.episode_success, self.episode_seeds = [], []
        self._n = 0

    def on_reset(self, env, observation):
        self._n = 0

    def on_action(self, env, observation, actions):
        self.observations.append(observation)
        self.actions.append(np.asarray(actions, dtype=np.float32))
        self.episode_starts.append(self._n == 0)
        self.scenario_seeds.append(self.seed)
        if self.noise > 0:
            return np.clip(actions + self.noise * self.rng.standard_normal(actions.shape), -1.0, 1.0)
        return actions

    def on_step(self, env, actions, rewards, infos):
        self.rewards.append([rewards[a] for a in env.possible_agents])
        self._n += 1
        return False


def save_demonstrations(data: dict, path: os.PathLike) -> None:
    """Write ``data`` to ``path`` (npz) atomically: a killed write leaves no file behind."""
    def save(tmp: pathlib.Path) -> None:
        with open(tmp, "wb") as fh:  # a file object: np.savez would append ".npz" to the bare name
            np.savez_compressed(fh, **data)

    atomic_save(save, path)


def load_demonstrations(path: os.PathLike) -> dict:
    """Read and check a dataset written by ``save_demonstrations``."""
    with np.load(path) as f:
        missing = [k for k in DEMO_KEYS if k not in f.files]
        if missing:
            raise ValueError(f"{path}: not a demonstration dataset (missing {', '.join(missing)})")
        data = {k: f[k] for k in DEMO_KEYS}
    n = len(data["observations"])
    for key in ("actions", "rewards", "episode_starts", "scenario_seeds"):
        if len(data[key]) != n:
            raise ValueError(f"{path}: {key} has {len(data[key])} rows, observations {n}")
    if n == 0 or not data["episode_starts"][0]:
        raise ValueError(f"{path}: empty, or the first row does not start an episode")
    return data


@dataclasses.dataclass(frozen=True)
class BCParams:
    """Supervised training of the policy on a dataset."""

    epochs: int = 30
    """Passes over the training rows."""
    batch_size: int = 256
    learning_rate: float = 1e-3
    """Adam step size."""
    val_fraction: float = 0.2
    """Fraction of episodes held out for validation (the last ones; at least one is kept for
    training)."""
    gamma: float = 0.99
    """Discount of the Monte-Carlo returns the value head is fitted to (so that PPO fine-tuning
    starts with a critic that matches the cloned actor)."""
    value_weight: float = 0.5
    """Weight of the value loss (the value head only; the actor loss is the MSE of the Gaussian
    mean to the expert action)."""

    def __post_init__(self) -> None:
        for name in ("epochs", "batch_size"):
            if not (isinstance(getattr(self, name), int) and getattr(self, name) >= 1):
                raise ValueError(f"BCParams.{name} must be an integer >= 1, got {getattr(self, name)!r}")
        if not (0 <= self.val_fraction < 1):
            raise ValueError(f"BCParams.val_fraction must be in [0, 1), got {self.val_fraction!r}")
        for name in ("learning_rate", "gamma", "value_weight"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"BCParams.{name} must be finite and >= 0, got {value!r}")


def discounted_returns(rewards: np.ndarray, episode_starts: np.ndarray, gamma: float) -> np.ndarray:
    """Per row, the discounted sum of its episode's rewards from that row on (rewards (N, ...))."""
    out = np.zeros_like(rewards, dtype=np.float64)
    running = np.zeros(rewards.shape[1:])
    for t in range(len(rewards) - 1, -1, -1):
        running = rewards[t] + gamma * running
        out[t] = running
        if episode_starts[t]:
            running = np.zeros(rewards.shape[1:])
    return out.astype(np.float32)


def training_rows(data: dict, wrapper: str, gamma: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(observations, actions, returns, episode index) rows for ``wrapper``: one row per step
    with the agents concatenated (``central``), or one per (step, agent) (``shared``)."""
    obs, act = data["observations"], data["actions"]
    ret = discounted_returns(data["rewards"], data["episode_starts"], gamma)
    episode = np.cumsum(data["episode_starts"]) - 1
    n, m = obs.shape[:2]
    if wrapper == "central":
        return obs.reshape(n, -1), act.reshape(n, -1), ret.mean(axis=1), episode
    if wrapper == "shared":
        return obs.reshape(n * m, -1), act.reshape(n * m, -1), ret.reshape(-1), np.repeat(episode, m)
    raise ValueError(f"wrapper must be 'central' or 'shared', got {wrapper!r}")


def behaviour_clone(policy, data: dict, wrapper: str, params: BCParams = BCParams(), seed: int = 0,
                    log=None) -> dict:
    """Fit an SB3 ``ActorCriticPolicy`` (PPO's) to the dataset, in place.

    The actor's Gaussian mean is fitted to the expert action (MSE), the value head to the
    discounted returns. Episodes are split into training and validation (``val_fraction``,
    the last episodes). ``log(epoch, train_loss, val_loss)`` is called after every epoch.

    Returns ``{"train_loss": [...], "val_loss": [...], "initial_val_loss": float,
    "train_rows": int, "val_rows": int}`` (action MSE per epoch; val_loss before any update is
    ``initial_val_loss``; None where there is no validation split, i.e. fewer than two episodes
    or ``val_fraction`` rounding to none).
    """
    import torch

    obs, act, ret, episode = training_rows(data, wrapper, params.gamma)
    if obs.shape[1] != policy.observation_space.shape[0] or act.shape[1] != policy.action_space.shape[0]:
        raise ValueError(f"dataset rows (obs {obs.shape[1]}, action {act.shape[1]}) do not fit the policy "
                         f"(obs {policy.observation_space.shape[0]}, action {policy.action_space.shape[0]}): "
                         "was it collected for another task?")
    n_episodes = int(episode.max()) + 1
    n_val = min(int(round(params.val_fraction * n_episodes)), n_episodes - 1)
    val = episode >= n_episodes - n_val
    device = policy.device
    tensors = lambda mask: tuple(torch.as_tensor(x[mask], device=device) for x in (obs, act, ret))
    train_t, val_t = tensors(~val), tensors(val)
    optimizer = torch.optim.Adam(policy.parameters(), lr=params.learning_rate)
    gen = torch.Generator().manual_seed(seed)

    def losses(o, a, r):
        dist = policy.get_distribution(o)
        mean = dist.distribution.mean
        action_loss = torch.mean((mean - a) ** 2)
        value_loss = torch.mean((policy.predict_values(o).flatten() - r) ** 2)
        return action_loss, value_loss

    def evaluate(t) -> float | None:
        if len(t[0]) == 0:
            return None
        policy.set_training_mode(False)
        with torch.no_grad():
            return float(losses(*t)[0])

    history = {"train_loss": [], "val_loss": [], "initial_val_loss": evaluate(val_t),
               "train_rows": int(len(train_t[0])), "val_rows": int(len(val_t[0]))}
    scale = float(np.std(ret)) or 1.0  # keep the value loss on the action loss's scale
    for epoch in range(params.epochs):
        policy.set_training_mode(True)
        order = torch.randperm(len(train_t[0]), generator=gen)
        total, count = 0.0, 0
        for start in range(0, len(order), params.batch_size):
            idx = order[start:start + params.batch_size]
            o, a, r = (x[idx] for x in train_t)
            action_loss, value_loss = losses(o, a, r)
            loss = action_loss + params.value_weight * value_loss / scale**2
            optimizer.zero_grad()
            loss.backward()
            optimizer.step()
            total += float(action_loss.detach()) * len(idx)
            count += len(idx)
        history["train_loss"].append(total / max(count, 1))
        history["val_loss"].append(evaluate(val_t))
        if log is not None:
            log(epoch, history["train_loss"][-1], history["val_loss"][-1])
    policy.set_training_mode(False)
    return history
