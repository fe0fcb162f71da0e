"""Scenarios: the public schema, validation, the built-in scenarios and the random generator.

INTERFACE STUB written by the lead so that the world/env and the planner can be built in
parallel. The scenario helper owns this file and replaces the bodies; the dataclasses and the
function signatures below are the contract and must keep their names and meaning.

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
"""

from __future__ import annotations

import dataclasses
from typing import Union

import numpy as np

DEFAULT_FRICTION = 0.4
"""Object-ground Coulomb coefficient when the scenario gives none [-]."""
DEFAULT_DENSITY = 5.0
"""Object areal density when the scenario gives neither mass nor density [kg/m^2]."""
DEFAULT_GOAL_TOLERANCE = 0.1
"""Success radius around the goal when the scenario gives none [m]."""
N_ROBOTS = 3


@dataclasses.dataclass(frozen=True)
class CircleObstacle:
    """A static disc obstacle."""

    center: tuple[float, float]
    """Centre, world frame [m]."""
    radius: float
    """Radius [m]."""


@dataclasses.dataclass(frozen=True)
class PolygonObstacle:
    """A static simple-polygon obstacle (convex or concave)."""

    vertices: tuple[tuple[float, float], ...]
    """Corners, world frame [m], counter-clockwise after loading."""


Obstacle = Union[CircleObstacle, PolygonObstacle]


@dataclasses.dataclass(frozen=True)
class Scenario:
    """A validated scenario. Immutable; build it with ``load_scenario`` or ``random_scenario``."""

    name: str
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
    goal: tuple[float, float]
    """Target of the object's centroid [m]."""
    goal_tolerance: float
    """Success radius [m]."""

    def to_dict(self) -> dict:
        """The scenario in the public schema (plain lists and floats); round-trips through
        ``load_scenario``."""
        raise NotImplementedError

    def obstacle_dicts(self) -> list[dict]:
        """Obstacles in the schema's dict format (the planner's input format)."""
        raise NotImplementedError


def load_scenario(spec, *, robot_radius: float) -> Scenario:
    """Load and validate a scenario from a built-in name (not ``"random"``), a YAML path, or a
    dict. Raises ValueError naming the field and the problem."""
    raise NotImplementedError


def random_scenario(rng: np.random.Generator, *, robot_radius: float) -> Scenario:
    """Draw a solvable-by-construction random scenario from ``rng`` (the env's np_random)."""
    raise NotImplementedError


BUILTIN_NAMES = ("paper_convex", "paper_concave", "random")
