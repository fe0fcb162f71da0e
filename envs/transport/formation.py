"""Proper points: where the three robots stand around the object (docs/method.md#proper-points).

The geometry of the paper's formations, shared by the planner (``controllers.planning.formation``
ranks and checks them against obstacles) and the ``push`` scenario families
(``envs.transport.families``, which start the robots on them): it lives in the lower layer.

Object corners X_1..X_n are normalised to counter-clockwise order. For edge j: centre C_j
(Eqs. 4-5), direction alpha_j (Eq. 6), inward normal n_in,j (left of a CCW edge) and
n_out,j = -n_in,j. Three formation kinds, all with the leader ahead along the transport
direction u and the two followers behind:

- ``"same_edge"`` (Sec. 2a, Eqs. 9-17): both followers on edge j, contact points k + 2R apart
  (k shrunk to L_j - 2R on shorter edges, down to ``k_min``), centres R outside the edge;
  u = n_in,j.
- ``"different_edges"`` (Sec. 2b, Eqs. 18-25): followers R outside the centres of edges j and
  j+2 (j and j+1 for a triangle); u = rot(+90 deg) of q_2 - q_1 (Eqs. 22, 24-25). With
  ``corners=True`` (not the paper's; the planner's fallback where nothing else is feasible, e.g.
  a square narrower than two robots) also on adjacent edges j and j+1 of any object: the
  followers cradle a corner in a V and push along its bisector.
- ``"notch"`` (Sec. 2c, Eqs. 7-8): a 2a/2b formation whose leader, instead of the apex, nests
  in a concave corner X_c of the far side, at d_XR = R / sin(phi/2) along the notch's outward
  bisector (phi = the notch's opening angle outside the object, Eq. 8). Taken when the line
  from the apex back along -u first meets the object on an edge of that notch.

The apex (Eqs. 15-17, 23-25) is q_0 = m + d_f u with m = (q_1 + q_2)/2 and
d_f = depth of the object ahead of m along u + R + delta. For 2a this is exactly Eq. 15,
d_f = d_j + 2R + delta; for 2b it equals Eq. 23 (d_(j+1) + 2R + delta) when m lies R outside
edge j+1 as in the paper's Fig. 3, and keeps the leader delta clear of the object otherwise
(Eq. 23 taken literally leaves the leader far off a rectangle's side).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import numpy as np
import shapely

from .geometry import as_counter_clockwise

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


def unit(v: np.ndarray) -> np.ndarray:
    """``v`` [any unit] scaled to length 1 (``v`` non-zero)."""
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
        ua, ub = unit(a), unit(b)
        phi = math.acos(min(max(float(ua @ ub), -1.0), 1.0))  # opening angle outside (< pi)
        bisector = unit(ua + ub)
        if bisector @ u <= 0:
            continue  # notch does not open forward
        p = V[c] + (R / math.sin(phi / 2.0)) * bisector
        if poly.distance(shapely.Point(p)) < R - 1e-9:
            continue  # disc does not fit: it would hit the notch's far ends
        d = float(np.hypot(*(first - V[c])))
        if best is None or d < best[0]:
            best = (d, p, c)
    return None if best is None else (best[1], best[2])


def disc_clearances(f: Formation, vertices, robot_radius: float) -> tuple[float, float]:
    """The least clearances [m] of a formation's robot discs (radius ``robot_radius``) from the
    object with corners ``vertices`` (centre distance minus R, the worst robot) and from each
    other (centre distance minus 2 R, the closest pair)."""
    pts, R = f.points, robot_radius
    obj = float(np.min(shapely.distance(shapely.Polygon(vertices), shapely.points(pts)) - R))
    pair = min(float(np.hypot(*(pts[a] - pts[b]))) for a, b in ((0, 1), (0, 2), (1, 2))) - 2 * R
    return obj, pair


def formation_candidates(vertices: Sequence[Sequence[float]], robot_radius: float, k: float = PAPER_FORMATION.k,
                         delta: float = PAPER_FORMATION.delta, min_push: float = PAPER_FORMATION.min_push,
                         k_min: float = PAPER_FORMATION.k_min, corners: bool = False) -> list[Formation]:
    """Every 2a and 2b formation (with 2c nesting where it applies), before any clearance test.

    2a on edge j uses the gap k, or L_j - 2R when the edge is shorter than k + 2R and that is at
    least ``k_min``. 2b candidates whose followers do not push usefully (``min_push``) are left out.
    ``corners``: also the 2b formations on adjacent edges (j, j+1) of objects with more than
    three corners (module docstring).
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
        partners = [(j + 1) % n] if n == 3 else [(j + 2) % n, (j + 1) % n] if corners else [(j + 2) % n]
        for m_edge in partners:
            q1 = C[j] + R * n_out[j]                           # Eqs. 18-21
            q2 = C[m_edge] + R * n_out[m_edge]
            phi12 = math.atan2(q2[1] - q1[1], q2[0] - q1[0])   # Eq. 22
            u = np.array([math.cos(phi12 + math.pi / 2), math.sin(phi12 + math.pi / 2)])
            if n_in[j] @ u >= min_push and n_in[m_edge] @ u >= min_push:
                finish(q1, q2, u, "different_edges", (j, m_edge))
    return out
