"""Scenarios: the public schema, validation, the built-in scenarios and the random generator.

Schema (YAML file, dict, or built-in name), units in metres and radians, origin at the arena's
lower-left corner, walls on the arena border::

    arena: [6.0, 6.0]            # width, height [m]
    object:
      vertices: [[x, y], ...]    # simple polygon, world frame [m], any winding
      mass: 3.0                  # [kg], optional
      density: 5.0               # [kg/m^2], optional (project extra); at most one of mass/density
      friction: 0.4              # ground friction coefficient, optional
    robots:                      # exactly 3 initial [x, y, theta]; the first is the leader
      - [0.2, 1.7, 0.0]
      - [0.2, 0.2, 0.0]
      - [0.2, 1.0, 0.0]
    obstacles:                   # optional
      - {center: [x, y], radius: r}
      - {vertices: [[x, y], ...]}
    goal: [x, y]                 # target of the object's centroid [m]
    goal_tolerance: 0.1          # [m], optional
    name: my_scenario            # optional (project extra)
    kind: notched                # optional (project extra): one of SCENARIO_KINDS
    corridor: [[x, y], ...]      # optional (project extra): the centroid's clear route

``arena``, ``object`` (with ``vertices``), ``robots`` and ``goal`` are required. Any other key,
at any level, is an error. Validation (all ``ValueError``, naming the field and the problem):

- the object and every polygon obstacle are simple polygons: at least 3 distinct vertices,
  finite, no repeated consecutive vertex, area >= ``geometry.MIN_POLYGON_AREA``, no
  self-intersection;
- exactly ``N_ROBOTS`` robots; robot discs (radius ``robot_radius``) do not overlap each other
  (centres >= 2 R apart), the object, or any obstacle;
- the robot discs, the object, the obstacles and the goal lie inside the arena;
- the object does not intersect an obstacle, and neither does the goal pose: the object
  translated so that its centroid is at ``goal`` (same orientation) lies inside the arena and
  clear of every obstacle;
- types and ranges: arena 2 positive numbers, radius > 0, mass > 0, density > 0,
  friction >= 0, goal_tolerance > 0, poses of 3 finite numbers; not both mass and density;
- ``kind``, when given, is one of ``SCENARIO_KINDS`` and agrees with the polygon ("convex"
  only for a convex object, any other kind only for a concave one); when absent it is
  "convex" or "concave" from the geometry. ``corridor``, when given, is a polyline of at least
  two points inside the arena, from the object's centroid to the goal.

Touching is allowed (a robot disc may touch a wall, an obstacle may touch the object); overlap
is not. Object and polygon-obstacle vertices are normalised to counter-clockwise order.

Built-in scenarios are ``envs/transport/scenarios/<name>.yaml`` (shipped as package data);
``"random"`` is drawn by ``random_scenario`` from the env's reset seed and cannot be loaded.
"""

from __future__ import annotations

import dataclasses
import importlib.resources
import math
import numbers
import os
from typing import Any, Optional, Union

import numpy as np
import shapely
import shapely.affinity
import yaml
from shapely.geometry import LineString, Point, Polygon, box

from envs.transport import geometry

DEFAULT_FRICTION = 0.4
"""Object-ground Coulomb coefficient when the scenario gives none [-]."""
DEFAULT_DENSITY = 5.0
"""Object areal density when the scenario gives neither mass nor density [kg/m^2]."""
DEFAULT_GOAL_TOLERANCE = 0.1
"""Success radius around the goal when the scenario gives none [m]."""
N_ROBOTS = 3

RANDOM_KINDS = ("convex", "L", "T", "U", "notched")
"""Object shape families drawn by ``random_scenario``."""
SCENARIO_KINDS = ("convex", "concave") + RANDOM_KINDS[1:]
"""Values of ``Scenario.kind``: the random families plus "concave" (any other concave shape)."""

_GEOMETRY_TOL = 1e-9
"""Slack for containment and overlap tests [m]: touching is fine, overlap is not."""
_OVERLAP_AREA = 1e-12
"""Shared area above which two polygons count as overlapping [m^2]."""
_TOP_KEYS = ("name", "kind", "arena", "object", "robots", "obstacles", "goal", "goal_tolerance",
             "corridor")
_REQUIRED_TOP_KEYS = ("arena", "object", "robots", "goal")
_OBJECT_KEYS = ("vertices", "mass", "density", "friction")
_CIRCLE_KEYS = ("center", "radius")
_POLYGON_KEYS = ("vertices",)


@dataclasses.dataclass(frozen=True)
class CircleObstacle:
    """A static disc obstacle."""

    center: tuple[float, float]
    """Centre, world frame [m]."""
    radius: float
    """Radius [m]."""

    def to_dict(self) -> dict:
        """The obstacle in the schema's dict format."""
        return {"center": list(self.center), "radius": self.radius}

    def shape(self, quad_segs: int = 16) -> Polygon:
        """Shapely polygon approximating the disc (inscribed, ``quad_segs`` per quarter)."""
        return Point(self.center).buffer(self.radius, quad_segs=quad_segs)


@dataclasses.dataclass(frozen=True)
class PolygonObstacle:
    """A static simple-polygon obstacle (convex or concave)."""

    vertices: tuple[tuple[float, float], ...]
    """Corners, world frame [m], counter-clockwise after loading."""

    def to_dict(self) -> dict:
        """The obstacle in the schema's dict format."""
        return {"vertices": [list(v) for v in self.vertices]}

    def shape(self, quad_segs: int = 16) -> Polygon:
        """Shapely polygon of the obstacle (``quad_segs`` is unused; same call as a circle)."""
        return Polygon(self.vertices)


Obstacle = Union[CircleObstacle, PolygonObstacle]


@dataclasses.dataclass(frozen=True)
class Scenario:
    """A validated scenario. Immutable, hashable and picklable (tuples of floats only); build it
    with ``load_scenario`` or ``random_scenario``."""

    name: str
    """Label: the built-in's name, the file's ``name`` (else its stem), or "random"."""
    arena: tuple[float, float]
    """(width, height) [m]."""
    object_vertices: tuple[tuple[float, float], ...]
    """Object polygon, world frame [m], normalised to counter-clockwise order."""
    object_mass: float
    """Object mass [kg] (from ``mass``, or ``density`` times the polygon's area)."""
    object_friction: float
    """Object-ground Coulomb coefficient [-]."""
    robots: tuple[tuple[float, float, float], ...]
    """Three initial robot poses (x [m], y [m], theta [rad]); index 0 is the leader."""
    obstacles: tuple[Obstacle, ...]
    """Static discs and polygons (polygon corners counter-clockwise), world frame [m]."""
    goal: tuple[float, float]
    """Target of the object's centroid [m]."""
    goal_tolerance: float
    """Success radius [m]."""
    kind: str = "convex"
    """Object shape family, one of ``SCENARIO_KINDS``: the random generator's draw ("convex",
    "L", "T", "U", "notched"), or "convex"/"concave" from the geometry for a loaded scenario."""
    corridor: tuple[tuple[float, float], ...] = ()
    """The object centroid's obstacle-free route from start to goal [m] (2 or 3 points for a
    random scenario, the middle one the bend); empty when the scenario gives none."""

    @property
    def object_area(self) -> float:
        """Area of the object polygon [m^2]."""
        return geometry.signed_area(self.object_vertices)

    @property
    def object_centroid(self) -> tuple[float, float]:
        """Area centroid of the object at its start pose [m]."""
        return geometry.polygon_centroid(self.object_vertices)

    def to_dict(self) -> dict:
        """The scenario in the public schema (plain lists and floats); round-trips through
        ``load_scenario``. Mass is written as ``mass`` (never ``density``)."""
        data = {
            "name": self.name,
            "kind": self.kind,
            "arena": list(self.arena),
            "object": {
                "vertices": [list(v) for v in self.object_vertices],
                "mass": self.object_mass,
                "friction": self.object_friction,
            },
            "robots": [list(r) for r in self.robots],
            "obstacles": self.obstacle_dicts(),
            "goal": list(self.goal),
            "goal_tolerance": self.goal_tolerance,
        }
        if self.corridor:
            data["corridor"] = [list(p) for p in self.corridor]
        return data

    def obstacle_dicts(self) -> list[dict]:
        """Obstacles in the schema's dict format (the planner's input format)."""
        return [obstacle.to_dict() for obstacle in self.obstacles]


# --------------------------------------------------------------------------------------------
# Loading and validation


def load_scenario(spec, *, robot_radius: float) -> Scenario:
    """Load and validate a scenario.

    Args:
        spec: a built-in name (``"paper_convex"``, ``"paper_concave"``; not ``"random"``), a
            str or ``os.PathLike`` path to a YAML file, a dict in the schema above, or a
            ``Scenario`` (re-validated for this ``robot_radius``).
        robot_radius: R, the robots' body radius [m] (``PAPER_ROBOT.radius``), used for the
            overlap and containment checks.

    Raises:
        ValueError: naming the field (e.g. ``object.vertices``, ``robots[2]``,
            ``obstacles[1].radius``, ``goal``) and the problem; also for a missing or
            unparsable file and for ``"random"``.
    """
    _require_positive_radius(robot_radius)
    if isinstance(spec, Scenario):
        return _scenario_from_dict(spec.to_dict(), robot_radius, default_name=spec.name)
    if isinstance(spec, dict):
        return _scenario_from_dict(spec, robot_radius, default_name="custom")
    if isinstance(spec, str) and spec == "random":
        raise ValueError(
            "scenario 'random' is drawn, not loaded: call random_scenario(rng, robot_radius=...) "
            "or pass scenario='random' to the env and seed its reset()"
        )
    if isinstance(spec, str) and spec in BUILTIN_NAMES:
        resource = importlib.resources.files("envs.transport") / "scenarios" / f"{spec}.yaml"
        return _scenario_from_dict(_parse_yaml(resource.read_text(), f"built-in scenario {spec!r}"),
                                   robot_radius, default_name=spec)
    if isinstance(spec, (str, os.PathLike)):
        path = os.fspath(spec)
        if not os.path.isfile(path):
            raise ValueError(
                f"scenario {path!r} is neither a built-in name {BUILTIN_NAMES} nor an existing "
                "YAML file"
            )
        with open(path, encoding="utf-8") as handle:
            data = _parse_yaml(handle.read(), f"scenario file {path!r}")
        stem = os.path.splitext(os.path.basename(path))[0]
        return _scenario_from_dict(data, robot_radius, default_name=stem)
    raise ValueError(
        f"scenario must be a built-in name, a YAML path, a dict or a Scenario, got "
        f"{type(spec).__name__}"
    )


def _parse_yaml(text: str, where: str) -> Any:
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise ValueError(f"{where} is not valid YAML: {error}") from error


def _require_positive_radius(robot_radius: float) -> None:
    if not _is_number(robot_radius) or not math.isfinite(robot_radius) or robot_radius <= 0:
        raise ValueError(f"robot_radius must be a finite number > 0 [m], got {robot_radius!r}")


def _is_number(value: Any) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def _number(value: Any, field: str, *, minimum: Optional[float] = None,
            strict: bool = True) -> float:
    """``value`` as a finite float, optionally > ``minimum`` (``strict``) or >= it."""
    if not _is_number(value):
        raise ValueError(f"{field} must be a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{field} must be finite, got {value!r}")
    if minimum is not None and (value <= minimum if strict else value < minimum):
        raise ValueError(f"{field} must be {'>' if strict else '>='} {minimum:g}, got {value!r}")
    return value


def _vector(value: Any, field: str, length: int, what: str) -> tuple[float, ...]:
    if not isinstance(value, (list, tuple)) or len(value) != length:
        raise ValueError(f"{field} must be a list of {length} numbers ({what}), got {value!r}")
    return tuple(_number(v, f"{field}[{i}]") for i, v in enumerate(value))


def _polygon(value: Any, field: str) -> tuple[tuple[float, float], ...]:
    """A validated simple polygon, counter-clockwise."""
    if not isinstance(value, (list, tuple)):
        raise ValueError(f"{field} must be a list of [x, y] vertices, got {value!r}")
    points = [_vector(v, f"{field}[{i}]", 2, "x, y [m]") for i, v in enumerate(value)]
    problem = geometry.polygon_problem(points)
    if problem:
        raise ValueError(f"{field} {problem}")
    return geometry.as_counter_clockwise(points)


def _check_keys(data: Any, field: str, allowed: tuple[str, ...]) -> None:
    if not isinstance(data, dict):
        raise ValueError(f"{field} must be a mapping, got {data!r}")
    for key in data:
        if key not in allowed:
            raise ValueError(f"{field}: unknown key {key!r} (allowed: {', '.join(allowed)})")


def _inside_arena(bounds, arena: tuple[float, float]) -> bool:
    """Whether the box ``bounds`` = (minx, miny, maxx, maxy) [m] lies inside the arena."""
    minx, miny, maxx, maxy = bounds
    return (minx >= -_GEOMETRY_TOL and miny >= -_GEOMETRY_TOL
            and maxx <= arena[0] + _GEOMETRY_TOL and maxy <= arena[1] + _GEOMETRY_TOL)


def _overlaps(polygon: Polygon, obstacle: Obstacle, obstacle_shape) -> bool:
    """True when the (polygon) region and the obstacle share interior area."""
    if isinstance(obstacle, CircleObstacle):
        return polygon.distance(Point(obstacle.center)) < obstacle.radius - _GEOMETRY_TOL
    return polygon.intersection(obstacle_shape).area > _OVERLAP_AREA


def _obstacle_from_dict(data: Any, field: str) -> Obstacle:
    if not isinstance(data, dict):
        raise ValueError(f"{field} must be a mapping {{center, radius}} or {{vertices}}, got "
                         f"{data!r}")
    if "vertices" in data:
        _check_keys(data, field, _POLYGON_KEYS)
        return PolygonObstacle(_polygon(data["vertices"], f"{field}.vertices"))
    _check_keys(data, field, _CIRCLE_KEYS)
    for key in _CIRCLE_KEYS:
        if key not in data:
            raise ValueError(f"{field}: missing key {key!r} (a circle needs center and radius, "
                             "a polygon needs vertices)")
    center = _vector(data["center"], f"{field}.center", 2, "x, y [m]")
    radius = _number(data["radius"], f"{field}.radius", minimum=0.0)
    return CircleObstacle(center, radius)


def _scenario_from_dict(data: Any, robot_radius: float, *, default_name: str) -> Scenario:
    """Parse and validate ``data`` (the schema) into a Scenario."""
    if not isinstance(data, dict):
        raise ValueError(f"a scenario must be a mapping of the schema's keys, got {data!r}")
    _check_keys(data, "scenario", _TOP_KEYS)
    for key in _REQUIRED_TOP_KEYS:
        if key not in data:
            raise ValueError(f"{key}: missing required key")
    name = data.get("name", default_name)
    if not isinstance(name, str) or not name:
        raise ValueError(f"name must be a non-empty string, got {name!r}")
    arena = _vector(data["arena"], "arena", 2, "width, height [m]")
    for i, side in enumerate(arena):
        if side <= 0:
            raise ValueError(f"arena[{i}] must be > 0 [m], got {side!r}")

    vertices, mass, friction = _parse_object(data["object"], arena)
    object_shape = Polygon(vertices)
    kind = _parse_kind(data.get("kind"), vertices)
    obstacles = _parse_obstacles(data.get("obstacles"), arena, object_shape)
    obstacle_shapes = [o.shape() for o in obstacles]
    robots = _parse_robots(data["robots"], float(robot_radius), arena, object_shape, obstacles,
                           obstacle_shapes)
    centroid = geometry.polygon_centroid(vertices)
    goal = _parse_goal(data["goal"], arena, object_shape, centroid, obstacles, obstacle_shapes)
    goal_tolerance = _number(data.get("goal_tolerance", DEFAULT_GOAL_TOLERANCE),
                             "goal_tolerance", minimum=0.0)
    corridor = _corridor(data.get("corridor"), arena, centroid, goal)
    return Scenario(name=name, arena=arena, object_vertices=vertices, object_mass=mass,
                    object_friction=friction, robots=robots, obstacles=obstacles, goal=goal,
                    goal_tolerance=goal_tolerance, kind=kind, corridor=corridor)


def _arena_text(arena: tuple[float, float]) -> str:
    return f"the arena [0, {arena[0]:g}] x [0, {arena[1]:g}]"


def _parse_object(obj: Any, arena) -> tuple[tuple[tuple[float, float], ...], float, float]:
    """(CCW vertices, mass [kg], friction [-]) of the ``object`` entry."""
    _check_keys(obj, "object", _OBJECT_KEYS)
    if "vertices" not in obj:
        raise ValueError("object.vertices: missing required key")
    vertices = _polygon(obj["vertices"], "object.vertices")
    area = geometry.signed_area(vertices)
    if "mass" in obj and "density" in obj:
        raise ValueError("object: give at most one of 'mass' and 'density', not both")
    if "mass" in obj:
        mass = _number(obj["mass"], "object.mass", minimum=0.0)
    elif "density" in obj:
        mass = _number(obj["density"], "object.density", minimum=0.0) * area
    else:
        mass = DEFAULT_DENSITY * area
    friction = _number(obj.get("friction", DEFAULT_FRICTION), "object.friction", minimum=0.0,
                       strict=False)
    bounds = Polygon(vertices).bounds
    if not _inside_arena(bounds, arena):
        raise ValueError(f"object.vertices: the object (bounds {_fmt(bounds)}) extends outside "
                         f"{_arena_text(arena)}")
    return vertices, mass, friction


def _parse_kind(value: Any, vertices) -> str:
    """The ``kind`` entry, or "convex"/"concave" from the polygon when absent."""
    convex = geometry.is_convex(vertices)
    kind = value if value is not None else ("convex" if convex else "concave")
    if kind not in SCENARIO_KINDS:
        raise ValueError(f"kind must be one of {SCENARIO_KINDS}, got {kind!r}")
    if (kind == "convex") != convex:
        raise ValueError(f"kind {kind!r} contradicts object.vertices, which is "
                         f"{'convex' if convex else 'concave'}")
    return kind


def _parse_obstacles(value: Any, arena, object_shape: Polygon) -> tuple[Obstacle, ...]:
    """The ``obstacles`` list, each inside the arena and clear of the object."""
    if value is None:
        return ()
    if not isinstance(value, (list, tuple)):
        raise ValueError(f"obstacles must be a list, got {value!r}")
    obstacles = tuple(_obstacle_from_dict(o, f"obstacles[{i}]") for i, o in enumerate(value))
    for i, obstacle in enumerate(obstacles):
        shape = obstacle.shape()
        if isinstance(obstacle, CircleObstacle):
            (cx, cy), r = obstacle.center, obstacle.radius
            bounds = (cx - r, cy - r, cx + r, cy + r)
        else:
            bounds = shape.bounds
        if not _inside_arena(bounds, arena):
            raise ValueError(f"obstacles[{i}] (bounds {_fmt(bounds)}) extends outside "
                             f"{_arena_text(arena)}")
        if _overlaps(object_shape, obstacle, shape):
            raise ValueError(f"obstacles[{i}] intersects the object at its start pose")
    return obstacles


def _parse_robots(value: Any, R: float, arena, object_shape: Polygon, obstacles,
                  obstacle_shapes) -> tuple[tuple[float, float, float], ...]:
    """Exactly N_ROBOTS poses whose discs of radius R are inside the arena and overlap nothing."""
    if not isinstance(value, (list, tuple)) or len(value) != N_ROBOTS:
        count = len(value) if isinstance(value, (list, tuple)) else "not a list"
        raise ValueError(f"robots must be a list of exactly {N_ROBOTS} poses [x, y, theta], got "
                         f"{count}")
    robots = tuple(_vector(r, f"robots[{i}]", 3, "x [m], y [m], theta [rad]")
                   for i, r in enumerate(value))
    for i, (x, y, _) in enumerate(robots):
        if not _inside_arena((x - R, y - R, x + R, y + R), arena):
            raise ValueError(f"robots[{i}]: the disc of radius {R:g} m at ({x:g}, {y:g}) extends "
                             f"outside {_arena_text(arena)}")
        centre = Point(x, y)
        gap = object_shape.distance(centre)
        if gap < R - _GEOMETRY_TOL:
            raise ValueError(f"robots[{i}] overlaps the object: its centre is {gap:.4g} m from "
                             f"the object, less than robot_radius {R:g} m")
        for k, (obstacle, shape) in enumerate(zip(obstacles, obstacle_shapes)):
            if isinstance(obstacle, CircleObstacle):
                gap = math.dist((x, y), obstacle.center) - obstacle.radius
            else:
                gap = shape.distance(centre)
            if gap < R - _GEOMETRY_TOL:
                raise ValueError(f"robots[{i}] overlaps obstacles[{k}]: its centre is {gap:.4g} m "
                                 f"from it, less than robot_radius {R:g} m")
        for j in range(i):
            apart = math.dist((x, y), robots[j][:2])
            if apart < 2 * R - _GEOMETRY_TOL:
                raise ValueError(f"robots[{j}] and robots[{i}] overlap: centres {apart:.4g} m "
                                 f"apart, less than 2 * robot_radius = {2 * R:g} m")
    return robots


def _parse_goal(value: Any, arena, object_shape: Polygon, centroid, obstacles,
                obstacle_shapes) -> tuple[float, float]:
    """The goal point; the object translated there (same orientation) must lie inside the
    arena and clear of every obstacle."""
    goal = _vector(value, "goal", 2, "x, y [m]")
    if not (0 <= goal[0] <= arena[0] and 0 <= goal[1] <= arena[1]):
        raise ValueError(f"goal ({goal[0]:g}, {goal[1]:g}) is outside {_arena_text(arena)}")
    at_goal = shapely.affinity.translate(object_shape, goal[0] - centroid[0],
                                         goal[1] - centroid[1])
    where = f"goal: the object with its centroid at ({goal[0]:g}, {goal[1]:g})"
    if not _inside_arena(at_goal.bounds, arena):
        raise ValueError(f"{where} (bounds {_fmt(at_goal.bounds)}) extends outside "
                         f"{_arena_text(arena)}")
    for k, (obstacle, shape) in enumerate(zip(obstacles, obstacle_shapes)):
        if _overlaps(at_goal, obstacle, shape):
            raise ValueError(f"{where} intersects obstacles[{k}]")
    return goal


def _corridor(value: Any, arena, centroid, goal) -> tuple[tuple[float, float], ...]:
    if value is None:
        return ()
    if not isinstance(value, (list, tuple)) or len(value) < 2:
        raise ValueError(f"corridor must be a list of at least 2 [x, y] points, got {value!r}")
    points = tuple(_vector(p, f"corridor[{i}]", 2, "x, y [m]") for i, p in enumerate(value))
    for i, (x, y) in enumerate(points):
        if not (0 <= x <= arena[0] and 0 <= y <= arena[1]):
            raise ValueError(f"corridor[{i}] ({x:g}, {y:g}) is outside {_arena_text(arena)}")
    if math.dist(points[0], centroid) > 1e-6:
        raise ValueError(f"corridor[0] {points[0]} must be the object's centroid "
                         f"({centroid[0]:.6g}, {centroid[1]:.6g})")
    if math.dist(points[-1], goal) > 1e-6:
        raise ValueError(f"corridor[{len(points) - 1}] {points[-1]} must be the goal {goal}")
    return points


def _fmt(bounds) -> str:
    return "(" + ", ".join(f"{b:.4g}" for b in bounds) + ")"



# --------------------------------------------------------------------------------------------
# Random scenarios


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
    """Object shape families to draw from, uniformly (a subset of ``RANDOM_KINDS``)."""
    object_size: tuple[float, float] = (0.4, 1.0)
    """Range of the object's size across: twice its circumradius about the centroid [m]."""
    concave_min_size: float = 0.55
    """Smallest size across of a concave (L, T, U, notched) object [m]. Smaller ones have arms
    and notches narrower than a robot, and no formation of the paper's method (two followers
    and a leader, all touching the object from outside) fits them: with 0.15 m robots, 29 of
    the first 300 draws with the 0.4 m lower bound had none, all of them below 0.52 m."""
    convex_corners: tuple[int, int] = (3, 8)
    """Range (inclusive) of the corner count of a convex object [-]."""
    object_mass: tuple[float, float] = (2.0, 4.0)
    """Range of the object's mass [kg]."""
    object_friction: tuple[float, float] = (0.3, 0.5)
    """Range of the object-ground Coulomb coefficient [-]."""
    max_obstacles: int = 4
    """The obstacle count is drawn uniformly from 0..max_obstacles [-]."""
    circle_fraction: float = 0.5
    """Probability that an obstacle is a disc rather than a convex polygon [-]."""
    obstacle_size: tuple[float, float] = (0.3, 0.9)
    """Range of an obstacle's size across (disc diameter, polygon circum-diameter) [m]."""
    obstacle_corners: tuple[int, int] = (3, 6)
    """Range (inclusive) of the corner count of a polygon obstacle [-]."""
    margin: float = 0.15
    """Clearance added to every footprint and gap [m] (>= 0.15)."""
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
    """Success radius of the drawn scenarios [m]."""
    placement_tries: int = 50
    """Draws per obstacle, per robot and per corridor before the whole scenario is redrawn [-]."""
    max_tries: int = 100
    """Whole-scenario redraws before ``random_scenario`` gives up with RuntimeError [-]."""

    def __post_init__(self) -> None:
        def check_range(name: str, low_bound: float, integer: bool = False) -> None:
            low, high = getattr(self, name)
            if integer and not all(isinstance(v, int) for v in (low, high)):
                raise ValueError(f"RandomScenarioParams.{name} must hold integers, got {(low, high)}")
            if not (math.isfinite(low) and math.isfinite(high) and low_bound <= low <= high):
                raise ValueError(f"RandomScenarioParams.{name} must be a range {low_bound:g} <= "
                                 f"low <= high, got {(low, high)}")

        if len(self.arena) != 2 or not all(math.isfinite(a) and a > 0 for a in self.arena):
            raise ValueError(f"RandomScenarioParams.arena must be 2 positive numbers, got "
                             f"{self.arena}")
        if not self.kinds or any(k not in RANDOM_KINDS for k in self.kinds):
            raise ValueError(f"RandomScenarioParams.kinds must be a non-empty subset of "
                             f"{RANDOM_KINDS}, got {self.kinds}")
        check_range("object_size", 1e-3)
        if not (math.isfinite(self.concave_min_size) and 0 < self.concave_min_size <= self.object_size[1]):
            raise ValueError("RandomScenarioParams.concave_min_size must lie in (0, object_size[1]] [m], "
                             f"got {self.concave_min_size!r}")
        check_range("convex_corners", 3, integer=True)
        check_range("object_mass", 1e-6)
        check_range("object_friction", 0.0)
        check_range("obstacle_size", 1e-3)
        check_range("obstacle_corners", 3, integer=True)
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
        if not self.margin >= 0.15:
            raise ValueError(f"RandomScenarioParams.margin must be >= 0.15 m, got {self.margin!r}")
        if not 0 < self.min_goal_distance <= self.max_goal_distance:
            raise ValueError("RandomScenarioParams needs 0 < min_goal_distance <= "
                             f"max_goal_distance, got {self.min_goal_distance!r}, "
                             f"{self.max_goal_distance!r}")
        for name in ("min_segment", "goal_tolerance"):
            if not getattr(self, name) > 0:
                raise ValueError(f"RandomScenarioParams.{name} must be > 0, got "
                                 f"{getattr(self, name)!r}")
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
    raise ValueError(f"unknown object kind {kind!r}")


def _place(template: np.ndarray, rng: np.random.Generator, size: float) -> np.ndarray:
    """The template centred on its centroid, rotated at random and scaled so that its
    circumradius about the centroid is ``size / 2``."""
    local = template - np.asarray(geometry.polygon_centroid(template))
    local = local @ geometry.rotation(rng.uniform(-math.pi, math.pi)).T
    return local * (0.5 * size / geometry.circumradius(local, (0.0, 0.0)))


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
    ``params.max_tries`` times. The result passes the same validation as ``load_scenario``.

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
    _require_positive_radius(robot_radius)
    R = float(robot_radius)
    smallest_clearance = 0.5 * params.object_size[0] + 2 * R + 2 * params.margin
    if not _corridor_fits(params, smallest_clearance):
        raise ValueError(
            f"the arena {params.arena} cannot hold a corridor {smallest_clearance:.3g} m from the "
            f"walls (smallest object, robot_radius {R:g} m) with min_goal_distance "
            f"{params.min_goal_distance:g} m"
        )
    reason = ""
    for _ in range(params.max_tries):
        kind = params.kinds[int(rng.integers(len(params.kinds)))]
        if kind == "convex":
            corners = int(rng.integers(params.convex_corners[0], params.convex_corners[1] + 1))
            template = _convex_template(rng, corners)
        else:
            template = _concave_template(rng, kind)
        low = params.object_size[0] if kind == "convex" else max(params.object_size[0], params.concave_min_size)
        size = rng.uniform(low, params.object_size[1])
        local = _place(template, rng, size)
        footprint = 0.5 * size + 2 * R + params.margin  # rho
        clearance = footprint + params.margin
        try:
            points = _draw_corridor(rng, params, clearance)
            vertices = geometry.as_counter_clockwise(local + points[0])
            object_shape = Polygon(vertices)
            centroid = geometry.polygon_centroid(vertices)
            corridor = LineString(np.vstack([centroid, points[1:]]))
            obstacles = _draw_obstacles(rng, params, corridor, clearance, 2 * R + params.margin)
            obstacle_shapes = [o.shape() for o in obstacles]
            robots = _draw_robots(rng, params, R, object_shape,
                                  [Point(centroid), Point(points[-1])], obstacle_shapes, footprint)
            _check_reachable(params, R, object_shape, obstacle_shapes, robots)
        except _Rejected as rejection:
            reason = str(rejection)
            continue
        data = {
            "name": "random",
            "kind": kind,
            "arena": list(params.arena),
            "object": {"vertices": [list(v) for v in vertices],
                       "mass": float(rng.uniform(*params.object_mass)),
                       "friction": float(rng.uniform(*params.object_friction))},
            "robots": [list(r) for r in robots],
            "obstacles": [o.to_dict() for o in obstacles],
            "goal": [float(points[-1][0]), float(points[-1][1])],
            "goal_tolerance": params.goal_tolerance,
            "corridor": [list(centroid)] + [[float(x), float(y)] for x, y in points[1:]],
        }
        return _scenario_from_dict(data, R, default_name="random")
    raise RuntimeError(
        f"random_scenario found no valid scenario in {params.max_tries} draws (last rejection: "
        f"{reason}); the params are too crowded for robot_radius {R:g} m"
    )


BUILTIN_NAMES = ("paper_convex", "paper_concave", "random")
