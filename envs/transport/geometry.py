"""Plain polygon geometry for scenarios: area, centroid, winding, convexity, degeneracy checks.

Vertices are sequences of (x, y) pairs in metres, the ring implicitly closed (the last vertex
is NOT a repeat of the first). Pure numpy and shapely; no simulator import.
"""

from __future__ import annotations

import math
from typing import Optional, Sequence

import numpy as np
import shapely
from shapely.geometry import Polygon

Vertices = Sequence[Sequence[float]]

MIN_POLYGON_AREA = 1e-6
"""Smallest polygon area accepted as non-degenerate [m^2] (one square millimetre)."""
MIN_VERTEX_SEPARATION = 1e-9
"""Consecutive vertices closer than this are treated as repeated [m]."""


def signed_area(vertices: Vertices) -> float:
    """Shoelace signed area [m^2]: positive for counter-clockwise winding."""
    xy = np.asarray(vertices, dtype=float)
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def polygon_centroid(vertices: Vertices) -> tuple[float, float]:
    """Area centroid of a simple polygon [m] (either winding)."""
    xy = np.asarray(vertices, dtype=float)
    origin = xy[0]
    local = xy - origin  # shift for numerical accuracy far from the origin
    x, y = local[:, 0], local[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = 0.5 * float(cross.sum())
    cx = float(np.dot(x + xn, cross)) / (6.0 * area)
    cy = float(np.dot(y + yn, cross)) / (6.0 * area)
    return (cx + float(origin[0]), cy + float(origin[1]))


def circumradius(vertices: Vertices, center: Sequence[float]) -> float:
    """Largest distance from ``center`` to a vertex [m]."""
    xy = np.asarray(vertices, dtype=float) - np.asarray(center, dtype=float)
    return float(np.sqrt((xy**2).sum(axis=1)).max())


def as_counter_clockwise(vertices: Vertices) -> tuple[tuple[float, float], ...]:
    """The vertices as a tuple of float pairs in counter-clockwise order (same first vertex
    when already CCW; reversed order otherwise)."""
    ring = tuple((float(x), float(y)) for x, y in vertices)
    return ring if signed_area(ring) > 0 else tuple(reversed(ring))


def is_convex(vertices: Vertices, tol: float = 1e-12) -> bool:
    """True when no corner of the simple polygon turns against its winding (collinear corners
    count as convex)."""
    xy = np.asarray(vertices, dtype=float)
    edges = np.roll(xy, -1, axis=0) - xy
    cross = edges[:, 0] * np.roll(edges[:, 1], -1) - edges[:, 1] * np.roll(edges[:, 0], -1)
    sign = 1.0 if signed_area(xy) > 0 else -1.0
    return bool(np.all(sign * cross >= -tol))


def polygon_problem(vertices: Vertices) -> Optional[str]:
    """Why ``vertices`` is not a usable simple polygon, or None when it is.

    Checks, in order: at least 3 vertices, finite numbers, no repeated consecutive vertex
    (including a closing repeat of the first), at least 3 distinct vertices, an enclosed area
    of at least ``MIN_POLYGON_AREA``, and no self-intersection (shapely validity, which also
    rejects spikes and rings that touch themselves at a vertex).
    """
    xy = np.asarray(vertices, dtype=float)
    n = len(xy)
    if n < 3:
        return f"needs at least 3 vertices, got {n}"
    if not np.all(np.isfinite(xy)):
        return "contains a non-finite coordinate"
    gaps = np.sqrt(((np.roll(xy, -1, axis=0) - xy) ** 2).sum(axis=1))
    repeated = np.flatnonzero(gaps < MIN_VERTEX_SEPARATION)
    if repeated.size:
        i = int(repeated[0])
        j = (i + 1) % n
        hint = " (do not repeat the first vertex at the end)" if j == 0 else ""
        return f"vertex {j} repeats vertex {i}{hint}"
    if len({(float(x), float(y)) for x, y in xy}) < 3:
        return "needs at least 3 distinct vertices"
    polygon = Polygon(xy)
    reason = shapely.is_valid_reason(polygon)
    # The area actually enclosed: a bow tie's signed area may cancel to zero, yet it encloses
    # area and is reported as self-intersecting rather than degenerate.
    area = abs(signed_area(xy)) if reason == "Valid Geometry" else shapely.make_valid(polygon).area
    if area < MIN_POLYGON_AREA:
        return f"is degenerate: area {area:.3g} m^2 is below {MIN_POLYGON_AREA:g} m^2"
    if reason != "Valid Geometry":
        return f"is not a simple polygon: {reason}"
    return None


def rotation(angle: float) -> np.ndarray:
    """2x2 rotation matrix for ``angle`` [rad], counter-clockwise."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])
