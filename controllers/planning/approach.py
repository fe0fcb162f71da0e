"""Approaching the proper points (docs/method.md#paths-and-approach, the paper's Section 3.2).

Each robot follows a Lazy Theta* path to its proper point, with the object inflated by the robot
radius (less ``object_slack``, since a follower's proper point touches the object), the obstacles
and walls by R + ``obstacle_margin``. A nonholonomic reference along the path: rotate in place
to each segment's heading (v = 0, trapezoidal omega), drive the straight segment (omega = 0,
trapezoidal v), finally rotate to the final heading and hold.

Robot-robot safety, which the paper ignores: prioritised planning with waiting. In a priority
order, robot i's path avoids (centres kept 2R + ``robot_margin`` apart, less where robot i's own
start or goal is nearer) the proper points of the robots before it and the starts of the robots
after it; robot i then waits
at its start, in steps of ``wait_step``, until its timed reference keeps more than
2R + ``check_margin`` from every earlier robot's at every sampled instant. Waiting ends, at
the latest once every earlier robot is parked on its proper point: robot i's path keeps
2R + k_min - ``DISC_SLACK`` > 2R + check_margin or more from it, and the earlier robots' paths
avoid robot i's start, where it waits (unless that start is itself within 2R + check_margin of
an earlier proper point: that order then fails). The six priority orders
are tried in turn (identity first); the first feasible one is returned.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Sequence

import numpy as np
import shapely

from envs.transport.angles import wrap_angle
from envs.transport.scenario import CircleObstacle

from .geometry import FreeSpace, PlannerObstacle
from .theta_star import NoPathError, search
from .timing import trapezoid, trapezoid_positions


@dataclasses.dataclass(frozen=True)
class ApproachParams:
    """Margins and motion limits of the approach references."""

    cruise_fraction: float = 1.0
    """Reference speed cap as a fraction of v_max, and turn-rate cap as a fraction of
    omega_max [-]. 1 (full speed, issue 15's "full v_max when far from any contact"): every
    piece runs from rest to rest, so a robot that lags on a piece catches up at its end, and
    the pieces keep R + object_margin from the object until the lead-in. Round 3 used 0.8
    (headroom for the tracking controller), which made the approach 25 % longer."""
    accel: float = 0.2
    """Linear acceleration of the reference [m/s^2] (the robot can do 2.8 m/s^2 at tau_max;
    round 3 used 0.05, 1.3 s to reach 0.064 m/s at every piece)."""
    angular_accel: float = 0.8
    """Angular acceleration of the reference [rad/s^2] (the paper's robot can do 1.19 rad/s^2 at
    tau_max, ``RobotParams.tau_max``; round 3 used 0.5)."""
    object_slack: float = 0.01
    """Fallback inflation of the object, R - object_slack [m] (followers' proper points touch
    it): used when a lead-in path (below) does not exist, e.g. from a start that touches the object."""
    object_margin: float = 0.03
    """Paths to the lead-in points keep R + object_margin [m] from the object, so that robots do
    not rub along it (contact friction would drag it) on the way to their proper points."""
    lead_in: float = 0.08
    """Each path ends with a straight lead-in of this length [m] along the outward normal of the
    object at the proper point, driven from rest to rest; > object_margin."""
    obstacle_margin: float = 0.02
    """Obstacles and walls are inflated by R + obstacle_margin [m]."""
    robot_margin: float = 0.05
    """Other robots' parked discs are inflated by R + robot_margin [m] (centres 2R + margin apart)."""
    check_margin: float = 0.02
    """Timed references keep centres more than 2R + check_margin [m] apart."""
    wait_step: float = 0.5
    """Waiting increment at the start [s]; a multiple of ``check_dt``."""
    check_dt: float = 0.05
    """Sampling period of the conflict check [s] (a robot moves <= v_max * check_dt between samples)."""

    def __post_init__(self) -> None:
        for name in ("cruise_fraction", "accel", "angular_accel", "wait_step", "check_dt"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"ApproachParams.{name} must be > 0, got {value!r}")
        if self.cruise_fraction > 1:
            raise ValueError(f"ApproachParams.cruise_fraction must be <= 1, got {self.cruise_fraction!r}")
        if not self.lead_in > self.object_margin:
            raise ValueError(f"ApproachParams.lead_in ({self.lead_in!r}) must exceed object_margin ({self.object_margin!r}) [m]")
        for name in ("object_slack", "object_margin", "lead_in", "obstacle_margin", "robot_margin", "check_margin"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"ApproachParams.{name} must be >= 0 [m], got {value!r}")
        ratio = self.wait_step / self.check_dt
        if abs(ratio - round(ratio)) > 1e-9:
            raise ValueError("ApproachParams.wait_step must be a multiple of check_dt")


DEFAULT_APPROACH = ApproachParams()
"""Defaults: the full speed limits, 2-5 cm margins."""


def approach_space(object_vertices: Sequence[Sequence[float]] | None, obstacles: Sequence[PlannerObstacle],
                   arena: Sequence[float], robot_radius: float, resolution: float = 0.05,
                   discs: Sequence[Sequence[float]] = (), params: ApproachParams = DEFAULT_APPROACH,
                   keep_free: Sequence[Sequence[float]] = (), lead_in: bool = False) -> FreeSpace:
    """Free space of one robot's centre: obstacles and walls inflated by R + obstacle_margin, the
    object by R - object_slack (R + object_margin with ``lead_in``: paths that end at a lead-in
    point), and the robot discs of radius R at ``discs`` (other robots'
    centres [m]) by R + robot_margin, less where that would cover a point of ``keep_free`` (the
    robot's own start and goal: a proper point may lie k_min from a neighbour's); the timed
    check of :func:`plan_approach` then keeps the robots apart."""
    R = float(robot_radius)
    items: list = [(ob, R + params.obstacle_margin) for ob in obstacles]
    if object_vertices is not None:
        inflation = R + params.object_margin if lead_in else R - params.object_slack
        items.append((shapely.Polygon(np.asarray(object_vertices, dtype=float)), inflation))
    for d in discs:
        room = [float(np.hypot(d[0] - p[0], d[1] - p[1])) - R - DISC_SLACK for p in keep_free]
        items.append((CircleObstacle((float(d[0]), float(d[1])), R), max(min([R + params.robot_margin, *room]), 0.0)))
    return FreeSpace(items, arena, R + params.obstacle_margin, resolution)


DISC_SLACK = 0.005
"""How far [m] a shrunk robot disc of :func:`approach_space` stays from the point kept free."""


@dataclasses.dataclass(frozen=True)
class _Piece:
    t0: float
    duration: float
    kind: str          # "rotate" | "drive" | "hold"
    x: float
    y: float
    theta: float
    amount: float      # rotation [rad] (signed) or distance [m]
    peak: float        # peak rate [rad/s] or [m/s]
    rate_accel: float  # [rad/s^2] or [m/s^2]


@dataclasses.dataclass(frozen=True)
class RobotReference:
    """One robot's timed reference: wait, then rotate/drive pieces, then hold the last pose."""

    pieces: tuple[_Piece, ...]
    path: np.ndarray
    """(K, 2) the geometric path [m]."""

    @property
    def duration(self) -> float:
        """Time [s] at which the robot reaches its final pose."""
        last = self.pieces[-1]
        return last.t0 + last.duration

    def sample(self, t: float) -> np.ndarray:
        """(6,) ``(x, y, theta, v, omega, vdot)`` at time ``t`` [s]; theta is continuous (unwrapped)."""
        piece = self.pieces[0]
        for p in self.pieces:
            if t >= p.t0:
                piece = p
            else:
                break
        tau = min(max(t - piece.t0, 0.0), piece.duration)
        if piece.kind == "hold":
            return np.array([piece.x, piece.y, piece.theta, 0.0, 0.0, 0.0])
        s, rate, acc, _ = trapezoid(abs(piece.amount), piece.peak, piece.rate_accel, tau)
        sign = 1.0 if piece.amount >= 0 else -1.0
        if t > piece.t0 + piece.duration:  # past the last piece: hold its end
            rate = acc = 0.0
        if piece.kind == "rotate":
            return np.array([piece.x, piece.y, piece.theta + sign * s, 0.0, sign * rate, 0.0])
        return np.array([piece.x + s * math.cos(piece.theta), piece.y + s * math.sin(piece.theta), piece.theta,
                         rate, 0.0, acc])

    def positions(self, times: np.ndarray) -> np.ndarray:
        """(N, 2) positions ``(x, y)`` [m] at the N times ``times`` [s]: ``sample(t)[:2]`` for
        each, to the last bit (the same floating-point operations, vectorized per piece; the
        approach planner's collision check samples thousands of times per robot)."""
        times = np.asarray(times, dtype=float).reshape(-1)
        starts = np.array([p.t0 for p in self.pieces])
        index = np.maximum(np.searchsorted(starts, times, side="right") - 1, 0)  # sample's piece
        out = np.empty((times.size, 2))
        for k, piece in enumerate(self.pieces):
            rows = index == k
            if not rows.any():
                continue
            if piece.kind != "drive":  # hold and rotate stay at the piece's start
                out[rows] = (piece.x, piece.y)
                continue
            tau = np.minimum(np.maximum(times[rows] - piece.t0, 0.0), piece.duration)
            s = trapezoid_positions(abs(piece.amount), piece.peak, piece.rate_accel, tau)
            out[rows, 0] = piece.x + s * math.cos(piece.theta)
            out[rows, 1] = piece.y + s * math.sin(piece.theta)
        return out


def unicycle_reference(path: np.ndarray, theta0: float, final_heading: float, v_max: float, omega_max: float,
                       delay: float = 0.0, params: ApproachParams = DEFAULT_APPROACH) -> RobotReference:
    """Rotate-drive-rotate reference along ``path`` (K, 2) [m] from heading ``theta0`` [rad],
    ending at ``final_heading`` [rad], after waiting ``delay`` [s]. Speeds at most
    ``cruise_fraction`` of ``v_max`` [m/s] and ``omega_max`` [rad/s]."""
    vm, wm = params.cruise_fraction * v_max, params.cruise_fraction * omega_max
    pieces = []
    t = 0.0
    x, y = float(path[0][0]), float(path[0][1])
    theta = float(theta0)
    if delay > 0:
        pieces.append(_Piece(0.0, delay, "hold", x, y, theta, 0.0, 0.0, 0.0))
        t = delay

    def rotate_to(target: float) -> None:
        nonlocal t, theta
        d = wrap_angle(target - theta)
        if abs(d) > 1e-9:
            duration = trapezoid(abs(d), wm, params.angular_accel)[3]
            pieces.append(_Piece(t, duration, "rotate", x, y, theta, d, wm, params.angular_accel))
            t += duration
            theta += d

    for a, b in zip(path[:-1], path[1:]):
        length = float(np.hypot(*(b - a)))
        if length < 1e-9:
            continue
        rotate_to(math.atan2(b[1] - a[1], b[0] - a[0]))
        duration = trapezoid(length, vm, params.accel)[3]
        pieces.append(_Piece(t, duration, "drive", x, y, theta, length, vm, params.accel))
        t += duration
        x, y = float(b[0]), float(b[1])
    rotate_to(float(final_heading))
    pieces.append(_Piece(t, 0.0, "hold", x, y, theta, 0.0, 0.0, 0.0))
    return RobotReference(tuple(pieces), np.asarray(path, dtype=float))


@dataclasses.dataclass(frozen=True)
class ApproachPlan:
    """Timed references of the three robots to their proper points (robot order)."""

    robots: tuple[RobotReference, RobotReference, RobotReference]
    """Per-robot references."""
    order: tuple[int, int, int]
    """Priority order used (robots planned first to last)."""
    delays: tuple[float, float, float]
    """Waiting time at the start per robot [s]."""

    @property
    def duration(self) -> float:
        """Time [s] at which the last robot is at its proper point, facing its final heading."""
        return max(r.duration for r in self.robots)

    def sample(self, t: float) -> np.ndarray:
        """(3, 6) rows ``(x, y, theta, v, omega, vdot)`` per robot at time ``t`` [s]; holds the
        final poses after :attr:`duration`."""
        return np.vstack([r.sample(t) for r in self.robots])


def _outward(body, point: np.ndarray, band: float = 0.01, spacing: float = 0.005) -> np.ndarray | None:
    """Unit vector [-] out of the polygon ``body`` at ``point`` (outside it): the mean of the unit
    vectors from the boundary points within ``band`` [m] of the nearest distance to ``point``
    (so a point touching both sides of a notch gets the notch's axis), or None at zero distance."""
    ring = body.exterior
    samples = shapely.line_interpolate_point(ring, np.arange(0.0, ring.length, spacing))
    q = shapely.get_coordinates(samples)
    d = np.hypot(*(point - q).T)
    if d.min() <= 1e-9:
        return None
    near = d <= d.min() + band
    mean = ((point - q[near]) / d[near, None]).sum(axis=0)
    length = float(np.hypot(*mean))
    return mean / length if length > 1e-9 else None


def _approach_path(start: np.ndarray, goal: np.ndarray, body, obstacles: Sequence[PlannerObstacle],
                   arena: Sequence[float], R: float, resolution: float, discs: list,
                   params: ApproachParams) -> np.ndarray:
    """(K, 2) path from ``start`` to the proper point ``goal``: a Theta* path that keeps
    R + object_margin from the object ``body`` to the lead-in point ``lead_in`` out along the
    object's outward direction at the goal (``_outward``), then the straight lead-in; where there
    is none (the lead-in point is within R + object_margin of the object, its segment is not
    free, or the start is not free), the Theta* path with the object inflated by R - object_slack."""
    vertices = body.exterior.coords[:-1]
    fallback = approach_space(vertices, obstacles, arena, R, resolution, discs, params, keep_free=(start, goal))
    normal = _outward(body, goal)
    if normal is not None:
        lead = goal + params.lead_in * normal
        if body.distance(shapely.Point(lead)) >= R + params.object_margin and fallback.segment_clear(lead, goal):
            space = approach_space(vertices, obstacles, arena, R, resolution, discs, params,
                                   keep_free=(start, goal), lead_in=True)
            try:
                return np.vstack([search(space, start, lead).path, goal])
            except NoPathError:
                pass
    return search(fallback, start, goal).path


def plan_approach(starts: np.ndarray, goals: np.ndarray, final_heading: Sequence[float] | float,
                  object_vertices: Sequence[Sequence[float]], obstacles: Sequence[PlannerObstacle],
                  arena: Sequence[float], robot_radius: float, v_max: float, omega_max: float,
                  resolution: float = 0.05, params: ApproachParams = DEFAULT_APPROACH) -> ApproachPlan:
    """Collision-free timed approaches of three robots (see the module docstring).

    Args:
        starts: (3, 3) poses ``[x, y, theta]`` [m, m, rad].
        goals: (3, 2) proper points in robot order [m] (e.g. ``formation.points[perm]``).
        final_heading: (3,) headings [rad], or the transport direction u as a 2-vector (all
            robots then face u).
        object_vertices: the object's corners [m].
        obstacles: ``CircleObstacle`` / ``PolygonObstacle`` (``envs.transport.scenario``) or
            shapely geometries.
        arena: ``(width, height)`` [m].
        robot_radius, v_max, omega_max: the robots' R [m], speed [m/s] and turn-rate [rad/s]
            limits (``RobotParams``: the env's ``snapshot().robot_params``).
        resolution: planning grid cell [m]; params: margins and reference limits.

    Raises:
        NoPathError: no priority order gives every robot a path.
    """
    starts = np.asarray(starts, dtype=float)
    goals = np.asarray(goals, dtype=float)
    if starts.shape != (3, 3) or not np.all(np.isfinite(starts)):
        raise ValueError(f"starts must be (3, 3) finite poses [x, y, theta], got shape {starts.shape}")
    if goals.shape != (3, 2) or not np.all(np.isfinite(goals)):
        raise ValueError(f"goals must be (3, 2) finite points, got shape {goals.shape}")
    fh = np.asarray(final_heading, dtype=float).reshape(-1)
    if fh.shape == (2,):
        if np.hypot(*fh) == 0:
            raise ValueError("final_heading as a direction must be non-zero")
        headings = np.full(3, math.atan2(fh[1], fh[0]))
    elif fh.shape == (3,):
        headings = fh
    else:
        raise ValueError(f"final_heading must be (3,) headings or a 2-vector u, got shape {fh.shape}")
    if not (v_max > 0 and omega_max > 0):
        raise ValueError("v_max and omega_max must be > 0")
    R = float(robot_radius)
    body = shapely.Polygon(np.asarray(object_vertices, dtype=float))
    step = int(round(params.wait_step / params.check_dt))
    failures = []
    for order in itertools.permutations(range(3)):
        refs: dict[int, RobotReference] = {}
        delays = {}
        try:
            for rank, i in enumerate(order):
                earlier, later = order[:rank], order[rank + 1:]
                discs = [goals[j] for j in earlier] + [starts[j, :2] for j in later]
                path = _approach_path(starts[i, :2], goals[i], body, obstacles, arena, R, resolution, discs, params)
                horizon = max([refs[j].duration for j in earlier], default=0.0)
                ref0 = unicycle_reference(path, starts[i, 2], headings[i], v_max, omega_max, 0.0, params)
                max_wait = int(math.ceil(horizon / params.wait_step)) + 1
                times = np.arange(0.0, horizon + ref0.duration + (max_wait + 1) * params.wait_step, params.check_dt)
                mine0 = ref0.positions(times)
                others = [refs[j].positions(times) for j in earlier]
                for n_wait in range(max_wait + 1):
                    shift = n_wait * step
                    mine = np.concatenate([np.repeat(mine0[:1], shift, axis=0), mine0[: len(times) - shift]])
                    if all(np.min(np.hypot(*(mine - o).T)) > 2 * R + params.check_margin for o in others):
                        break
                else:
                    raise NoPathError(f"robot {i} finds no conflict-free departure time")
                delay = n_wait * params.wait_step
                refs[i] = unicycle_reference(path, starts[i, 2], headings[i], v_max, omega_max, delay, params)
                delays[i] = delay
        except NoPathError as err:
            failures.append(f"order {order}: {err}")
            continue
        return ApproachPlan(tuple(refs[i] for i in range(3)), tuple(order), tuple(delays[i] for i in range(3)))
    raise NoPathError("no priority order gives every robot a collision-free approach: " + "; ".join(failures))
