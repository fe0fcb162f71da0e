"""Proper points (docs/method.md#proper-points) and the paper's two runs (issue 4)."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
import shapely.affinity
import yaml

from controllers.planning import Formation, NoFormationError, assign_robots, proper_points
from controllers.planning.approach import approach_space
from controllers.planning.formation import PAPER_FORMATION, ccw_vertices, formation_candidates, ranked_formations
from envs.transport.formation import disc_clearances
from controllers.planning.theta_star import search
from envs.transport.params import PAPER_ROBOT
from envs.transport.scenario import CircleObstacle

R = PAPER_ROBOT.radius
K, DELTA = PAPER_FORMATION.k, PAPER_FORMATION.delta
SCENARIOS = Path(__file__).resolve().parents[1] / "envs" / "transport" / "scenarios"

SHAPES = {
    "triangle": [[0, 0], [1.6, 0], [0.5, 1.2]],
    "right_triangle": [[0, 0], [1.5, 0], [0, 1.5]],
    "rectangle": [[0, 0], [1.6, 0], [1.6, 0.8], [0, 0.8]],
    "pentagon": [[0, 0], [1.3, -0.2], [1.8, 0.6], [1.0, 1.3], [0.1, 0.9]],
    "hexagon": [[math.cos(a) * 0.9, math.sin(a) * 0.9] for a in np.arange(6) * math.pi / 3],
    "L": [[0, 0], [1.6, 0], [1.6, 0.5], [0.5, 0.5], [0.5, 1.4], [0, 1.4]],
    "U": [[0, 0], [1.8, 0], [1.8, 1.0], [1.3, 1.0], [1.3, 0.45], [0.5, 0.45], [0.5, 1.0], [0, 1.0]],
    "T": [[0, 0], [1.8, 0], [1.8, 0.4], [1.15, 0.4], [1.15, 1.3], [0.65, 1.3], [0.65, 0.4], [0, 0.4]],
    "notched": [[0, 0], [1.4, 0], [1.4, 0.7], [0.9, 0.7], [0.7, 0.45], [0.5, 0.7], [0, 0.7]],
}
DIRECTIONS = [(math.cos(a), math.sin(a)) for a in np.arange(8) * math.pi / 4]


def check_invariants(f: Formation, vertices) -> None:
    poly = shapely.Polygon(ccw_vertices(vertices))
    q1, q2 = f.followers
    u = f.direction
    assert abs(np.hypot(*u) - 1) < 1e-12
    for q in (q1, q2):  # followers at distance R from the boundary, never inside
        assert not poly.contains(shapely.Point(q))
        assert poly.distance(shapely.Point(q)) == pytest.approx(R, abs=1e-9)
    assert not poly.contains(shapely.Point(f.leader))
    assert poly.distance(shapely.Point(f.leader)) >= R - 1e-9  # leader never penetrates
    m = 0.5 * (q1 + q2)
    assert abs((q2 - q1) @ u) < 1e-9  # u is perpendicular to q1 q2 (Eqs. 16, 24-25)
    if f.kind == "same_edge" or (f.kind == "notch" and f.edges[0] == f.edges[1]):
        j = f.edges[0]
        V = ccw_vertices(vertices)
        edge = np.hypot(*(V[(j + 1) % len(V)] - V[j]))
        k_j = min(K, edge - 2 * R)  # the paper's k, shrunk on short edges
        assert k_j >= PAPER_FORMATION.k_min - 1e-12
        assert np.hypot(*(q2 - q1)) == pytest.approx(k_j + 2 * R)  # |q1 q2| = k + 2R
        C = 0.5 * (V[j] + V[(j + 1) % len(V)])
        assert np.hypot(*(q1 - C)) == pytest.approx(np.hypot(*(q2 - C)))  # symmetric about C_j
        depth = float(np.max((V - C) @ u))
        assert f.apex_distance == pytest.approx(depth + 2 * R + DELTA)  # Eq. 15
    if f.kind != "notch":  # the apex at d_f along u
        assert np.allclose(f.leader, m + f.apex_distance * u)
        # the leader's disc is delta ahead of the object's farthest point along u
        V = ccw_vertices(vertices)
        assert float(np.max((V - f.leader) @ u)) == pytest.approx(-(R + DELTA), abs=1e-9)
    else:  # nested: touches both notch edges (Eq. 8)
        assert poly.distance(shapely.Point(f.leader)) == pytest.approx(R, abs=1e-9)
        assert (f.leader - m) @ u < f.apex_distance
    pts = f.points
    for a in range(3):
        for b in range(a + 1, 3):
            assert np.hypot(*(pts[a] - pts[b])) >= 2 * R + PAPER_FORMATION.k_min - 1e-9


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_invariants_on_every_selected_formation(name):
    vertices = SHAPES[name]
    kinds = set()
    for d in DIRECTIONS:
        try:
            f = proper_points(vertices, R, d)
        except NoFormationError:
            continue
        check_invariants(f, vertices)
        kinds.add(f.kind)
        # best match: no feasible candidate has a direction closer to d
        feasible = [c for c in formation_candidates(vertices, R)
                    if shapely.Polygon(ccw_vertices(vertices)).distance(shapely.MultiPoint(c.points)) >= R - 1e-9
                    and min(np.hypot(*(c.points[i] - c.points[j])) for i, j in ((0, 1), (0, 2), (1, 2))) >= 2 * R - 1e-9]
        assert f.direction @ np.asarray(d) >= max(c.direction @ np.asarray(d) for c in feasible) / np.hypot(*d) - 1e-9
    assert kinds, f"{name}: no direction gave a formation"
    if name in ("U", "notched"):
        assert "notch" in kinds


def test_rectangle_different_edges_is_rejected_as_a_squeeze():
    # followers on opposite parallel sides push nowhere along u (docs/method.md#push-caveat)
    cands = formation_candidates(SHAPES["rectangle"], R)
    assert all(c.kind != "different_edges" for c in cands)
    # a square with edges under 2R + k_min has no formation at all; at 0.6 m it gets k = 0.3 m
    with pytest.raises(NoFormationError):
        proper_points([[0, 0], [0.34, 0], [0.34, 0.34], [0, 0.34]], R, (1, 0))
    f = proper_points([[0, 0], [0.6, 0], [0.6, 0.6], [0, 0.6]], R, (1, 0))
    assert f.kind == "same_edge" and np.hypot(*(f.followers[1] - f.followers[0])) == pytest.approx(0.6)


def test_obstacles_and_walls_exclude_candidates():
    vertices = SHAPES["rectangle"]
    free = proper_points(vertices, R, (0, 1))
    assert free.kind == "same_edge" and np.allclose(free.direction, [0, 1])
    # an obstacle on the followers' side forces another formation, clear of it
    blocker = CircleObstacle((0.25, -0.5), 0.2)
    f = proper_points(vertices, R, (0, 1), obstacles=[blocker])
    assert not np.allclose(f.direction, [0, 1])
    d = np.hypot(*(f.points - [0.25, -0.5]).T) - 0.2 - R
    assert d.min() >= PAPER_FORMATION.obstacle_margin - 1e-9
    with pytest.raises(NoFormationError):
        proper_points(np.asarray(vertices) + 0.05, R, (0, 1), arena=(1.7, 0.9))


def test_bad_input():
    with pytest.raises(ValueError, match="simple polygon"):
        proper_points([[0, 0], [1, 1], [1, 0], [0, 1]], R, (1, 0))
    with pytest.raises(ValueError, match="direction"):
        proper_points(SHAPES["rectangle"], R, (0, 0))
    with pytest.raises(ValueError, match="k must"):
        proper_points(SHAPES["rectangle"], R, (0, 1), k=-1.0)


PAPER = {
    # name: (paper's points in robot order [leader, robot 1, robot 2], kind, distances we state [m])
    "paper_convex": ([[1.8, 1.7], [1.2, 0.2], [1.0, 1.1]], "same_edge", [0.247, 0.295, 0.295]),
    "paper_concave": ([[1.9, 1.8], [2.5, 1.0], [1.4, 1.0]], "notch", [0.0, 0.0, 0.0]),
}


@pytest.mark.parametrize("name", sorted(PAPER))
def test_paper_runs_reproduce_the_proper_points(name):
    sc = yaml.safe_load((SCENARIOS / f"{name}.yaml").read_text())
    V = np.asarray(sc["object"]["vertices"], dtype=float)
    poly = shapely.Polygon(V)
    starts = np.asarray(sc["robots"], dtype=float)
    obstacles = [CircleObstacle(tuple(o["center"]), o["radius"]) for o in sc.get("obstacles") or []]
    arena = sc["arena"]
    goal = np.asarray(sc["goal"], dtype=float)
    centroid = np.asarray(poly.centroid.coords[0])
    f = proper_points(V, R, goal - centroid, obstacles=obstacles, arena=arena)
    perm = assign_robots(starts, f.points, obstacles, arena, V, R)
    assert perm[0] == 0
    got = f.points[list(perm)]
    paper, kind, stated = PAPER[name]
    assert f.kind == kind
    dist = np.hypot(*(got - np.asarray(paper)).T)
    assert dist == pytest.approx(stated, abs=0.001)
    check_invariants(f, V)
    # the scenario stays valid: object clear of the robots, obstacles and walls, at start and goal
    assert shapely.distance(poly, shapely.points(starts[:, :2])).min() >= R
    goal_poly = shapely.affinity.translate(poly, *(goal - centroid))
    box = shapely.box(0, 0, *arena)
    assert box.contains(poly) and box.contains(goal_poly)
    for ob in obstacles:
        disc = shapely.Point(ob.center).buffer(ob.radius)
        assert not disc.intersects(poly) and not disc.intersects(goal_poly)


def test_assignment_minimises_total_path_length():
    V = (np.asarray(SHAPES["rectangle"]) + [2.0, 2.0]).tolist()
    f = proper_points(V, R, (1, 0))
    starts = np.array([[0.8, 2.4, 0.0], [5.0, 2.4, 0.0], [0.8, 1.0, 0.0]])
    space = approach_space(V, [], (6.0, 6.0), R)
    cost = {(i, j): search(space, starts[i, :2], f.points[j]).length for i in range(3) for j in range(3)}

    def total(perm):
        return sum(cost[(i, perm[i])] for i in range(3))

    perms = list(itertools.permutations(range(3)))
    free = assign_robots(starts, f.points, [], (6.0, 6.0), V, R, pin_leader=False)
    pinned = assign_robots(starts, f.points, [], (6.0, 6.0), V, R, pin_leader=True)
    assert total(free) == pytest.approx(min(total(p) for p in perms))
    assert pinned[0] == 0
    assert total(pinned) == pytest.approx(min(total(p) for p in perms if p[0] == 0))
    # the example is one where pinning the leader costs something
    assert total(pinned) > total(free) + 0.1


def test_an_object_narrower_than_two_robots_gets_the_corner_formations_only_on_request():
    # A 0.3 m square (the hard suite's small_square): no edge holds two followers (0.35 m needed)
    # and opposite edges only squeeze, so the paper's construction has nothing; with
    # corners=True the followers stand R outside the centres of two adjacent edges and push
    # along the corner's bisector, 45 deg into both edges.
    square = [[0.0, 0.0], [0.3, 0.0], [0.3, 0.3], [0.0, 0.3]]
    assert formation_candidates(square, R) == []
    with pytest.raises(NoFormationError):
        ranked_formations(square, R, (0.0, 1.0))
    found = ranked_formations(square, R, (1.0, 1.0), corners=True)
    assert len(found) == 4 and {f.kind for f in found} == {"different_edges"}
    best = found[0]
    assert np.allclose(best.direction, np.array([1.0, 1.0]) / math.sqrt(2), atol=1e-12)
    assert {tuple(np.round(q, 9)) for q in best.followers} == {(0.15, -0.15), (-0.15, 0.15)}
    obj, pair = disc_clearances(best, square, R)
    assert obj == pytest.approx(0.0, abs=1e-12) and pair >= PAPER_FORMATION.k_min
    # on a larger rectangle the corner candidates come on top of the paper's, never instead
    rect = SHAPES["rectangle"]
    assert len(formation_candidates(rect, R, corners=True)) == len(formation_candidates(rect, R)) + 4
