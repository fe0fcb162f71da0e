"""The exact reference: shortest path in the visibility graph of the inflated polygons.

Among polygonal obstacles the shortest path bends only at obstacle corners, so it is the
shortest path in the graph whose nodes are the corners of the free space plus the start and
the goal, and whose edges are the mutually visible pairs (docs/method.md#paths-and-approach). Used to measure
Theta*'s path quality on the same inflated geometry (:class:`~.geometry.FreeSpace`).
"""

from __future__ import annotations

from collections.abc import Sequence

import networkx as nx
import numpy as np
import shapely

from .geometry import FreeSpace
from .theta_star import NoPathError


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
    corners = _corners(space.free)
    trip = np.concatenate(corners) if corners else np.zeros((0, 3, 2))
    prev, pts, nxt = trip[:, 0], trip[:, 1], trip[:, 2]
    # Keep only convex corners of the obstacles (reflex corners of the free region): turning left
    # or right depends on ring orientation, so test the corner against the free space directly.
    n = len(pts)
    nodes = np.concatenate([pts, start[None], goal[None]])
    m = len(nodes)
    ii, jj = np.triu_indices(m, k=1)
    d = nodes[jj] - nodes[ii]

    def tangent(k: np.ndarray, direction: np.ndarray) -> np.ndarray:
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

    keep = tangent(ii, d) & tangent(jj, -d)
    ii, jj = ii[keep], jj[keep]
    clear = space.segments_clear(nodes[ii], nodes[jj])
    ii, jj = ii[clear], jj[clear]
    graph = nx.Graph()
    graph.add_nodes_from(range(m))
    lengths = np.hypot(*(nodes[jj] - nodes[ii]).T)
    graph.add_weighted_edges_from(zip(ii.tolist(), jj.tolist(), lengths.tolist()))
    try:
        length, route = nx.single_source_dijkstra(graph, m - 2, m - 1)
    except nx.NetworkXNoPath:
        raise NoPathError(f"no path from {start.tolist()} to {goal.tolist()}") from None
    return nodes[route], float(length)
