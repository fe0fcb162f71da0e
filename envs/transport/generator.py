"""The random scenario generator behind ``scenario="random"``: ``random_scenario`` and its
parameters ``RandomScenarioParams``.

Each draw is solvable by construction (see ``random_scenario``): the object's centroid gets an
obstacle-free corridor of the formation's width plus a margin, and the robots start in the
free space that borders the object. The draw is built from typed parts (``Scenario``,
``CircleObstacle``, ``PolygonObstacle``) and validated once, by ``load_scenario``, with the
same rules as a scenario file. Every robot-size limit comes from the ``robot_radius`` given to
``random_scenario``, never from a constant here.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import shapely
from shapely.geometry import LineString, Point, Polygon, box

from envs.transport import geometry
from envs.transport.scenario import (
    DEFAULT_GOAL_TOLERANCE,
    MAX_ARENA_SIDE,
    MAX_VERTICES,
    N_ROBOTS,
    OBJECT_FRICTION_RANGE,
    OBJECT_MASS_RANGE,
    CONVEX_KINDS,
    GENERATOR_KINDS,
    RANDOM_KINDS,
    CircleObstacle,
    Obstacle,
    PolygonObstacle,
    Scenario,
    load_scenario,
    require_robot_radius,
)



@dataclasses.dataclass(frozen=True)
class RandomScenarioParams:
    """What ``random_scenario`` draws, and the clearances that make every draw solvable.

    The formation footprint radius is rho = (object circumradius about its centroid)
    + 2 * robot_radius + ``margin``: a disc of radius rho about the object's centroid holds the
    object and any formation of robots touching it. The centroid's corridor (its route from
    start to goal) is kept at least rho + ``margin`` from every obstacle and every wall.
    """

    arena: tuple[float, float] = (6.0, 6.0)
    """Arena (width, height) [m]."""
    kinds: tuple[str, ...] = RANDOM_KINDS
    """Object shape families to draw from, uniformly (a subset of ``GENERATOR_KINDS``; the
    default ``RANDOM_KINDS`` leaves out the bars, crosses and stars of ``WIDE_KINDS``)."""
    object_size: tuple[float, float] = (0.4, 1.0)
    """Range of the object's size across: twice its circumradius about the centroid [m]."""
    concave_min_size: float = 0.55
    """Smallest size across of a concave (L, T, U, notched) object [m]. Smaller ones have arms
    and notches narrower than a robot, and no formation of the paper's method (two followers
    and a leader, all touching the object from outside) fits them: with 0.15 m robots, 29 of
    the first 300 draws with the 0.4 m lower bound had none, all of them below 0.52 m."""
    bar_min_size: float = 0.8
    """Smallest length of a bar (kind "bar") [m]: at aspect 4-6 a 0.8 m bar is 0.13-0.2 m wide."""
    convex_corners: tuple[int, int] = (3, 8)
    """Range (inclusive) of the corner count of a convex object [-]."""
    object_mass: tuple[float, float] = (2.0, 4.0)
    """Range of the object's mass [kg], inside ``scenario.OBJECT_MASS_RANGE``."""
    object_friction: tuple[float, float] = (0.3, 0.5)
    """Range of the object-ground Coulomb coefficient [-], inside
    ``scenario.OBJECT_FRICTION_RANGE``."""
    max_obstacles: int = 4
    """The obstacle count is drawn uniformly from 0..max_obstacles [-]."""
    circle_fraction: float = 0.5
    """Probability that an obstacle is a disc rather than a convex polygon [-]."""
    obstacle_size: tuple[float, float] = (0.3, 0.9)
    """Range of an obstacle's size across (disc diameter, polygon circum-diameter) [m]."""
    obstacle_corners: tuple[int, int] = (3, 6)
    """Range (inclusive) of the corner count of a polygon obstacle [-]."""
    margin: float = 0.15
    """Clearance added to every footprint and gap [m], any finite value >= 0. Each clearance
    already counts the robot radius R given to ``random_scenario`` (robot discs R + margin from
    walls, obstacles and the object, 2 R + margin apart; passages wider than 2 R + margin;
    footprint 2 R + margin beyond the object), so the margin is slack on top of the robots'
    size, not a robot size itself; 0 still gives valid (touching) draws. The default, 0.15 m,
    is one paper robot radius."""
    min_goal_distance: float = 1.5
    """Least straight-line distance from the object's start centroid to the goal [m]."""
    max_goal_distance: float = 4.0
    """Largest straight-line distance from start centroid to goal [m]."""
    bend_fraction: float = 0.5
    """Probability that the corridor has one bend (two segments) rather than none [-]."""
    bend_angle: tuple[float, float] = (math.radians(20.0), math.radians(90.0))
    """Range of the heading change at the bend [rad], either sense."""
    min_segment: float = 0.75
    """Least length of each corridor segment of a bent corridor [m]."""
    goal_tolerance: float = DEFAULT_GOAL_TOLERANCE
    """Success radius of the drawn scenarios [m], below ``min_goal_distance`` (so that no draw
    starts at its goal)."""
    placement_tries: int = 50
    """Draws per obstacle, per robot and per corridor before the whole scenario is redrawn [-]."""
    max_tries: int = 100
    """Whole-scenario redraws before ``random_scenario`` gives up with RuntimeError [-]."""

    def __post_init__(self) -> None:
        def check_range(name: str, low_bound: float, integer: bool = False,
                        high_bound: float = math.inf) -> None:
            low, high = getattr(self, name)
            if integer and not all(isinstance(v, int) for v in (low, high)):
                raise ValueError(f"RandomScenarioParams.{name} must hold integers, got {(low, high)}")
            if not (math.isfinite(low) and math.isfinite(high) and low_bound <= low <= high <= high_bound):
                limit = f" <= {high_bound:g}" if math.isfinite(high_bound) else ""
                raise ValueError(f"RandomScenarioParams.{name} must be a range {low_bound:g} <= "
                                 f"low <= high{limit}, got {(low, high)}")

        if len(self.arena) != 2 or not all(math.isfinite(a) and 0 < a <= MAX_ARENA_SIDE for a in self.arena):
            raise ValueError(f"RandomScenarioParams.arena must be 2 numbers in (0, {MAX_ARENA_SIDE:g}] "
                             f"[m] (scenario.MAX_ARENA_SIDE), got {self.arena}")
        if not self.kinds or any(k not in GENERATOR_KINDS for k in self.kinds):
            raise ValueError(f"RandomScenarioParams.kinds must be a non-empty subset of "
                             f"{GENERATOR_KINDS}, got {self.kinds}")
        check_range("object_size", 1e-3)
        if not (math.isfinite(self.concave_min_size) and 0 < self.concave_min_size <= self.object_size[1]):
            raise ValueError("RandomScenarioParams.concave_min_size must lie in (0, object_size[1]] [m], "
                             f"got {self.concave_min_size!r}")
        check_range("convex_corners", 3, integer=True, high_bound=MAX_VERTICES)
        check_range("object_mass", OBJECT_MASS_RANGE[0], high_bound=OBJECT_MASS_RANGE[1])
        check_range("object_friction", OBJECT_FRICTION_RANGE[0], high_bound=OBJECT_FRICTION_RANGE[1])
        check_range("obstacle_size", 1e-3)
        check_range("obstacle_corners", 3, integer=True, high_bound=MAX_VERTICES)
        check_range("bend_angle", 0.0)
        if self.bend_angle[1] > math.pi / 2:
            raise ValueError(f"RandomScenarioParams.bend_angle must not exceed pi/2, got "
                             f"{self.bend_angle}")
        if not (isinstance(self.max_obstacles, int) and self.max_obstacles >= 0):
            raise ValueError(f"RandomScenarioParams.max_obstacles must be an integer >= 0, got "
                             f"{self.max_obstacles!r}")
        for name in ("circle_fraction", "bend_fraction"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"RandomScenarioParams.{name} must lie in [0, 1], got "
                                 f"{getattr(self, name)!r}")
        if not (math.isfinite(self.margin) and self.margin >= 0):
            raise ValueError(f"RandomScenarioParams.margin must be finite and >= 0 [m], got "
                             f"{self.margin!r}")
        if not 0 < self.min_goal_distance <= self.max_goal_distance:
            raise ValueError("RandomScenarioParams needs 0 < min_goal_distance <= "
                             f"max_goal_distance, got {self.min_goal_distance!r}, "
                             f"{self.max_goal_distance!r}")
        for name in ("min_segment", "goal_tolerance"):
            if not getattr(self, name) > 0:
                raise ValueError(f"RandomScenarioParams.{name} must be > 0, got "
                                 f"{getattr(self, name)!r}")
        if not self.goal_tolerance < self.min_goal_distance:
            raise ValueError(f"RandomScenarioParams.goal_tolerance ({self.goal_tolerance!r} m) must be "
                             f"below min_goal_distance ({self.min_goal_distance!r} m): a draw would "
                             "start at its goal")
        for name in ("placement_tries", "max_tries"):
            if not (isinstance(getattr(self, name), int) and getattr(self, name) >= 1):
                raise ValueError(f"RandomScenarioParams.{name} must be an integer >= 1, got "
                                 f"{getattr(self, name)!r}")


DEFAULT_RANDOM_PARAMS = RandomScenarioParams()
"""The ``random`` built-in: a 6 m x 6 m arena, objects 0.4-1.0 m across, 0-4 obstacles."""


_BUFFER_SLACK = 2e-3
"""Added to the reachability erosion so that the polygonal buffers (chords inside the true
arcs, about 1 mm short) never make a passage look wider than it is [m]."""


class _Rejected(Exception):
    """A draw that broke an invariant; ``random_scenario`` redraws."""


def _convex_template(rng: np.random.Generator, corners: int) -> np.ndarray:
    """``corners`` points on an ellipse (aspect 0.6-1) at jittered, evenly spaced angles: a
    convex polygon with exactly that many corners, none nearly collinear."""
    step = 2 * math.pi / corners
    angles = step * np.arange(corners) + rng.uniform(-0.3, 0.3, corners) * step
    aspect = rng.uniform(0.6, 1.0)
    return np.column_stack([np.cos(angles), aspect * np.sin(angles)])


def _concave_template(rng: np.random.Generator, kind: str) -> np.ndarray:
    """An L, T, U or notched outline in a box of width 1 and height ``h`` (CCW)."""
    h = rng.uniform(0.6, 1.0)
    if kind == "L":
        tx, ty = rng.uniform(0.35, 0.6), rng.uniform(0.35, 0.6) * h
        return np.array([(0, 0), (1, 0), (1, ty), (tx, ty), (tx, h), (0, h)])
    if kind == "T":
        stem, bar = rng.uniform(0.3, 0.5), rng.uniform(0.3, 0.55) * h
        a, b = 0.5 - stem / 2, 0.5 + stem / 2
        return np.array([(a, 0), (b, 0), (b, h - bar), (1, h - bar), (1, h), (0, h),
                         (0, h - bar), (a, h - bar)])
    if kind == "U":
        side, base = rng.uniform(0.2, 0.33), rng.uniform(0.25, 0.5) * h
        return np.array([(0, 0), (1, 0), (1, h), (1 - side, h), (1 - side, base), (side, base),
                         (side, h), (0, h)])
    if kind == "notched":  # a rectangle with a V notch cut into its top edge
        width, depth = rng.uniform(0.3, 0.5), rng.uniform(0.35, 0.7) * h
        centre = rng.uniform(0.5 - (0.5 - width / 2) * 0.5, 0.5 + (0.5 - width / 2) * 0.5)
        return np.array([(0, 0), (1, 0), (1, h), (centre + width / 2, h), (centre, h - depth),
                         (centre - width / 2, h), (0, h)])
    if kind == "cross":  # a plus: two arms of relative width w across the unit box
        w = rng.uniform(0.3, 0.45)
        a, b = 0.5 - w / 2, 0.5 + w / 2
        return np.array([(a, 0), (b, 0), (b, a), (1, a), (1, b), (b, b), (b, 1), (a, 1), (a, b),
                         (0, b), (0, a), (a, a)])
    if kind == "star":  # 5 or 6 points, inner radius 0.45-0.6 of the outer
        points, inner = int(rng.integers(5, 7)), rng.uniform(0.45, 0.6)
        angles = np.pi / points * np.arange(2 * points)
        radii = np.where(np.arange(2 * points) % 2 == 0, 1.0, inner)
        return np.column_stack([radii * np.cos(angles), radii * np.sin(angles)])
    raise ValueError(f"unknown object kind {kind!r}")


def _bar_template(rng: np.random.Generator) -> np.ndarray:
    """A rectangle of length 1 and aspect ratio 4-6 (CCW)."""
    width = 1.0 / rng.uniform(4.0, 6.0)
    return np.array([(0, 0), (1, 0), (1, width), (0, width)])


def _place(template: np.ndarray, rng: np.random.Generator, size: float) -> np.ndarray:
    """The template centred on its centroid, rotated at random and scaled so that its
    circumradius about the centroid is ``size / 2``."""
    local = template - np.asarray(geometry.polygon_centroid(template))
    local = local @ geometry.rotation(rng.uniform(-math.pi, math.pi)).T
    return local * (0.5 * size / geometry.circumradius(local, (0.0, 0.0)))


def draw_object(rng: np.random.Generator, params: RandomScenarioParams) -> tuple[str, np.ndarray, float]:
    """The object of a draw from ``rng``: its kind (uniform over ``params.kinds``), its corners
    (n, 2) [m] about its centroid (at the origin), rotated at random, and its size across
    (twice its circumradius) [m], uniform in ``params.object_size`` (from
    ``params.concave_min_size`` for a concave kind)."""
    kind = params.kinds[int(rng.integers(len(params.kinds)))]
    if kind == "convex":
        corners = int(rng.integers(params.convex_corners[0], params.convex_corners[1] + 1))
        template = _convex_template(rng, corners)
    elif kind == "bar":
        template = _bar_template(rng)
    else:
        template = _concave_template(rng, kind)
    if kind == "bar":  # long enough that the bar is at least 0.13 m wide
        low = max(params.object_size[0], min(params.bar_min_size, params.object_size[1]))
    elif kind in CONVEX_KINDS:
        low = params.object_size[0]
    else:
        low = max(params.object_size[0], params.concave_min_size)
    size = float(rng.uniform(low, params.object_size[1]))
    return kind, _place(template, rng, size), size


def _draw_corridor(rng: np.random.Generator, p: RandomScenarioParams,
                   clearance: float) -> np.ndarray:
    """A polyline from start to goal (2 or 3 points) whose every point is ``clearance`` from
    the walls; the straight-line start-goal distance lies in the params' range."""
    lo = np.array([clearance, clearance])
    hi = np.array(p.arena) - clearance
    if not _corridor_fits(p, clearance):
        raise _Rejected("the object is too large for a corridor in this arena")
    bent = rng.random() < p.bend_fraction
    for _ in range(p.placement_tries):
        start = rng.uniform(lo, hi)
        heading = rng.uniform(-math.pi, math.pi)
        if bent:
            turn = rng.uniform(*p.bend_angle) * rng.choice((-1.0, 1.0))
            first, second = rng.uniform(p.min_segment, p.max_goal_distance, 2)
            bend = start + first * np.array([math.cos(heading), math.sin(heading)])
            goal = bend + second * np.array([math.cos(heading + turn), math.sin(heading + turn)])
            points = np.array([start, bend, goal])
        else:
            length = rng.uniform(p.min_goal_distance, p.max_goal_distance)
            goal = start + length * np.array([math.cos(heading), math.sin(heading)])
            points = np.array([start, goal])
        distance = float(np.hypot(*(goal - start)))
        if (np.all(points >= lo) and np.all(points <= hi)
                and p.min_goal_distance <= distance <= p.max_goal_distance):
            return points
    raise _Rejected("no corridor fits the arena")


def _corridor_fits(p: RandomScenarioParams, clearance: float) -> bool:
    """Whether the box of points ``clearance`` from the walls holds two points
    ``min_goal_distance`` apart."""
    width, height = p.arena[0] - 2 * clearance, p.arena[1] - 2 * clearance
    return width >= 0 and height >= 0 and math.hypot(width, height) >= p.min_goal_distance


def _draw_obstacles(rng: np.random.Generator, p: RandomScenarioParams, corridor: LineString,
                    corridor_clearance: float, gap: float) -> list[Obstacle]:
    """0..max_obstacles discs and convex polygons inside the arena, each at least
    ``corridor_clearance`` from the corridor and ``gap`` from the others."""
    obstacles: list[Obstacle] = []
    shapes: list[Polygon] = []
    arena = np.array(p.arena)
    for _ in range(int(rng.integers(0, p.max_obstacles + 1))):
        for _ in range(p.placement_tries):
            size = rng.uniform(*p.obstacle_size)
            centre = rng.uniform(0.5 * size, arena - 0.5 * size)
            if rng.random() < p.circle_fraction:
                obstacle: Obstacle = CircleObstacle((float(centre[0]), float(centre[1])),
                                                    float(0.5 * size))
                clear = corridor.distance(Point(centre)) - obstacle.radius
            else:
                corners = int(rng.integers(p.obstacle_corners[0], p.obstacle_corners[1] + 1))
                local = _place(_convex_template(rng, corners), rng, size)
                obstacle = PolygonObstacle(geometry.as_counter_clockwise(local + centre))
                clear = corridor.distance(Polygon(obstacle.vertices))
            if clear < corridor_clearance:
                continue
            shape = obstacle.shape()
            if any(shape.distance(other) < gap for other in shapes):
                continue
            obstacles.append(obstacle)
            shapes.append(shape)
            break
        else:
            raise _Rejected("an obstacle found no free place")
    return obstacles


def _draw_robots(rng: np.random.Generator, p: RandomScenarioParams, R: float,
                 object_shape: Polygon, keep_out: list[Point], obstacle_shapes: list[Polygon],
                 footprint: float) -> list[tuple[float, float, float]]:
    """Three poses: discs ``margin`` clear of walls, obstacles, the object and each other, and
    outside the footprint discs (radius ``footprint``) about the corridor's start and goal."""
    clearance = R + p.margin
    lo = np.array([clearance, clearance])
    hi = np.array(p.arena) - clearance
    robots: list[tuple[float, float, float]] = []
    for _ in range(N_ROBOTS):
        for _ in range(p.placement_tries):
            x, y = rng.uniform(lo, hi)
            theta = rng.uniform(-math.pi, math.pi)
            centre = Point(x, y)
            if (object_shape.distance(centre) < clearance
                    or any(centre.distance(k) < footprint + R for k in keep_out)
                    or any(shape.distance(centre) < clearance for shape in obstacle_shapes)
                    or any(math.dist((x, y), r[:2]) < 2 * R + p.margin for r in robots)):
                continue
            robots.append((float(x), float(y), float(theta)))
            break
        else:
            raise _Rejected("a robot start found no free place")
    return robots


def _check_reachable(p: RandomScenarioParams, R: float, object_shape: Polygon,
                     obstacle_shapes: list[Polygon], robots) -> None:
    """Every robot start lies in the one connected component of free space (the arena minus
    obstacles and object, eroded by R + margin/2, so passages are wider than 2R + margin) that
    borders the object."""
    erosion = R + 0.5 * p.margin + _BUFFER_SLACK
    blocked = shapely.union_all([object_shape] + obstacle_shapes).buffer(erosion, quad_segs=8)
    free = box(erosion, erosion, p.arena[0] - erosion, p.arena[1] - erosion).difference(blocked)
    parts = list(getattr(free, "geoms", [free]))
    # The eroded boundary of the object lies at distance <= erosion from it (chords of the
    # buffer's arcs cut slightly inside), so 1 mm of slack finds the bordering components.
    near = [part for part in parts if part.distance(object_shape) <= erosion + 1e-3]
    if len(near) != 1:
        raise _Rejected(f"free space around the object is split into {len(near)} parts")
    for x, y, _ in robots:
        if not near[0].covers(Point(x, y)):
            raise _Rejected("a robot start is cut off from the object")


def random_scenario(rng: np.random.Generator, *, robot_radius: float,
                    params: RandomScenarioParams = DEFAULT_RANDOM_PARAMS) -> Scenario:
    """Draw a solvable-by-construction random scenario from ``rng`` (the env's np_random).

    The draw, in order: the object's kind (uniform over ``params.kinds``), shape, size and
    rotation; the corridor (its centroid's route: one segment, or two with a bend of
    ``params.bend_angle``), kept rho + margin from the walls, where rho = circumradius +
    2 R + margin is the formation footprint; 0..max_obstacles obstacles, each rho + margin
    from the corridor and 2 R + margin from one another; then three robot starts, margin clear
    of walls, obstacles, the object and each other, outside the footprint discs at the
    corridor's start and goal, and all in the free-space component (passages wider than
    2 R + margin) that borders the object. A draw that breaks an invariant is redrawn, up to
    ``params.max_tries`` times. The result is validated once, by ``load_scenario`` (the rules
    of a scenario file).

    Consequences: the object's whole sweep along the corridor (and the formation around it)
    is clear of obstacles and walls by at least ``margin``; the goal pose is clear; the free
    ring of width >= 2 R + 2 margin around the object's circumcircle, at start and at goal,
    lets robots circle the object.

    Args:
        rng: the only source of randomness (same state, same scenario).
        robot_radius: R [m] (``PAPER_ROBOT.radius``).
        params: the distributions and clearances.

    Raises:
        ValueError: for a bad ``robot_radius`` or an arena too small for the params.
        RuntimeError: when ``params.max_tries`` draws all fail (params too crowded).
    """
    R = require_robot_radius(robot_radius)
    smallest_clearance = 0.5 * params.object_size[0] + 2 * R + 2 * params.margin
    if not _corridor_fits(params, smallest_clearance):
        raise ValueError(
            f"the arena {params.arena} cannot hold a corridor {smallest_clearance:.3g} m from the "
            f"walls (smallest object, robot_radius {R:g} m) with min_goal_distance "
            f"{params.min_goal_distance:g} m"
        )
    reason = ""
    for _ in range(params.max_tries):
        kind, local, size = draw_object(rng, params)
        footprint = 0.5 * size + 2 * R + params.margin  # rho
        clearance = footprint + params.margin
        try:
            points = _draw_corridor(rng, params, clearance)
            vertices = geometry.as_counter_clockwise(local + points[0])
            object_shape = Polygon(vertices)
            centroid = geometry.polygon_centroid(vertices)
            if math.dist(centroid, points[-1]) <= params.goal_tolerance:  # rounding only
                raise _Rejected("the object starts within goal_tolerance of the goal")
            corridor = LineString(np.vstack([centroid, points[1:]]))
            obstacles = _draw_obstacles(rng, params, corridor, clearance, 2 * R + params.margin)
            obstacle_shapes = [o.shape() for o in obstacles]
            robots = _draw_robots(rng, params, R, object_shape,
                                  [Point(centroid), Point(points[-1])], obstacle_shapes, footprint)
            _check_reachable(params, R, object_shape, obstacle_shapes, robots)
        except _Rejected as rejection:
            reason = str(rejection)
            continue
        mass = float(rng.uniform(*params.object_mass))
        friction = float(rng.uniform(*params.object_friction))
        drawn = Scenario(
            name="random", arena=params.arena, object_vertices=vertices, object_mass=mass,
            object_friction=friction, robots=tuple(robots), obstacles=tuple(obstacles),
            goal=(float(points[-1][0]), float(points[-1][1])),
            goal_tolerance=params.goal_tolerance, kind=kind,
            corridor=(centroid,) + tuple((float(x), float(y)) for x, y in points[1:]),
        )
        return load_scenario(drawn, robot_radius=R)
    raise RuntimeError(
        f"random_scenario found no valid scenario in {params.max_tries} draws (last rejection: "
        f"{reason}); the params are too crowded for robot_radius {R:g} m"
    )


