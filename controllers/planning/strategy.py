"""The expert's planning strategy: from a snapshot to a formation, its transport and its approach.

The scripted expert (``controllers.expert``) keeps the state machine; everything it plans at a
phase change is a pure function of the env's snapshot, here (Dai, Qian, Lee 2018, Sections
3.1-3.3; docs/expert.md says why each addition is there):

1. the wanted direction: the first leg of the object's route to the goal (``plan_path`` with the
   footprint's size as clearance), straight to the goal when that fails;
2. the feasible formations of the paper's construction (Eqs. 4-25, ``ranked_formations``) on the
   object and, for a concave object, on its convex hull (followers moved onto the object,
   :func:`close_in`), ranked by :func:`formation_cost`;
3. for the first of the best ``max_candidates`` that plans: its transport reference
   (:func:`plan_formation_transport`: a lead-in leg along its push direction, straight for the
   goal, or a re-orienting stage), the robots' assignment with the leader pinned
   (``assign_robots``) and their timed, mutually collision-free approaches (``plan_approach``).

:func:`make_plan` does all of it and returns a :class:`Plan`, or raises :class:`PlanningError`
(or the planner's ``NoFormationError`` / ``NoPathError``). Every robot limit comes from the
snapshot's ``robot_params``, the arena from ``snapshot.arena``, the obstacles are the snapshot's
typed obstacles. No simulator import (the snapshot is only a type here).
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING

import numpy as np
import shapely

from envs.transport.angles import angle_between

from .approach import DEFAULT_APPROACH, ApproachParams, ApproachPlan, plan_approach
from .formation import PAPER_FORMATION, Formation, FormationParams, NoFormationError, assign_robots, ranked_formations
from .theta_star import NoPathError, plan_path
from .transport import DEFAULT_TRANSPORT, TransportParams, TransportReference, plan_transport

if TYPE_CHECKING:
    from envs.transport.snapshot import Snapshot


@dataclasses.dataclass(frozen=True)
class StrategyParams:
    """Knobs of the planning strategy (``ExpertParams.strategy``)."""

    resolution: float = 0.05
    """Planning grid cell [m]."""
    formation: FormationParams = PAPER_FORMATION
    """Proper-point construction (k, delta, margins)."""
    approach: ApproachParams = DEFAULT_APPROACH
    """Approach reference limits and margins."""
    transport: TransportParams = DEFAULT_TRANSPORT
    """Transport reference limits and margins."""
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
    stage_turns: tuple[float, ...] = (math.radians(90.0), math.radians(60.0), math.radians(35.0))
    """Turns tried, in order, for a re-orienting stage when no formation can go for the goal [rad]."""
    stage_leg: float = 1.0
    """Length of each straight leg of a re-orienting stage (lead-in, exit) [m]."""
    straight_push_angle: float = math.radians(25.0)
    """Largest angle between u and the goal direction at which the followers may push straight
    for the goal when a lead-in leg along u is blocked [rad] (inside the robot-object friction
    cone, atan 0.5 = 26.6 deg)."""

    def __post_init__(self) -> None:
        if not (isinstance(self.max_candidates, int) and self.max_candidates >= 1):
            raise ValueError(f"StrategyParams.max_candidates must be an integer >= 1, got {self.max_candidates!r}")
        if not (self.stage_turns and all(isinstance(t, (int, float)) and 0 < t <= math.pi for t in self.stage_turns)):
            raise ValueError(f"StrategyParams.stage_turns must be a non-empty tuple of angles in (0, pi] [rad], got {self.stage_turns!r}")
        for name in ("resolution", "walk_cost", "push_cost", "retry_cost", "stage_leg", "straight_push_angle"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"StrategyParams.{name} must be finite and > 0, got {value!r}")
        for name, kind in (("formation", FormationParams), ("approach", ApproachParams), ("transport", TransportParams)):
            if not isinstance(getattr(self, name), kind):
                raise ValueError(f"StrategyParams.{name} must be {kind.__name__}, got {getattr(self, name)!r}")


DEFAULT_STRATEGY = StrategyParams()
"""The expert's default strategy."""


class PlanningError(RuntimeError):
    """No formation, approach or transport plan could be made from the current state."""


@dataclasses.dataclass(frozen=True)
class Plan:
    """The output of the calculate phase (:func:`make_plan`), kept for plots and debugging."""

    proper_points: np.ndarray
    """(3, 2) proper points in robot order (robot i's point is row i) [m]."""
    kind: str
    """Formation kind: ``same_edge``, ``different_edges`` or ``notch``."""
    direction: np.ndarray
    """(2,) unit transport direction u of the first leg."""
    approach: ApproachPlan
    """The robots' timed approaches to their proper points."""
    transport: TransportReference
    """The formation's transport reference, rows in robot order."""
    roles: tuple[int, int, int]
    """Robot i stands on the formation's point ``roles[i]`` (0 = leader, 1 and 2 = followers)."""
    final: bool = True
    """Whether the transport reference ends at the goal (else it is a re-orienting stage)."""
    key: tuple = ()
    """The formation's identity relative to the object (see :func:`formation_key`)."""


def close_in(formation: Formation, vertices: np.ndarray, robot_radius: float, reach: float = 0.3) -> Formation | None:
    """A formation built on the object's convex hull, with each follower moved along u until its
    disc (radius ``robot_radius`` [m]) touches the object ``vertices`` [m] itself (a follower
    bridging a concavity would otherwise start up to the concavity's depth short of it, and the
    object would lag its reference by as much). None if a follower would have to move more than
    ``reach`` [m]."""
    body = shapely.Polygon(vertices).buffer(robot_radius, quad_segs=32)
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


def formation_key(formation: Formation, object_pose: np.ndarray) -> tuple:
    """The formation's kind and its followers' points in the body frame of the object at
    ``object_pose`` (x [m], y [m], phi [rad]), rounded to 2 cm: the same formation relative to
    the object, wherever the object now is."""
    x, y, phi = object_pose
    c, s = math.cos(phi), math.sin(phi)
    rel = formation.followers - np.array([x, y])
    body = np.column_stack([c * rel[:, 0] + s * rel[:, 1], -s * rel[:, 0] + c * rel[:, 1]])
    return (formation.kind, *sorted(tuple(np.round(p / 0.02).astype(int)) for p in body))


def formation_cost(formation: Formation, direction: np.ndarray, snap: Snapshot, params: StrategyParams,
                   failures: dict[tuple, int]) -> float:
    """Cost [rad] of a formation: the angle between u and the wanted ``direction`` [rad], plus
    ``walk_cost`` times the robots' straight-line distance to the proper points [m] (leader
    pinned, followers either way), plus ``retry_cost`` per earlier transport failure of the same
    formation (``failures``, keyed by :func:`formation_key`), plus ``push_cost`` times
    (1 - the smallest cosine between u and a follower's contact normal): a formation next to where
    the robots stand wins over a slightly better aligned one across the object, and one that
    keeps failing gives way."""
    u = formation.direction
    angle = angle_between(u, direction)
    pts, positions = formation.points, snap.robot_poses[:, :2]
    leader = float(np.hypot(*(positions[0] - pts[0])))
    followers = min(float(np.hypot(*(positions[1] - pts[a])) + np.hypot(*(positions[2] - pts[b])))
                    for a, b in ((1, 2), (2, 1)))
    retries = failures.get(formation_key(formation, snap.object_pose), 0)
    # How squarely the followers push: the smallest cosine between u and a follower's contact
    # normal (1 on one edge; a follower far off u slides along its edge and the object
    # squeezes out between the two).
    body = shapely.Polygon(snap.object_vertices)
    nearest = shapely.get_coordinates(shapely.shortest_line(shapely.points(formation.followers), body))[1::2]
    normals = nearest - formation.followers
    square = float(np.min(normals @ u / np.maximum(np.hypot(*normals.T), 1e-12)))
    p = params
    return (angle + p.walk_cost * (leader + followers) + p.retry_cost * retries
            + p.push_cost * (1.0 - square))


def plan_formation_transport(formation: Formation, snap: Snapshot, params: StrategyParams) -> tuple[TransportReference, bool]:
    """``(reference, final)``: the formation's transport reference for the snapshot's object, goal,
    obstacles, arena and robot limits (rows in the formation's point order), and whether it ends
    at the goal.

    Tried in turn: to the goal with a lead-in leg along u when the goal lies off u; straight
    for the goal when u is within ``straight_push_angle`` of it; else a stage that leads in
    along u and turns toward the goal by at most ``stage_turns`` (then the expert re-plans
    from where the stage ends, with the object turned by that much). Raises the first attempt's
    ``NoPathError`` when none plans.
    """
    p, rp = params, snap.robot_params
    vertices = np.asarray(snap.object_vertices)
    goal = snap.goal
    rest = (snap.obstacles, snap.arena, rp.radius, rp.v_max, rp.omega_max, p.resolution, p.transport)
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


def make_plan(snap: Snapshot, params: StrategyParams = DEFAULT_STRATEGY, failures: dict[tuple, int] | None = None) -> Plan:
    """The calculate phase (Section 3.1 plus the plans of 3.2 and 3.3) from the snapshot's state.

    ``failures``: transport failures so far this episode per formation (:func:`formation_key`),
    which :func:`formation_cost` penalises; None for none. Raises :class:`PlanningError`,
    ``NoFormationError`` or ``NoPathError`` when nothing plans.
    """
    failures = {} if failures is None else failures
    p = params
    rp = snap.robot_params
    R = rp.radius
    obstacles = snap.obstacles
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

    def feasible(outline: np.ndarray, corners: bool = False) -> list[Formation]:
        return ranked_formations(outline, R, direction, obstacles=obstacles, arena=snap.arena, k=f.k, delta=f.delta,
                                 min_push=f.min_push, obstacle_margin=f.obstacle_margin, k_min=f.k_min,
                                 corners=corners)

    ranked, last = [], None
    hull = np.asarray(shapely.Polygon(vertices).convex_hull.exterior.coords[:-1])
    for outline in (vertices, hull) if len(hull) < len(vertices) else (vertices,):
        try:
            found = feasible(outline)
        except NoFormationError as err:
            last = err
            continue
        if outline is hull:
            found = [g for g in (close_in(h, vertices, R) for h in found) if g is not None]
        ranked += found
    if not ranked:
        # An object too small for the paper's formations (a square narrower than two robots):
        # the followers cradle one of its corners instead.
        try:
            ranked = feasible(vertices, corners=True)
        except NoFormationError:
            raise last if last is not None else PlanningError("no formation survived closing in on the object") from None
    ranked.sort(key=lambda g: formation_cost(g, direction, snap, p, failures))
    errors = []
    for formation in ranked[:p.max_candidates]:
        try:
            transport, final = plan_formation_transport(formation, snap, p)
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
        return Plan(points, formation.kind, formation.direction, approach, transport, tuple(perm), final,
                    formation_key(formation, snap.object_pose))
    raise PlanningError("; ".join(errors[:3]))


__all__ = ["DEFAULT_STRATEGY", "Plan", "PlanningError", "StrategyParams", "close_in", "formation_cost", "formation_key",
           "make_plan", "plan_formation_transport"]
