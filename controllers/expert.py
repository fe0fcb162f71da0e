"""The scripted expert: the paper's three processes as a state machine driving the env's robots.

Phases (``ExpertPolicy.phase``), after Dai, Qian, Lee (2018) Section 3:

1. ``"calculate"`` (Section 3.1): plan the object's route to the goal and take the direction of
   its first leg; list the feasible formations of the paper's construction (Eqs. 4-25,
   ``ranked_formations``, on the object and, for a concave one, on its convex hull) and rank
   them by a cost (``ExpertPolicy._formation_cost``); for the first that plans, assign the
   robots by least total path length with the leader pinned (``assign_robots``), plan the rigid
   formation's transport reference (Section 3.3, ``plan_transport`` with a lead-in leg along its
   push direction, or a re-orienting stage) and the robots' timed, mutually collision-free
   Theta* approaches to the proper points (Section 3.2, ``plan_approach``), ending facing the
   transport reference's initial headings. docs/expert.md says why each addition is there.
2. ``"approach"``: track the approach references.
3. ``"transport"``: track the formation's transport reference until the env reports success.
4. ``"backoff"``: when nothing could be planned, robots next to the object back away from it,
   then ``"calculate"`` again.

Each phase's per-robot reference rows (x, y, theta, v, omega, vdot) go through the kinematic
sliding-mode controller (Eqs. 26-36) to (v, omega); in torque mode the adaptive integral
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

from envs.transport.angles import angle_between, wrap_angle

if TYPE_CHECKING:
    from envs.transport.snapshot import Snapshot

from .dynamic import AdaptiveISMC
from .kinematic import kinematic_smc
from .planning import NoFormationError, NoPathError, assign_robots, plan_approach, plan_path, plan_transport, ranked_formations
from .planning.approach import DEFAULT_APPROACH, ApproachParams
from .planning.formation import PAPER_FORMATION, FormationParams
from .planning.transport import DEFAULT_TRANSPORT, TransportParams
from .presets import ControllerPreset, get_preset



@dataclasses.dataclass(frozen=True)
class ExpertParams:
    """Settings of the scripted expert."""

    preset: str = "tuned"
    """Controller preset (``controllers.presets``): ``"tuned"`` or ``"paper"``."""
    formation: FormationParams = PAPER_FORMATION
    """Proper-point construction (k, delta, margins)."""
    approach: ApproachParams = DEFAULT_APPROACH
    """Approach reference limits and margins."""
    transport: TransportParams = DEFAULT_TRANSPORT
    """Transport reference limits and margins."""
    resolution: float = 0.05
    """Planning grid cell [m]."""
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
    stage_turns: tuple[float, ...] = (math.radians(90.0), math.radians(60.0), math.radians(35.0))
    """Turns tried, in order, for a re-orienting stage when no formation can go for the goal [rad]."""
    stage_leg: float = 1.0
    """Length of each straight leg of a re-orienting stage (lead-in, exit) [m]."""
    walk_cost: float = 0.3
    """Weight of the robots' distance to a formation's proper points against its misalignment
    when choosing among formations [rad/m]."""
    push_cost: float = 1.0
    """Cost of a formation per unit of (1 - the smallest cosine between u and a follower's
    contact normal) [rad]."""
    retry_cost: float = 0.6
    """Cost added to a formation per earlier transport failure of it this episode [rad]."""
    max_candidates: int = 12
    """Formations tried, best first, until one has transport and approach plans."""
    straight_push_angle: float = math.radians(25.0)
    """Largest angle between u and the goal direction at which the followers may push straight
    for the goal when a lead-in leg along u is blocked [rad] (inside the robot-object friction
    cone, atan 0.5 = 26.6 deg)."""

    def __post_init__(self) -> None:
        get_preset(self.preset)  # validates the name
        if not (isinstance(self.max_candidates, int) and self.max_candidates >= 1):
            raise ValueError(f"ExpertParams.max_candidates must be an integer >= 1, got {self.max_candidates!r}")
        if not (self.stage_turns and all(isinstance(t, (int, float)) and 0 < t <= math.pi for t in self.stage_turns)):
            raise ValueError(f"ExpertParams.stage_turns must be a non-empty tuple of angles in (0, pi] [rad], got {self.stage_turns!r}")
        for name in ("resolution", "settle_time", "arrival_tolerance", "approach_timeout", "contact_timeout", "stuck_distance",
                     "drift_distance", "drift_angle", "seek_rate", "seek_max", "walk_cost", "push_cost", "retry_cost", "overtime", "backoff_time", "backoff_max", "backoff_speed", "straight_push_angle"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"ExpertParams.{name} must be finite and > 0, got {value!r}")


class PlanningError(RuntimeError):
    """No formation, approach or transport plan could be made from the current state."""


@dataclasses.dataclass(frozen=True)
class Plan:
    """The output of the calculate phase, kept for plots and debugging."""

    proper_points: np.ndarray
    """(3, 2) proper points in robot order (robot i's point is row i) [m]."""
    kind: str
    """Formation kind: ``same_edge``, ``different_edges`` or ``notch``."""
    direction: np.ndarray
    """(2,) unit transport direction u of the first leg."""
    approach: object
    """``controllers.planning.ApproachPlan``."""
    transport: object
    """``controllers.planning.TransportReference``."""
    final: bool = True
    """Whether the transport reference ends at the goal (else it is a re-orienting stage)."""
    key: tuple = ()
    """The formation's identity relative to the object (see ``ExpertPolicy._formation_key``)."""


def _close_in(formation, vertices: np.ndarray, R: float, reach: float = 0.3):
    """A formation built on the object's convex hull, with each follower moved along u until its
    disc touches the object itself (a follower bridging a concavity would otherwise start up
    to the concavity's depth short of it, and the object would lag its reference by as much).
    None if a follower would have to move more than ``reach`` [m]."""
    body = shapely.Polygon(vertices).buffer(R, quad_segs=32)
    u = np.asarray(formation.direction, dtype=float)
    moved = []
    for q in formation.followers:
        ray = shapely.LineString([q, q + reach * u])
        hit = shapely.intersection(ray, body)
        if hit.is_empty:
            return None
        t = min(float(np.hypot(*(np.asarray(c) - q))) for c in shapely.get_coordinates(hit))
        moved.append(q + max(t - 1e-4, 0.0) * u)
    return dataclasses.replace(formation, followers=np.array(moved))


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
        self._no_contact = np.zeros(3)
        self._advance = np.zeros(3)
        self._followers: list[int] = []
        self._roles: list[int] = [0, 1, 2]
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
            self.reference_errors.append(np.hypot(*(snap.robot_poses[:, :2] - rows[:, :2]).T))
        return rows

    def backoff_command(self, snap: Snapshot) -> tuple[np.ndarray, np.ndarray]:
        """(v [m/s], omega [rad/s]) per robot while backing off: robots within 2R of the object
        drive straight away from its nearest point (forward or in reverse, whichever their
        heading allows) at ``backoff_speed`` x v_max; the others stand still."""
        rp = snap.robot_params
        centres = shapely.points(snap.robot_poses[:, :2])
        body = shapely.Polygon(snap.object_vertices)
        nearest = shapely.get_coordinates(shapely.shortest_line(centres, body))[1::2]
        away = snap.robot_poses[:, :2] - nearest  # from the object's nearest point
        facing = np.cos(snap.robot_poses[:, 2]) * away[:, 0] + np.sin(snap.robot_poses[:, 2]) * away[:, 1]
        near = shapely.distance(body, centres) < 2 * rp.radius
        v = np.where(near, np.where(facing >= 0, 1.0, -1.0) * self.params.backoff_speed * rp.v_max, 0.0)
        return v, np.zeros(3)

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
            v, w = kinematic_smc(snap.robot_poses, rows[:, :3], rows[:, 3], rows[:, 4], rows[:, 5], self.preset.kinematic)
        self.log.append({"time": snap.time, "phase": self.phase, "poses": snap.robot_poses.copy(),
                         "velocities": snap.robot_velocities.copy(), "object_pose": snap.object_pose.copy(),
                         "reference": None if rows is None else rows.copy(), "command": np.column_stack([v, w])})
        if snap.action_mode == "velocity":
            action = np.column_stack([v / rp.v_max, w / rp.omega_max])
        else:
            tau = self._ismc.step(np.column_stack([v, w]), snap.robot_velocities, snap.control_dt)
            action = tau / rp.tau_max
        return np.clip(action, -1.0, 1.0).astype(np.float32)

    # ------------------------------------------------------------------ phases
    def _start(self, phase: str, snap: Snapshot) -> None:
        self.phase = phase
        self._phase_start = snap.time
        self._no_contact[:] = 0.0
        self._advance[:] = 0.0

    def _reference(self, snap: Snapshot) -> np.ndarray | None:
        p = self.params
        tau = snap.time - self._phase_start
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
        self._followers = [i for i in range(3) if self._roles[i] != 0]
        self._start("approach", snap)

    def _plan_transport(self, formation, vertices, goal, obstacles, snap: Snapshot):
        """``(reference, final)``: the formation's transport reference (rows in the formation's
        point order) and whether it ends at the goal.

        Tried in turn: to the goal with a lead-in leg along u when the goal lies off u; straight
        for the goal when u is within ``straight_push_angle`` of it; else a stage that leads in
        along u and turns toward the goal by at most ``stage_turns`` (then the expert re-plans
        from where the stage ends, with the object turned by that much).
        """
        p, rp = self.params, snap.robot_params
        rest = (obstacles, snap.arena, rp.radius, rp.v_max, rp.omega_max, p.resolution, p.transport)
        u = np.asarray(formation.direction, dtype=float)
        try:
            return plan_transport(formation.points, vertices, goal, *rest, lead_in=u), True
        except NoPathError as err:
            first = err
        centroid = snap.object_pose[:2]
        to_goal = goal - centroid
        if float(u @ to_goal) >= math.cos(p.straight_push_angle) * float(np.hypot(*to_goal)):
            try:
                return plan_transport(formation.points, vertices, goal, *rest), True
            except NoPathError:
                pass
        side = 1.0 if u[0] * to_goal[1] - u[1] * to_goal[0] >= 0 else -1.0
        misalign = angle_between(u, to_goal)
        for turn in p.stage_turns:
            phi = side * min(turn, misalign)
            leg = p.stage_leg
            exit_dir = np.array([math.cos(phi) * u[0] - math.sin(phi) * u[1], math.sin(phi) * u[0] + math.cos(phi) * u[1]])
            stage_goal = centroid + leg * u + leg * exit_dir
            try:
                return plan_transport(formation.points, vertices, stage_goal, *rest, lead_in=u), False
            except NoPathError:
                continue
        raise first

    @staticmethod
    def _formation_key(formation, snap: Snapshot) -> tuple:
        """The formation's kind and its followers' points in the object's body frame, rounded to
        2 cm: the same formation relative to the object, wherever the object now is."""
        x, y, phi = snap.object_pose
        c, s = math.cos(phi), math.sin(phi)
        rel = formation.followers - np.array([x, y])
        body = np.column_stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]])
        return (formation.kind, *sorted(tuple(np.round(p / 0.02).astype(int)) for p in body))

    def _formation_cost(self, formation, direction: np.ndarray, snap: Snapshot) -> float:
        """Angle between u and the wanted direction [rad], plus ``walk_cost`` times the robots'
        straight-line distance to the proper points [m] (leader pinned, followers either way),
        plus ``retry_cost`` per earlier transport failure of the same formation: a formation
        next to where the robots stand wins over a slightly better aligned one across the
        object, and one that keeps failing gives way."""
        u = formation.direction
        angle = angle_between(u, direction)
        pts, positions = formation.points, snap.robot_poses[:, :2]
        leader = float(np.hypot(*(positions[0] - pts[0])))
        followers = min(float(np.hypot(*(positions[1] - pts[a])) + np.hypot(*(positions[2] - pts[b])))
                        for a, b in ((1, 2), (2, 1)))
        failures = self._failures.get(self._formation_key(formation, snap), 0)
        # How squarely the followers push: the smallest cosine between u and a follower's contact
        # normal (1 on one edge; a follower far off u slides along its edge and the object
        # squeezes out between the two).
        body = shapely.Polygon(snap.object_vertices)
        nearest = shapely.get_coordinates(shapely.shortest_line(shapely.points(formation.followers), body))[1::2]
        normals = nearest - formation.followers
        square = float(np.min(normals @ u / np.maximum(np.hypot(*normals.T), 1e-12)))
        p = self.params
        return (angle + p.walk_cost * (leader + followers) + p.retry_cost * failures
                + p.push_cost * (1.0 - square))

    def _make_plan(self, snap: Snapshot) -> Plan:
        p = self.params
        rp = snap.robot_params
        R = rp.radius
        obstacles = snap.obstacle_dicts()
        vertices = np.asarray(snap.object_vertices)
        centroid = snap.object_pose[:2]
        goal = snap.goal
        to_goal = goal - centroid
        if np.hypot(*to_goal) < 1e-9:
            raise PlanningError("the object is at the goal")
        # The wanted direction: the first leg of the object's route, planned with the footprint's
        # size (object circumradius + a robot diameter) as clearance; straight to the goal if
        # that fails (plan_transport makes the exact check).
        rho = float(np.max(np.hypot(*(vertices - centroid).T))) + 2 * R
        try:
            route = plan_path(centroid, goal, obstacles, clearance=rho, arena=snap.arena, resolution=p.resolution)
            direction = route[1] - route[0]
        except NoPathError:
            direction = to_goal
        # Candidates of the paper's construction on the object, then (for a concave object) on its
        # convex hull: followers that bridge a concavity push on the corners beside it.
        f = p.formation
        ranked, last = [], None
        hull = np.asarray(shapely.Polygon(vertices).convex_hull.exterior.coords[:-1])
        for outline in (vertices, hull) if len(hull) < len(vertices) else (vertices,):
            try:
                found = ranked_formations(outline, R, direction, obstacles=obstacles, arena=snap.arena, k=f.k,
                                          delta=f.delta, min_push=f.min_push, obstacle_margin=f.obstacle_margin,
                                          k_min=f.k_min)
            except NoFormationError as err:
                last = err
                continue
            if outline is hull:
                found = [g for g in (_close_in(h, vertices, R) for h in found) if g is not None]
            ranked += found
        if not ranked:
            raise last if last is not None else PlanningError("no formation survived closing in on the object")
        ranked.sort(key=lambda f: self._formation_cost(f, direction, snap))
        errors = []
        for formation in ranked[:p.max_candidates]:
            try:
                transport, final = self._plan_transport(formation, vertices, goal, obstacles, snap)
                perm = assign_robots(snap.robot_poses, formation.points, obstacles, snap.arena, vertices, R,
                                     pin_leader=True, resolution=p.resolution)
                points = formation.points[list(perm)]
                rows = transport.rows[:, list(perm)]  # the reference in robot order
                transport = dataclasses.replace(transport, rows=rows)
                approach = plan_approach(snap.robot_poses, points, transport.initial_headings, vertices, obstacles,
                                         snap.arena, R, rp.v_max, rp.omega_max, p.resolution, p.approach)
            except NoPathError as err:
                errors.append(str(err))
                continue
            self._roles = list(perm)
            return Plan(points, formation.kind, formation.direction, approach, transport, final,
                        self._formation_key(formation, snap))
        raise PlanningError("; ".join(errors[:3]))
