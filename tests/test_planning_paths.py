"""Geometry, Theta* / Lazy Theta* and the visibility-graph reference (issue 4)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from controllers.planning import FreeSpace, NoPathError, plan_path, search, visibility_shortest_path
from benchmarks.random_maps import BENCH_MAPS, RandomMapParams, random_map
from controllers.planning.geometry import inflate, obstacle_shape
from envs.transport.scenario import CircleObstacle, PolygonObstacle

ARENA = (6.0, 6.0)
CLEARANCE = 0.2


def raw_geometry(obstacle) -> shapely.Geometry:
    """The obstacle's true shape (a circle as a fine polygon inside the true disc is NOT
    conservative, so circles are measured analytically in ``segment_clearance``)."""
    return obstacle_shape(obstacle)


def segment_clearance(path: np.ndarray, obstacles, arena=ARENA) -> float:
    """Least exact distance [m] from the polyline to any obstacle or wall."""
    line = shapely.LineString(path)
    d = math.inf
    for ob in obstacles:
        geom = raw_geometry(ob)
        if isinstance(geom, CircleObstacle):
            d = min(d, line.distance(shapely.Point(*geom.center)) - geom.radius)
        else:
            d = min(d, line.distance(geom))
    xs, ys = path[:, 0], path[:, 1]
    return min(d, xs.min(), ys.min(), arena[0] - xs.max(), arena[1] - ys.max())


def test_inflated_polygon_contains_the_true_offset():
    square = PolygonObstacle(((1.0, 1.0), (2.0, 1.0), (2.0, 2.0), (1.0, 2.0)))
    disc = CircleObstacle((4.0, 4.0), 0.5)
    for ob in (square, disc):
        geom = obstacle_shape(ob)
        infl = inflate(geom, 0.3).polygon
        ring = shapely.get_coordinates(infl.exterior)
        # every chord midpoint and vertex of the inflated ring is at >= 0.3 from the obstacle
        mids = 0.5 * (ring[1:] + ring[:-1])
        for pts in (ring, mids):
            if isinstance(geom, CircleObstacle):
                d = np.hypot(pts[:, 0] - geom.center[0], pts[:, 1] - geom.center[1]) - geom.radius
            else:
                d = shapely.distance(geom, shapely.points(pts))
            assert d.min() >= 0.3 - 1e-9
    # a plain shapely buffer is NOT conservative: its chords cut inside the offset
    plain = obstacle_shape(square).buffer(0.3, quad_segs=8)
    mids = 0.5 * (shapely.get_coordinates(plain.exterior)[1:] + shapely.get_coordinates(plain.exterior)[:-1])
    assert shapely.distance(obstacle_shape(square), shapely.points(mids)).min() < 0.3 - 1e-4


def test_grid_is_conservative_and_its_line_of_sight_implies_exact_clearance():
    rng = np.random.default_rng(7)
    obstacles, _, _ = random_map(rng)
    space = FreeSpace([(ob, CLEARANCE) for ob in obstacles], ARENA, CLEARANCE, 0.05)
    h = space.resolution
    iy, ix = np.nonzero(~space.blocked)
    tol = 1e-9  # floating-point round-off of (ix + 1) * h
    boxes = shapely.box(ix * h + tol, iy * h + tol, (ix + 1) * h - tol, (iy + 1) * h - tol)
    # every free cell square lies in the exact free space
    assert np.all(shapely.covers(space.free, boxes))
    # grid line of sight => exact clearance, on random segments between free points
    pts = rng.uniform(0.2, 5.8, (600, 2))
    ok_grid = np.array([space.grid_line_of_sight(*(a / h).tolist(), *(b / h).tolist())
                        for a, b in zip(pts[::2], pts[1::2])])
    exact = space.segments_clear(pts[::2], pts[1::2])
    assert ok_grid.sum() >= 20  # the test has teeth: many segments pass the grid test
    assert np.all(exact[ok_grid])


def test_straight_line_on_an_empty_map_keeps_start_and_goal_exactly():
    start, goal = (0.3137, 0.4411), (5.4419, 5.1203)
    for algorithm in ("theta", "lazy"):
        path = plan_path(start, goal, [], clearance=0.2, arena=ARENA, resolution=0.05, algorithm=algorithm)
        assert path.shape == (2, 2)
        assert tuple(path[0]) == start and tuple(path[-1]) == goal


def test_path_around_a_wall_is_near_optimal_with_exact_endpoints():
    wall = PolygonObstacle(((2.9, 0.0), (3.1, 0.0), (3.1, 4.5), (2.9, 4.5)))
    start, goal = (1.0, 1.0), (5.0, 1.0)
    space = FreeSpace([(wall, CLEARANCE)], ARENA, CLEARANCE, 0.05)
    for algorithm in ("theta", "lazy"):
        result = search(space, start, goal, algorithm)
        _, best = visibility_shortest_path(space, start, goal)
        assert tuple(result.path[0]) == start and tuple(result.path[-1]) == goal
        assert result.length <= best * 1.002
        assert segment_clearance(result.path, [wall]) >= CLEARANCE - 1e-9


def test_no_corner_cutting_between_diagonal_blocked_cells():
    # Two squares meeting at one corner (2, 2), zero clearance. The straight start-goal segment
    # crosses square a; the shortest exact path squeezes through the corner point (1.89 m). The
    # grid search must not cut between the two diagonal blocked cells there: it goes round.
    a = PolygonObstacle(((1.0, 1.0), (2.0, 1.0), (2.0, 2.0), (1.0, 2.0)))
    b = PolygonObstacle(((2.0, 2.0), (3.0, 2.0), (3.0, 3.0), (2.0, 3.0)))
    space = FreeSpace([(a, 0.0), (b, 0.0)], ARENA, 0.0, 0.05)
    h = space.resolution
    assert not space.grid_line_of_sight(1.5 / h, 2.5 / h, 2.5 / h, 1.5 / h)
    assert space.grid_line_of_sight(1.5 / h, 2.5 / h, 1.9 / h, 2.5 / h)
    start, goal = (1.2, 2.5), (2.5, 1.2)
    _, through_corner = visibility_shortest_path(space, start, goal)
    assert through_corner == pytest.approx(2 * math.hypot(0.8, 0.5))
    for algorithm in ("theta", "lazy"):
        result = search(space, start, goal, algorithm, refine=False)
        assert result.length > through_corner + 0.5
        assert shapely.LineString(result.path).distance(shapely.Point(2.0, 2.0)) > 0.0


def test_walled_off_goal_raises_no_path_error():
    ring = shapely.Point(4.0, 4.0).buffer(1.0).difference(shapely.Point(4.0, 4.0).buffer(0.7))
    for algorithm in ("theta", "lazy"):
        with pytest.raises(NoPathError):
            plan_path((1.0, 1.0), (4.0, 4.0), [ring], clearance=0.1, arena=ARENA, algorithm=algorithm)
    with pytest.raises(NoPathError, match="not in free space"):
        plan_path((1.0, 1.0), (4.0, 4.0), [CircleObstacle((4.0, 4.1), 0.3)], clearance=0.2, arena=ARENA)


def test_bad_input_is_a_value_error():
    with pytest.raises(ValueError, match="radius"):
        plan_path((1, 1), (2, 2), [CircleObstacle((3.0, 3.0), -1.0)], clearance=0.2, arena=ARENA)
    with pytest.raises(ValueError, match="vertices"):
        plan_path((1, 1), (2, 2), [PolygonObstacle(((3.0, 3.0), (4.0, 3.0)))], clearance=0.2, arena=ARENA)
    with pytest.raises(ValueError, match="simple polygon"):
        plan_path((1, 1), (2, 2), [PolygonObstacle(((3.0, 3.0), (4.0, 4.0), (4.0, 3.0), (3.0, 4.0)))],
                  clearance=0.2, arena=ARENA)
    with pytest.raises(ValueError, match="CircleObstacle"):
        plan_path((1, 1), (2, 2), [{"center": [3, 3], "radius": 0.2}], clearance=0.2, arena=ARENA)
    with pytest.raises(ValueError, match="algorithm"):
        plan_path((1, 1), (2, 2), [], clearance=0.2, arena=ARENA, algorithm="astar")
    with pytest.raises(ValueError, match="arena"):
        plan_path((1, 1), (2, 2), [], clearance=0.2, arena=(6.0, -1.0))
    with pytest.raises(ValueError, match="resolution"):
        plan_path((1, 1), (2, 2), [], clearance=0.2, arena=ARENA, resolution=0.0)


@pytest.mark.slow
def test_quality_and_clearance_over_50_random_maps():
    """Mean <= 1.01 x and worst <= 1.03 x the visibility-graph optimum, every path clear; Lazy
    Theta* matches Theta*'s quality with fewer line-of-sight checks."""
    rng = np.random.default_rng(2024)
    ratios = {"theta": [], "lazy": []}
    los = {"theta": [], "lazy": []}
    for _ in range(50):
        obstacles, start, goal = random_map(rng, BENCH_MAPS)
        space = FreeSpace([(ob, CLEARANCE) for ob in obstacles], ARENA, CLEARANCE, 0.05)
        _, best = visibility_shortest_path(space, start, goal)
        for algorithm in ("theta", "lazy"):
            result = search(space, start, goal, algorithm)
            assert np.array_equal(result.path[0], start) and np.array_equal(result.path[-1], goal)
            assert segment_clearance(result.path, obstacles) >= CLEARANCE - 1e-9
            ratios[algorithm].append(result.length / best)
            los[algorithm].append(result.los_checks)
    for algorithm in ("theta", "lazy"):
        r = np.array(ratios[algorithm])
        assert r.min() >= 1.0 - 1e-9  # the reference really is the optimum
        assert r.mean() <= 1.01 and r.max() <= 1.03
    assert abs(np.mean(ratios["lazy"]) - np.mean(ratios["theta"])) <= 0.002
    assert np.mean(los["lazy"]) < 0.4 * np.mean(los["theta"])


def test_random_maps_are_seeded_and_respect_the_gap_filter():
    params = RandomMapParams(n_obstacles=6)
    a = random_map(np.random.default_rng(3), params)
    b = random_map(np.random.default_rng(3), params)
    assert a[0] == b[0] and np.array_equal(a[1], b[1]) and np.array_equal(a[2], b[2])
    assert {type(ob) for ob in a[0]} == {CircleObstacle, PolygonObstacle}
    polys = [inflate(obstacle_shape(ob), params.clearance).polygon for ob in a[0]]
    for i in range(len(polys)):
        for j in range(i + 1, len(polys)):
            d = polys[i].distance(polys[j])
            assert d == 0.0 or d >= params.min_gap


def test_a_gap_narrower_than_a_grid_cell_is_taken_at_the_optimum():
    """A wall whose gap leaves 0.02-0.1 m of free width once both sides are inflated by the
    clearance: the conservative 0.05 m grid sees it closed and goes round the wall's end (1.26x
    the optimum or more); search falls back on the exact visibility graph and takes the gap."""
    for gap in (0.42, 0.45, 0.5):
        wall = [shapely.box(2.8, 0.0, 3.2, 2.9), shapely.box(2.8, 2.9 + gap, 3.2, 5.0)]
        space = lambda: FreeSpace([(ob, CLEARANCE) for ob in wall], ARENA, CLEARANCE, 0.05)
        start, goal = (1.0, 2.0), (5.0, 4.5)
        _, best = visibility_shortest_path(space(), start, goal)
        bare = search(space(), start, goal, refine=False)
        assert bare.length > 1.25 * best  # the grid's detour over the wall's end
        result = search(space(), start, goal)
        assert result.length == pytest.approx(best, rel=1e-12)
        assert np.array_equal(result.path[0], start) and np.array_equal(result.path[-1], goal)
        assert segment_clearance(result.path, wall) >= CLEARANCE - 1e-9
        at_wall = (result.path[:, 0] > 2.5) & (result.path[:, 0] < 3.5)
        assert at_wall.any() and result.path[at_wall, 1].max() < 2.9 + gap  # through the gap, not over the end
    # Where the gap is the only way, the grid alone finds none; search still does.
    wall = [shapely.box(2.8, 0.0, 3.2, 2.9), shapely.box(2.8, 3.32, 3.2, 6.0)]
    path = plan_path((1.0, 2.0), (5.0, 4.5), wall, clearance=CLEARANCE, arena=ARENA)
    assert segment_clearance(path, wall) >= CLEARANCE - 1e-9 and path[:, 0].min() == 1.0


@pytest.mark.slow
def test_within_one_percent_of_the_optimum_on_maps_with_slivers():
    """Maps without the narrow-gap filter (the benchmark's worst case was 1.53x before the exact
    fallback): every refined path within 1.01x the visibility-graph optimum."""
    rng = np.random.default_rng(7)
    params = RandomMapParams(min_gap=0.0)
    worst = 0.0
    for _ in range(40):
        obstacles, start, goal = random_map(rng, params)
        space = FreeSpace([(ob, CLEARANCE) for ob in obstacles], ARENA, CLEARANCE, 0.05)
        try:
            _, best = visibility_shortest_path(space, start, goal)
        except NoPathError:
            continue
        result = search(FreeSpace([(ob, CLEARANCE) for ob in obstacles], ARENA, CLEARANCE, 0.05), start, goal)
        assert segment_clearance(result.path, obstacles) >= CLEARANCE - 1e-9
        worst = max(worst, result.length / best)
    assert 1.0 - 1e-9 <= worst <= 1.01
