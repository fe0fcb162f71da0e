"""The ``track`` task: the paper's planner supplies per-robot references; a learned controller
tracks them.

``ReferenceGenerator`` runs the expert's planner and state machine (``ExpertPolicy.reference``:
calculate, approach, transport, re-plan, back off) on the env's privileged snapshot and hands
out each step's (3, 6) reference rows (x_w, y_w, theta_w, v_w, omega_w, vdot_w). The sliding-mode
controllers that the expert would use on the same rows are ``ReferenceGenerator.smc_action``.

``TrackingParallelEnv`` wraps a ``transport_v1`` ParallelEnv: every agent's observation gets
``REFERENCE_FIELDS`` appended (its reference expressed relative to the robot), and every
agent's reward gets the tracking penalty ``TrackingWeights`` added to the team reward. It lives
outside ``envs/`` because it depends on the planner (``controllers``).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from controllers.expert import PHASES, ExpertParams, ExpertPolicy
from envs.transport.angles import wrap_angle

REFERENCE_FIELDS = ("ref_x", "ref_y", "ref_cos", "ref_sin", "ref_v", "ref_omega")
"""Appended to each agent's observation, in this order: the reference position in the robot
frame (x forward, y left) [m], cos and sin of (theta_w - theta) [-], and the reference speeds
v_w [m/s] and omega_w [rad/s]."""


@dataclasses.dataclass(frozen=True)
class TrackingWeights:
    """The ``track`` task's per-agent reward terms (per step), and its two training options.

    The defaults are the task as evaluated: a linear penalty, no bonus, the paper's
    time-indexed references and no early end. The training options (``terminate_distance``,
    ``reference_hold``) make a lagging learner's episodes short and its references patient;
    evaluations leave them off (``for_evaluation``)."""

    position: float = 2.0
    """Per metre of the robot's distance to its reference position [1/m]."""
    heading: float = 0.2
    """Per radian of |wrap(theta_w - theta)| [1/rad]."""
    bonus: float = 0.0
    """Per step, times exp(-(e / scale)^2) of the robot's position error e: a bounded
    per-robot tracking reward, ``bonus`` on the reference and almost 0 beyond 2 ``scale`` [-]."""
    scale: float = 0.1
    """The bonus's length scale [m] (> 0)."""
    terminate_distance: float | None = None
    """Training option: the episode ends (terminated, not a success; ``infos[a]
    ["tracking_terminated"]``) after a step that leaves some robot farther than this from its
    reference [m]. None: never."""
    reference_hold: float | None = None
    """Training option: the reference generator's ``ExpertParams.reference_hold`` [m] (its
    clock stops while a robot lags by more). None: the paper's time-indexed references."""
    held_bonus: bool = True
    """Training option, with ``reference_hold``: whether the bonus is paid on a step that ends
    with some robot farther than ``reference_hold`` from its reference (a step on which the
    references wait). False: no robot gets the bonus on such a step, so a team cannot collect
    it for a whole episode by keeping one robot just far enough behind for the references to
    wait (docs/results.md, the centralized PPO at 5M robot-steps). The penalties are paid
    either way; without ``reference_hold`` it changes nothing."""

    def __post_init__(self) -> None:
        if not isinstance(self.held_bonus, bool):
            raise ValueError(f"TrackingWeights.held_bonus must be a bool, got {self.held_bonus!r}")
        for name in ("position", "heading", "bonus", "scale", "terminate_distance", "reference_hold"):
            value = getattr(self, name)
            if value is None and name in ("terminate_distance", "reference_hold"):
                continue
            positive = name in ("scale", "terminate_distance", "reference_hold")
            if not (isinstance(value, (int, float)) and math.isfinite(value) and (value > 0 if positive else value >= 0)):
                kind = "None or finite and > 0" if name in ("terminate_distance", "reference_hold") else \
                    "finite and > 0" if positive else "finite and >= 0"
                raise ValueError(f"TrackingWeights.{name} must be {kind}, got {value!r}")

    def for_evaluation(self) -> TrackingWeights:
        """The same reward without the training options."""
        return dataclasses.replace(self, terminate_distance=None, reference_hold=None, held_bonus=True)

    def expert(self, params: ExpertParams) -> ExpertParams:
        """``params`` with this task's ``reference_hold`` (unchanged when it is None)."""
        return params if self.reference_hold is None else dataclasses.replace(params, reference_hold=self.reference_hold)

    def penalized(self, reward, position, heading, withheld=False):
        """The ``track`` reward: ``reward`` (the team reward) minus ``position`` x the position
        error [m] minus ``heading`` x the heading error [rad], plus ``bonus`` x
        exp(-(position / scale)^2) when the bonus is on and not ``withheld`` (a bool, or an
        array shaped as ``position``: ``withheld(errors)`` of the team's errors); scalars or
        arrays alike (the same float operations in the same order, so one world and a batch
        agree bit for bit)."""
        out = reward - self.position * position - self.heading * heading
        if self.bonus:  # math.exp per entry: NumPy's vectorised exp may differ in the last bit
            gauss = np.array([math.exp(-((float(e) / self.scale) ** 2)) for e in np.ravel(position)])
            term = self.bonus * (gauss.reshape(np.shape(position)) if np.ndim(position) else gauss[0])
            out = out + (np.where(withheld, 0.0, term) if np.any(withheld) else term)
        return out

    def withheld(self, position) -> bool | np.ndarray:
        """Whether the step's bonus is withheld from every robot (``held_bonus`` False): some
        robot's ``position`` error (last axis, [m]) beyond ``reference_hold``, the step on which
        the references wait. Always False with ``held_bonus`` True or without ``reference_hold``."""
        return _beyond(position, None if self.held_bonus else self.reference_hold)

    def lost(self, position) -> bool | np.ndarray:
        """Whether the step ends the episode early: some robot's ``position`` error (last axis,
        [m]) beyond ``terminate_distance`` (always False when it is None)."""
        return _beyond(position, self.terminate_distance)


def _beyond(position, limit: float | None) -> bool | np.ndarray:
    """Whether some entry of ``position`` (last axis) exceeds ``limit``: a bool for one world's
    (3,) errors, an (N,) bool array for (N, 3); always False when ``limit`` is None."""
    if limit is None:
        return np.zeros(np.shape(position)[:-1], dtype=bool) if np.ndim(position) > 1 else False
    far = np.any(np.asarray(position) > limit, axis=-1)
    return far if np.ndim(position) > 1 else bool(far)


def reference_bounds(p) -> np.ndarray:
    """(6,) float32 bounds of ``REFERENCE_FIELDS`` for ``ObservationParams`` ``p``: ±position_bound
    for the position, ±1 for cos/sin, ±velocity_bound and ±angular_velocity_bound for v_w, omega_w."""
    return np.array([p.position_bound, p.position_bound, 1.0, 1.0, p.velocity_bound, p.angular_velocity_bound],
                    dtype=np.float32)


def tracking_space(layout, bounds: np.ndarray) -> spaces.Box:
    """The ``track`` task's per-agent observation Box: the base env's ``ObservationLayout``
    bounds, then ``±bounds`` (``reference_bounds``) for ``REFERENCE_FIELDS``."""
    low = np.concatenate([layout.low, -bounds]).astype(np.float32)
    high = np.concatenate([layout.high, bounds]).astype(np.float32)
    return spaces.Box(low, high, dtype=np.float32)


class ReferenceGenerator:
    """The paper's planner as a reference source, one per env.

    Args:
        env: a ``transport_v1`` env (parallel or wrapped); only ``env.unwrapped.snapshot()`` is read.
        params: the expert's settings (planner, state machine, and the SMC preset of
            ``smc_action``).

    Call ``update(snap)`` exactly once per env step (and once after reset): it advances the
    state machine. While the expert would back off (planning failed), the rows are the back-off
    motion (current pose, v = back-off speed) so a tracking controller backs off too.
    """

    def __init__(self, env, params: ExpertParams = ExpertParams()):
        self.expert = ExpertPolicy(env, params)
        self.rows: np.ndarray | None = None
        self.bounds = reference_bounds(getattr(env, "unwrapped", env).obs_params)
        """Bounds of the ``features`` (``reference_bounds`` of the env's observation parameters)."""

    @property
    def transport_errors(self) -> list[np.ndarray]:
        """Per transport step, the (3,) robot position errors to the reference [m]."""
        return self.expert.transport_errors

    @property
    def reference_errors(self) -> list[np.ndarray]:
        """Per step with a planner reference (approach and transport), the (3,) position errors [m]."""
        return self.expert.reference_errors

    @property
    def phase(self) -> str:
        return self.expert.phase

    @property
    def phase_index(self) -> int:
        """The planner's phase as its index in ``controllers.expert.PHASES``."""
        return PHASES.index(self.expert.phase)

    @property
    def replans(self) -> int:
        return self.expert.replans

    def reset(self) -> None:
        self.expert.reset()
        self.rows = None

    def update(self, snap) -> np.ndarray:
        """This step's (3, 6) reference rows in robot order (see ``ExpertPolicy.reference``)."""
        rows = self.expert.reference(snap)
        if rows is None:
            v, w = self.expert.backoff_command(snap)
            poses = snap.robot_poses
            dt = snap.control_dt
            rows = np.column_stack([poses[:, 0] + v * dt * np.cos(poses[:, 2]), poses[:, 1] + v * dt * np.sin(poses[:, 2]),
                                    poses[:, 2], v, w, np.zeros(3)])
        self.rows = np.array(rows, dtype=float)
        return self.rows

    def features(self, snap, rows: np.ndarray) -> np.ndarray:
        """(3, 6) float32 ``REFERENCE_FIELDS`` per robot, clipped to ``±self.bounds``."""
        poses = snap.robot_poses
        c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
        dx, dy = rows[:, 0] - poses[:, 0], rows[:, 1] - poses[:, 1]
        dth = rows[:, 2] - poses[:, 2]
        out = np.column_stack([c * dx + s * dy, -s * dx + c * dy, np.cos(dth), np.sin(dth), rows[:, 3], rows[:, 4]])
        return np.clip(out, -self.bounds, self.bounds).astype(np.float32)

    def observe(self, snap, observation: np.ndarray) -> np.ndarray:
        """The ``track`` task's observation, built here only (for training by
        ``TrackingParallelEnv`` and for evaluation by ``LearnedPolicy``): advances the state
        machine one step (``update``) and returns the (3, D + 6) float32 rows of ``observation``
        (the base env's (3, D) observations in robot order) followed by their ``features``."""
        rows = self.update(snap)
        return np.concatenate([np.asarray(observation, dtype=np.float32), self.features(snap, rows)], axis=1)

    def track(self, snap, observation: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One step of the ``track`` task for one world (``TrackingParallelEnv`` and the batched
        ``baselines.vector.TrackingVectorEnv`` both call this): ``observe`` (advancing the state
        machine), then the robots' ``errors`` to the new rows. Returns the (3, D + 6) float32
        observations, the (3,) position errors [m] and the (3,) |heading errors| [rad]."""
        observed = self.observe(snap, observation)
        position, heading = self.errors(snap, self.rows)
        return observed, position, heading

    @staticmethod
    def errors(snap, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per robot: position error [m] and |heading error| [rad] to ``rows``."""
        poses = snap.robot_poses
        position = np.hypot(rows[:, 0] - poses[:, 0], rows[:, 1] - poses[:, 1])
        heading = np.abs(wrap_angle(rows[:, 2] - poses[:, 2]))
        return position, heading

    def smc_action(self, snap) -> np.ndarray:
        """The paper's controllers (kinematic SMC + adaptive ISMC in torque mode) on the current
        rows: the expert's own action for this step, the ``track`` task's demonstrator."""
        if self.rows is None:
            raise RuntimeError("smc_action() before update()")
        return self.expert.control(snap, self.rows)


class TrackingParallelEnv(ParallelEnv):
    """A ``transport_v1`` ParallelEnv with each robot's planner reference in its observation.

    Observation: the base env's (71 entries by default) followed by ``REFERENCE_FIELDS`` (6),
    bounded by ``reference_bounds`` and clipped.

    Reward per agent: the base team reward minus ``weights.position`` x its position error [m]
    minus ``weights.heading`` x its heading error [rad], both to the reference of the new step,
    plus ``weights.bonus`` x exp(-(error / ``weights.scale``)^2) (``TrackingWeights.penalized``;
    withheld from every agent on a waiting step with ``weights.held_bonus`` False).
    ``infos[a]`` adds ``tracking_error_m`` [m] and ``heading_error_rad`` [rad] (that agent's) and
    ``phase_index`` (int: the planner's phase as its index in ``controllers.expert.PHASES``), so
    every info entry stays a flat number, as in the base env.

    Actions, seeding: those of the base env (the planner is deterministic). Episode end: the base
    env's, and with ``weights.terminate_distance`` (a training option) also a step that leaves
    some robot farther than that from its reference: every agent terminated, not a success,
    ``infos[a]["tracking_terminated"]`` True (the key is present, False otherwise, only with the
    option). ``weights.reference_hold`` is passed to the planner (``ExpertParams.reference_hold``).
    """

    metadata = {"name": "transport_track_v0", "render_modes": ["human", "rgb_array"], "is_parallelizable": True,
                "render_fps": 10}

    def __init__(self, env, weights: TrackingWeights = TrackingWeights(), expert: ExpertParams = ExpertParams()):
        if not isinstance(weights, TrackingWeights):
            raise TypeError(f"weights must be a TrackingWeights, got {type(weights).__name__}")
        self.env = env
        self.weights = weights
        base = env.unwrapped
        self.possible_agents = list(env.possible_agents)
        self.agents: list[str] = []
        self.render_mode = env.render_mode
        self.generator = ReferenceGenerator(env, weights.expert(expert))
        self._obs_space = tracking_space(base.observation_layout, self.generator.bounds)

    @property
    def unwrapped(self):
        return self.env.unwrapped

    def observation_space(self, agent: str) -> spaces.Box:
        return self._obs_space

    def action_space(self, agent: str) -> spaces.Box:
        return self.env.action_space(agent)

    def _augment(self, obs: dict, infos: dict) -> tuple[dict, np.ndarray, np.ndarray]:
        """Advance the planner one step; the observations with their reference features, and the
        robots' position and heading errors (also written into ``infos``)."""
        snap = self.env.unwrapped.snapshot()
        observed, position, heading = self.generator.track(snap, np.stack([obs[a] for a in self.possible_agents]))
        out = {a: observed[i] for i, a in enumerate(self.possible_agents)}
        for i, a in enumerate(self.possible_agents):
            if a in infos:
                infos[a].update(tracking_error_m=float(position[i]), heading_error_rad=float(heading[i]),
                                phase_index=self.generator.phase_index)
        return out, position, heading

    def reset(self, seed: int | None = None, options: dict | None = None):
        obs, infos = self.env.reset(seed=seed, options=options)
        self.generator.reset()
        self.agents = list(self.env.agents)
        obs, _, _ = self._augment(obs, infos)
        if self.weights.terminate_distance is not None:
            for a in infos:
                infos[a]["tracking_terminated"] = False
        return obs, infos

    def step(self, actions):
        if not self.agents and self.env.agents:
            raise RuntimeError("step() called after the episode ended (a robot lost its reference): call reset()")
        obs, rewards, terminations, truncations, infos = self.env.step(actions)
        self.agents = list(self.env.agents)
        obs, position, heading = self._augment(obs, infos)
        withheld = self.weights.withheld(position)
        for i, a in enumerate(self.possible_agents):
            if a in rewards:
                rewards[a] = float(self.weights.penalized(rewards[a], position[i], heading[i], withheld))
        if self.weights.terminate_distance is not None:
            lost = self.weights.lost(position) and bool(self.agents)  # an episode still running
            for a in infos:
                infos[a]["tracking_terminated"] = lost
            if lost:
                terminations = {a: True for a in terminations}
                self.agents = []
        return obs, rewards, terminations, truncations, infos

    def state(self) -> np.ndarray:
        return self.env.state()

    def render(self):
        return self.env.render()

    def close(self) -> None:
        self.env.close()
