"""The exact reference: shortest path in the visibility graph of the inflated polygons.

Among polygonal obstacles the shortest path bends only at obstacle corners, so it is the
shortest path in the graph whose nodes are the corners of the free space plus the start and
the goal, and whose edges are the mutually visible pairs (docs/method.md#paths-and-approach). It
measures Theta*'s path quality on the same inflated geometry (:class:`~.geometry.FreeSpace`), and
:func:`~.theta_star.search` falls back on it where the grid path may be more than 1 % long.

The corner-to-corner part of the graph depends on the space only: it is built on the first query
and kept on the space (``FreeSpace`` is never mutated after it is built), so later queries on the
same space only link their start and goal.
"""

from __future__ import annotations

from collections.abc import Sequence

import networkx as nx
import numpy as np
import shapely

from .geometry import FreeSpace, NoPathError


def _corners(free: shapely.Geometry) -> list[np.ndarray]:
    """(M, 3, 2) arrays (previous, corner, next) for every ring of the free space."""
    polys = list(free.geoms) if hasattr(free, "geoms") else [free]
    out = []
    for poly in polys:
        for ring in [poly.exterior, *poly.interiors]:
            c = np.asarray(ring.coords)[:-1]
            if len(c) >= 3:
                out.append(np.stack([np.roll(c, 1, axis=0), c, np.roll(c, -1, axis=0)], axis=1))
    return out


def _tangent(prev: np.ndarray, pts: np.ndarray, nxt: np.ndarray, k: np.ndarray, direction: np.ndarray,
             n: int) -> np.ndarray:
    """Whether a segment leaving node k along ``direction`` is tangent at k (both ring neighbours
    on one side); nodes >= n (start, goal) always are. A shortest path only uses tangent edges."""
    ok = np.ones(len(k), dtype=bool)
    is_corner = k < n
    kc = k[is_corner]
    a = prev[kc] - pts[kc]
    b = nxt[kc] - pts[kc]
    dd = direction[is_corner]
    ca = dd[:, 0] * a[:, 1] - dd[:, 1] * a[:, 0]
    cb = dd[:, 0] * b[:, 1] - dd[:, 1] * b[:, 0]
    ok[is_corner] = ca * cb >= -1e-12
    return ok


def _corner_graph(space: FreeSpace):
    """(prev, corners, next, graph of the visible tangent corner pairs) of ``space``, built once
    and kept on the space."""
    cached = getattr(space, "_visibility_corners", None)
    if cached is not None:
        return cached
    corners = _corners(space.free)
    trip = np.concatenate(corners) if corners else np.zeros((0, 3, 2))
    prev, pts, nxt = trip[:, 0], trip[:, 1], trip[:, 2]
    n = len(pts)
    ii, jj = np.triu_indices(n, k=1)
    d = pts[jj] - pts[ii]
    keep = _tangent(prev, pts, nxt, ii, d, n) & _tangent(prev, pts, nxt, jj, -d, n)
    ii, jj = ii[keep], jj[keep]
    clear = space.segments_clear(pts[ii], pts[jj])
    ii, jj = ii[clear], jj[clear]
    graph = nx.Graph()
    graph.add_nodes_from(range(n))
    lengths = np.hypot(*(pts[jj] - pts[ii]).T)
    graph.add_weighted_edges_from(zip(ii.tolist(), jj.tolist(), lengths.tolist()))
    space._visibility_corners = (prev, pts, nxt, graph)
    return space._visibility_corners


def visibility_shortest_path(space: FreeSpace, start: Sequence[float], goal: Sequence[float]) -> tuple[np.ndarray, float]:
    """Exact shortest path ``(path (K, 2) [m], length [m])`` in ``space.free``.

    Only "tangent" corner pairs become edges (the segment leaves each corner with both ring
    neighbours on one side), which every shortest path satisfies; the rest are tested exactly,
    vectorised. Raises :class:`NoPathError` when the goal is unreachable.
    """
    start = np.asarray(start, dtype=float)
    goal = np.asarray(goal, dtype=float)
    for name, pt in (("start", start), ("goal", goal)):
        if not space.point_clear(pt):
            raise NoPathError(f"{name} {pt.tolist()} is not in free space")
    prev, pts, nxt, corner_graph = _corner_graph(space)
    n = len(pts)
    nodes = np.concatenate([pts, start[None], goal[None]])
    # The start's and the goal's edges: to every corner they see tangentially, and to each other.
    ii = np.concatenate([np.arange(n), np.arange(n), [n]])
    jj = np.concatenate([np.full(n, n), np.full(n, n + 1), [n + 1]])
    d = nodes[jj] - nodes[ii]
    keep = _tangent(prev, pts, nxt, ii, d, n)
    ii, jj = ii[keep], jj[keep]
    clear = space.segments_clear(nodes[ii], nodes[jj])
    ii, jj = ii[clear], jj[clear]
    graph = corner_graph.copy()
    graph.add_nodes_from((n, n + 1))
    lengths = np.hypot(*(nodes[jj] - nodes[ii]).T)
    graph.add_weighted_edges_from(zip(ii.tolist(), jj.tolist(), lengths.tolist()))
    try:
        length, route = nx.single_source_dijkstra(graph, n, n + 1)
    except nx.NetworkXNoPath:
        raise NoPathError(f"no path from {start.tolist()} to {goal.tolist()}") from None
    return nodes[route], float(length)
