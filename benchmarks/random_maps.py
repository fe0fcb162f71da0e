"""Seeded random maps for measuring the planners (tests and ``bench_planning``).

A map is a 6 m x 6 m arena (by default) with random discs and random convex polygons (the
scenario's typed ``CircleObstacle`` / ``PolygonObstacle``), and a
start and a goal at least ``min_separation`` apart in free space. ``min_gap`` rejects maps in
which two inflated obstacles (or an inflated obstacle and the shrunk wall) leave a gap narrower
than ``min_gap`` but wider than zero: an exact planner threads such slivers, a grid planner at
resolution h cannot when the gap is under about 2 h; the benchmark reports both kinds of map.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import shapely

from controllers.planning.geometry import FreeSpace, inflate, obstacle_shape
from envs.transport.geometry import as_counter_clockwise
from envs.transport.scenario import CircleObstacle, Obstacle, PolygonObstacle


@dataclasses.dataclass(frozen=True)
class RandomMapParams:
    """How random maps are drawn."""

    arena: tuple[float, float] = (6.0, 6.0)
    """Arena (width, height) [m]."""
    n_obstacles: int = 10
    """Obstacles per map [-]; about half discs, half convex polygons."""
    radius_range: tuple[float, float] = (0.15, 0.6)
    """Disc radius and polygon vertex-radius range [m]."""
    clearance: float = 0.2
    """Clearance the planner keeps [m] (used for the gap test and the start/goal draw)."""
    min_gap: float = 0.2
    """Narrowest open gap allowed between inflated obstacles/walls [m]; 0 disables the test.
    0.2 m = 4 cells of 0.05 m: a gap that a conservative grid at that resolution always passes."""
    min_separation: float = 3.0
    """Least start-goal distance [m]."""

    def __post_init__(self) -> None:
        if len(self.arena) != 2 or min(self.arena) <= 0:
            raise ValueError(f"arena must be two positive numbers [m], got {self.arena!r}")
        if self.n_obstacles < 0:
            raise ValueError(f"n_obstacles must be >= 0, got {self.n_obstacles}")
        lo, hi = self.radius_range
        if not (0 < lo <= hi):
            raise ValueError(f"radius_range must satisfy 0 < lo <= hi, got {self.radius_range!r}")
        if self.clearance < 0 or self.min_gap < 0 or self.min_separation < 0:
            raise ValueError("clearance, min_gap and min_separation must be >= 0")


BENCH_MAPS = RandomMapParams()
"""The benchmark's maps: 10 obstacles in 6 m x 6 m, 0.2 m clearance, open gaps >= 0.2 m."""


def _gap_ok(candidate: shapely.Geometry, others: list[shapely.Geometry], box: shapely.Geometry, min_gap: float) -> bool:
    if min_gap <= 0:
        return True
    for other in [*others, box.exterior]:
        d = candidate.distance(other)
        if 0 < d < min_gap:
            return False
    return True


def random_map(rng: np.random.Generator, params: RandomMapParams = BENCH_MAPS) -> tuple[list[Obstacle], np.ndarray, np.ndarray]:
    """``(obstacles, start, goal)``: typed obstacles (polygons counter-clockwise) and two points [m].

    Every draw comes from ``rng``. Retries obstacles that would leave a sliver gap and start/goal
    pairs that are not in free space or too close together.
    """
    width, height = params.arena
    c = params.clearance
    box = shapely.box(c, c, width - c, height - c)
    lo, hi = params.radius_range
    obstacles: list[Obstacle] = []
    inflated: list[shapely.Geometry] = []
    attempts = 0
    while len(obstacles) < params.n_obstacles:
        attempts += 1
        if attempts > 1000 * max(params.n_obstacles, 1):
            raise ValueError(f"could not place {params.n_obstacles} obstacles with these parameters")
        centre = rng.uniform((0.3, 0.3), (width - 0.3, height - 0.3))
        if rng.random() < 0.5:
            ob: Obstacle = CircleObstacle((float(centre[0]), float(centre[1])), float(rng.uniform(lo, hi)))
        else:
            k = int(rng.integers(3, 7))
            ang = rng.uniform(0.0, 2.0 * math.pi, k)
            rad = rng.uniform(lo, hi, k)
            hull = shapely.MultiPoint(centre + np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])).convex_hull
            if not isinstance(hull, shapely.Polygon) or hull.area < 0.01:
                continue
            ob = PolygonObstacle(as_counter_clockwise(np.asarray(hull.exterior.coords)[:-1]))
        poly = inflate(obstacle_shape(ob), c).polygon
        if not _gap_ok(poly, inflated, box, params.min_gap):
            continue
        obstacles.append(ob)
        inflated.append(poly)
    space = FreeSpace([(ob, c) for ob in obstacles], params.arena, c, 0.5)
    parts = list(getattr(space.free, "geoms", [space.free]))
    for _ in range(10000):
        start = rng.uniform((c, c), (width - c, height - c))
        goal = rng.uniform((c, c), (width - c, height - c))
        if np.hypot(*(goal - start)) >= params.min_separation and space.point_clear(start) and space.point_clear(goal):
            if not any(shapely.intersects_xy(part, *start) and shapely.intersects_xy(part, *goal) for part in parts):
                continue  # different connected components of the free space
            return obstacles, start, goal
    raise ValueError("could not draw a start and a goal in free space")
