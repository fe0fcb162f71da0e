"""Convex decomposition of the scenario's polygons into pieces pymunk can simulate.

pymunk's shapes are convex, so a concave object (or polygon obstacle) is a union of convex
pieces. ``convex_pieces`` computes them with Chipmunk's approximate convex decomposition
(``cpPolylineConvexDecomposition``, tolerance 0) carried out here, step for step, in Python
(``chipmunk_decomposition``): pymunk's C version (pymunk 7.4) fails on some valid polygons
with a segmentation fault no Python code can catch (a regular 300-vertex star of radii 1 and
0.2 m centred at (7, 7) m, where a split gives back its own input and the recursion never
ends; on other stars a Steiner point's index rounds past the last edge and is read out of
bounds). The port gives the same pieces, bit for bit, wherever the C version terminates
(tested), and reports non-termination instead of crashing. Its convex hulls are Chipmunk's own
(``pymunk.autogeometry.to_convex_hull``, the function the C decomposition calls).

Units: metres; vertices are (N, 2) arrays, counter-clockwise, the ring implicitly closed.
"""

from __future__ import annotations

import math
import sys
from typing import Optional

import numpy as np
import pymunk
import shapely
from pymunk import autogeometry
from shapely.geometry import Polygon

from .geometry import signed_area

PIECE_AREA_FRACTION = 1e-12
"""Convex pieces with at most this fraction of the polygon's area are dropped [-]. A
decomposition of nearly repeated or collinear vertices can emit such slivers (three points
within 1e-14 m of one another, area 1e-30 m^2, from a valid 200-vertex star), whose pymunk
moment of inertia is -inf and on which Chipmunk aborts the process. The triangulation of a
polygon of at most ``scenario.MAX_VERTICES`` (1000) vertices has at most 998 triangles, so the
area it drops stays below 1e-9 of the polygon's (``AREA_TOLERANCE``, which every piece set
returned is checked against)."""
AREA_TOLERANCE = 1e-9
"""Relative difference allowed between the pieces' total area and the polygon's [-]."""
_TINY = sys.float_info.min
"""Chipmunk's CPFLOAT_MIN (DBL_MIN), the guard in its cpvnormalize."""


def convex_pieces(vertices: np.ndarray) -> list[np.ndarray]:
    """Split a simple CCW polygon (N, 2) [m] into convex pieces whose union is the polygon.

    Convex input is returned whole. Concave input uses Chipmunk's exact convex decomposition
    (``chipmunk_decomposition``); if that does not terminate or does not reproduce the
    polygon's area to ``AREA_TOLERANCE`` relative, it falls back to shapely's constrained
    Delaunay triangulation. Either way a piece of at most ``PIECE_AREA_FRACTION`` of the
    polygon's area, or with a moment of inertia that is not positive and finite, is dropped,
    so every piece can be a pymunk shape of a dynamic body.

    Raises:
        ValueError: when no piece set has the polygon's area (a polygon that
            ``geometry.polygon_problem`` rejects, such as one of zero area).
    """
    vertices = np.asarray(vertices, dtype=float)
    poly = Polygon(vertices)
    min_area = PIECE_AREA_FRACTION * poly.area
    if abs(poly.convex_hull.area - poly.area) <= 1e-12 * max(poly.area, 1.0):
        if not _usable_piece(vertices, min_area):
            raise ValueError(f"convex_pieces: the convex polygon of area {poly.area:.3g} m^2 is degenerate")
        return [vertices]
    pieces = chipmunk_decomposition(vertices) if signed_area(vertices) >= 0 else None
    if pieces is not None:
        pieces = [p for p in pieces if _usable_piece(p, min_area)]
        if pieces and _same_area(pieces, poly.area):
            return pieces
    triangles = [np.asarray(t.exterior.coords[:-1], dtype=float)
                 for t in shapely.constrained_delaunay_triangles(poly).geoms]
    triangles = [t for t in triangles if _usable_piece(t, min_area)]
    if triangles and _same_area(triangles, poly.area):
        return triangles
    raise ValueError(f"convex_pieces: no convex decomposition of the polygon of area "
                     f"{poly.area:.3g} m^2 reproduces its area")


def _usable_piece(points: np.ndarray, min_area: float) -> bool:
    """Whether ``points`` can be a pymunk piece: at least 3 points, area above ``min_area``
    [m^2], and a positive, finite moment of inertia for a unit mass."""
    if len(points) < 3 or not Polygon(points).area > min_area:
        return False
    moment = pymunk.moment_for_poly(1.0, [tuple(p) for p in points])
    return 0.0 < moment < math.inf


def _same_area(pieces: list[np.ndarray], area: float) -> bool:
    """Whether the pieces' areas sum to ``area`` [m^2] within ``AREA_TOLERANCE`` relative."""
    return abs(sum(Polygon(p).area for p in pieces) - area) <= AREA_TOLERANCE * area


def chipmunk_decomposition(vertices: np.ndarray) -> Optional[list[np.ndarray]]:
    """Chipmunk's ``cpPolylineConvexDecomposition(line, 0.0)`` (src/cpPolyline.c,
    ApproximateConcaveDecomposition with DeepestNotch and FindSteiner), the same arithmetic in
    the same order, depth first without recursion: the convex pieces (each an (M, 2) array,
    the hull's vertices, not closed) of the CCW polygon ``vertices`` [m], or None where the C
    version would not terminate or reads out of bounds (a split that gives back as much work
    as it removes, seen as more than ``8 N + 64`` sub-polygons for N vertices; a hull walk
    that never closes; a sub-polygon's Steiner point past its last edge, see ``_split``).
    """
    points = [(float(x), float(y)) for x, y in vertices]
    budget = 8 * len(points) + 64
    stack = [(points, True)]  # (polygon, whether it is the input)
    pieces = []
    while stack:
        budget -= 1
        if budget < 0:
            return None
        verts, top = stack.pop()
        count = len(verts)
        hull = [(p.x, p.y) for p in autogeometry.to_convex_hull(verts, 0.0)[:-1]]
        split = _split(verts, hull, top) if len(hull) != count else (None, None)
        if split is None:
            return None
        sub1, sub2 = split
        if sub1 is None:
            pieces.append(np.array(hull, dtype=float))
        else:
            stack.append((sub2, False))
            stack.append((sub1, False))
    return pieces


def _split(verts: list, hull: list, top: bool):
    """ApproximateConcaveDecomposition's cut of ``verts`` at its deepest notch: (sub1, sub2),
    or (None, None) where Chipmunk keeps the hull (no notch deeper than 0, or no Steiner
    point), or None where its hull walk would not terminate or it reads past the polygon.

    The Steiner point's index, index + t, can round up to ``len(verts)``; C then reads the
    vertex after the last: for the input polygon (``top``) that is the closing repeat of the
    first vertex in pymunk's closed polyline (so Chipmunk's result is defined, and reproduced),
    for a sub-polygon memory past its scratch array (undefined: None)."""
    count, hull_count = len(verts), len(hull)
    first = _loop_start(verts)
    # DeepestNotch(tol = 0)
    notch_d, notch_i, notch_v, notch_n = 0.0, 0, (0.0, 0.0), (0.0, 0.0)
    j = (first + 1) % count
    for i in range(hull_count):
        a, b = hull[i], hull[(i + 1) % hull_count]
        x, y = a[1] - b[1], -(a[0] - b[0])  # cpvrperp(cpvsub(a, b))
        inv = 1.0 / (math.sqrt(x * x + y * y) + _TINY)
        n = (x * inv, y * inv)
        d = n[0] * a[0] + n[1] * a[1]
        v = verts[j]
        steps = 0
        while v != b:
            depth = n[0] * v[0] + n[1] * v[1] - d
            if depth > notch_d:
                notch_d, notch_i, notch_v, notch_n = depth, j, v, n
            j = (j + 1) % count
            v = verts[j]
            steps += 1
            if steps > count:
                return None
        j = (j + 1) % count
    if not notch_d > 0.0:
        return None, None
    # FindSteiner
    nx, ny = notch_n
    vx, vy = notch_v
    best, feature = math.inf, -1.0
    for i in range(1, count - 1):
        index = (notch_i + i) % count
        sa, sb = verts[index], verts[(index + 1) % count]
        ta = nx * (sa[1] - vy) - ny * (sa[0] - vx)
        tb = nx * (sb[1] - vy) - ny * (sb[0] - vx)
        if ta * tb <= 0.0:
            denominator = ta - tb
            if denominator == 0.0:  # 0/0: NaN in C, which no comparison accepts
                continue
            t = ta / denominator
            px, py = sa[0] * (1.0 - t) + sb[0] * t, sa[1] * (1.0 - t) + sb[1] * t
            dist = nx * (px - vx) + ny * (py - vy)
            if dist >= 0.0 and dist <= best:
                best, feature = dist, index + t
    if not feature >= 0.0:
        return None, None
    steiner_i = int(feature)
    if steiner_i >= count and not top:
        return None
    t = feature - steiner_i
    sa, sb = verts[steiner_i % count], verts[(steiner_i + 1) % count]
    steiner = (sa[0] * (1.0 - t) + sb[0] * t, sa[1] * (1.0 - t) + sb[1] * t)
    k = (steiner_i - notch_i + count) % count
    sub1 = [verts[(notch_i + i) % count] for i in range(k + 1)] + [steiner]
    sub2 = [verts[(steiner_i + 1 + i) % count] for i in range(count - k)] + [steiner]
    return sub1, sub2


def _loop_start(verts: list) -> int:
    """cpLoopIndexes' start: the index of the lowest-x vertex (lowest y among ties, first
    occurrence), where cpConvexHull starts its hull."""
    start = 0
    low = verts[0]
    for i in range(1, len(verts)):
        v = verts[i]
        if v[0] < low[0] or (v[0] == low[0] and v[1] < low[1]):
            low, start = v, i
    return start
