"""Proper points: where the three robots stand around the object (docs/method.md#proper-points).

Object corners X_1..X_n are normalised to counter-clockwise order. For edge j: centre C_j
(Eqs. 4-5), direction alpha_j (Eq. 6), inward normal n_in,j (left of a CCW edge) and
n_out,j = -n_in,j. Three formation kinds, all with the leader ahead along the transport
direction u and the two followers behind:

- ``"same_edge"`` (Sec. 2a, Eqs. 9-17): both followers on edge j, contact points k + 2R apart
  (k shrunk to L_j - 2R on shorter edges, down to ``k_min``), centres R outside the edge;
  u = n_in,j.
- ``"different_edges"`` (Sec. 2b, Eqs. 18-25): followers R outside the centres of edges j and
  j+2 (j and j+1 for a triangle); u = rot(+90 deg) of q_2 - q_1 (Eqs. 22, 24-25).
- ``"notch"`` (Sec. 2c, Eqs. 7-8): a 2a/2b formation whose leader, instead of the apex, nests
  in a concave corner X_c of the far side, at d_XR = R / sin(phi/2) along the notch's outward
  bisector (phi = the notch's opening angle outside the object, Eq. 8). Taken when the line
  from the apex back along -u first meets the object on an edge of that notch.

The apex (Eqs. 15-17, 23-25) is q_0 = m + d_f u with m = (q_1 + q_2)/2 and
d_f = depth of the object ahead of m along u + R + delta. For 2a this is exactly Eq. 15,
d_f = d_j + 2R + delta; for 2b it equals Eq. 23 (d_(j+1) + 2R + delta) when m lies R outside
edge j+1 as in the paper's Fig. 3, and keeps the leader delta clear of the object otherwise
(Eq. 23 taken literally leaves the leader far off a rectangle's side).

Choosing (the paper leaves it implicit, docs/method.md#formation-choice): every candidate whose discs clear the object,
each other (by ``k_min``), the obstacles and the walls, and (2b) whose followers push usefully
(n_in . u >= ``min_push`` at both contacts); best match of u with the wanted direction, ties
broken by the total distance from the robots' starts when given.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Sequence

import numpy as np
import shapely

from envs.transport.geometry import as_counter_clockwise

from .geometry import PlannerObstacle, obstacle_distance, obstacle_shape
from .theta_star import NoPathError, search

KINDS = ("same_edge", "different_edges", "notch")
"""Values of :attr:`Formation.kind`."""


class NoFormationError(ValueError):
    """No feasible formation exists for this object, direction and environment."""


@dataclasses.dataclass(frozen=True)
class FormationParams:
    """Free parameters of the proper-point construction (docs/method.md#proper-points)."""

    k: float = 0.8
    """Gap between the two followers' discs in the same-edge formation [m] (Eq. 9,
    d_rr = k + 2R). 0.8 m reproduces the paper's concave run, whose followers stand 1.1 m apart."""
    k_min: float = 0.05
    """Smallest gap between any two robot discs of a formation [m], and the smallest follower gap
    on edges shorter than k + 2R: such an edge j still gets a same-edge formation with
    k_j = L_j - 2R (contact points at the edge's ends) when k_j >= k_min. Not in the paper,
    whose objects are large; the env's random objects have 0.1-0.6 m edges, shorter than the
    paper's k + 2R = 1.1 m. Keep it above ``ApproachParams.check_margin``."""
    delta: float = 0.02
    """delta: gap between the leader's disc and the object's far side [m] (Eqs. 15, 23)."""
    min_push: float = 0.1
    """Least n_in . u at a different-edges follower's contact [-] (docs/method.md#push-caveat: a
    follower whose contact normal is nearly perpendicular to u only squeezes the object)."""
    obstacle_margin: float = 0.05
    """Extra distance [m] every robot disc keeps from obstacles and walls at its proper point."""

    def __post_init__(self) -> None:
        if not (math.isfinite(self.k) and self.k > 0):
            raise ValueError(f"FormationParams.k must be > 0 [m], got {self.k!r}")
        if not (math.isfinite(self.k_min) and 0 <= self.k_min <= self.k):
            raise ValueError(f"FormationParams.k_min must lie in [0, k] [m], got {self.k_min!r}")
        if not (math.isfinite(self.delta) and self.delta >= 0):
            raise ValueError(f"FormationParams.delta must be >= 0 [m], got {self.delta!r}")
        if not (-1.0 <= self.min_push < 1.0):
            raise ValueError(f"FormationParams.min_push must lie in [-1, 1), got {self.min_push!r}")
        if not (math.isfinite(self.obstacle_margin) and self.obstacle_margin >= 0):
            raise ValueError(f"FormationParams.obstacle_margin must be >= 0 [m], got {self.obstacle_margin!r}")


PAPER_FORMATION = FormationParams()
"""Defaults fitted to the paper's two runs (docs/planning.md)."""


@dataclasses.dataclass(frozen=True)
class Formation:
    """Proper points of one formation, world frame [m]."""

    leader: np.ndarray
    """q_0 (2,): the leader's centre [m]."""
    followers: np.ndarray
    """(2, 2): q_1, q_2, the followers' centres [m]."""
    direction: np.ndarray
    """u (2,): unit transport direction."""
    kind: str
    """One of :data:`KINDS`."""
    edges: tuple[int, int]
    """Indices (into the CCW-normalised vertices) of the followers' edges (equal for same_edge)."""
    notch_vertex: int | None = None
    """Index of the concave corner the leader nests in (``kind == "notch"``), else ``None``."""
    apex_distance: float = 0.0
    """d_f [m]: distance from the followers' midpoint to the apex along u (Eqs. 15, 23)."""

    @property
    def points(self) -> np.ndarray:
        """(3, 2) [leader, follower 1, follower 2] [m]."""
        return np.vstack([self.leader, self.followers])


def ccw_vertices(vertices: Sequence[Sequence[float]]) -> np.ndarray:
    """(n, 2) corners [m] of a simple polygon in counter-clockwise order
    (``envs.transport.geometry.as_counter_clockwise`` as an array); ``ValueError`` unless they
    are >= 3 finite pairs forming a simple polygon with positive area."""
    v = np.asarray(vertices, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3 or not np.all(np.isfinite(v)):
        raise ValueError(f"object vertices must be >= 3 finite [x, y] pairs, got {np.asarray(vertices).tolist()}")
    poly = shapely.Polygon(v)
    if not poly.is_valid or poly.area <= 0:
        raise ValueError("object vertices do not form a simple polygon with positive area")
    return np.array(as_counter_clockwise(v))


def _unit(v: np.ndarray) -> np.ndarray:
    return v / float(np.hypot(*v))


def _notch_leader(V: np.ndarray, poly: shapely.Polygon, apex: np.ndarray, u: np.ndarray, R: float) -> tuple[np.ndarray, int] | None:
    """Leader nested in the notch that the line from ``apex`` along -u meets first (Eq. 8)."""
    n = len(V)
    depth = float(np.max(np.hypot(*(V - apex).T))) + 1.0
    ray = shapely.LineString([apex, apex - depth * u])
    hit = ray.intersection(poly.boundary)
    if hit.is_empty:
        return None
    pts = shapely.get_coordinates(hit)
    first = pts[np.argmin(np.hypot(*(pts - apex).T))]
    edge_dist = [shapely.LineString([V[i], V[(i + 1) % n]]).distance(shapely.Point(first)) for i in range(n)]
    j = int(np.argmin(edge_dist))
    best = None
    for c in (j, (j + 1) % n):
        a, b = V[c - 1] - V[c], V[(c + 1) % n] - V[c]
        turn = (V[c] - V[c - 1])[0] * (V[(c + 1) % n] - V[c])[1] - (V[c] - V[c - 1])[1] * (V[(c + 1) % n] - V[c])[0]
        if turn >= 0:
            continue  # convex corner
        ua, ub = _unit(a), _unit(b)
        phi = math.acos(min(max(float(ua @ ub), -1.0), 1.0))  # opening angle outside (< pi)
        bisector = _unit(ua + ub)
        if bisector @ u <= 0:
            continue  # notch does not open forward
        p = V[c] + (R / math.sin(phi / 2.0)) * bisector
        if poly.distance(shapely.Point(p)) < R - 1e-9:
            continue  # disc does not fit: it would hit the notch's far ends
        d = float(np.hypot(*(first - V[c])))
        if best is None or d < best[0]:
            best = (d, p, c)
    return None if best is None else (best[1], best[2])


def formation_candidates(vertices: Sequence[Sequence[float]], robot_radius: float, k: float = PAPER_FORMATION.k,
                         delta: float = PAPER_FORMATION.delta, min_push: float = PAPER_FORMATION.min_push,
                         k_min: float = PAPER_FORMATION.k_min) -> list[Formation]:
    """Every 2a and 2b formation (with 2c nesting where it applies), before any clearance test.

    2a on edge j uses the gap k, or L_j - 2R when the edge is shorter than k + 2R and that is at
    least ``k_min``. 2b candidates whose followers do not push usefully (``min_push``) are left out.
    """
    if not (math.isfinite(robot_radius) and robot_radius > 0):
        raise ValueError(f"robot_radius must be > 0 [m], got {robot_radius!r}")
    R = float(robot_radius)
    V = ccw_vertices(vertices)
    poly = shapely.Polygon(V)
    n = len(V)
    nxt = np.roll(V, -1, axis=0)
    C = 0.5 * (V + nxt)                                   # Eqs. 4-5
    E = nxt - V
    L = np.hypot(*E.T)
    e = E / L[:, None]                                    # (cos alpha_j, sin alpha_j), Eq. 6
    n_in = np.column_stack([-e[:, 1], e[:, 0]])
    n_out = -n_in
    out: list[Formation] = []

    def finish(q1: np.ndarray, q2: np.ndarray, u: np.ndarray, kind: str, edges: tuple[int, int]) -> None:
        m = 0.5 * (q1 + q2)
        d_f = float(np.max((V - m) @ u)) + R + delta       # Eqs. 15, 23
        apex = m + d_f * u                                 # Eqs. 16-17, 24-25
        nest = _notch_leader(V, poly, apex, u, R)
        if nest is None:
            out.append(Formation(apex, np.vstack([q1, q2]), u, kind, edges, None, d_f))
        else:
            out.append(Formation(nest[0], np.vstack([q1, q2]), u, "notch", edges, nest[1], d_f))

    for j in range(n):
        d_rr = min(k, L[j] - 2.0 * R) + 2.0 * R             # Eq. 9, k adapted to short edges
        if d_rr - 2.0 * R >= k_min - 1e-12:                # Eqs. 9-14
            q1 = C[j] - 0.5 * d_rr * e[j] + R * n_out[j]
            q2 = C[j] + 0.5 * d_rr * e[j] + R * n_out[j]
            finish(q1, q2, n_in[j].copy(), "same_edge", (j, j))
        m_edge = (j + 1) % n if n == 3 else (j + 2) % n
        q1 = C[j] + R * n_out[j]                           # Eqs. 18-21
        q2 = C[m_edge] + R * n_out[m_edge]
        phi12 = math.atan2(q2[1] - q1[1], q2[0] - q1[0])   # Eq. 22
        u = np.array([math.cos(phi12 + math.pi / 2), math.sin(phi12 + math.pi / 2)])
        if n_in[j] @ u >= min_push and n_in[m_edge] @ u >= min_push:
            finish(q1, q2, u, "different_edges", (j, m_edge))
    return out


def formation_clearances(f: Formation, vertices: np.ndarray, obstacles: Sequence, arena: Sequence[float],
                         robot_radius: float) -> dict[str, float]:
    """Least clearances [m] of a formation's discs: ``object`` (centre distance to the object
    minus R, per robot min), ``robots`` (centre distance minus 2R), ``obstacles`` and ``walls``
    (disc edge to obstacle / wall; ``inf`` without obstacles)."""
    pts = f.points
    R = robot_radius
    poly = shapely.Polygon(vertices)
    obj = shapely.distance(poly, shapely.points(pts)) - R
    pair = min(float(np.hypot(*(pts[a] - pts[b]))) for a, b in itertools.combinations(range(3), 2)) - 2 * R
    obs = min((float(np.min(obstacle_distance(obstacle_shape(o), pts))) for o in obstacles), default=math.inf) - R
    width, height = arena
    walls = float(np.min(np.concatenate([pts[:, 0], pts[:, 1], width - pts[:, 0], height - pts[:, 1]]))) - R
    return {"object": float(np.min(obj)), "robots": pair, "obstacles": obs, "walls": walls}


def proper_points(vertices: Sequence[Sequence[float]], robot_radius: float,
                  direction: Sequence[float] = (1.0, 0.0), obstacles: Sequence = (),
                  arena: Sequence[float] | None = None, k: float = PAPER_FORMATION.k,
                  delta: float = PAPER_FORMATION.delta, min_push: float = PAPER_FORMATION.min_push,
                  obstacle_margin: float = PAPER_FORMATION.obstacle_margin,
                  starts: np.ndarray | None = None, k_min: float = PAPER_FORMATION.k_min) -> Formation:
    """The feasible formation whose transport direction u best matches ``direction``: the first
    of :func:`ranked_formations` (same arguments).

    Args:
        vertices: the object's corners [m], any winding.
        robot_radius: R [m].
        direction: wanted direction of motion (any non-zero 2-vector), e.g. toward the next
            point of the object's planned path.
        obstacles: ``CircleObstacle`` / ``PolygonObstacle`` (``envs.transport.scenario``) or
            shapely geometries; every disc keeps ``obstacle_margin`` from them.
        arena: ``(width, height)`` [m]; when given every disc keeps ``obstacle_margin`` from the walls.
        k, delta, min_push, k_min: see :class:`FormationParams`.
        starts: optional (3, 2) robot positions [m]; breaks ties by total straight distance of the
            best assignment.

    Raises:
        NoFormationError: no candidate is feasible.
    """
    return ranked_formations(vertices, robot_radius, direction, obstacles, arena, k, delta, min_push,
                             obstacle_margin, starts, k_min)[0]


def ranked_formations(vertices: Sequence[Sequence[float]], robot_radius: float,
                      direction: Sequence[float] = (1.0, 0.0), obstacles: Sequence = (),
                      arena: Sequence[float] | None = None, k: float = PAPER_FORMATION.k,
                      delta: float = PAPER_FORMATION.delta, min_push: float = PAPER_FORMATION.min_push,
                      obstacle_margin: float = PAPER_FORMATION.obstacle_margin,
                      starts: np.ndarray | None = None, k_min: float = PAPER_FORMATION.k_min) -> list[Formation]:
    """Every feasible formation, best first (see :func:`proper_points` for the arguments and the
    order: u closest to ``direction``, then the least total distance from ``starts``), so that a
    caller whose later planning fails for the best one can fall back on the next.

    Raises:
        NoFormationError: no candidate is feasible.
    """
    FormationParams(k=k, k_min=k_min, delta=delta, min_push=min_push, obstacle_margin=obstacle_margin)  # validates
    want = np.asarray(direction, dtype=float)
    if want.shape != (2,) or not np.all(np.isfinite(want)) or np.hypot(*want) == 0:
        raise ValueError(f"direction must be a finite non-zero 2-vector, got {direction!r}")
    want = _unit(want)
    V = ccw_vertices(vertices)
    tol = 1e-9
    scored = []
    for f in formation_candidates(V, robot_radius, k, delta, min_push, k_min):
        c = formation_clearances(f, V, obstacles, arena if arena is not None else (math.inf, math.inf), robot_radius)
        if c["object"] < -tol or c["robots"] < k_min - tol or c["obstacles"] < obstacle_margin - tol:
            continue
        if arena is not None and c["walls"] < obstacle_margin - tol:
            continue
        tie = 0.0
        if starts is not None:
            s = np.asarray(starts, dtype=float).reshape(3, 2)
            tie = min(sum(float(np.hypot(*(s[i] - f.points[p[i]]))) for i in range(3))
                      for p in itertools.permutations(range(3)))
        scored.append((-round(float(f.direction @ want), 9), tie, len(scored), f))
    if not scored:
        raise NoFormationError(
            f"no feasible formation for this object (R={robot_radius} m, k={k} m): every candidate's robot discs "
            "overlap the object, an obstacle, a wall or each other, or its followers do not push along u")
    return [t[3] for t in sorted(scored, key=lambda t: t[:3])]


def assign_robots(starts: np.ndarray, points: np.ndarray, obstacles: Sequence[PlannerObstacle], arena: Sequence[float],
                  object_vertices: Sequence[Sequence[float]] | None, robot_radius: float,
                  pin_leader: bool = True, resolution: float = 0.05) -> tuple[int, int, int]:
    """Robot-to-point assignment by least total path length (docs/method.md#proper-points).

    ``starts`` (3, 2) or (3, 3) robot positions [m]; ``points`` (3, 2) [leader, follower 1,
    follower 2]; ``obstacles`` typed scenario obstacles (or shapely geometries); ``arena``
    ``(width, height)`` [m]; ``object_vertices`` the object's corners [m] (None: no object);
    ``robot_radius`` R [m]. Path lengths are Lazy Theta* paths avoiding the obstacles and the object (see
    :func:`~.approach.approach_space`). Returns ``perm``: robot i goes to point ``perm[i]``.
    ``pin_leader=True`` keeps robot 0 (the scenario's leader) on point 0 and assigns the
    followers; ``False`` tries all 3! assignments. Unreachable pairs count as infinite; raises
    ``NoPathError`` when every assignment has one.
    """
    from .approach import approach_space  # local: approach imports this module

    starts = np.asarray(starts, dtype=float)
    points = np.asarray(points, dtype=float)
    if starts.ndim != 2 or starts.shape[0] != 3 or starts.shape[1] not in (2, 3):
        raise ValueError(f"starts must be (3, 2) or (3, 3), got shape {starts.shape}")
    if points.shape != (3, 2):
        raise ValueError(f"points must be (3, 2), got shape {points.shape}")
    space = approach_space(object_vertices, obstacles, arena, robot_radius, resolution)
    perms = [p for p in itertools.permutations(range(3)) if not pin_leader or p[0] == 0]
    cost: dict[tuple[int, int], float] = {}
    for i, j in {(i, p[i]) for p in perms for i in range(3)}:
        try:
            cost[(i, j)] = search(space, starts[i, :2], points[j]).length
        except NoPathError:
            cost[(i, j)] = math.inf
    totals = [sum(cost[(i, p[i])] for i in range(3)) for p in perms]
    best = int(np.argmin(totals))
    if not math.isfinite(totals[best]):
        raise NoPathError("no assignment of robots to proper points has a path for every robot")
    return perms[best]


__all__ = ["Formation", "FormationParams", "KINDS", "NoFormationError", "PAPER_FORMATION", "assign_robots",
           "ccw_vertices", "formation_candidates", "formation_clearances", "proper_points", "ranked_formations"]
