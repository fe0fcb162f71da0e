"""Formation choice: the proper points (``envs.transport.formation``, docs/method.md#proper-points)
checked against the object, each other, obstacles and walls, ranked, and assigned to robots.

The candidates' geometry (Sec. 2a-2c, Eqs. 4-25) is ``envs.transport.formation``'s, re-exported
here; this module adds what needs the planner's obstacles and paths.

Choosing (the paper leaves it implicit, docs/method.md#formation-choice): every candidate whose discs clear the object,
each other (by ``k_min``), the obstacles and the walls, and (2b) whose followers push usefully
(n_in . u >= ``min_push`` at both contacts); best match of u with the wanted direction, ties
broken by the total distance from the robots' starts when given.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np

from envs.transport.formation import (  # noqa: F401  (re-exported: the planner's formation API)
    KINDS,
    PAPER_FORMATION,
    Formation,
    FormationParams,
    NoFormationError,
    ccw_vertices,
    disc_clearances,
    formation_candidates,
    unit,
)

from .geometry import PlannerObstacle, obstacle_distance, obstacle_shape
from .theta_star import NoPathError, search


def formation_clearances(f: Formation, vertices: np.ndarray, obstacles: Sequence, arena: Sequence[float],
                         robot_radius: float) -> dict[str, float]:
    """Least clearances [m] of a formation's discs: ``object`` (centre distance to the object
    minus R, per robot min), ``robots`` (centre distance minus 2R), ``obstacles`` and ``walls``
    (disc edge to obstacle / wall; ``inf`` without obstacles)."""
    pts = f.points
    R = robot_radius
    obj, pair = disc_clearances(f, vertices, R)
    obs = min((float(np.min(obstacle_distance(obstacle_shape(o), pts))) for o in obstacles), default=math.inf) - R
    width, height = arena
    walls = float(np.min(np.concatenate([pts[:, 0], pts[:, 1], width - pts[:, 0], height - pts[:, 1]]))) - R
    return {"object": obj, "robots": pair, "obstacles": obs, "walls": walls}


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
                      starts: np.ndarray | None = None, k_min: float = PAPER_FORMATION.k_min,
                      corners: bool = False) -> list[Formation]:
    """Every feasible formation, best first (see :func:`proper_points` for the arguments and the
    order: u closest to ``direction``, then the least total distance from ``starts``), so that a
    caller whose later planning fails for the best one can fall back on the next. ``corners``:
    include the followers-round-a-corner formations (``formation_candidates``), the expert's
    fallback where nothing else is feasible.

    Raises:
        NoFormationError: no candidate is feasible.
    """
    FormationParams(k=k, k_min=k_min, delta=delta, min_push=min_push, obstacle_margin=obstacle_margin)  # validates
    want = np.asarray(direction, dtype=float)
    if want.shape != (2,) or not np.all(np.isfinite(want)) or np.hypot(*want) == 0:
        raise ValueError(f"direction must be a finite non-zero 2-vector, got {direction!r}")
    want = unit(want)
    V = ccw_vertices(vertices)
    tol = 1e-9
    scored = []
    for f in formation_candidates(V, robot_radius, k, delta, min_push, k_min, corners=corners):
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
