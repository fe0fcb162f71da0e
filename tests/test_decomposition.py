"""Convex decomposition: the Python port of Chipmunk's equals pymunk's bit for bit, degenerate
pieces are dropped, and the polygons that aborted or crashed the process build a world.

Whatever could abort the interpreter (Chipmunk's SIGABRT, a segmentation fault) runs in a
subprocess (``tests.polygon_fuzz --scenario``), so that it fails the test instead of killing
pytest.
"""

from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys

import numpy as np
import pymunk
import pytest
from pymunk import autogeometry
from shapely.geometry import Polygon

from envs.transport import geometry
from envs.transport.decomposition import PIECE_AREA_FRACTION, _split, chipmunk_decomposition, convex_pieces
from envs.transport.generator import _concave_template
from envs.transport.scenario import load_scenario
from tests.polygon_fuzz import draw, star
from tests.test_physics import SHAPES

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def alternating_star(n: int, outer: float, inner: float, centre=(0.0, 0.0)) -> np.ndarray:
    """n vertices at even angles, radii alternating outer, inner [m] (CCW)."""
    angles = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
    radii = np.where(np.arange(n) % 2 == 0, outer, inner)
    return np.column_stack([centre[0] + radii * np.cos(angles), centre[1] + radii * np.sin(angles)])


def pymunk_pieces(vertices: np.ndarray) -> list[np.ndarray]:
    closed = [tuple(p) for p in vertices] + [tuple(vertices[0])]
    return [np.array([tuple(p) for p in piece[:-1]]) for piece in autogeometry.convex_decomposition(closed, 0.0)]


def clean_polygons() -> list[np.ndarray]:
    """The concave shapes the env uses (test shapes, the generator's four families at several
    draws, the paper's concave object) and seeded random stars, at three offsets."""
    rng = np.random.default_rng(5)
    shapes = [np.array(v, dtype=float) for v in SHAPES.values()]
    shapes += [_concave_template(rng, kind) for kind in ("L", "T", "U", "notched") for _ in range(10)]
    shapes += [np.array(load_scenario("paper_concave", robot_radius=0.15).object_vertices)]
    shapes += [star(rng, int(rng.integers(5, 80)), alternate=bool(k % 2)) for k in range(60)]
    out = []
    for k, shape in enumerate(shapes):
        offset = (0.0, 0.0) if k % 3 == 0 else ((2.5, 1.0) if k % 3 == 1 else (7.0, 7.0))
        out.append(np.array(geometry.as_counter_clockwise(shape + offset)))
    return out


def test_port_gives_pymunks_pieces_bit_for_bit():
    compared = 0
    for vertices in clean_polygons():
        mine = chipmunk_decomposition(vertices)
        assert mine is not None
        theirs = pymunk_pieces(vertices)
        assert len(mine) == len(theirs)
        for a, b in zip(mine, theirs):
            assert a.shape == b.shape and np.array_equal(a, b)
        compared += 1
    assert compared == 5 + 40 + 1 + 60


def test_convex_pieces_of_a_clean_polygon_are_chipmunks():
    # convex_pieces keeps the decomposition the world always had for the env's shapes.
    for vertices in clean_polygons()[:46]:
        pieces = convex_pieces(vertices)
        theirs = pymunk_pieces(vertices)
        assert len(theirs) > 1 and len(pieces) == len(theirs)
        assert all(np.array_equal(a, b) for a, b in zip(pieces, theirs))


def test_port_follows_chipmunk_past_the_last_edge_of_the_input():
    # The 96th fuzz draw of seed 1 (130 vertices: an L with points along its edges): its first
    # Steiner point's index (count - 1) + t rounds up to count, and C reads the vertex after
    # the last, which in pymunk's closed polyline is the first again (defined, reproduced).
    rng = np.random.default_rng(1)
    for _ in range(96):
        poly = draw(rng)
    vertices = np.array(geometry.as_counter_clockwise(poly))
    points = [tuple(map(float, p)) for p in vertices]
    hull = [(p.x, p.y) for p in autogeometry.to_convex_hull(points, 0.0)[:-1]]
    assert len(vertices) == 130 and _split(points, hull, top=False) is None
    mine, theirs = chipmunk_decomposition(vertices), pymunk_pieces(vertices)
    assert len(mine) == len(theirs) and all(np.array_equal(a, b) for a, b in zip(mine, theirs))


def test_port_reports_the_star_that_crashes_pymunk():
    # A regular 300-vertex star (radii 1 and 0.2 m) at (7, 7): pymunk's C decomposition
    # recurses without end on it (segmentation fault, pymunk 7.4); the port says so.
    vertices = alternating_star(300, 1.0, 0.2, (7.0, 7.0))
    assert geometry.polygon_problem(vertices) is None
    assert chipmunk_decomposition(vertices) is None
    pieces = convex_pieces(vertices)  # the triangulation instead
    assert sum(Polygon(p).area for p in pieces) == pytest.approx(Polygon(vertices).area, rel=1e-9)
    assert len(pieces) == 298


def test_degenerate_pieces_are_dropped_and_every_moment_is_positive():
    # A 200-vertex star (radii 0.5, 0.2 m, centred on its centroid) whose decomposition holds a
    # piece of three points within 1e-14 m (area 3e-30 m^2, pymunk moment -inf): Chipmunk
    # aborted the process on it ("Moment of Inertia must be positive").
    vertices = alternating_star(200, 0.5, 0.2)
    vertices = vertices - np.array(geometry.polygon_centroid(vertices))
    raw = chipmunk_decomposition(vertices)
    areas = np.array([Polygon(p).area for p in raw])
    assert areas.min() < 1e-20 * Polygon(vertices).area
    pieces = convex_pieces(vertices)
    assert len(pieces) == len(raw) - int((areas <= PIECE_AREA_FRACTION * Polygon(vertices).area).sum())
    assert sum(Polygon(p).area for p in pieces) == pytest.approx(Polygon(vertices).area, rel=1e-9)
    for p in pieces:
        moment = pymunk.moment_for_poly(1.0, [tuple(q) for q in p])
        assert 0.0 < moment < math.inf
        assert Polygon(p).area > PIECE_AREA_FRACTION * Polygon(vertices).area


def test_degenerate_polygon_raises():
    with pytest.raises(ValueError, match="convex_pieces: the convex polygon of area 0 m\\^2 is degenerate"):
        convex_pieces(np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]))


def run_scenario(tmp_path, scenario: dict) -> tuple[int, str]:
    """Run ``scenario`` through ``tests.polygon_fuzz --scenario`` in a subprocess: (exit code,
    result line: ``OK 0``, ``REJECTED 0 <message>`` or ``FAIL 0 <why>``)."""
    path = tmp_path / "scenario.json"
    path.write_text(json.dumps(scenario))
    env = dict(os.environ, PYTHONPATH=ROOT)
    proc = subprocess.run([sys.executable, "-m", "tests.polygon_fuzz", "--scenario", str(path)],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    lines = proc.stdout.splitlines()
    return proc.returncode, (lines[-1] if lines else proc.stderr[-500:])


def star_scenario(vertices: np.ndarray, as_obstacle: bool = False) -> dict:
    """The star as the object (robot_0 1 cm right of its rightmost tip, facing it) or as an
    obstacle (robot_0 likewise), with a small square as the other of the two."""
    tip = vertices[np.argmax(vertices[:, 0])]
    robots = [[float(tip[0]) + 0.16, float(tip[1]), math.pi], [1.2, 0.4, 0.0], [2.0, 0.4, 0.0]]
    square = [[0.5, 5.0], [1.0, 5.0], [1.0, 5.5], [0.5, 5.5]]
    if as_obstacle:
        return {"arena": [10.0, 10.0], "object": {"vertices": square, "mass": 3.0}, "robots": robots,
                "obstacles": [{"vertices": vertices.tolist()}], "goal": [2.0, 8.0]}
    return {"arena": [10.0, 10.0], "object": {"vertices": vertices.tolist(), "mass": 3.0},
            "robots": robots, "goal": [3.0, 6.5]}


@pytest.mark.parametrize("as_obstacle", [False, True], ids=["object", "obstacle"])
def test_500_vertex_star_builds_and_steps_in_a_subprocess(tmp_path, as_obstacle):
    # The valid 500-vertex star (radii 0.5, 0.2 m) that aborted reset() with SIGABRT.
    vertices = alternating_star(500, 0.5, 0.2, (3.0, 3.0) if not as_obstacle else (7.0, 7.0))
    code, line = run_scenario(tmp_path, star_scenario(vertices, as_obstacle))
    assert (code, line) == (0, "OK 0")


def test_star_that_crashed_pymunk_builds_in_a_subprocess(tmp_path):
    code, line = run_scenario(tmp_path, star_scenario(alternating_star(300, 1.0, 0.2, (7.0, 7.0)), True))
    assert (code, line) == (0, "OK 0")


@pytest.mark.parametrize("gap, expected", [
    (0.0, r"REJECTED 0 object\.vertices vertex 101 repeats vertex 100"),
    (1e-12, r"REJECTED 0 object\.vertices vertex 101 repeats vertex 100"),
    (1e-8, r"OK 0"),  # 10 nm apart: a valid (if odd) polygon
])
def test_500_vertex_star_with_duplicate_points_loads_or_raises_in_a_subprocess(tmp_path, gap, expected):
    # Vertices 100, 250 and 400 doubled, the copy ``gap`` along the edge to the next vertex.
    vertices = alternating_star(500, 0.5, 0.2, (3.0, 3.0))
    at = np.array([100, 250, 400])
    edge = vertices[at + 1] - vertices[at]
    copies = vertices[at] + gap * edge / np.hypot(edge[:, 0], edge[:, 1])[:, None]
    doubled = np.insert(vertices, at + 1, copies, axis=0)
    code, line = run_scenario(tmp_path, star_scenario(doubled))
    assert code == 0
    assert re.fullmatch(expected, line), line
