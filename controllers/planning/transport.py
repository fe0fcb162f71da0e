"""The formation's transport reference (docs/method.md#transport, the paper's Section 3.3).

The object and the three robots move as one rigid body. Its reference point is the object's
centroid c; its path is

1. the straight segment to the goal when the translated footprint sweeps clear of the obstacles
   and walls (checked exactly: the union of the convex hulls of each footprint piece at both
   ends); this is the paper's case (Eqs. 45-50: a straight line of waypoints);
2. otherwise a Lazy Theta* path of c with obstacles and walls inflated by the footprint's
   circumradius about c (+ ``clearance_margin``), so that every orientation is safe;
3. when the goal itself lies within that circumradius of an obstacle or a wall (so 2 cannot
   reach it), such a path to a staging point and a straight final leg to the goal that the
   footprint, rotated as the formation arrives, sweeps clear of (checked exactly as in 1;
   ``TransportParams.final_legs``, ``final_directions``; docs/method.md section 4e);
4. when 2 and 3 find nothing (a passage or a goal too tight for the circle), the same with
   obstacles and walls inflated only by the footprint's half-width across u (with a lead-in) or
   the direction to the goal, each candidate path accepted only if the footprint itself,
   turning with the path, clears everything by ``clearance_margin`` at poses
   ``footprint_step`` apart (``TransportParams.corridor``; docs/method.md section 4f).

Corners (design choice, docs/planning.md): smoothed, never stop-and-re-form. Each corner of
turn angle theta becomes a symmetric "smootherstep" turn: heading psi(sigma) = psi_0 + theta
S(sigma / L) with S(x) = 6x^5 - 15x^4 + 10x^3, so curvature kappa = theta S'(sigma/L) / L is zero
at both ends and dkappa/ds is continuous: every robot's heading and turn rate are continuous.
The body rotates with the path tangent. A robot at body offset (a ahead, b left) of c moves with
dp/ds = (1 - kappa b) t + kappa a n, so its heading is psi + atan2(kappa a, 1 - kappa b); it
stays strictly forward while kappa b < 1. The turn length L makes max kappa |b| equal to
``lateral_limit`` (< 1) for the robot farthest to the side: the instantaneous centre of rotation
stays outside every robot's lateral offset, as the issue requires. The turn starts and ends
T = L c(theta) / (2 cos(theta/2)) before and after the corner on the two segments, c(theta) the
mean of cos(psi - psi_mid) along the turn, so it joins them exactly; a corner whose turn does
not fit between its neighbours raises ``NoPathError``.

Time scaling: the reference speed v(s) of c is the largest that keeps every robot's speed
v f_i(s) <= ``cruise_fraction`` v_max and turn rate |v dtheta_i/ds| <= ``omega_fraction``
omega_max, with |dv/dt| <= ``accel``, from rest to rest (forward-backward pass on the samples).
So every robot moves forward (v_i > 0) between t = 0 and the end, and holds its pose after it.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import numpy as np
import shapely
import shapely.affinity

from envs.transport.angles import angle_between, wrap_angle
from envs.transport.scenario import CircleObstacle

from .formation import ccw_vertices
from .geometry import FreeSpace, PlannerObstacle, inflate, obstacle_distance, obstacle_shape
from .theta_star import NoPathError, search, shortcut


@dataclasses.dataclass(frozen=True)
class TransportParams:
    """Limits and margins of the transport reference."""

    cruise_fraction: float = 0.8
    """Every robot's reference speed is at most this fraction of v_max [-]."""
    omega_fraction: float = 0.8
    """Every robot's reference turn rate is at most this fraction of omega_max [-]."""
    accel: float = 0.02
    """Tangential acceleration bound of the reference point [m/s^2]."""
    lateral_limit: float = 0.8
    """Largest kappa |b| along a turn [-], < 1: the innermost robot keeps at least 1 - 0.8 = 20 %
    of the body's forward speed component."""
    clearance_margin: float = 0.03
    """Extra clearance of the footprint from obstacles and walls [m]."""
    ds: float = 0.005
    """Arc-length sampling step of the reference [m]."""
    lead_in_tolerance: float = math.radians(10.0)
    """With a ``lead_in`` direction u: if u and the direction to the goal differ by more than
    this [rad], the path starts with a straight leg along u and turns toward the goal."""
    final_legs: tuple[float, ...] = (0.3, 0.45, 0.6, 0.8, 1.0, 1.3, 1.6)
    """Lengths [m] tried, shortest first, for the straight final leg when the goal lies within
    the footprint's circumradius of an obstacle or a wall (so no path of the circle reaches it):
    the path then ends at a staging point that the circle clears, and a final leg that the
    rotated footprint sweeps clear of everything, checked exactly."""
    final_directions: int = 24
    """Directions tried for that final leg, evenly spaced, nearest the object's direction to
    the goal first."""
    corridor: bool = True
    """When no path of the footprint's circle (nor a final leg) reaches the goal, plan again with
    obstacles and walls inflated only by the footprint's half-width across u (with a lead-in)
    or the direction to the goal, and accept a path only if the footprint itself, turning with
    the path, clears everything by ``clearance_margin`` at poses ``footprint_step`` apart:
    passages narrower than the circle but wide enough for the rigid body moving along them."""
    footprint_step: float = 0.01
    """Spacing [m] of that check's poses, in motion of the footprint's farthest point: at most
    this plus one path sample's motion (``ds`` on a straight piece, more in a turn, where the
    footprint also rotates) between two checked poses."""

    def __post_init__(self) -> None:
        for name in ("cruise_fraction", "omega_fraction", "accel", "ds", "footprint_step"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"TransportParams.{name} must be > 0, got {value!r}")
        if self.cruise_fraction > 1 or self.omega_fraction > 1:
            raise ValueError("TransportParams cruise_fraction and omega_fraction must be <= 1")
        if not (0 < self.lateral_limit < 1):
            raise ValueError(f"TransportParams.lateral_limit must lie in (0, 1), got {self.lateral_limit!r}")
        if not (math.isfinite(self.clearance_margin) and self.clearance_margin >= 0):
            raise ValueError(f"TransportParams.clearance_margin must be >= 0 [m], got {self.clearance_margin!r}")
        if not (self.final_legs and all(isinstance(d, (int, float)) and d > 0 for d in self.final_legs)):
            raise ValueError(f"TransportParams.final_legs must be a non-empty tuple of lengths > 0 [m], got {self.final_legs!r}")
        if not (isinstance(self.final_directions, int) and self.final_directions >= 1):
            raise ValueError(f"TransportParams.final_directions must be an integer >= 1, got {self.final_directions!r}")


DEFAULT_TRANSPORT = TransportParams()
"""Defaults: 80 % of the speed limits, 0.02 m/s^2, 3 cm margin."""

_S_PEAK = 30.0 / 16.0  # max of S'(x) = 30 x^2 (1 - x)^2, at x = 1/2


def _smootherstep(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return x**3 * (x * (6 * x - 15) + 10), 30 * x**2 * (1 - x) ** 2


@dataclasses.dataclass(frozen=True)
class TransportReference:
    """Sampled reference of the rigid formation; linear interpolation between samples."""

    times: np.ndarray
    """(N,) sample times [s], from 0 to :attr:`duration`."""
    rows: np.ndarray
    """(N, 3, 6) per-robot ``(x, y, theta, v, omega, vdot)`` [m, m, rad, m/s, rad/s, m/s^2];
    theta is continuous (unwrapped)."""
    object_poses: np.ndarray
    """(N, 3) the object's centroid ``(x, y, phi)`` [m, m, rad], phi = rotation since t = 0."""
    path: np.ndarray
    """(K, 2) the centroid's planned polyline before corner smoothing [m]."""

    @property
    def duration(self) -> float:
        """Time [s] at which the object reaches the goal."""
        return float(self.times[-1])

    @property
    def initial_headings(self) -> np.ndarray:
        """(3,) each robot's heading at t = 0 [rad]: the approach should end facing these."""
        return self.rows[0, :, 2].copy()

    def _at(self, table: np.ndarray, t: float) -> np.ndarray:
        if t <= 0 or len(self.times) == 1:
            return table[0].copy()
        if t >= self.times[-1]:
            return table[-1].copy()
        k = int(np.searchsorted(self.times, t, side="right")) - 1
        w = (t - self.times[k]) / (self.times[k + 1] - self.times[k])
        return (1 - w) * table[k] + w * table[k + 1]

    def sample(self, t: float) -> np.ndarray:
        """(3, 6) rows ``(x, y, theta, v, omega, vdot)`` at time ``t`` [s]; after the end the
        final poses with zero rates."""
        row = self._at(self.rows, t)
        if t >= self.times[-1]:
            row[:, 3:] = 0.0
        return row

    def object_pose(self, t: float) -> np.ndarray:
        """(3,) reference ``(x, y, phi)`` of the object's centroid at time ``t`` [s]."""
        return self._at(self.object_poses, t)


def _footprint(vertices: np.ndarray, points: np.ndarray, R: float) -> list[shapely.Geometry]:
    discs = [inflate(CircleObstacle((float(p[0]), float(p[1])), R), 0.0).polygon for p in points]
    return [shapely.Polygon(vertices), *discs]


def _distance_target(obstacle) -> tuple[shapely.Geometry, float]:
    """``(geometry, pad)`` [m]: an obstacle's distance from anything is its distance to the
    geometry minus pad (a disc: its centre and radius; a polygon: itself and 0)."""
    ob = obstacle_shape(obstacle)
    return (shapely.Point(*ob.center), ob.radius) if isinstance(ob, CircleObstacle) else (ob, 0.0)


def _straight_clear(pieces: list[shapely.Geometry], shift: np.ndarray, obstacles: Sequence,
                    arena: tuple[float, float], margin: float) -> bool:
    swept = shapely.union_all([shapely.convex_hull(shapely.union(p, shapely.affinity.translate(p, *shift)))
                               for p in pieces])
    width, height = arena
    if not shapely.box(margin, margin, width - margin, height - margin).covers(swept):
        return False
    for ob in obstacles:
        target, pad = _distance_target(ob)
        if swept.distance(target) < pad + margin:
            return False
    return True


def _footprint_clear(V: np.ndarray, pts: np.ndarray, R: float, c0: np.ndarray, poses: np.ndarray,
                     obstacles: Sequence, arena: tuple[float, float], margin: float, step: float) -> bool:
    """Whether the footprint (the object ``V`` and the robot discs at ``pts``, radius ``R``, as
    they stand with the centroid at ``c0``) clears every obstacle and wall by ``margin`` [m] at
    the centroid poses ``poses`` (N, 3) ``(x, y, rotation since the start)``: the first pose at or
    past each multiple of ``step`` [m] of the footprint's largest point motion along them, and
    the last (so checked poses lie at most ``step`` plus one pose's motion apart)."""
    rel_v, rel_p = V - c0, pts - c0
    reach = float(max(np.max(np.hypot(*rel_v.T)), np.max(np.hypot(*rel_p.T)) + R))
    motion = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(poses[:, :2], axis=0).T)
                                              + reach * np.abs(np.diff(poses[:, 2])))])
    keep = np.unique(np.concatenate([np.searchsorted(motion, np.arange(0.0, motion[-1], step)), [len(poses) - 1]]))
    x, y, phi = poses[keep, 0][:, None], poses[keep, 1][:, None], poses[keep, 2][:, None]
    c, s = np.cos(phi), np.sin(phi)

    def place(rel: np.ndarray) -> np.ndarray:  # (K, n, 2) world coordinates
        return np.stack([x + c * rel[:, 0] - s * rel[:, 1], y + s * rel[:, 0] + c * rel[:, 1]], axis=2)

    verts, discs = place(rel_v), place(rel_p)
    width, height = arena
    if (np.min(verts) < margin or np.max(verts[..., 0]) > width - margin or np.max(verts[..., 1]) > height - margin
            or np.min(discs) < R + margin or np.max(discs[..., 0]) > width - R - margin
            or np.max(discs[..., 1]) > height - R - margin):
        return False
    bodies = shapely.polygons(verts)
    centres = shapely.points(discs.reshape(-1, 2))
    for ob in obstacles:
        target, pad = _distance_target(ob)
        if (np.min(shapely.distance(bodies, target)) < pad + margin
                or np.min(shapely.distance(centres, target)) < pad + R + margin):
            return False
    return True


def _turn_length(theta: float, b_max: float, params: TransportParams) -> tuple[float, float]:
    """``(L, T)`` [m] of the smootherstep turn by ``theta`` [rad]: its arc length, with max
    kappa * b_max = lateral_limit, and its tangent length on each segment."""
    L = max(_S_PEAK * abs(theta) * b_max / params.lateral_limit, 0.05)
    xs = np.linspace(0.0, 1.0, 2001)
    S, _ = _smootherstep(xs)
    chord = float(np.trapezoid(np.cos(theta * (S - 0.5)), xs)) * L  # along the bisector
    return L, chord / (2.0 * math.cos(theta / 2.0))


def _turns(path: np.ndarray) -> np.ndarray:
    seg = np.diff(path, axis=0)
    headings = np.arctan2(seg[:, 1], seg[:, 0])
    return wrap_angle(np.diff(headings))


def merge_corners(path: np.ndarray, space: FreeSpace, b_max: float, params: TransportParams) -> np.ndarray:
    """Merge corners whose turns do not fit on the segment between them.

    A too-short interior segment P_k P_(k+1) is replaced by the meeting point X of the lines of
    its neighbours (one corner instead of two), kept only when X lies ahead on both lines and the
    two new segments are clear in ``space`` (on the outer side of a bend, away from the corner's
    obstacle). Raises ``NoPathError`` when a short segment cannot be merged.
    """
    path = np.asarray(path, dtype=float)
    while len(path) > 2:
        seg = np.diff(path, axis=0)
        lengths = np.hypot(*seg.T)
        tangents = [_turn_length(t, b_max, params)[1] if abs(t) > 1e-9 else 0.0 for t in _turns(path)]
        need = np.zeros(len(seg))
        need[:-1] += tangents
        need[1:] += tangents
        short = np.nonzero(need > lengths + 1e-9)[0]
        if not len(short):
            return path
        k = int(short[np.argmax(need[short] - lengths[short])])
        if k == 0 or k == len(seg) - 1:
            raise NoPathError(f"transport path's {'first' if k == 0 else 'last'} segment ({lengths[k]:.2f} m) is too "
                              f"short for its corner turn ({need[k]:.2f} m): stop and re-form the formation instead")
        d0, d1 = seg[k - 1] / lengths[k - 1], seg[k + 1] / lengths[k + 1]
        cross = d0[0] * d1[1] - d0[1] * d1[0]
        ok = False
        if abs(cross) > 1e-9:
            rhs = path[k + 1] - path[k]
            alpha = (rhs[0] * d1[1] - rhs[1] * d1[0]) / cross
            beta = (d0[0] * rhs[1] - d0[1] * rhs[0]) / cross
            X = path[k] + alpha * d0
            ok = alpha > 0 and beta > 0 and space.segment_clear(path[k - 1], X) and space.segment_clear(X, path[k + 2])
        if not ok:
            raise NoPathError(f"transport path corners near {np.round(path[k], 2).tolist()} are too close together for "
                              "the rigid formation's turns: stop and re-form the formation instead")
        path = np.vstack([path[:k], X[None], path[k + 2:]])
    return path


def _centreline(path: np.ndarray, b_max: float, params: TransportParams) -> tuple[np.ndarray, ...]:
    """Samples ``(s, x, y, psi, kappa)`` of the corner-smoothed polyline ``path``."""
    seg = np.diff(path, axis=0)
    lengths = np.hypot(*seg.T)
    keep = lengths > 1e-9
    path = np.vstack([path[:1], path[1:][keep]])
    seg = np.diff(path, axis=0)
    lengths = np.hypot(*seg.T)
    # Unwrapped, so that each straight piece continues the heading its turn ended with (a turn
    # across +-pi would otherwise jump by 2 pi where it meets the next piece).
    headings = np.unwrap(np.arctan2(seg[:, 1], seg[:, 0]))
    turns = [headings[k + 1] - headings[k] for k in range(len(seg) - 1)]
    blends = []
    for theta in turns:
        if abs(theta) < 1e-9:
            blends.append(None)
            continue
        if abs(theta) > math.radians(150):
            raise NoPathError(f"transport path turns {math.degrees(theta):.0f} deg at a corner: too sharp for the "
                              "rigid formation; stop and re-form the formation for the new direction instead")
        blends.append((theta, *_turn_length(theta, b_max, params)))
    for k, seg_len in enumerate(lengths):
        need = (blends[k - 1][2] if k > 0 and blends[k - 1] else 0.0) + (blends[k][2] if k < len(blends) and blends[k] else 0.0)
        if need > seg_len + 1e-9:
            raise NoPathError(f"transport path segment {k} ({seg_len:.2f} m) is too short for its corner turns "
                              f"({need:.2f} m): stop and re-form the formation for the new direction instead")
    s_out, x_out, y_out, psi_out, k_out = [np.zeros(1)], [path[:1, 0]], [path[:1, 1]], [headings[:1]], [np.zeros(1)]
    pos = path[0].copy()
    s_now = 0.0
    ds = params.ds
    for k in range(len(seg)):
        e = np.array([math.cos(headings[k]), math.sin(headings[k])])
        end_trim = blends[k][2] if k < len(blends) and blends[k] else 0.0
        stop = path[k + 1] - end_trim * e
        run = float((stop - pos) @ e)
        if run > 1e-12:
            n = max(int(math.ceil(run / ds)), 1)
            sig = np.linspace(run / n, run, n)
            s_out.append(s_now + sig)
            x_out.append(pos[0] + sig * e[0])
            y_out.append(pos[1] + sig * e[1])
            psi_out.append(np.full(n, headings[k]))
            k_out.append(np.zeros(n))
            pos = pos + run * e
            s_now += run
        if k < len(blends) and blends[k]:
            theta, L, _ = blends[k]
            n = max(int(math.ceil(L / ds)), 8)
            sig = np.linspace(0.0, L, n + 1)
            S, dS = _smootherstep(sig / L)
            psi = headings[k] + theta * S
            step_x = 0.5 * (np.cos(psi[1:]) + np.cos(psi[:-1])) * (L / n)
            step_y = 0.5 * (np.sin(psi[1:]) + np.sin(psi[:-1])) * (L / n)
            xs_b = pos[0] + np.cumsum(step_x)
            ys_b = pos[1] + np.cumsum(step_y)
            s_out.append(s_now + sig[1:])
            x_out.append(xs_b)
            y_out.append(ys_b)
            psi_out.append(psi[1:])
            k_out.append(theta * dS[1:] / L)
            pos = np.array([xs_b[-1], ys_b[-1]])
            s_now += L
    return tuple(np.concatenate(a) for a in (s_out, x_out, y_out, psi_out, k_out))


def _lead_in_path(c0: np.ndarray, u: np.ndarray, goal: np.ndarray, space: FreeSpace, b_max: float,
                  params: TransportParams) -> np.ndarray:
    """``[c0, c0 + l u, ..., goal]``: a straight leg along ``u`` as long as the turn onto the rest
    of the path needs, then the rest: straight to the goal, or a Theta* path when that is
    blocked. ``NoPathError`` if the leg or the rest is blocked."""

    def leg_and_rest(length: float) -> np.ndarray:
        P = c0 + length * u
        if not (space.point_clear(P) and space.segment_clear(c0, P)):
            raise NoPathError("the lead-in leg along the formation's direction is blocked")
        if space.segment_clear(P, goal):
            return np.array([P, goal])
        return shortcut(space, search(space, P, goal, refine=False).path)

    length = 0.0
    rest = leg_and_rest(length)
    for _ in range(6):  # the turn angle depends on where the leg ends: iterate to a fixed point
        d = rest[1] - rest[0]
        theta = math.atan2(u[0] * d[1] - u[1] * d[0], float(u @ d))
        need = _turn_length(theta, b_max, params)[1] + params.ds
        if need <= length + 1e-6:
            break
        length = need
        rest = leg_and_rest(length)
    path = np.vstack([c0[None], rest])
    return merge_corners(path, space, b_max, params) if len(path) > 3 else path


def _body_offsets(pts: np.ndarray, c0: np.ndarray, psi0: float) -> tuple[np.ndarray, np.ndarray]:
    """Robots' offsets (a ahead, b left) [m] from c0 in the frame of heading ``psi0``."""
    rel = pts - c0
    return (rel[:, 0] * math.cos(psi0) + rel[:, 1] * math.sin(psi0),
            -rel[:, 0] * math.sin(psi0) + rel[:, 1] * math.cos(psi0))


def _lateral_extent(pts: np.ndarray, c0: np.ndarray, path: np.ndarray) -> float:
    """max |b| [m] over the robots, in the frame of the path's first heading."""
    psi0 = math.atan2(path[1, 1] - path[0, 1], path[1, 0] - path[0, 0])
    return float(np.max(np.abs(_body_offsets(pts, c0, psi0)[1])))


def plan_transport(formation_points: np.ndarray, object_vertices: Sequence[Sequence[float]], goal: Sequence[float],
                   obstacles: Sequence[PlannerObstacle], arena: Sequence[float], robot_radius: float,
                   v_max: float, omega_max: float, resolution: float = 0.05,
                   params: TransportParams = DEFAULT_TRANSPORT, lead_in: Sequence[float] | None = None) -> TransportReference:
    """Time-parameterised reference of the rigid formation from its current pose to ``goal``.

    ``lead_in`` (optional, a 2-vector): the formation's transport direction u. The followers push
    along u, so a formation cannot start moving at a large angle to it (contact friction holds
    only within its friction cone); when the goal lies more than ``params.lead_in_tolerance``
    off u, the path starts with a straight leg along u just long enough for a smooth turn toward
    the goal (and is then straight, or a Theta* path, to the goal), all checked with the
    footprint's circumradius.

    Args:
        formation_points: (3, 2) robot positions in robot order [m] (at their proper points).
        object_vertices: the object's corners [m], any winding.
        goal: target of the object's centroid [m].
        obstacles: ``CircleObstacle`` / ``PolygonObstacle`` (``envs.transport.scenario``) or
            shapely geometries; arena: ``(width, height)`` [m].
        robot_radius, v_max, omega_max: the robots' R [m], speed [m/s] and turn-rate [rad/s]
            limits (``RobotParams``: the env's ``snapshot().robot_params``).

    Raises:
        NoPathError: no path for the footprint, or a corner too sharp to smooth (module docstring).
    """
    pts = np.asarray(formation_points, dtype=float)
    if pts.shape != (3, 2) or not np.all(np.isfinite(pts)):
        raise ValueError(f"formation_points must be (3, 2) finite points, got shape {pts.shape}")
    goal = np.asarray(goal, dtype=float)
    if goal.shape != (2,) or not np.all(np.isfinite(goal)):
        raise ValueError(f"goal must be 2 finite numbers, got {goal!r}")
    if not (v_max > 0 and omega_max > 0 and robot_radius > 0):
        raise ValueError("robot_radius, v_max and omega_max must be > 0")
    arena = (float(arena[0]), float(arena[1]))
    V = ccw_vertices(object_vertices)
    c0 = np.asarray(shapely.Polygon(V).centroid.coords[0])
    R = float(robot_radius)
    pieces = _footprint(V, pts, R)
    rho = max(float(np.max(np.hypot(*(shapely.get_coordinates(p) - c0).T))) for p in pieces)  # circumradius
    margin = params.clearance_margin
    to_goal = goal - c0
    if float(np.hypot(*to_goal)) < 1e-9:
        rows = np.zeros((1, 3, 6))
        rows[0, :, :2] = pts
        return TransportReference(np.zeros(1), rows, np.array([[c0[0], c0[1], 0.0]]), np.array([c0, goal]))
    lead = None if lead_in is None else np.asarray(lead_in, dtype=float) / float(np.hypot(*lead_in))
    straight_to_goal = _straight_clear(pieces, to_goal, obstacles, arena, margin)

    def attempt(inflation: float, exact: bool) -> TransportReference:
        """Plan with obstacles and walls inflated by ``inflation`` [m] (+ margin); ``exact``: the
        inflation does not cover every orientation, so the footprint is checked along the path."""
        spaces: list[FreeSpace] = []
        what = (f"the footprint's half-width {inflation:.2f} m across its heading" if exact
                else f"circumradius {inflation:.2f} m about the object's centroid")

        def free() -> FreeSpace:  # built on first use: a straight push needs none
            if not spaces:
                spaces.append(FreeSpace([(ob, inflation + margin) for ob in obstacles], arena, inflation + margin,
                                        resolution))
            return spaces[0]

        def route(target: np.ndarray, straight: bool) -> np.ndarray:
            """The centroid's polyline to ``target``; ``straight``: the footprint sweeps clear."""
            to_target = target - c0
            off_axis = lead is not None and angle_between(lead, to_target) > params.lead_in_tolerance
            try:
                if lead is not None and (off_axis or not straight):
                    return _lead_in_path(c0, lead, target, free(), _lateral_extent(pts, c0, np.array([c0, c0 + lead])),
                                         params)
                if straight:
                    return np.array([c0, target])
                # The bare (Lazy) Theta* path: few corners, each half a cell or more off the inflated
                # obstacles; the rubber-banded one wraps round corners in many short segments that
                # leave no room for the formation's turns.
                path = shortcut(free(), search(free(), c0, target, refine=False).path)
                return merge_corners(path, free(), _lateral_extent(pts, c0, path), params)
            except NoPathError as err:
                raise NoPathError(f"no path for the formation's footprint ({what}): {err}") from None

        def timed(path: np.ndarray, final_leg: float = 0.0) -> TransportReference:
            return _time_scale(path, pts, c0, None if exact else rho, obstacles, arena, v_max, omega_max, params,
                               final_leg=final_leg, footprint=(V, R) if exact else None)

        try:
            return timed(route(goal, straight_to_goal))
        except NoPathError as err:
            if free().point_clear(goal):
                raise
            first = err
        # The goal is within the inflation of an obstacle or a wall: end with a straight final leg
        # that the footprint itself (rotated as the formation arrives) sweeps clear of.
        ahead = math.atan2(to_goal[1], to_goal[0])
        offsets = sorted((2 * math.pi * j / params.final_directions for j in range(params.final_directions)),
                         key=lambda o: abs(wrap_angle(o)))
        for offset in offsets:
            heading = ahead + offset
            e = np.array([math.cos(heading), math.sin(heading)])
            for leg in params.final_legs:
                staging = goal - leg * e
                if not free().point_clear(staging):
                    continue
                try:
                    path = np.vstack([route(staging, _straight_clear(pieces, staging - c0, obstacles, arena, margin)), goal])
                except NoPathError:
                    continue
                psi0 = math.atan2(path[1, 1] - path[0, 1], path[1, 0] - path[0, 0])
                turned = [shapely.affinity.translate(shapely.affinity.rotate(q, heading - psi0, origin=tuple(c0),
                                                                             use_radians=True), *(staging - c0))
                          for q in pieces]
                if not _straight_clear(turned, goal - staging, obstacles, arena, margin):
                    break  # a longer leg along this direction sweeps a superset: try the next direction
                try:
                    return timed(merge_corners(path, free(), _lateral_extent(pts, c0, path), params) if len(path) > 3
                                 else path, final_leg=leg)
                except NoPathError:
                    continue
        raise NoPathError(f"{first}; and no straight final leg to the goal ({params.final_directions} directions, "
                          f"legs of {min(params.final_legs)}-{max(params.final_legs)} m) sweeps the footprint clear")

    try:
        return attempt(rho, exact=False)
    except NoPathError as err:
        heading = lead if lead is not None else to_goal / float(np.hypot(*to_goal))
        across = math.atan2(heading[1], heading[0])
        half_width = max(float(np.max(np.abs(_body_offsets(V, c0, across)[1]))),
                         float(np.max(np.abs(_body_offsets(pts, c0, across)[1]))) + R)
        if not params.corridor or half_width >= rho - resolution:
            raise
        circle = err
    # A passage narrower than the circle: plan with the half-width, check the footprint itself.
    try:
        return attempt(half_width, exact=True)
    except NoPathError as err:
        raise NoPathError(f"{circle}; and with {err}") from None


def _time_scale(path: np.ndarray, pts: np.ndarray, c0: np.ndarray, rho: float | None,
                obstacles: Sequence[PlannerObstacle], arena: tuple[float, float], v_max: float, omega_max: float,
                params: TransportParams, final_leg: float = 0.0,
                footprint: tuple[np.ndarray, float] | None = None) -> TransportReference:
    """The rigid formation's timed reference along the centroid's polyline ``path`` (module
    docstring: smoothed corners, speed caps, rest to rest). Smoothed corners must keep the
    centre ``rho`` [m] from obstacles and walls, except on the last ``final_leg`` [m] of the
    path (a final leg that the caller has checked with the footprint itself). With
    ``footprint`` = ``(object vertices, R)`` instead (``rho`` None): the footprint, turning with
    the path, must clear everything by ``clearance_margin`` along the whole path."""
    psi0 = math.atan2(path[1, 1] - path[0, 1], path[1, 0] - path[0, 0])
    a, b = _body_offsets(pts, c0, psi0)
    s, x, y, psi, kappa = _centreline(path, float(np.max(np.abs(b))) if len(b) else 0.0, params)
    if footprint is not None:
        poses = np.column_stack([x, y, psi - psi0])
        if not _footprint_clear(footprint[0], pts, footprint[1], c0, poses, obstacles, arena,
                                params.clearance_margin, params.footprint_step):
            raise NoPathError("the footprint, turning with the path, comes within the clearance margin of an "
                              "obstacle or a wall")
    elif len(path) > 2:
        centre = np.column_stack([x, y])[s <= s[-1] - final_leg]
        for ob in obstacles:
            if float(np.min(obstacle_distance(obstacle_shape(ob), centre))) < rho:
                raise NoPathError("smoothed transport corners cut within the footprint's radius of an obstacle")
        if np.min(np.concatenate([centre.ravel(), (np.asarray(arena) - centre).ravel()])) < rho:
            raise NoPathError("smoothed transport corners cut within the footprint's radius of a wall")

    ka, kb = kappa[:, None] * a[None, :], kappa[:, None] * b[None, :]  # (N, 3)
    if np.any(kb >= 1.0):
        raise NoPathError("a corner turns about a point inside the formation")  # cannot happen by construction
    cos_p, sin_p = np.cos(psi)[:, None], np.sin(psi)[:, None]
    rx = x[:, None] + a * cos_p - b * sin_p
    ry = y[:, None] + a * sin_p + b * cos_p
    theta = psi[:, None] + np.arctan2(ka, 1.0 - kb)
    speed_factor = np.hypot(1.0 - kb, ka)
    dtheta_ds = np.gradient(theta, s, axis=0)
    v_cap = params.cruise_fraction * v_max / np.max(speed_factor, axis=1)
    turn = np.max(np.abs(dtheta_ds), axis=1)
    v_cap = np.minimum(v_cap, np.where(turn > 1e-12, params.omega_fraction * omega_max / np.maximum(turn, 1e-12), np.inf))
    v = v_cap.copy()
    v[0] = v[-1] = 0.0
    dsk = np.diff(s)
    for k in range(len(s) - 1):
        v[k + 1] = min(v[k + 1], math.sqrt(v[k] ** 2 + 2.0 * params.accel * dsk[k]))
    for k in range(len(s) - 2, -1, -1):
        v[k] = min(v[k], math.sqrt(v[k + 1] ** 2 + 2.0 * params.accel * dsk[k]))
    dt = 2.0 * dsk / (v[:-1] + v[1:])
    times = np.concatenate([[0.0], np.cumsum(dt)])
    v_i = v[:, None] * speed_factor
    omega_i = v[:, None] * dtheta_ds
    vdot_i = np.gradient(v_i, times, axis=0)
    rows = np.stack([rx, ry, theta, v_i, omega_i, vdot_i], axis=2)
    obj = np.column_stack([x, y, psi - psi0])
    return TransportReference(times, rows, obj, path)
