"""Inflated geometry and the conservative occupancy grid that the planners search.

Conventions (docs/method.md#paths-and-approach and #transport): the arena is ``[0, W] x [0, H]`` metres with walls on its
border; an obstacle is one of the scenario's typed obstacles (``CircleObstacle``,
``PolygonObstacle`` from ``envs.transport.scenario``, plain data) or a shapely geometry. "Inflating by a clearance c" means taking
the Minkowski sum with a disc of radius c; every inflated polygon built here CONTAINS the true
offset (its chords lie outside it), so a segment clear of the inflated polygon keeps at least c
from the obstacle. The walls are inflated exactly (the free box shrinks by c).

The grid is conservative: a cell is blocked when its closed square touches the inflated geometry
(or leaves the shrunk arena), so a segment that crosses only free cells is clear of the exact
geometry. ``FreeSpace.grid_line_of_sight`` walks such a segment without allocating, jumping over
open space with a Chebyshev clearance map; ``FreeSpace.segment_clear`` is the exact test on the
geometry.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from collections.abc import Iterable, Sequence
from typing import Union

import numpy as np
import shapely

from envs.transport.scenario import CircleObstacle, PolygonObstacle

QUAD_SEGS = 8
"""Segments per quarter circle of every inflated arc (a circle becomes a 32-gon)."""

MAX_JUMP_CELLS = 32
"""Cap of the Chebyshev clearance map [cells]: the longest jump of the line-of-sight walk."""

_EPS = 1e-9


def _cover_factor(quad_segs: int) -> float:
    """Radius factor so that a polygonal arc of ``quad_segs`` chords per quarter circle has its
    chords outside the true arc: the chord midpoints of a circle of radius rho*f sit at rho."""
    return 1.0 / math.cos(math.pi / (4 * quad_segs))


PlannerObstacle = Union[CircleObstacle, PolygonObstacle, shapely.Geometry]
"""What the planners accept as an obstacle: the scenario's typed obstacles, or a shapely geometry."""


def obstacle_shape(obstacle: PlannerObstacle) -> CircleObstacle | shapely.Geometry:
    """The planner's form of one obstacle: a :class:`CircleObstacle` as it is (inflated and
    measured as an exact circle), a :class:`PolygonObstacle` as its ``shapely.Polygon``, a
    shapely geometry as it is. Raises ``ValueError`` on anything else, on a circle whose centre
    is not 2 finite numbers or whose radius is not > 0 [m], and on a polygon that is not simple
    with positive area.
    """
    if isinstance(obstacle, CircleObstacle):
        center = np.asarray(obstacle.center, dtype=float)
        if center.shape != (2,) or not np.all(np.isfinite(center)):
            raise ValueError(f"obstacle center must be 2 finite numbers, got {obstacle.center!r}")
        if not (isinstance(obstacle.radius, numbers.Real) and not isinstance(obstacle.radius, bool)
                and math.isfinite(obstacle.radius) and obstacle.radius > 0):
            raise ValueError(f"obstacle radius must be a finite positive number, got {obstacle.radius!r}")
        return obstacle
    if isinstance(obstacle, PolygonObstacle):
        vertices = np.asarray(obstacle.vertices, dtype=float)
        if vertices.ndim != 2 or vertices.shape[1] != 2 or len(vertices) < 3 or not np.all(np.isfinite(vertices)):
            raise ValueError(f"obstacle vertices must be >= 3 finite (x, y) pairs, got {obstacle.vertices!r}")
        polygon = shapely.Polygon(vertices)
        if not polygon.is_valid or polygon.area <= 0:
            raise ValueError(f"obstacle polygon is not a simple polygon with positive area: {vertices.tolist()}")
        return polygon
    if isinstance(obstacle, shapely.Geometry):
        if obstacle.is_empty:
            raise ValueError("obstacle geometry is empty")
        return obstacle
    raise ValueError("obstacle must be a CircleObstacle, a PolygonObstacle or a shapely geometry, "
                     f"got {type(obstacle).__name__}")


def obstacle_distance(obstacle: CircleObstacle | shapely.Geometry, points: np.ndarray) -> np.ndarray:
    """Exact distance [m] from each of ``points`` (M, 2) to the obstacle (an
    :func:`obstacle_shape`; 0 inside it)."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    if isinstance(obstacle, CircleObstacle):
        cx, cy = obstacle.center
        return np.maximum(np.hypot(points[:, 0] - cx, points[:, 1] - cy) - obstacle.radius, 0.0)
    return shapely.distance(obstacle, shapely.points(points))


def regular_polygon(cx: float, cy: float, circumradius: float, n: int) -> shapely.Polygon:
    """Regular n-gon with vertices at ``circumradius`` from ``(cx, cy)``, first vertex at angle 0."""
    angles = np.arange(n) * (2.0 * math.pi / n)
    return shapely.Polygon(np.column_stack([cx + circumradius * np.cos(angles), cy + circumradius * np.sin(angles)]))


@dataclasses.dataclass(frozen=True)
class InflatedObstacle:
    """An obstacle inflated conservatively by a clearance."""

    polygon: shapely.Geometry
    """The inflated polygon [m]; it contains the true offset of the obstacle by the clearance."""
    disc: tuple[float, float, float] | None
    """``(cx, cy, r)`` [m] of a disc that contains ``polygon`` when the obstacle is a circle
    (used for fast rasterisation), else ``None``."""


def inflate(obstacle: CircleObstacle | shapely.Geometry, clearance: float, quad_segs: int = QUAD_SEGS) -> InflatedObstacle:
    """Conservative offset of ``obstacle`` (an :func:`obstacle_shape`) by ``clearance`` [m]
    (Minkowski sum with a disc).

    A :class:`CircleObstacle` becomes the regular ``4*quad_segs``-gon circumscribed about the offset
    circle; other geometries are buffered with round joins at ``clearance / cos(pi / (4 quad_segs))``
    so that every chord of every arc lies outside the true offset. ``clearance == 0`` returns a
    polygon geometry unchanged.
    """
    if not (math.isfinite(clearance) and clearance >= 0):
        raise ValueError(f"clearance must be a finite number >= 0, got {clearance!r}")
    if isinstance(obstacle, CircleObstacle):
        cx, cy = obstacle.center
        circum = (obstacle.radius + clearance) * _cover_factor(quad_segs)
        return InflatedObstacle(regular_polygon(cx, cy, circum, 4 * quad_segs), (cx, cy, circum))
    if clearance == 0:
        return InflatedObstacle(obstacle, None)
    grown = obstacle.buffer(clearance * _cover_factor(quad_segs), quad_segs=quad_segs)
    # GEOS simplifies the offset curve slightly; measure and grow again by what is missing.
    short = clearance - _boundary_distance(obstacle, grown)
    if short > 0:
        grown = obstacle.buffer(clearance * _cover_factor(quad_segs) + 2.0 * short + 1e-9, quad_segs=quad_segs)
        if _boundary_distance(obstacle, grown) < clearance:
            raise ValueError("could not build a conservative offset of this obstacle")  # not seen in practice
    return InflatedObstacle(grown, None)


def _boundary_distance(obstacle: shapely.Geometry, grown: shapely.Geometry) -> float:
    """Least distance [m] from ``obstacle`` to the boundary of its offset ``grown``."""
    return float(shapely.distance(obstacle, grown.boundary))


def _validate_arena(arena: Sequence[float]) -> tuple[float, float]:
    try:
        width, height = (float(v) for v in arena)
    except (TypeError, ValueError):
        raise ValueError(f"arena must be (width, height) in metres, got {arena!r}") from None
    if not (math.isfinite(width) and math.isfinite(height) and width > 0 and height > 0):
        raise ValueError(f"arena must be two finite positive numbers, got {arena!r}")
    return width, height


class NoPathError(ValueError):
    """No collision-free path exists between the given start and goal."""


class FreeSpace:
    """The arena shrunk by a wall clearance, minus conservatively inflated obstacles.

    Holds the exact geometry (``free``, prepared) and the conservative grid: cell ``(ix, iy)``
    covers ``[ix h, (ix+1) h] x [iy h, (iy+1) h]`` [m] and is blocked when its closed square
    touches the inflated geometry or leaves the shrunk arena. Grid arrays are padded by one
    blocked cell on each side; the padded index of cell ``(ix, iy)`` is ``(iy+1)*(nx+2)+ix+1``.
    Built once per planning query; never mutated afterwards.

    Args:
        items: ``(obstacle, clearance [m])`` pairs; an obstacle as accepted by :func:`obstacle_shape`.
        arena: ``(width, height)`` [m].
        wall_clearance: distance kept from the walls [m].
        resolution: grid cell side h [m].
    """

    def __init__(self, items: Iterable[tuple[PlannerObstacle, float]], arena: Sequence[float], wall_clearance: float,
                 resolution: float, quad_segs: int = QUAD_SEGS) -> None:
        width, height = _validate_arena(arena)
        if not (math.isfinite(resolution) and resolution > 0):
            raise ValueError(f"resolution must be a finite positive number [m], got {resolution!r}")
        if not (math.isfinite(wall_clearance) and wall_clearance >= 0):
            raise ValueError(f"wall clearance must be a finite number >= 0, got {wall_clearance!r}")
        if 2 * wall_clearance >= min(width, height):
            raise ValueError(f"clearance {wall_clearance} m leaves no room in a {width} x {height} m arena")
        self.arena = (width, height)
        self.resolution = h = float(resolution)
        self.wall_clearance = float(wall_clearance)
        self.inflated = [inflate(obstacle_shape(ob), float(c), quad_segs) for ob, c in items]
        box = shapely.box(wall_clearance, wall_clearance, width - wall_clearance, height - wall_clearance)
        self.obstacle_union = shapely.union_all([o.polygon for o in self.inflated]) if self.inflated else None
        self.free = box if self.obstacle_union is None else box.difference(self.obstacle_union)
        shapely.prepare(self.free)
        self.nx = nx = int(math.ceil(width / h - _EPS))
        self.ny = ny = int(math.ceil(height / h - _EPS))
        self.blocked = self._rasterise(width, height)
        padded = np.ones((ny + 2, nx + 2), dtype=bool)
        padded[1:-1, 1:-1] = self.blocked
        self.stride = nx + 2
        # rho[p] = -1 for blocked cells, else the Chebyshev radius (in cells) of free cells around p.
        self.rho = (_chebyshev_distance(padded, MAX_JUMP_CELLS) - 1).ravel().tolist()

    # ----------------------------------------------------------------------------- raster
    def _rasterise(self, width: float, height: float) -> np.ndarray:
        h, nx, ny, c = self.resolution, self.nx, self.ny, self.wall_clearance
        x0 = np.arange(nx) * h
        y0 = np.arange(ny) * h
        # A cell whose edge lies on the shrunk wall is free: points there keep exactly c.
        col_out = (x0 < c - _EPS) | (x0 + h > width - c + _EPS)
        row_out = (y0 < c - _EPS) | (y0 + h > height - c + _EPS)
        blocked = row_out[:, None] | col_out[None, :]
        for ob in self.inflated:
            minx, miny, maxx, maxy = ob.polygon.bounds
            i0, i1 = max(int(math.floor(minx / h)) - 1, 0), min(int(math.ceil(maxx / h)) + 1, nx)
            j0, j1 = max(int(math.floor(miny / h)) - 1, 0), min(int(math.ceil(maxy / h)) + 1, ny)
            if i0 >= i1 or j0 >= j1:
                continue
            xs, ys = x0[i0:i1], y0[j0:j1]
            if ob.disc is not None:
                cx, cy, r = ob.disc
                ddx = np.maximum(np.maximum(xs - cx, cx - (xs + h)), 0.0)
                ddy = np.maximum(np.maximum(ys - cy, cy - (ys + h)), 0.0)
                hit = ddy[:, None] ** 2 + ddx[None, :] ** 2 <= (r + _EPS) ** 2
            else:
                gx, gy = np.meshgrid(xs, ys)
                boxes = shapely.box(gx, gy, gx + h, gy + h)
                shapely.prepare(ob.polygon)
                hit = shapely.intersects(ob.polygon, boxes)
            blocked[j0:j1, i0:i1] |= hit
        return blocked

    # ----------------------------------------------------------------------------- exact
    def point_clear(self, point: Sequence[float]) -> bool:
        """True when ``point`` [m] lies in the closed free space (exact geometry)."""
        return bool(shapely.intersects_xy(self.free, float(point[0]), float(point[1])))

    def segment_clear(self, a: Sequence[float], b: Sequence[float]) -> bool:
        """True when the segment ``a``-``b`` [m] lies in the closed free space (exact geometry)."""
        if a[0] == b[0] and a[1] == b[1]:
            return self.point_clear(a)
        return bool(self.free.covers(shapely.LineString([a, b])))

    def segments_clear(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Vectorised :meth:`segment_clear` over ``(M, 2)`` arrays of endpoints [m]."""
        lines = shapely.linestrings(np.stack([a, b], axis=1))
        return np.asarray(shapely.covers(self.free, lines), dtype=bool)

    # ----------------------------------------------------------------------------- grid
    def grid_line_of_sight(self, x0: float, y0: float, x1: float, y1: float) -> bool:
        """True when the segment (in CELL units, metres / h) crosses only free cells.

        Conservative: True implies the segment is clear of the exact geometry. A segment through a
        cell corner needs both side cells free (no corner cutting). Allocation-free walk: in open
        space it jumps by the Chebyshev clearance of the current cell; next to blocked cells it
        steps cell boundary by cell boundary.
        """
        rho = self.rho
        stride = self.stride
        x0, y0 = float(x0), float(y0)
        dx = float(x1) - x0
        dy = float(y1) - y0
        span = abs(dx) if abs(dx) > abs(dy) else abs(dy)
        sx = (dx > 0) - (dx < 0)
        sy = (dy > 0) - (dy < 0)
        bx = sx * _EPS
        by = sy * _EPS
        floor = math.floor
        if span == 0.0:
            return rho[(floor(y0) + 1) * stride + floor(x0) + 1] >= 0
        t = 0.0
        while True:
            x = x0 + t * dx
            y = y0 + t * dy
            ix = floor(x + bx)
            iy = floor(y + by)
            if ix < -1 or iy < -1 or ix > self.nx or iy > self.ny:
                return False
            p = (iy + 1) * stride + ix + 1
            r = rho[p]
            if r < 0:
                return False
            if t >= 1.0:
                return True
            if r > 0:
                t += r / span
            else:
                tx = ((ix + (sx > 0) - x0) / dx) if sx else 2.0
                ty = ((iy + (sy > 0) - y0) / dy) if sy else 2.0
                if abs(tx - ty) < _EPS:
                    if rho[p + sx] < 0 or rho[p + sy * stride] < 0:
                        return False
                t = tx if tx < ty else ty
            if t > 1.0:
                t = 1.0


def _chebyshev_distance(blocked: np.ndarray, cap: int) -> np.ndarray:
    """Chebyshev distance [cells] from each cell to the nearest blocked cell (0 on blocked
    cells), capped at ``cap``. Iterated 3x3 dilation; ``blocked`` must have a blocked border."""
    dist = np.where(blocked, 0, cap).astype(np.int32)
    reached = blocked.copy()
    for k in range(1, cap):
        grown = reached.copy()
        grown[1:, :] |= reached[:-1, :]
        grown[:-1, :] |= reached[1:, :]
        grown2 = grown.copy()
        grown2[:, 1:] |= grown[:, :-1]
        grown2[:, :-1] |= grown[:, 1:]
        newly = grown2 & ~reached
        if not newly.any():
            break
        dist[newly] = k
        reached = grown2
    return dist
