"""Theta* and Lazy Theta* on the conservative grid of a :class:`~.geometry.FreeSpace`.

Theta* (Nash, Daniel, Koenig, Felner, AAAI 2007) is A* whose parent pointers may skip to any
node in line of sight, giving any-angle paths; Lazy Theta* (Nash, Koenig, Tovey, AAAI 2010)
assumes line of sight when it generates a node and checks it once, when the node is expanded,
falling back to the best expanded neighbour. docs/method.md#paths-and-approach uses them for every path.

Nodes are the centres of free cells, 8-connected; a diagonal move needs both side cells free
(no corner cutting). The start and the goal are extra nodes at their exact positions, linked
to the free cell centres around them whose segments are clear on the exact geometry. Line of
sight is the grid walk (conservative, allocation-free) and, for segments that end at the start
or the goal (whose cells may be blocked although the point is free), the exact geometric test.
"""

from __future__ import annotations

import dataclasses
import heapq
import math
from collections.abc import Sequence

import numpy as np

from .geometry import FreeSpace, NoPathError
from .visibility import visibility_shortest_path

ALGORITHMS = ("theta", "lazy")
"""Names accepted by :func:`search`: ``"theta"`` = Theta*, ``"lazy"`` = Lazy Theta*."""

TIE_BREAK = 1e-7
"""Relative weight added to the heuristic (f = g + (1 + TIE_BREAK) h): among equal f it
prefers nodes nearer the goal, which cuts expansions on open maps at no measurable cost."""

EXACT_FALLBACK_SLACK = 0.01
"""A refined path longer than (1 + this) x the straight start-goal distance, a lower bound of
the optimum, is compared with the exact visibility-graph path, which replaces it where the grid
path is more than (1 + this) x longer; so ``search(refine=True)`` is never more than 1 % longer
than the exact optimum on its geometry, and the grid's path is kept wherever it is that good."""

MAX_LINK_RING = 4
"""Largest Chebyshev ring [cells] searched for free cell centres to link the start/goal to."""


@dataclasses.dataclass(frozen=True)
class SearchResult:
    """Outcome of one grid search."""

    path: np.ndarray
    """(K, 2) waypoints [m], ``path[0]`` the start and ``path[-1]`` the goal."""
    length: float
    """Polyline length [m]."""
    expansions: int
    """Nodes taken off the open list and expanded."""
    los_checks: int
    """Line-of-sight tests made (grid walks, plus exact fallbacks at the start/goal)."""


def polyline_length(path: np.ndarray) -> float:
    """Length [m] of a (K, 2) polyline."""
    return float(np.hypot(*np.diff(np.asarray(path, dtype=float), axis=0).T).sum())


def _link_cells(space: FreeSpace, point: tuple[float, float]) -> list[int]:
    """Padded indices of free cells whose centre sees ``point`` exactly (nearest ring first)."""
    h = space.resolution
    ix0, iy0 = int(math.floor(point[0] / h)), int(math.floor(point[1] / h))
    for ring in range(1, MAX_LINK_RING + 1):
        cand = []
        for iy in range(iy0 - ring, iy0 + ring + 1):
            for ix in range(ix0 - ring, ix0 + ring + 1):
                if 0 <= ix < space.nx and 0 <= iy < space.ny:
                    p = (iy + 1) * space.stride + ix + 1
                    if space.rho[p] >= 0:
                        cand.append((p, ((ix + 0.5) * h, (iy + 0.5) * h)))
        if not cand:
            continue
        ends = np.array([c for _, c in cand])
        ok = space.segments_clear(np.repeat(np.asarray(point, dtype=float)[None, :], len(cand), axis=0), ends)
        cells = [p for (p, _), good in zip(cand, ok) if good]
        if cells:
            return cells
    return []


def search(space: FreeSpace, start: Sequence[float], goal: Sequence[float], algorithm: str = "lazy",
           refine: bool = True) -> SearchResult:
    """Any-angle shortest path from ``start`` to ``goal`` [m] on ``space``.

    ``refine`` post-processes the grid path with :func:`shortcut` and :func:`tighten` on the
    exact geometry, and guarantees 1 % of the optimum: where the path is longer than
    (1 + ``EXACT_FALLBACK_SLACK``) x the straight-line distance (a lower bound), or where the
    grid finds no path (a gap narrower than a cell may still be passable), the exact
    visibility-graph path (:func:`~.visibility.visibility_shortest_path`) is computed, and it
    replaces the grid path where that is more than 1 % longer. ``refine=False`` returns the
    bare Theta* / Lazy Theta* path (few corners, each half a cell or more off the inflated
    obstacles).

    Raises :class:`NoPathError` when the start or goal is not in free space or the goal cannot be
    reached, ``ValueError`` on an unknown ``algorithm``.
    """
    if not refine:
        return _grid_search(space, start, goal, algorithm, refine=False)
    try:
        result = _grid_search(space, start, goal, algorithm, refine=True)
    except NoPathError as error:
        if not all(space.point_clear(p) for p in (start, goal)):
            raise  # no geometry can help a start or goal inside an obstacle's clearance
        try:
            return _exact_fallback(space, (float(start[0]), float(start[1])), (float(goal[0]), float(goal[1])), None)
        except NoPathError:
            raise error from None
    return _exact_fallback(space, (float(start[0]), float(start[1])), (float(goal[0]), float(goal[1])), result)


def _grid_search(space: FreeSpace, start: Sequence[float], goal: Sequence[float], algorithm: str,
                 refine: bool) -> SearchResult:
    """The grid search of :func:`search`, without the exact fallback."""
    if algorithm not in ALGORITHMS:
        raise ValueError(f"algorithm must be one of {ALGORITHMS}, got {algorithm!r}")
    lazy = algorithm == "lazy"
    start = (float(start[0]), float(start[1]))
    goal = (float(goal[0]), float(goal[1]))
    for name, pt in (("start", start), ("goal", goal)):
        if not all(math.isfinite(v) for v in pt):
            raise ValueError(f"{name} must be finite, got {pt}")
        if not space.point_clear(pt):
            raise NoPathError(f"{name} {pt} is not in free space (within clearance of an obstacle or a wall)")
    if space.segment_clear(start, goal):
        path = np.array([start, goal])
        return SearchResult(path, polyline_length(path), 0, 1)

    h = space.resolution
    stride = space.stride
    n_cells = stride * (space.ny + 2)
    S, G = n_cells, n_cells + 1
    start_cells = _link_cells(space, start)
    goal_cells = _link_cells(space, goal)
    if not start_cells or not goal_cells:
        raise NoPathError(f"the {'start' if not start_cells else 'goal'} is boxed in: no free cell in sight")

    idx = np.arange(n_cells)
    X = ((idx % stride) - 0.5).astype(float).tolist() + [start[0] / h, goal[0] / h]
    Y = ((idx // stride) - 0.5).astype(float).tolist() + [start[1] / h, goal[1] / h]
    free = [r >= 0 for r in space.rho] + [True, True]
    g = [math.inf] * (n_cells + 2)
    parent = [-1] * (n_cells + 2)
    closed = bytearray(n_cells + 2)
    links = {S: start_cells, G: goal_cells}
    to_goal = bytearray(n_cells + 2)
    for p in goal_cells:
        to_goal[p] = 1
    from_start = bytearray(n_cells + 2)
    for p in start_cells:
        from_start[p] = 1
    gx, gy = X[G], Y[G]
    w = 1.0 + TIE_BREAK
    hypot = math.hypot
    grid_los = space.grid_line_of_sight
    los_count = 0

    def los(a: int, b: int) -> bool:
        nonlocal los_count
        los_count += 1
        if grid_los(X[a], Y[a], X[b], Y[b]):
            return True
        if a >= S or b >= S:
            return space.segment_clear((X[a] * h, Y[a] * h), (X[b] * h, Y[b] * h))
        return False

    straight = (1, -1, stride, -stride)
    diagonal = ((1, stride), (1, -stride), (-1, stride), (-1, -stride))

    def neighbours(s: int) -> list[int]:
        if s >= S:
            return links[s]
        out = [s + d for d in straight if free[s + d]]
        for a, b in diagonal:
            if free[s + a] and free[s + b] and free[s + a + b]:
                out.append(s + a + b)
        if to_goal[s]:
            out.append(G)
        if from_start[s]:
            out.append(S)
        return out

    g[S] = 0.0
    parent[S] = S
    heap = [(w * hypot(X[S] - gx, Y[S] - gy), S)]
    expansions = 0
    while heap:
        _, s = heapq.heappop(heap)
        if closed[s]:
            continue
        if lazy and parent[s] != s and not los(parent[s], s):
            best, best_parent = math.inf, -1
            for n in neighbours(s):
                if closed[n]:
                    value = g[n] + hypot(X[n] - X[s], Y[n] - Y[s])
                    if value < best:
                        best, best_parent = value, n
            g[s], parent[s] = best, best_parent
        if s == G:
            break
        closed[s] = 1
        expansions += 1
        ps = parent[s]
        for n in neighbours(s):
            if closed[n]:
                continue
            if lazy or los(ps, n):
                cand = g[ps] + hypot(X[ps] - X[n], Y[ps] - Y[n])
                par = ps
            else:
                cand = g[s] + hypot(X[s] - X[n], Y[s] - Y[n])
                par = s
            if cand < g[n]:
                g[n] = cand
                parent[n] = par
                heapq.heappush(heap, (cand + w * hypot(X[n] - gx, Y[n] - gy), n))
    else:
        raise NoPathError(f"no collision-free path from {start} to {goal}")

    nodes = [G]
    while nodes[-1] != S:
        nodes.append(parent[nodes[-1]])
    nodes.reverse()
    path = np.array([(X[n] * h, Y[n] * h) for n in nodes])
    path[0], path[-1] = start, goal
    if refine:
        path = tighten(space, shortcut(space, path))
    return SearchResult(path, polyline_length(path), expansions, los_count)


def _exact_fallback(space: FreeSpace, start, goal, result: SearchResult | None) -> SearchResult:
    """``result`` (a refined grid path, or None where the grid found none), or the exact
    visibility-graph path where that is shorter (see :func:`search`)."""
    if result is not None and result.length <= (1.0 + EXACT_FALLBACK_SLACK) * math.dist(start, goal):
        return result
    try:
        path, length = visibility_shortest_path(space, start, goal)
    except NoPathError:
        if result is None:
            raise
        return result
    if result is not None and result.length <= (1.0 + EXACT_FALLBACK_SLACK) * length:
        return result  # within the slack of the optimum: keep the grid's path
    expansions, los = (result.expansions, result.los_checks) if result is not None else (0, 0)
    return SearchResult(path, length, expansions, los)


def shortcut(space: FreeSpace, path: np.ndarray) -> np.ndarray:
    """Greedy string pulling on the exact geometry: from each kept vertex, jump to the farthest
    later vertex in exact line of sight. Never lengthens the path (triangle inequality)."""
    if len(path) <= 2:
        return path
    kept = [0]
    i = 0
    while i < len(path) - 1:
        later = np.arange(len(path) - 1, i + 1, -1)
        ok = space.segments_clear(np.repeat(path[i][None, :], len(later), axis=0), path[later])
        j = int(later[np.argmax(ok)]) if ok.any() else i + 1
        kept.append(j)
        i = j
    return path[kept]


TIGHTEN_PASSES = 4
"""Passes of :func:`tighten` after the search."""

TIGHTEN_SPLIT = 0.1
"""Distance [m] from a bend at which :func:`tighten` adds a vertex on each of its segments."""

TIGHTEN_STEPS = 16
"""Trial positions per vertex and pass in :func:`tighten`."""


def tighten(space: FreeSpace, path: np.ndarray, passes: int = TIGHTEN_PASSES) -> np.ndarray:
    """Rubber-band the path on the exact geometry, then shortcut it.

    Each pass first splits every bend: it adds a vertex on each of the bend's two segments, at
    ``TIGHTEN_SPLIT`` [m] (at most 40 % of the segment) from the bend, which leaves the path
    unchanged; then it pulls every interior vertex toward the chord of its two neighbours as far
    as both of its segments stay clear (``TIGHTEN_STEPS`` trial positions, one vectorised exact
    test). Grid nodes sit at cell centres, at least half a cell off the inflated corners, and a
    single bend cannot wrap a rounded corner; the split vertices let the band lie along it.
    Never lengthens the path: every move goes toward the straight chord and is taken only when
    clear; shortcuts obey the triangle inequality.
    """
    path = np.array(path, dtype=float)
    lam = np.linspace(1.0, 0.0, TIGHTEN_STEPS, endpoint=False)
    for _ in range(passes):
        if len(path) <= 2:
            break
        split = [path[0]]
        for i in range(1, len(path) - 1):
            for j in (i - 1, i + 1):
                seg = path[j] - path[i]
                length = float(np.hypot(*seg))
                if length > 1e-9 and j < i:
                    split.append(path[i] + seg * min(TIGHTEN_SPLIT, 0.4 * length) / length)
            split.append(path[i])
            seg = path[i + 1] - path[i]
            length = float(np.hypot(*seg))
            if length > 1e-9:
                split.append(path[i] + seg * min(TIGHTEN_SPLIT, 0.4 * length) / length)
        split.append(path[-1])
        path = np.array(split)
        for i in range(1, len(path) - 1):
            a, v, b = path[i - 1], path[i], path[i + 1]
            ab = b - a
            denom = float(ab @ ab)
            if denom == 0.0:
                continue
            s = min(max(float((v - a) @ ab) / denom, 0.0), 1.0)
            target = a + s * ab
            trial = v + lam[:, None] * (target - v)
            ok = space.segments_clear(np.concatenate([np.repeat(a[None], len(lam), 0), trial]),
                                      np.concatenate([trial, np.repeat(b[None], len(lam), 0)]))
            ok = ok[: len(lam)] & ok[len(lam):]
            if ok.any():
                path[i] = trial[int(np.argmax(ok))]
        path = shortcut(space, path)
    return path


def plan_path(start: Sequence[float], goal: Sequence[float], obstacles: Sequence, *, clearance: float,
              arena: Sequence[float], resolution: float = 0.05, algorithm: str = "lazy") -> np.ndarray:
    """Any-angle collision-free path [m] from ``start`` to ``goal`` (docs/method.md#paths-and-approach).

    Args:
        start, goal: ``(x, y)`` [m]; kept exactly (``path[0] == start``, ``path[-1] == goal``).
        obstacles: ``CircleObstacle`` / ``PolygonObstacle`` (``envs.transport.scenario``) or
            shapely geometries.
        clearance: distance [m] every segment keeps from every obstacle and from the walls.
        arena: ``(width, height)`` [m]; walls on the border of ``[0, W] x [0, H]``.
        resolution: grid cell side [m].
        algorithm: ``"lazy"`` (Lazy Theta*, default) or ``"theta"`` (Theta*).

    Returns:
        (K, 2) waypoints [m].

    Raises:
        NoPathError: no path exists (also when the start or goal is within ``clearance`` of an
            obstacle or a wall).
        ValueError: malformed input.
    """
    space = FreeSpace([(ob, clearance) for ob in obstacles], arena, clearance, resolution)
    return search(space, start, goal, algorithm).path
