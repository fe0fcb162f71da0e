"""Scenarios: the public schema, its validation and the built-in scenarios.

The random generator (``scenario="random"``) lives in ``envs.transport.generator``; it builds a
``Scenario`` from typed parts and validates it here, through ``load_scenario``.

Schema (YAML file, dict, or built-in name), units in metres and radians, origin at the arena's
lower-left corner, walls on the arena border. In a dict, any list may be a numpy array and any
number a numpy scalar; a YAML file is read with YAML 1.2 floats (``mass: 1e3`` is a number,
``envs.files.load_yaml``)::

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

- the object and every polygon obstacle are simple polygons: 3 to ``MAX_VERTICES`` (1000)
  vertices, at least 3 distinct, finite, no repeated consecutive vertex (closer than
  ``geometry.MIN_VERTEX_SEPARATION``, 1e-9 m), area >= ``geometry.MIN_POLYGON_AREA``
  (1e-6 m^2), no self-intersection;
- exactly ``N_ROBOTS`` robots; robot discs (radius ``robot_radius``) do not overlap each other
  (centres >= 2 R apart), the object, or any obstacle;
- the robot discs, the object, the obstacles and the goal lie inside the arena;
- the object does not intersect an obstacle, and neither does the goal pose: the object
  translated so that its centroid is at ``goal`` (same orientation) lies inside the arena and
  clear of every obstacle;
- types and ranges: numbers are real (not bool, not text) and finite; not both mass and
  density; each range keeps the physics finite and is what a robotics set-up could mean (the
  constants' docstrings say more):

  * ``arena``: 2 numbers in (0, ``MAX_ARENA_SIDE`` = 1000] m: a 1 km floor exceeds any lab or
    warehouse; the least size is what the robots, object and goal pose need to fit inside.
  * ``object.mass``: ``OBJECT_MASS_RANGE`` = [1e-3, 1e5] kg: 1 g to 100 t spans what three
    7.5 kg robots could push or fail to; Chipmunk's friction joint gives NaN from ~1e150 kg.
  * ``object.density``: > 0 kg/m^2 with density x area in ``OBJECT_MASS_RANGE``: the mass's
    limits (the error names ``object.density``).
  * ``object.friction``: ``OBJECT_FRICTION_RANGE`` = [0, 10]: 0 is an air table, real floors
    stay below about 1.5, so more is a slip (a percentage?) and mu m g stays finite.
  * vertices: 3 to ``MAX_VERTICES`` = 1000 per polygon: 1000 costs 0.12 s per reset, and the
    observation sees the outline at 16 points only.
  * object and obstacle extent: inside the arena (so at most its size), area >= 1e-6 m^2: a
    1 mm^2 object still simulates; a smaller area is numerically a line.
  * ``obstacles[i].radius``: > 0 m, the disc inside the arena: a static disc of any such size
    simulates.
  * ``goal_tolerance``: > 0 m and below the start distance from the object's centroid to the
    goal: otherwise the episode would be over before its first step.
  * ``robots[i]``: 3 numbers x, y [m] (the disc inside the arena), theta [rad] (any finite
    heading);
- ``kind``, when given, is one of ``SCENARIO_KINDS`` and agrees with the polygon ("convex"
  only for a convex object, any other kind only for a concave one); when absent it is
  "convex" or "concave" from the geometry. ``corridor``, when given, is a polyline of at least
  two points inside the arena, from the object's centroid to the goal.

A ``Scenario`` given to ``load_scenario`` gets the same checks field by field (its obstacles
must be ``CircleObstacle`` or ``PolygonObstacle``); an empty ``corridor`` means none.

Touching is allowed (a robot disc may touch a wall, an obstacle may touch the object); overlap
is not. Object and polygon-obstacle vertices are normalised to counter-clockwise order.

Built-in scenarios are ``envs/transport/scenarios/<name>.yaml`` (shipped as package data);
``"random"`` is drawn by ``envs.transport.generator.random_scenario`` from the env's reset seed
and cannot be loaded.
"""

from __future__ import annotations

import dataclasses
import importlib.resources
import math
import numbers
import os
from typing import Any, Optional, Union

import numpy as np
import shapely.affinity
import yaml
from shapely.geometry import Point, Polygon

from envs.files import load_yaml
from envs.transport import geometry

DEFAULT_FRICTION = 0.4
"""Object-ground Coulomb coefficient when the scenario gives none [-]."""
DEFAULT_DENSITY = 5.0
"""Object areal density when the scenario gives neither mass nor density [kg/m^2]."""
DEFAULT_GOAL_TOLERANCE = 0.1
"""Success radius around the goal when the scenario gives none [m]."""
N_ROBOTS = 3

OBJECT_MASS_RANGE = (1e-3, 1e5)
"""Accepted object mass [kg], given as ``mass`` or as ``density`` x area: 1 g (a paper cup) to
100 t spans every object three 7.5 kg robots could push or fail to push, while Chipmunk's
friction joint, which squares 1/m, gives NaN above about 1e150 kg (and loses its friction
below about 1e-150 kg)."""
OBJECT_FRICTION_RANGE = (0.0, 10.0)
"""Accepted object-ground Coulomb coefficient [-]: 0 (an air table) to 10; real floor pairings
lie below about 1.5 (rubber on concrete about 1), so more is a slip such as a percentage, and
the bound keeps the friction force mu m g finite."""
MAX_ARENA_SIDE = 1000.0
"""Largest arena width or height [m]: a 1 km floor exceeds any lab or warehouse, and keeps
float64 positions (resolution 1e-13 m there) far finer than the 1 mm contact slop. The least
size is implied: the robots, the object and the goal pose must fit inside."""
MAX_VERTICES = 1000
"""Most vertices of the object or of a polygon obstacle [-]: a 1000-vertex star object costs
0.12 s per reset (convex decomposition into 501 pieces, support radius) and 3x the step time
of a square, while the observation sees the outline at only 16 points, so finer outlines add
cost and no information."""

RANDOM_KINDS = ("convex", "L", "T", "U", "notched")
"""Object shape families drawn by ``envs.transport.generator.random_scenario`` by default (the
``random`` family)."""
WIDE_KINDS = ("bar", "cross", "star")
"""Further shape families the generator can draw (the ``random_wide`` family, issue 15): slender
bars (aspect 4-6, convex), plus-shaped crosses and five- or six-point stars (concave)."""
GENERATOR_KINDS = RANDOM_KINDS + WIDE_KINDS
"""Every shape family ``random_scenario`` can draw (``RandomScenarioParams.kinds``)."""
CONVEX_KINDS = ("convex", "bar")
"""The families whose outlines are convex."""
SCENARIO_KINDS = ("convex", "concave") + GENERATOR_KINDS[1:]
"""Values of ``Scenario.kind``: the generator's families plus "concave" (any other concave shape)."""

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
    with ``load_scenario`` (or ``generator.random_scenario``, which calls it)."""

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
    """Object shape family, one of ``SCENARIO_KINDS``: the random generator's draw
    (``GENERATOR_KINDS``: "convex", "L", "T", "U", "notched", "bar", "cross", "star"), or
    "convex"/"concave" from the geometry for a loaded scenario."""
    corridor: tuple[tuple[float, float], ...] = ()
    """The object centroid's obstacle-free route from start to goal [m] (2 or 3 points for a
    random scenario, the middle one the bend); empty when the scenario gives none."""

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
            ``Scenario`` (re-validated for this ``robot_radius``: how the generator, which
            builds one from typed parts, validates its draw).
        robot_radius: R, the robots' body radius [m] (``PAPER_ROBOT.radius``), used for the
            overlap and containment checks.

    Raises:
        ValueError: naming the field (e.g. ``object.vertices``, ``robots[2]``,
            ``obstacles[1].radius``, ``goal``) and the problem; also for a missing or
            unparsable file and for ``"random"``.
    """
    robot_radius = require_robot_radius(robot_radius)
    if isinstance(spec, Scenario):
        fields = {f.name: getattr(spec, f.name) for f in dataclasses.fields(spec)}
        return _validated(robot_radius, **dict(fields, corridor=spec.corridor or None))
    if isinstance(spec, dict):
        return _scenario_from_dict(spec, robot_radius, default_name="custom")
    if isinstance(spec, str) and spec in FAMILY_NAMES:
        raise ValueError(
            f"scenario {spec!r} is a family, drawn, not loaded: call envs.transport.families."
            f"draw_scenario({spec!r}, rng, robot_radius=...) or pass scenario={spec!r} to the env "
            "and seed its reset()"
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
        return load_yaml(text)
    except yaml.YAMLError as error:
        raise ValueError(f"{where} is not valid YAML: {error}") from error


def require_robot_radius(robot_radius: float) -> float:
    """``robot_radius`` [m] as a float; ValueError unless it is a finite number > 0."""
    if not _is_number(robot_radius) or not math.isfinite(robot_radius) or robot_radius <= 0:
        raise ValueError(f"robot_radius must be a finite number > 0 [m], got {robot_radius!r}")
    return float(robot_radius)


def _is_number(value: Any) -> bool:
    """A real number: Python's or numpy's (``np.float32(1.0)``, ``np.int64(2)``), not a bool."""
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def _is_sequence(value: Any) -> bool:
    """A list, a tuple or a numpy array of at least one dimension (what the schema's lists may
    be when a scenario dict is built in code)."""
    return isinstance(value, (list, tuple)) or (isinstance(value, np.ndarray) and value.ndim >= 1)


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


def _in_range(value: float, field: str, bounds: tuple[float, float], name: str, unit: str) -> float:
    """``value``, or ValueError naming ``field`` unless it lies in ``bounds`` (the constant
    ``name``, in ``unit``)."""
    low, high = bounds
    if not low <= value <= high:
        unit = f" {unit}" if unit else ""
        raise ValueError(f"{field} must lie in {name} [{low:g}, {high:g}]{unit}, got {value!r}")
    return value


def _vector(value: Any, field: str, length: int, what: str) -> tuple[float, ...]:
    if not _is_sequence(value) or len(value) != length:
        raise ValueError(f"{field} must be a list of {length} numbers ({what}), got {value!r}")
    return tuple(_number(v, f"{field}[{i}]") for i, v in enumerate(value))


def _polygon(value: Any, field: str) -> tuple[tuple[float, float], ...]:
    """A validated simple polygon, counter-clockwise."""
    if not _is_sequence(value):
        raise ValueError(f"{field} must be a list of [x, y] vertices, got {value!r}")
    if len(value) > MAX_VERTICES:
        raise ValueError(f"{field} has {len(value)} vertices, more than MAX_VERTICES = {MAX_VERTICES}")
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
    """The obstacle of a schema entry, its keys checked; its values are checked by
    ``_checked_obstacle``."""
    if not isinstance(data, dict):
        raise ValueError(f"{field} must be a mapping {{center, radius}} or {{vertices}}, got "
                         f"{data!r}")
    if "vertices" in data:
        _check_keys(data, field, _POLYGON_KEYS)
        return PolygonObstacle(data["vertices"])
    _check_keys(data, field, _CIRCLE_KEYS)
    for key in _CIRCLE_KEYS:
        if key not in data:
            raise ValueError(f"{field}: missing key {key!r} (a circle needs center and radius, "
                             "a polygon needs vertices)")
    return CircleObstacle(data["center"], data["radius"])


def _scenario_from_dict(data: Any, robot_radius: float, *, default_name: str) -> Scenario:
    """Parse ``data`` (the schema) into a Scenario: the keys and the dict-only entries (mass
    from ``density``, defaults) here, every value and relation in ``_validated``."""
    if not isinstance(data, dict):
        raise ValueError(f"a scenario must be a mapping of the schema's keys, got {data!r}")
    _check_keys(data, "scenario", _TOP_KEYS)
    for key in _REQUIRED_TOP_KEYS:
        if key not in data:
            raise ValueError(f"{key}: missing required key")
    obj = data["object"]
    _check_keys(obj, "object", _OBJECT_KEYS)
    if "vertices" not in obj:
        raise ValueError("object.vertices: missing required key")
    obstacles = data.get("obstacles")
    if obstacles is None:
        obstacles = ()
    elif not _is_sequence(obstacles):
        raise ValueError(f"obstacles must be a list, got {obstacles!r}")
    return _validated(
        robot_radius, name=data.get("name", default_name), arena=data["arena"],
        object_vertices=obj["vertices"], object_mass=_object_mass(obj),
        object_friction=obj.get("friction", DEFAULT_FRICTION), robots=data["robots"],
        obstacles=tuple(_obstacle_from_dict(o, f"obstacles[{i}]") for i, o in enumerate(obstacles)),
        goal=data["goal"], goal_tolerance=data.get("goal_tolerance", DEFAULT_GOAL_TOLERANCE),
        kind=data.get("kind"), corridor=data.get("corridor"),
    )


def _object_mass(obj: dict) -> Any:
    """The ``object`` entry's mass [kg]: ``mass`` as given (checked by ``_validated``), else
    ``density`` (or ``DEFAULT_DENSITY``) times the polygon's area."""
    if "mass" in obj and "density" in obj:
        raise ValueError("object: give at most one of 'mass' and 'density', not both")
    if "mass" in obj:
        return obj["mass"]
    area = geometry.signed_area(_polygon(obj["vertices"], "object.vertices"))
    if "density" in obj:
        density = _number(obj["density"], "object.density", minimum=0.0)
        mass = density * area
        low, high = OBJECT_MASS_RANGE
        if not low <= mass <= high:
            raise ValueError(f"object.density {density!r} kg/m^2 gives a mass of {mass:.6g} kg "
                             f"(x area {area:.6g} m^2), outside OBJECT_MASS_RANGE [{low:g}, {high:g}] kg")
        return mass
    return DEFAULT_DENSITY * area


def _validated(robot_radius: float, *, name: Any, arena: Any, object_vertices: Any,
               object_mass: Any, object_friction: Any, robots: Any, obstacles: Any, goal: Any,
               goal_tolerance: Any, kind: Any, corridor: Any) -> Scenario:
    """The Scenario of these fields (``Scenario``'s, any sequence types) after every check of
    the module docstring: floats and tuples, polygons counter-clockwise, ``kind`` None derived
    from the geometry, ``corridor`` None for none."""
    if not isinstance(name, str) or not name:
        raise ValueError(f"name must be a non-empty string, got {name!r}")
    arena = _vector(arena, "arena", 2, "width, height [m]")
    for i, side in enumerate(arena):
        if side <= 0:
            raise ValueError(f"arena[{i}] must be > 0 [m], got {side!r}")
        if side > MAX_ARENA_SIDE:
            raise ValueError(f"arena[{i}] must be at most MAX_ARENA_SIDE = {MAX_ARENA_SIDE:g} m, got {side!r}")
    vertices = _polygon(object_vertices, "object.vertices")
    mass = _in_range(_number(object_mass, "object.mass", minimum=0.0), "object.mass",
                     OBJECT_MASS_RANGE, "OBJECT_MASS_RANGE", "kg")
    friction = _in_range(_number(object_friction, "object.friction", minimum=0.0, strict=False),
                         "object.friction", OBJECT_FRICTION_RANGE, "OBJECT_FRICTION_RANGE", "")
    object_shape = Polygon(vertices)
    bounds = object_shape.bounds
    if not _inside_arena(bounds, arena):
        raise ValueError(f"object.vertices: the object (bounds {_fmt(bounds)}) extends outside "
                         f"{_arena_text(arena)}")
    kind = _parse_kind(kind, vertices)
    obstacles = _parse_obstacles(obstacles, arena, object_shape)
    obstacle_shapes = [o.shape() for o in obstacles]
    R = float(robot_radius)
    robots = _parse_robots(robots, R, arena, object_shape, obstacles, obstacle_shapes)
    centroid = geometry.polygon_centroid(vertices)
    goal = _parse_goal(goal, arena, object_shape, centroid, obstacles, obstacle_shapes)
    goal_tolerance = _number(goal_tolerance, "goal_tolerance", minimum=0.0)
    start_distance = math.dist(centroid, goal)
    if start_distance <= goal_tolerance:
        raise ValueError(f"goal ({goal[0]:g}, {goal[1]:g}) is within goal_tolerance {goal_tolerance:g} m "
                         f"of the object's start centroid ({centroid[0]:.6g}, {centroid[1]:.6g}), "
                         f"{start_distance:.4g} m away: the episode would be over before it starts")
    corridor = _corridor(corridor, arena, centroid, goal)
    return Scenario(name=name, arena=arena, object_vertices=vertices, object_mass=mass,
                    object_friction=friction, robots=robots, obstacles=obstacles, goal=goal,
                    goal_tolerance=goal_tolerance, kind=kind, corridor=corridor)


def _arena_text(arena: tuple[float, float]) -> str:
    return f"the arena [0, {arena[0]:g}] x [0, {arena[1]:g}]"


def _parse_kind(value: Any, vertices) -> str:
    """The ``kind`` entry, or "convex"/"concave" from the polygon when absent."""
    convex = geometry.is_convex(vertices)
    kind = value if value is not None else ("convex" if convex else "concave")
    if kind not in SCENARIO_KINDS:
        raise ValueError(f"kind must be one of {SCENARIO_KINDS}, got {kind!r}")
    if (kind in CONVEX_KINDS) != convex:
        raise ValueError(f"kind {kind!r} contradicts object.vertices, which is "
                         f"{'convex' if convex else 'concave'}")
    return kind


def _checked_obstacle(obstacle: Any, field: str) -> Obstacle:
    """``obstacle`` with its values checked: floats, a radius > 0, a simple CCW polygon."""
    if isinstance(obstacle, CircleObstacle):
        return CircleObstacle(_vector(obstacle.center, f"{field}.center", 2, "x, y [m]"),
                              _number(obstacle.radius, f"{field}.radius", minimum=0.0))
    if isinstance(obstacle, PolygonObstacle):
        return PolygonObstacle(_polygon(obstacle.vertices, f"{field}.vertices"))
    raise ValueError(f"{field} must be a CircleObstacle or a PolygonObstacle, got "
                     f"{type(obstacle).__name__}")


def _parse_obstacles(value: Any, arena, object_shape: Polygon) -> tuple[Obstacle, ...]:
    """The obstacles, each checked, inside the arena and clear of the object."""
    if not _is_sequence(value):
        raise ValueError(f"obstacles must be a list, got {value!r}")
    obstacles = tuple(_checked_obstacle(o, f"obstacles[{i}]") for i, o in enumerate(value))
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
    if not _is_sequence(value) or len(value) != N_ROBOTS:
        count = len(value) if _is_sequence(value) else "not a list"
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
    if not _is_sequence(value) or len(value) < 2:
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


FAMILY_NAMES = ("random", "push", "push_turn", "approach", "random_wide")
"""Built-in names that draw a new scenario on every reset (``envs.transport.families``)."""
BUILTIN_NAMES = ("paper_convex", "paper_concave", *FAMILY_NAMES)
