"""The scripted expert: the paper's three processes as a state machine driving the env's robots.

Phases (``ExpertPolicy.phase``), after Dai, Qian, Lee (2018) Section 3:

1. ``"calculate"`` (Section 3.1, with the plans of 3.2 and 3.3): ``make_plan`` of
   ``controllers.planning.strategy``, a pure function of the snapshot: plan the object's route to
   the goal and take the direction of its first leg; list the feasible formations of the paper's
   construction (Eqs. 4-25, ``ranked_formations``, on the object and, for a concave one, on its
   convex hull) and rank them by a cost (``strategy.formation_cost``); for the first that plans,
   assign the robots by least total path length with the leader pinned (``assign_robots``), plan
   the rigid formation's transport reference (Section 3.3, ``strategy.plan_formation_transport``:
   ``plan_transport`` with a lead-in leg along its push direction, or a re-orienting stage) and
   the robots' timed, mutually collision-free Theta* approaches to the proper points (Section
   3.2, ``plan_approach``), ending facing the transport reference's initial headings.
   docs/expert.md says why each addition is there.
2. ``"approach"``: track the approach references.
3. ``"transport"``: track the formation's transport reference until the env reports success.
4. ``"backoff"``: when nothing could be planned, robots next to the object back away from it,
   then ``"calculate"`` again.

Each phase's per-robot reference rows (x, y, theta, v, omega, vdot) go through the kinematic
sliding-mode controller (Eqs. 26-36), saturated at the snapshot's ``robot_params.v_max`` /
``omega_max``, to (v, omega); in torque mode the adaptive integral
sliding-mode controller (Eqs. 37-44) turns them into wheel torques. Planning runs only at phase
changes; a control step costs well under 1 ms (``benchmarks/bench_expert.py``).

Re-planning (back to ``"calculate"``, ``ExpertPolicy.replans`` counts them) when transport goes
wrong: both followers have lost contact with the object for ``contact_timeout``; a robot is farther
than ``stuck_distance`` from its reference (stuck or shoved); the object's centroid drifts more
than ``drift_distance`` from its reference or turns ``drift_angle`` off it; or the reference
ended and the object is not at the goal. When planning fails from where the robots stand (for
example a robot pressed against the object inside the planner's inflated geometry), the robots
next to the object back away from it for ``backoff_time`` and planning is tried again.

The expert reads the world only through ``env.unwrapped.snapshot()`` (the env's documented
privileged interface): never pymunk objects, never observation slices.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING

import numpy as np
import shapely

from envs.transport.angles import wrap_angle
from envs.transport.params import GRAVITY

if TYPE_CHECKING:
    from envs.transport.snapshot import Snapshot

from .dynamic import AdaptiveISMC
from .kinematic import kinematic_smc
from .planning import NoFormationError, NoPathError
from .planning.geometry import obstacle_distance, obstacle_shape
from .planning.strategy import DEFAULT_STRATEGY, Plan, PlanningError, StrategyParams, make_plan
from .presets import ControllerPreset, get_preset

__all__ = ["PHASES", "ExpertParams", "ExpertPolicy", "Plan", "PlanningError"]

PHASES = ("calculate", "approach", "transport", "backoff")
"""The expert's phases (``ExpertPolicy.phase``), numbered by their index here (the tracking env
reports ``PHASES.index(phase)`` as the flat info entry ``phase_index``)."""


@dataclasses.dataclass(frozen=True)
class ExpertParams:
    """Settings of the scripted expert."""

    preset: str = "tuned"
    """Controller preset (``controllers.presets``): ``"tuned"`` or ``"paper"``."""
    strategy: StrategyParams = DEFAULT_STRATEGY
    """The planning strategy's knobs (grid, formation, approach, transport, formation costs,
    re-orienting stages): ``controllers.planning.strategy``."""
    settle_time: float = 1.0
    """Extra time after the approach reference ends before transport starts [s]."""
    arrival_tolerance: float = 0.03
    """Largest position error [m] at which a robot counts as on its proper point."""
    approach_timeout: float = 10.0
    """Transport starts anyway this long after the approach reference ended [s]."""
    contact_timeout: float = 4.0
    """Both followers without object contact this long during transport trigger a re-plan [s]
    (one follower alone may lose contact while the other pushes the object along its
    reference: the drift checks catch it when that stops working)."""
    stuck_distance: float = 0.15
    """A robot this far from its reference triggers a re-plan [m]."""
    drift_distance: float = 0.12
    """The object's centroid this far from its reference triggers a re-plan [m]."""
    drift_angle: float = 0.35
    """The object's rotation this far from its reference triggers a re-plan [rad]."""
    seek_rate: float = 0.01
    """Speed at which a follower without object contact moves ahead of its reference [m/s]."""
    seek_max: float = 0.06
    """Largest such lead [m]."""
    overtime: float = 5.0
    """After the transport reference ends, wait this long for success before re-planning [s]."""
    backoff_time: float = 2.0
    """When planning fails, every robot within 2R of the object drives straight away from it
    (forward or in reverse, whichever its heading allows; the others stand still) for this
    long, then planning is tried again [s]."""
    backoff_max: float = 16.0
    """The back-off doubles after each planning failure in a row, up to this long [s] (planning
    can take a second when every candidate fails; a hopeless state is not re-planned every 2 s)."""
    backoff_speed: float = 0.5
    """Back-off speed as a fraction of v_max [-]."""
    backoff_clearance: float = 0.05
    """A backing robot stops where its centre, this much further along its way [m], would come
    within R of a wall or an obstacle (it backs away from the object, not into them)."""
    load_feedforward: float = 1.0
    """Torque mode, transport phase: the fraction [-] of the object's nominal Coulomb load
    (``object_friction`` x ``object_mass`` x g from the snapshot [N]) that the followers in
    contact with the object, moving forward on their reference, feed forward to their wheels
    (``AdaptiveISMC.step(load=)``: the known part of Eq. 3's tau_d), half each, along their
    headings. Without it (0, the paper's ISMC alone) the followers stand still
    against the object's static friction for the first 1-2 s of a push while the integral
    builds up, fall 4 cm behind and overshoot. Velocity mode ignores it (the env's wheel servo
    carries the load)."""
    reference_hold: float | None = None
    """None (default): the paper's time-indexed references. A distance [m]: the reference's
    clock stops on every step that ends with some robot farther than this from its reference
    row, so that the reference waits for a lagging robot instead of running away from it (the
    ``track`` task's training option, ``baselines.tracking``; the expert's own controllers
    never need it). Keep it below ``stuck_distance``, which still triggers a re-plan."""

    def __post_init__(self) -> None:
        get_preset(self.preset)  # validates the name
        if not isinstance(self.strategy, StrategyParams):
            raise ValueError(f"ExpertParams.strategy must be StrategyParams, got {self.strategy!r}")
        for name in ("settle_time", "arrival_tolerance", "approach_timeout", "contact_timeout", "stuck_distance",
                     "drift_distance", "drift_angle", "seek_rate", "seek_max", "overtime", "backoff_time", "backoff_max",
                     "backoff_speed", "backoff_clearance"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"ExpertParams.{name} must be finite and > 0, got {value!r}")
        if not (isinstance(self.load_feedforward, (int, float)) and 0 <= self.load_feedforward <= 2):
            raise ValueError(f"ExpertParams.load_feedforward must lie in [0, 2], got {self.load_feedforward!r}")
        hold = self.reference_hold
        if hold is not None and not (isinstance(hold, (int, float)) and math.isfinite(hold) and hold > 0):
            raise ValueError(f"ExpertParams.reference_hold must be None or finite and > 0 [m], got {hold!r}")


class ExpertPolicy:
    """The paper's method as a policy with SB3's ``predict`` signature.

    Args:
        env: the env (parallel or AEC); only ``env.unwrapped.snapshot()`` is ever called.
        params: ``ExpertParams``.

    Attributes read by evaluation and plots: ``phase``, ``plans`` (every ``Plan`` made this
    episode), ``replans``, ``transport_errors`` (per transport step, the (3,) robot position
    errors to the reference [m]), ``reference_errors`` (the same for every step with a
    reference: approach and transport), ``log`` (per step, a dict: ``time`` [s], ``phase``, ``poses``
    (3, 3), ``velocities`` (3, 2) measured (v, omega), ``object_pose`` (3,), ``reference`` (3, 6)
    rows (x, y, theta, v, omega, vdot) or None while backing off, ``command`` (3, 2) the
    kinematic controller's (v_d, omega_d)).
    """

    def __init__(self, env, params: ExpertParams = ExpertParams()):
        self._source = getattr(env, "unwrapped", env)
        if not callable(getattr(self._source, "snapshot", None)):
            raise TypeError("ExpertPolicy needs an env whose unwrapped form has snapshot()")
        self.params = params
        self.preset: ControllerPreset = get_preset(params.preset)
        self._ismc: AdaptiveISMC | None = None
        self.reset()

    # ------------------------------------------------------------------ interface
    def reset(self) -> None:
        """Forget the episode: back to the calculate phase."""
        self.phase = "calculate"
        self.plans: list[Plan] = []
        self.replans = 0
        self.replan_reasons: list[tuple[float, str]] = []
        """(time [s], why) for every re-plan, including failed planning attempts."""
        self.transport_errors: list[np.ndarray] = []
        self.reference_errors: list[np.ndarray] = []
        """Per step with a reference (approach and transport, not backing off), the (3,) robot
        position errors to it [m]."""
        self.log: list[dict] = []
        self._phase_start = 0.0
        self._held = 0.0
        """Time the reference clock stood still in this phase (``ExpertParams.reference_hold``) [s]."""
        self._no_contact = np.zeros(3)
        self._advance = np.zeros(3)
        self._followers: list[int] = []
        self._plan_failures = 0
        self._object_phi0 = 0.0
        self._referenced = False
        self._failures: dict[tuple, int] = {}
        """Transport failures per formation (keyed by its followers' points in the object's
        frame), so that a formation that keeps failing gives way to another."""
        if self._ismc is not None:
            self._ismc.reset()

    def predict(self, observation=None, state=None, episode_start=None, deterministic: bool = True):
        """(3, 2) actions in [-1, 1] for the three robots, in agent order, and ``state`` unchanged.
        ``episode_start`` true (or any entry true) resets the state machine; the observation is
        not used: the expert reads the env's snapshot."""
        if episode_start is not None and bool(np.any(episode_start)):
            self.reset()
        return self.act(self._source.snapshot()), state

    def act(self, snap: Snapshot) -> np.ndarray:
        """Actions for the snapshot's state (see ``predict``): ``control(snap, reference(snap))``."""
        return self.control(snap, self.reference(snap))

    def reference(self, snap: Snapshot) -> np.ndarray | None:
        """Advance the state machine (planning at phase changes) and return this step's (3, 6)
        reference rows (x [m], y [m], theta [rad], v [m/s], omega [rad/s], vdot [m/s^2]) in
        robot order, or None while backing off. A learned controller can track these rows in
        place of ``control`` (``baselines.tracking``)."""
        if snap.step == 0 and (self.log or self._referenced):
            self.reset()
        self._referenced = True
        if self.phase == "calculate":
            self._calculate(snap)
        rows = self._reference(snap)
        if rows is not None:
            errors = np.hypot(*(snap.robot_poses[:, :2] - rows[:, :2]).T)
            self.reference_errors.append(errors)
            if self.params.reference_hold is not None and errors.max() > self.params.reference_hold:
                self._held += snap.control_dt  # the next step samples the reference where this one did
        return rows

    def backoff_command(self, snap: Snapshot) -> tuple[np.ndarray, np.ndarray]:
        """(v [m/s], omega [rad/s]) per robot while backing off: robots within 2R of the object
        drive straight away from its nearest point (forward or in reverse, whichever their
        heading allows) at ``backoff_speed`` x v_max, unless ``backoff_clearance`` further along
        that way their disc would touch a wall or an obstacle; the others stand still."""
        rp = snap.robot_params
        positions, headings = snap.robot_poses[:, :2], snap.robot_poses[:, 2]
        centres = shapely.points(positions)
        body = shapely.Polygon(snap.object_vertices)
        nearest = shapely.get_coordinates(shapely.shortest_line(centres, body))[1::2]
        away = positions - nearest  # from the object's nearest point
        facing = np.cos(headings) * away[:, 0] + np.sin(headings) * away[:, 1]
        sign = np.where(facing >= 0, 1.0, -1.0)
        ahead = positions + (sign * self.params.backoff_clearance)[:, None] * np.column_stack([np.cos(headings),
                                                                                               np.sin(headings)])
        room = np.min(np.column_stack([ahead, np.asarray(snap.arena) - ahead]), axis=1)
        for ob in snap.obstacles:
            room = np.minimum(room, obstacle_distance(obstacle_shape(ob), ahead))
        backing = (shapely.distance(body, centres) < 2 * rp.radius) & (room > rp.radius)
        v = np.where(backing, sign * self.params.backoff_speed * rp.v_max, 0.0)
        return v, np.zeros(3)

    def push_load(self, snap: Snapshot, rows: np.ndarray | None) -> np.ndarray | None:
        """(3, 2) known load rows (force along the heading [N], yaw moment [N m]) for the
        ISMC in the transport phase: ``load_feedforward`` x object_friction x object_mass x g
        in equal shares per follower, given to each follower that touches the object and whose
        reference moves forward (a follower alone gets only its share, so that it never pushes
        the whole load on one side of the object); None in other phases, without such a
        follower, or with ``load_feedforward`` 0."""
        if self.phase != "transport" or rows is None or self.params.load_feedforward == 0:
            return None
        pushing = [i for i in self._followers if snap.robot_object_contact[i] and rows[i, 3] > 0]
        if not pushing:
            return None
        force = self.params.load_feedforward * snap.object_friction * snap.object_mass * GRAVITY
        load = np.zeros((3, 2))
        load[pushing, 0] = force / len(self._followers)  # a lone pusher gets its half, not the whole
        return load

    def control(self, snap: Snapshot, rows: np.ndarray | None) -> np.ndarray:
        """(3, 2) env actions in [-1, 1] that track ``rows`` (from ``reference``): the kinematic
        SMC (Eqs. 26-36) gives (v_d, omega_d); in torque mode the adaptive ISMC (Eqs. 37-44)
        turns them into wheel torques. ``rows=None`` drives ``backoff_command``."""
        rp = snap.robot_params
        if self._ismc is None or self._ismc.robot != rp:
            self._ismc = AdaptiveISMC(self.preset.dynamic, robot=rp, n_robots=3)
        if rows is None:
            v, w = self.backoff_command(snap)
        else:
            v, w = kinematic_smc(snap.robot_poses, rows[:, :3], rows[:, 3], rows[:, 4], rows[:, 5], self.preset.kinematic,
                                 v_max=rp.v_max, omega_max=rp.omega_max)
        self.log.append({"time": snap.time, "phase": self.phase, "poses": snap.robot_poses.copy(),
                         "velocities": snap.robot_velocities.copy(), "object_pose": snap.object_pose.copy(),
                         "reference": None if rows is None else rows.copy(), "command": np.column_stack([v, w])})
        if snap.action_mode == "velocity":
            action = np.column_stack([v / rp.v_max, w / rp.omega_max])
        else:
            tau = self._ismc.step(np.column_stack([v, w]), snap.robot_velocities, snap.control_dt,
                                  load=self.push_load(snap, rows))
            action = tau / rp.tau_max
        return np.clip(action, -1.0, 1.0).astype(np.float32)

    # ------------------------------------------------------------------ phases
    def _start(self, phase: str, snap: Snapshot) -> None:
        self.phase = phase
        self._phase_start = snap.time
        self._held = 0.0
        self._no_contact[:] = 0.0
        self._advance[:] = 0.0

    def _reference(self, snap: Snapshot) -> np.ndarray | None:
        p = self.params
        tau = snap.time - self._phase_start - self._held
        if self.phase == "backoff":
            if tau >= min(p.backoff_time * 2.0 ** (self._plan_failures - 1), p.backoff_max):
                self.phase = "calculate"
                self._calculate(snap)
                return self._reference(snap)
            return None
        plan = self.plans[-1]
        if self.phase == "approach":
            rows = plan.approach.sample(tau)
            error = np.hypot(*(snap.robot_poses[:, :2] - rows[:, :2]).T)
            if tau >= plan.approach.duration + p.settle_time and np.all(error <= p.arrival_tolerance) \
                    or tau >= plan.approach.duration + p.approach_timeout:
                self._start("transport", snap)
                self._object_phi0 = float(snap.object_pose[2])
                return self._reference(snap)
            return rows
        # transport
        ref = plan.transport
        if not plan.final and tau >= ref.duration + p.settle_time:
            self._calculate(snap)  # the re-orienting stage is done: plan again from here
            return self._reference(snap)
        rows = ref.sample(tau)
        # Contact seeking: a follower that has lost the object (it turned away from it) creeps
        # ahead of its reference until it touches again, restoring the push on that side.
        for i in self._followers:
            if not snap.robot_object_contact[i] and rows[i, 3] > 0:
                self._advance[i] = min(self._advance[i] + p.seek_rate * snap.control_dt, p.seek_max)
        rows[:, 0] += self._advance * np.cos(rows[:, 2])
        rows[:, 1] += self._advance * np.sin(rows[:, 2])
        error = np.hypot(*(snap.robot_poses[:, :2] - rows[:, :2]).T)
        self.transport_errors.append(error)
        if self._transport_failed(snap, ref, tau, error):
            self.replans += 1
            self._failures[plan.key] = self._failures.get(plan.key, 0) + 1
            self.transport_errors.pop()
            self._calculate(snap)
            return self._reference(snap)
        return rows

    def _transport_failed(self, snap: Snapshot, ref, tau: float, error: np.ndarray) -> bool:
        p = self.params
        touching = snap.robot_object_contact
        for i in self._followers:
            self._no_contact[i] = 0.0 if touching[i] else self._no_contact[i] + snap.control_dt
        obj = ref.object_pose(tau)
        reasons = {
            "contact lost": bool(np.all(self._no_contact[self._followers] >= p.contact_timeout)),
            "robot off reference": bool(np.any(error > p.stuck_distance)),
            "object drift": bool(np.hypot(*(snap.object_pose[:2] - obj[:2])) > p.drift_distance),
            "object turned": abs(wrap_angle(snap.object_pose[2] - self._object_phi0 - obj[2])) > p.drift_angle,
            "reference ended": tau > ref.duration + p.overtime,
        }
        failed = [name for name, hit in reasons.items() if hit]
        if failed:
            self.replan_reasons.append((snap.time, ", ".join(failed)))
        return bool(failed)

    def _calculate(self, snap: Snapshot) -> None:
        """Section 3.1 plus the plans of 3.2 and 3.3; on failure, back off and retry later."""
        try:
            plan = self._make_plan(snap)
        except (NoFormationError, NoPathError, PlanningError) as err:
            self.replan_reasons.append((snap.time, f"planning failed: {err}"))
            self._plan_failures += 1
            self._start("backoff", snap)
            return
        self._plan_failures = 0
        self.plans.append(plan)
        self._followers = [i for i, role in enumerate(plan.roles) if role != 0]
        self._start("approach", snap)

    def _make_plan(self, snap: Snapshot) -> Plan:
        """``controllers.planning.strategy.make_plan`` with this policy's strategy and the
        episode's formation failures (one hook, which ``benchmarks/bench_expert.py`` times)."""
        return make_plan(snap, self.params.strategy, self._failures)
