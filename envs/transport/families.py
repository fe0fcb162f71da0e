"""Scenario families: the built-in names that draw a new scenario on every reset (task tiers).

| family | robots start | obstacles | goal | tolerance | default max_cycles |
|---|---|---|---|---|---|
| ``push`` | on the expert's proper points, facing the transport direction u | none | 1-2 m along u | 0.1 m | 600 |
| ``push_turn`` | as ``push`` | none | 1-2 m, up to +-45 degrees off u | 0.1 m | 800 |
| ``approach`` | anywhere free | none | none: success is every robot within ``APPROACH_TOLERANCE`` of the object | 0.05 m | 1500 |
| ``random`` | anywhere free (``envs.transport.generator``) | 0-4 | 1.5-4 m, maybe round a bend | 0.1 m | 4000 |
| ``random_wide`` | as ``random``, with bars, crosses and stars among the objects | 0-5 | as ``random`` | 0.1 m | 4000 |

``push`` and ``push_turn`` isolate the transport: the approach is done, the robots stand where
the paper's planner puts them (a formation of ``envs.transport.formation``, Sec. 2a-2c, drawn
uniformly among the object's feasible ones) and face u, as the rigid-body transport starts
them; only pushing remains. ``approach`` is the other half: the ``random`` generator without
obstacles, where an episode succeeds once the three robots have gathered at the object (every
robot's disc within ``APPROACH_TOLERANCE`` of it, as the expert's robots stand on their proper
points) and the progress reward pays for the mean robot-object gap closing (see
``envs.transport.env.RewardWeights``); the drawn goal is still observed but plays no part.
``random`` is the full task; ``random_wide`` (issue 15) widens it to every shape family of the
generator (``GENERATOR_KINDS``: slender bars, crosses and stars as well, each kind equally
likely) and one more obstacle, so that the expert is tested off the generator it was developed
on. Each family has its own parameters
(``PushScenarioParams``, ``RandomScenarioParams``), given as the env's ``generator=`` argument.

``draw_scenario(name, rng, robot_radius, params)`` is the one entry point the env calls; every
draw comes from ``rng`` alone.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from . import geometry
from .formation import PAPER_FORMATION, FormationParams, disc_clearances, formation_candidates
from .generator import DEFAULT_RANDOM_PARAMS, RandomScenarioParams, draw_object, random_scenario
from .scenario import FAMILY_NAMES, GENERATOR_KINDS, Scenario, load_scenario, require_robot_radius


@dataclasses.dataclass(frozen=True)
class PushScenarioParams:
    """What a ``push`` or ``push_turn`` draw holds (see the module docstring)."""

    objects: RandomScenarioParams = DEFAULT_RANDOM_PARAMS
    """The object's distribution and the arena: ``arena``, ``kinds``, ``object_size``,
    ``concave_min_size``, ``convex_corners``, ``object_mass`` and ``object_friction`` of the
    random generator's params (its obstacle and corridor fields are not used)."""
    goal_distance: tuple[float, float] = (1.0, 2.0)
    """Range of the straight start-to-goal distance of the centroid [m]."""
    turn: tuple[float, float] = (0.0, 0.0)
    """Range of the goal direction's angle off u [rad], drawn uniformly in [low, high] and given
    a random sense: (0, 0) for ``push``, (0, pi/4) for ``push_turn``."""
    goal_tolerance: float = 0.1
    """Success radius [m]."""
    margin: float = 0.15
    """Clearance [m] of the formation's footprint (object circumradius + 2 R) from the walls,
    at the start and at the goal."""
    formation: FormationParams = PAPER_FORMATION
    """The proper points' parameters (those the expert uses by default)."""
    max_tries: int = 100
    """Redraws before ``push_scenario`` gives up with RuntimeError [-]."""

    def __post_init__(self) -> None:
        if not isinstance(self.objects, RandomScenarioParams):
            raise TypeError(f"PushScenarioParams.objects must be a RandomScenarioParams, got "
                            f"{type(self.objects).__name__}")
        low, high = self.goal_distance
        if not (math.isfinite(low) and math.isfinite(high) and 0 < low <= high):
            raise ValueError(f"PushScenarioParams.goal_distance must be a range 0 < low <= high [m], "
                             f"got {self.goal_distance}")
        low, high = self.turn
        if not (0.0 <= low <= high <= math.pi / 2):
            raise ValueError(f"PushScenarioParams.turn must be a range 0 <= low <= high <= pi/2 [rad], "
                             f"got {self.turn}")
        if not (math.isfinite(self.goal_tolerance) and 0 < self.goal_tolerance < self.goal_distance[0]):
            raise ValueError(f"PushScenarioParams.goal_tolerance must lie in (0, goal_distance[0]) [m], "
                             f"got {self.goal_tolerance!r}")
        if not (math.isfinite(self.margin) and self.margin >= 0):
            raise ValueError(f"PushScenarioParams.margin must be finite and >= 0 [m], got {self.margin!r}")
        if not isinstance(self.formation, FormationParams):
            raise TypeError(f"PushScenarioParams.formation must be a FormationParams, got "
                            f"{type(self.formation).__name__}")
        if not (isinstance(self.max_tries, int) and self.max_tries >= 1):
            raise ValueError(f"PushScenarioParams.max_tries must be an integer >= 1, got {self.max_tries!r}")


APPROACH_TOLERANCE = 0.05
"""An ``approach`` episode succeeds when every robot's disc is at most this far from the
object [m]: the expert's followers touch it and its leader stands ``FormationParams.delta``
(0.02 m) off it."""
APPROACH_PARAMS = RandomScenarioParams(max_obstacles=0)
"""The ``approach`` family: the ``random`` generator without obstacles."""
PUSH_PARAMS = PushScenarioParams()
"""The ``push`` family: the goal straight ahead, 1-2 m."""
PUSH_TURN_PARAMS = PushScenarioParams(turn=(0.0, math.pi / 4))
"""The ``push_turn`` family: the goal up to 45 degrees off the transport direction."""

WIDE_PARAMS = RandomScenarioParams(kinds=GENERATOR_KINDS, max_obstacles=5)
"""The ``random_wide`` family (issue 15): the full task with every shape family of the generator
(bars of aspect 4-6, crosses and stars besides ``random``'s convex, L, T, U and notched objects,
each kind equally likely) and up to 5 obstacles instead of 4."""
DEFAULT_PARAMS = {"random": DEFAULT_RANDOM_PARAMS, "push": PUSH_PARAMS, "push_turn": PUSH_TURN_PARAMS,
                  "approach": APPROACH_PARAMS, "random_wide": WIDE_PARAMS}
"""Each family's default ``generator`` params."""
PARAMS_TYPES = {name: type(params) for name, params in DEFAULT_PARAMS.items()}
"""The params type each family takes."""
DEFAULT_MAX_CYCLES = {"random": 4000, "push": 600, "push_turn": 800, "approach": 1500, "random_wide": 4000}
"""Each family's episode length when the env is given no ``max_cycles`` [steps of 0.1 s]. A
push covers its 1-2 m in 25 s at the paper's 0.08 m/s; 600 steps (60 s) leave room for a
slow start and the final approach to the tolerance, 800 for the turn as well. An approach
crosses up to 6 m of arena and circles the object: 150 s."""
GATHER_FAMILIES = ("approach",)
"""Families whose episodes succeed when the robots gather at the object (not when the object
reaches its goal)."""
if set(DEFAULT_PARAMS) != set(FAMILY_NAMES):
    raise RuntimeError("envs.transport.families must define every family of scenario.FAMILY_NAMES")


def feasible_formations(local: np.ndarray, robot_radius: float, params: FormationParams = PAPER_FORMATION) -> list:
    """The object's formations (``formation_candidates``) whose robot discs clear the object
    and keep ``params.k_min`` from each other: those a push can start from, before any walls
    or obstacles (``local``: the object's corners (n, 2) [m])."""
    found = []
    for f in formation_candidates(local, robot_radius, k=params.k, delta=params.delta, min_push=params.min_push,
                                  k_min=params.k_min):
        obj, pair = disc_clearances(f, local, robot_radius)  # the planner's test (ranked_formations), 1e-9 m slack
        if obj >= -1e-9 and pair >= params.k_min - 1e-9:
            found.append(f)
    return found


def push_scenario(rng: np.random.Generator, *, robot_radius: float, params: PushScenarioParams = PUSH_PARAMS,
                  name: str = "push") -> Scenario:
    """Draw a ``push`` / ``push_turn`` scenario from ``rng``: an object (``draw_object``), one
    of its feasible formations (uniformly), the goal direction (u turned by an angle drawn from
    ``params.turn``, either sense) and distance (``params.goal_distance``), and the start
    centroid (uniform where the footprint disc, circumradius + 2 R + margin, fits inside the
    walls at the start and at the goal). The robots stand on the formation's proper points
    (leader first), all facing u. Validated by ``load_scenario``.

    Raises:
        ValueError: a bad ``robot_radius``.
        RuntimeError: ``params.max_tries`` draws found no object with a formation, or no place.
    """
    R = require_robot_radius(robot_radius)
    arena = np.array(params.objects.arena, dtype=float)
    reason = ""
    for _ in range(params.max_tries):
        kind, local, size = draw_object(rng, params.objects)
        formations = feasible_formations(local, R, params.formation)
        if not formations:
            reason = f"a {kind} object {size:.2f} m across has no formation"
            continue
        f = formations[int(rng.integers(len(formations)))]
        turn = float(rng.uniform(*params.turn)) * float(rng.choice((-1.0, 1.0)))
        distance = float(rng.uniform(*params.goal_distance))
        direction = geometry.rotation(turn) @ f.direction
        footprint = max(float(np.max(np.hypot(*f.points.T))) + R, 0.5 * size + 2 * R) + params.margin
        low, high = np.full(2, footprint), arena - footprint
        if np.any(high < low):
            reason = f"the arena {tuple(arena)} cannot hold a footprint of radius {footprint:.2f} m"
            continue
        for _ in range(50):
            start = rng.uniform(low, high)
            goal = start + distance * direction
            if np.all(goal >= low) and np.all(goal <= high):
                break
        else:
            reason = "no start fits the goal distance inside the arena"
            continue
        vertices = geometry.as_counter_clockwise(local + start)
        centroid = geometry.polygon_centroid(vertices)
        heading = math.atan2(f.direction[1], f.direction[0])
        robots = tuple((float(x), float(y), heading) for x, y in f.points + start)
        drawn = Scenario(
            name=name, arena=tuple(float(a) for a in arena), object_vertices=vertices,
            object_mass=float(rng.uniform(*params.objects.object_mass)),
            object_friction=float(rng.uniform(*params.objects.object_friction)),
            robots=robots, obstacles=(), goal=(float(goal[0]), float(goal[1])), goal_tolerance=params.goal_tolerance,
            kind=kind, corridor=(tuple(centroid), (float(goal[0]), float(goal[1]))),
        )
        return load_scenario(drawn, robot_radius=R)
    raise RuntimeError(f"{name}: no scenario in {params.max_tries} draws (last: {reason})")


def draw_scenario(name: str, rng: np.random.Generator, *, robot_radius: float, params=None) -> Scenario:
    """A new scenario of family ``name`` (``FAMILY_NAMES``) from ``rng``, with ``params`` (the
    family's ``PARAMS_TYPES`` entry; None: ``DEFAULT_PARAMS[name]``)."""
    if name not in DEFAULT_PARAMS:
        raise ValueError(f"unknown scenario family {name!r}; families are {FAMILY_NAMES}")
    params = DEFAULT_PARAMS[name] if params is None else params
    if not isinstance(params, PARAMS_TYPES[name]):
        raise TypeError(f"family {name!r} takes {PARAMS_TYPES[name].__name__} params, got {type(params).__name__}")
    if PARAMS_TYPES[name] is RandomScenarioParams:  # random, approach, random_wide
        drawn = random_scenario(rng, robot_radius=robot_radius, params=params)
        return drawn if name == "random" else dataclasses.replace(drawn, name=name)
    return push_scenario(rng, robot_radius=robot_radius, params=params, name=name)
