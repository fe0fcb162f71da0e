"""The one episode loop: a policy (``controllers.policy.Policy``) acting on a ``transport_v1``
ParallelEnv from a seeded reset, with hooks for what a caller records.

Every rollout in the project goes through ``rollout``: the evaluation (``experiments.evaluate``),
the paper reproduction (``experiments.reproduce_paper``), the demonstration datasets
(``baselines.bc``) and the expert's timing (``benchmarks.bench_expert``). What they differ in --
frames, trajectories, dataset rows, executed-action noise, an early stop, timers -- is a
``RolloutObserver``. The module lives beside the policy interface and imports no simulator: it
receives the env (anything with PettingZoo's parallel ``reset``/``step``/``agents`` and an
``unwrapped.snapshot()``).

The loop, per episode:

1. ``env.reset(seed=seed)``; a policy with its own generator (an ``rng`` attribute,
   ``RandomPolicy``) gets ``np.random.default_rng(seed)``, so each episode is reproducible on
   its own; ``start`` = the snapshot; every observer's ``on_reset``.
2. While ``env.agents``: ``predict`` on the (3, D) observations in agent order
   (``episode_start`` true on the first step only, ``deterministic`` as given), timed with
   ``time.perf_counter``; each observer's ``on_action`` may replace the actions to execute;
   ``env.step``; each observer's ``on_step``, and the episode ends early if one returns true.
3. ``end`` = the snapshot; the result is a ``Rollout``.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from envs.transport.snapshot import Snapshot

    from .policy import Policy


class RolloutObserver:
    """Hooks of ``rollout``; override the ones you need (each default does nothing). Observers
    are called in the order given."""

    def on_reset(self, env, observation: np.ndarray) -> None:
        """After the seeded reset, before the first ``predict``; ``observation`` is (3, D)."""

    def on_action(self, env, observation: np.ndarray, actions: np.ndarray) -> np.ndarray:
        """After ``predict`` (``actions`` (3, 2) for ``observation`` (3, D)), before the step:
        returns the actions to execute (default: ``actions`` unchanged)."""
        return actions

    def on_step(self, env, actions: np.ndarray, rewards: dict, infos: dict) -> bool:
        """After each step (``actions`` as executed, PettingZoo's per-agent ``rewards`` and
        ``infos``); return true to end the episode now."""
        return False


@dataclasses.dataclass
class Rollout:
    """What ``rollout`` returns about one episode."""

    seed: int
    """The reset seed."""
    steps: int
    """Env steps taken."""
    predict_s: list[float]
    """Per step, the wall-clock time of the ``predict`` call [s] (the only non-deterministic figure)."""
    info: dict
    """The last step's info of the first agent ({} without a step)."""
    start: Snapshot
    """The env's snapshot after the reset."""
    end: Snapshot
    """The env's snapshot at the episode's end."""

    @property
    def success(self) -> bool:
        """Whether the last step's info reports ``is_success``."""
        return bool(self.info.get("is_success", False))


class FrameRecorder(RolloutObserver):
    """Appends to ``frames`` the rendered frame (``env.render()``, an rgb_array env) at full size
    after the reset and after every ``every``-th step."""

    def __init__(self, frames: list, every: int = 10):
        if not (isinstance(every, int) and not isinstance(every, bool) and every >= 1):
            raise ValueError(f"FrameRecorder.every must be an integer >= 1, got {every!r}")
        self.frames = frames
        self.every = every
        self._steps = 0

    def on_reset(self, env, observation):
        self._steps = 0
        self.frames.append(env.render())

    def on_step(self, env, actions, rewards, infos):
        self._steps += 1
        if self._steps % self.every == 0:
            self.frames.append(env.render())
        return False


class RenderText(RolloutObserver):
    """Puts the policy's ``phase`` (when it has one that is not None: the expert's "approach",
    "transport", ...) into the env's ``render_text`` overlay after the reset and after every
    ``predict``, so the frames rendered after the step show it. Place it before a
    ``FrameRecorder``."""

    def __init__(self, policy):
        self.policy = policy

    def _update(self, env) -> None:
        phase = getattr(self.policy, "phase", None)
        text = env.unwrapped.render_text
        if phase is None:
            text.pop("phase", None)
        else:
            text["phase"] = str(phase)

    def on_reset(self, env, observation):
        self._update(env)

    def on_action(self, env, observation, actions):
        self._update(env)
        return actions


class PhaseTimer(RolloutObserver):
    """Time spent in each of the policy's phases (its ``phase`` after every ``predict``: the
    expert's "calculate", "approach", "transport", "backoff"; nothing for a policy without
    one): ``seconds`` maps a phase to its steps x the env's ``control_dt`` [s]."""

    def __init__(self, policy):
        self.policy = policy
        self.steps: dict[str, int] = {}
        self.control_dt = 0.0

    def on_reset(self, env, observation):
        self.steps = {}
        self.control_dt = env.unwrapped.physics.control_dt

    def on_action(self, env, observation, actions):
        phase = getattr(self.policy, "phase", None)
        if phase is not None:
            self.steps[str(phase)] = self.steps.get(str(phase), 0) + 1
        return actions

    @property
    def seconds(self) -> dict[str, float]:
        return {phase: n * self.control_dt for phase, n in self.steps.items()}


class StepLimit(RolloutObserver):
    """Ends the episode after ``max_steps`` steps (an early stop: the env's ``max_cycles``, and so
    its observations' ``time_fraction``, stay as they are)."""

    def __init__(self, max_steps: int):
        if isinstance(max_steps, bool) or not (isinstance(max_steps, int) and max_steps >= 1):
            raise ValueError(f"StepLimit.max_steps must be an integer >= 1, got {max_steps!r}")
        self.max_steps = max_steps
        self._steps = 0

    def on_reset(self, env, observation):
        self._steps = 0

    def on_step(self, env, actions, rewards, infos):
        self._steps += 1
        return self._steps >= self.max_steps


class PoseRecorder(RolloutObserver):
    """The robots' and the object's poses from the reset on, one row per snapshot: ``robot_poses``
    (T, 3, 3) and ``object_pose`` (T, 3) lists of (x [m], y [m], theta [rad]) arrays."""

    def __init__(self):
        self.robot_poses: list[np.ndarray] = []
        self.object_pose: list[np.ndarray] = []

    def _record(self, env) -> None:
        snap = env.unwrapped.snapshot()
        self.robot_poses.append(snap.robot_poses.copy())
        self.object_pose.append(snap.object_pose.copy())

    def on_reset(self, env, observation):
        self.robot_poses.clear()
        self.object_pose.clear()
        self._record(env)

    def on_step(self, env, actions, rewards, infos):
        self._record(env)
        return False


def rollout(env, policy: Policy, seed: int, observers: Sequence[RolloutObserver] = (),
            deterministic: bool = True) -> Rollout:
    """One episode of ``policy`` in the ParallelEnv ``env`` from ``reset(seed=seed)``, with the
    ``observers``' hooks (see the module docstring for the order). Returns its ``Rollout``."""
    obs, _ = env.reset(seed=seed)
    if hasattr(policy, "rng"):
        policy.rng = np.random.default_rng(seed)
    agents = list(env.possible_agents)
    start = env.unwrapped.snapshot()
    batch = np.stack([obs[a] for a in agents])
    for observer in observers:
        observer.on_reset(env, batch)
    state: Any = None
    episode_start = True
    predict_s: list[float] = []
    info: dict = {}
    while env.agents:
        tic = time.perf_counter()
        actions, state = policy.predict(batch, state=state, episode_start=episode_start, deterministic=deterministic)
        predict_s.append(time.perf_counter() - tic)
        episode_start = False
        for observer in observers:
            actions = observer.on_action(env, batch, actions)
        obs, rewards, _, _, infos = env.step({a: actions[i] for i, a in enumerate(agents)})
        info = infos[agents[0]]
        stop = False
        for observer in observers:
            stop = bool(observer.on_step(env, actions, rewards, infos)) or stop
        if stop:
            break
        batch = np.stack([obs[a] for a in agents])
    return Rollout(seed=seed, steps=len(predict_s), predict_s=predict_s, info=info, start=start,
                   end=env.unwrapped.snapshot())
