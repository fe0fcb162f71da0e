"""Scenario schema, validation and built-ins (envs/transport/scenario.py), and the random
generator (envs/transport/generator.py)."""

from __future__ import annotations

import copy
import dataclasses
import math
import pickle
from collections import Counter

import numpy as np
import pytest
import shapely
import shapely.affinity
import yaml
from shapely.geometry import LineString, Point, Polygon

from envs.transport import geometry
from envs.transport.generator import DEFAULT_RANDOM_PARAMS, RandomScenarioParams, random_scenario
from envs.transport.params import PAPER_ROBOT
from envs.transport.scenario import (
    BUILTIN_NAMES,
    DEFAULT_DENSITY,
    DEFAULT_FRICTION,
    DEFAULT_GOAL_TOLERANCE,
    GENERATOR_KINDS,
    RANDOM_KINDS,
    WIDE_KINDS,
    CircleObstacle,
    PolygonObstacle,
    Scenario,
    load_scenario,
)

R = PAPER_ROBOT.radius
N_RANDOM = 200

# A valid scenario: a 1 m x 0.5 m box object (centroid (3, 1.25)) in a 6 x 6 arena.
BASE = {
    "arena": [6.0, 6.0],
    "object": {"vertices": [[2.5, 1.0], [3.5, 1.0], [3.5, 1.5], [2.5, 1.5]], "mass": 3.0,
               "friction": 0.4},
    "robots": [[0.5, 0.5, 0.0], [1.0, 0.5, 0.0], [1.5, 0.5, 0.0]],
    "obstacles": [{"center": [5.0, 5.0], "radius": 0.3},
                  {"vertices": [[4.5, 2.5], [5.5, 2.5], [5.5, 3.0], [4.5, 3.0]]}],
    "goal": [3.0, 4.0],
    "goal_tolerance": 0.1,
}


def load(data):
    return load_scenario(data, robot_radius=R)


def edited(**changes):
    """BASE with dotted-path changes, e.g. edited(**{"object.mass": -1})."""
    data = copy.deepcopy(BASE)
    for path, value in changes.items():
        *parents, last = path.split(".")
        node = data
        for key in parents:
            node = node[int(key)] if isinstance(node, list) else node[key]
        if isinstance(node, list):
            node[int(last)] = value
        elif value is _DELETE:
            del node[last]
        else:
            node[last] = value
    return data


_DELETE = object()


# ---------------------------------------------------------------------------- loading


@pytest.mark.parametrize("name", ["paper_convex", "paper_concave"])
def test_builtins_load_with_paper_robot_starts(name):
    scenario = load_scenario(name, robot_radius=R)
    assert scenario.name == name
    # docs/method.md#paper-runs: both runs start from these poses, the first the leader.
    assert scenario.robots == ((0.2, 1.7, 0.0), (0.2, 0.2, 0.0), (0.2, 1.0, 0.0))
    assert scenario.kind == ("convex" if name == "paper_convex" else "concave")
    assert geometry.signed_area(scenario.object_vertices) > 0


def test_paper_concave_keeps_its_two_obstacles():
    scenario = load_scenario("paper_concave", robot_radius=R)
    centres = [o.center for o in scenario.obstacles]
    assert centres == [(0.7, 2.6), (0.7, 3.5)]


@pytest.mark.parametrize("family", ["random", "push", "push_turn"])
def test_families_are_not_loadable(family):
    assert family in BUILTIN_NAMES
    with pytest.raises(ValueError, match=f"scenario '{family}' is a family.*draw_scenario\\('{family}'"):
        load_scenario(family, robot_radius=R)


def test_missing_file_names_the_path(tmp_path):
    missing = tmp_path / "nope.yaml"
    with pytest.raises(ValueError, match="nope.yaml"):
        load_scenario(missing, robot_radius=R)
    with pytest.raises(ValueError, match="nope.yaml"):
        load_scenario(str(missing), robot_radius=R)


def test_bad_yaml_and_non_mapping_are_value_errors(tmp_path):
    broken = tmp_path / "broken.yaml"
    broken.write_text("arena: [6, 6\n")
    with pytest.raises(ValueError, match="broken.yaml.*not valid YAML"):
        load_scenario(broken, robot_radius=R)
    listy = tmp_path / "listy.yaml"
    listy.write_text("- 1\n- 2\n")
    with pytest.raises(ValueError, match="mapping"):
        load_scenario(listy, robot_radius=R)
    with pytest.raises(ValueError, match="built-in name"):
        load_scenario(42, robot_radius=R)


def test_yaml_path_and_dict_give_the_same_scenario(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text(yaml.safe_dump(BASE))
    from_path = load_scenario(path, robot_radius=R)
    from_dict = load_scenario(dict(BASE, name="mine"), robot_radius=R)
    assert from_path == from_dict
    assert from_path.name == "mine"  # the file's stem when the file gives no name


@pytest.mark.parametrize("name", ["paper_convex", "paper_concave"])
def test_to_dict_round_trips_builtins_through_dict_and_yaml(name, tmp_path):
    scenario = load_scenario(name, robot_radius=R)
    assert load(scenario.to_dict()) == scenario
    path = tmp_path / "copy.yaml"
    path.write_text(yaml.safe_dump(scenario.to_dict()))
    assert load_scenario(path, robot_radius=R) == scenario


def test_scenario_is_hashable_and_picklable():
    scenario = load(BASE)
    twin = load(copy.deepcopy(BASE))
    assert hash(scenario) == hash(twin) and len({scenario, twin}) == 1
    assert pickle.loads(pickle.dumps(scenario)) == scenario
    assert all(type(c) is float for v in scenario.object_vertices for c in v)


def test_obstacle_dicts_are_the_schema_format():
    scenario = load(BASE)
    assert scenario.obstacle_dicts() == [
        {"center": [5.0, 5.0], "radius": 0.3},
        {"vertices": [[4.5, 2.5], [5.5, 2.5], [5.5, 3.0], [4.5, 3.0]]},
    ]
    assert isinstance(scenario.obstacles[0], CircleObstacle)
    assert isinstance(scenario.obstacles[1], PolygonObstacle)


def test_defaults_apply_when_optional_keys_are_absent():
    data = edited(**{"object.mass": _DELETE, "object.friction": _DELETE,
                     "goal_tolerance": _DELETE, "obstacles": _DELETE})
    scenario = load(data)
    assert scenario.object_mass == pytest.approx(DEFAULT_DENSITY * 0.5)  # 1 m x 0.5 m
    assert scenario.object_friction == DEFAULT_FRICTION
    assert scenario.goal_tolerance == DEFAULT_GOAL_TOLERANCE
    assert scenario.obstacles == ()
    assert scenario.name == "custom"


def test_mass_from_density_times_area():
    data = edited(**{"object.mass": _DELETE, "object.density": 2.5})
    assert load(data).object_mass == pytest.approx(2.5 * 0.5, rel=1e-12)
    # An L of area 0.75 m^2 (unit square minus a quarter).
    data["object"]["vertices"] = [[2, 1], [3, 1], [3, 1.5], [2.5, 1.5], [2.5, 2], [2, 2]]
    assert load(data).object_mass == pytest.approx(2.5 * 0.75, rel=1e-12)


def test_clockwise_vertices_are_normalised_to_counter_clockwise():
    clockwise = [[2.5, 1.0], [2.5, 1.5], [3.5, 1.5], [3.5, 1.0]]
    obstacle_cw = [[4.5, 2.5], [4.5, 3.0], [5.5, 3.0], [5.5, 2.5]]
    data = edited(**{"object.vertices": clockwise, "obstacles.1.vertices": obstacle_cw})
    scenario = load(data)
    assert scenario.object_vertices == tuple(tuple(v) for v in reversed(clockwise))
    assert geometry.signed_area(scenario.object_vertices) == pytest.approx(0.5)
    assert geometry.signed_area(scenario.obstacles[1].vertices) == pytest.approx(0.5)
    # Already counter-clockwise input keeps its order.
    assert load(BASE).object_vertices == tuple(tuple(v) for v in BASE["object"]["vertices"])


def test_touching_is_allowed():
    # Robot discs exactly touching each other, the object's bottom edge and the left wall.
    data = edited(robots=[[R, 1.0 - R, 0.0], [2.8, 1.0 - R, 0.0], [2.8 + 2 * R, 1.0 - R, 0.0]])
    assert load(data).robots[1] == (2.8, 1.0 - R, 0.0)


# ---------------------------------------------------------------------------- validation

BOWTIE = [[2.5, 1.0], [3.5, 1.5], [3.5, 1.0], [2.5, 1.5]]

INVALID = {
    # Polygons.
    "object self-intersecting": (edited(**{"object.vertices": BOWTIE}),
                                 r"object\.vertices .*(?i:self-intersection)"),
    "object two vertices": (edited(**{"object.vertices": [[2, 1], [3, 1]]}),
                            r"object\.vertices needs at least 3 vertices"),
    "object repeated vertex": (edited(**{"object.vertices": [[2, 1], [3, 1], [3, 1], [3, 2]]}),
                               r"object\.vertices vertex 2 repeats vertex 1"),
    "object closed ring": (edited(**{"object.vertices": [[2, 1], [3, 1], [3, 2], [2, 1]]}),
                           r"object\.vertices vertex 0 repeats vertex 3 \(do not repeat"),
    "object two distinct": (edited(**{"object.vertices": [[2, 1], [3, 1], [2, 1], [3, 1]]}),
                            r"object\.vertices needs at least 3 distinct"),
    "object collinear": (edited(**{"object.vertices": [[2, 1], [3, 1], [4, 1]]}),
                         r"object\.vertices is degenerate: area"),
    "object sliver": (edited(**{"object.vertices": [[2, 1], [3, 1], [2.5, 1 + 1e-7]]}),
                      r"object\.vertices is degenerate"),
    "object nan": (edited(**{"object.vertices": [[2, 1], [math.nan, 1], [3, 2]]}),
                   r"object\.vertices\[1\]\[0\] must be finite"),
    "object inf": (edited(**{"object.vertices": [[2, 1], [3, math.inf], [3, 2]]}),
                   r"object\.vertices\[1\]\[1\] must be finite"),
    "object vertex not a pair": (edited(**{"object.vertices": [[2, 1], [3, 1, 0], [3, 2]]}),
                                 r"object\.vertices\[1\] must be a list of 2"),
    "obstacle self-intersecting": (edited(**{"obstacles.1.vertices": [
        [4.5, 2.5], [5.5, 3.0], [5.5, 2.5], [4.5, 3.0]]}),
        r"obstacles\[1\]\.vertices .*(?i:self-intersection)"),
    # Robots.
    "two robots": (edited(robots=BASE["robots"][:2]), r"robots must be .*exactly 3.*got 2"),
    "four robots": (edited(robots=BASE["robots"] + [[2.0, 0.5, 0.0]]),
                    r"robots must be .*exactly 3.*got 4"),
    "robot pose of 2": (edited(**{"robots.1": [1.0, 0.5]}), r"robots\[1\] must be a list of 3"),
    "robot theta string": (edited(**{"robots.1": [1.0, 0.5, "up"]}),
                           r"robots\[1\]\[2\] must be a number"),
    "robots overlap": (edited(**{"robots.1": [0.5 + 2 * R - 0.01, 0.5, 0.0]}),
                       r"robots\[0\] and robots\[1\] overlap"),
    # Centre outside the polygon but the disc crosses its bottom edge.
    "robot overlaps object": (edited(**{"robots.2": [3.0, 1.0 - R + 0.02, 0.0]}),
                              r"robots\[2\] overlaps the object"),
    "robot overlaps circle": (edited(**{"robots.1": [5.0, 5.0 - 0.3 - R + 0.01, 0.0]}),
                              r"robots\[1\] overlaps obstacles\[0\]"),
    "robot overlaps polygon": (edited(**{"robots.1": [5.0, 2.5 - R + 0.01, 0.0]}),
                               r"robots\[1\] overlaps obstacles\[1\]"),
    # Centre inside the arena, disc across the left wall.
    "robot outside arena": (edited(**{"robots.1": [R - 0.01, 3.0, 0.0]}),
                            r"robots\[1\].*outside the arena"),
    # Arena and containment.
    "arena of 1": (edited(arena=[6.0]), r"arena must be a list of 2"),
    "arena negative": (edited(arena=[-6.0, 6.0]), r"arena\[0\] must be > 0"),
    "object outside arena": (edited(**{"object.vertices": [[5.5, 1], [6.5, 1], [6.5, 2]]}),
                             r"object\.vertices.*outside the arena"),
    "circle outside arena": (edited(**{"obstacles.0.center": [5.9, 5.0]}),
                             r"obstacles\[0\].*outside the arena"),
    "polygon outside arena": (edited(**{"obstacles.1.vertices": [
        [5.5, 2.5], [6.5, 2.5], [6.5, 3.0]]}), r"obstacles\[1\].*outside the arena"),
    "goal outside arena": (edited(goal=[3.0, 6.5]), r"goal \(3, 6.5\) is outside the arena"),
    # Goal point inside the arena, but the object centred there crosses the top wall.
    "goal pose outside arena": (edited(goal=[3.0, 5.9]), r"goal: the object .*outside the arena"),
    # Goal point 0.72 m from the disc's centre (radius 0.3), but the object's corner reaches it.
    "goal pose hits obstacle": (edited(goal=[4.4, 4.6]),
                                r"goal: the object .*intersects obstacles\[0\]"),
    "object hits obstacle": (edited(**{"obstacles.0.center": [3.7, 1.25]}),
                             r"obstacles\[0\] intersects the object"),
    # Types and ranges.
    "radius zero": (edited(**{"obstacles.0.radius": 0.0}), r"obstacles\[0\]\.radius must be > 0"),
    "radius negative": (edited(**{"obstacles.0.radius": -0.2}),
                        r"obstacles\[0\]\.radius must be > 0"),
    "circle without radius": (edited(obstacles=[{"center": [5.0, 5.0]}]),
                              r"obstacles\[0\]: missing key 'radius'"),
    "obstacle not a mapping": (edited(obstacles=[[5.0, 5.0, 0.3]]),
                               r"obstacles\[0\] must be a mapping"),
    "mass zero": (edited(**{"object.mass": 0.0}), r"object\.mass must be > 0"),
    "mass bool": (edited(**{"object.mass": True}), r"object\.mass must be a number"),
    "density negative": (edited(**{"object.mass": _DELETE, "object.density": -1.0}),
                         r"object\.density must be > 0"),
    "mass and density": (edited(**{"object.density": 5.0}),
                         r"object: give at most one of 'mass' and 'density'"),
    "friction negative": (edited(**{"object.friction": -0.1}), r"object\.friction must be >= 0"),
    # Ranges that keep the physics finite (a 1e160 kg object or a density of 1e308 gave NaN
    # observations on step 1; friction 1e300 is a slip).
    "mass huge": (edited(**{"object.mass": 1e160}),
                  r"object\.mass must lie in OBJECT_MASS_RANGE \[0\.001, 100000\] kg, got 1e\+160"),
    "mass above 100 t": (edited(**{"object.mass": 1.0001e5}), r"object\.mass must lie in"),
    "mass below 1 g": (edited(**{"object.mass": 9.9e-4}), r"object\.mass must lie in"),
    "density huge": (edited(**{"object.mass": _DELETE, "object.density": 1e308}),
                     r"object\.density 1e\+308 kg/m\^2 gives a mass of .* outside OBJECT_MASS_RANGE"),
    "density tiny": (edited(**{"object.mass": _DELETE, "object.density": 1e-6}),
                     r"object\.density 1e-06 kg/m\^2 gives a mass of 5e-07 kg"),
    "friction huge": (edited(**{"object.friction": 1e300}),
                      r"object\.friction must lie in OBJECT_FRICTION_RANGE \[0, 10\], got 1e\+300"),
    "arena huge": (edited(arena=[6.0, 1001.0]), r"arena\[1\] must be at most MAX_ARENA_SIDE = 1000 m"),
    "too many vertices": (edited(**{"object.vertices": [[2.5 + 1e-3 * i, 1.0] for i in range(1001)]}),
                          r"object\.vertices has 1001 vertices, more than MAX_VERTICES = 1000"),
    "obstacle too many vertices": (edited(**{"obstacles.1.vertices": [[4.5, 2.5]] * 1001}),
                                   r"obstacles\[1\]\.vertices has 1001 vertices"),
    "goal at the start": (edited(goal=[3.0, 1.25]),
                          r"goal \(3, 1\.25\) is within goal_tolerance 0\.1 m of the object's start"),
    "goal at the tolerance": (edited(goal=[3.0, 1.5], goal_tolerance=0.25),  # exactly 0.25 m away
                              r"goal \(3, 1\.5\) is within goal_tolerance 0\.25 m"),
    "tolerance reaching the goal": (edited(goal_tolerance=2.75), r"goal .* is within goal_tolerance 2\.75"),
    "tolerance zero": (edited(goal_tolerance=0.0), r"goal_tolerance must be > 0"),
    "goal of 3": (edited(goal=[3.0, 4.0, 0.0]), r"goal must be a list of 2"),
    "missing goal": (edited(goal=_DELETE), r"goal: missing required key"),
    "missing vertices": (edited(**{"object.vertices": _DELETE}),
                         r"object\.vertices: missing required key"),
    "kind contradicts shape": (edited(kind="L"), r"kind 'L' contradicts object\.vertices"),
    "kind unknown": (edited(kind="blob"), r"kind must be one of"),
    "corridor off the centroid": (edited(corridor=[[2.0, 2.0], [3.0, 4.0]]),
                                  r"corridor\[0\] .* must be the object's centroid"),
    "corridor off the goal": (edited(corridor=[[3.0, 1.25], [3.0, 3.0]]),
                              r"corridor\[1\] .* must be the goal"),
}


@pytest.mark.parametrize("case", sorted(INVALID))
def test_invalid_scenarios_raise_value_error_naming_the_field(case):
    data, pattern = INVALID[case]
    with pytest.raises(ValueError, match=pattern):
        load(data)


def test_base_scenario_is_valid():
    # Guards the table above: each case must fail for its own edit, not for a broken BASE.
    scenario = load(BASE)
    assert scenario.object_centroid == pytest.approx((3.0, 1.25))
    assert load(edited(corridor=[[3.0, 1.25], [3.0, 4.0]])).corridor == ((3.0, 1.25), (3.0, 4.0))


def test_range_bounds_are_accepted():
    # The ends of every range load (the table above fails just outside them).
    assert load(edited(**{"object.mass": 1e-3})).object_mass == 1e-3
    assert load(edited(**{"object.mass": 1e5})).object_mass == 1e5
    assert load(edited(**{"object.friction": 0.0})).object_friction == 0.0
    assert load(edited(**{"object.friction": 10.0})).object_friction == 10.0
    assert load(edited(**{"object.mass": _DELETE, "object.density": 2e5})).object_mass == pytest.approx(1e5)
    assert load(edited(arena=[1000.0, 1000.0])).arena == (1000.0, 1000.0)
    assert load(edited(goal=[3.0, 1.3500001])).goal == (3.0, 1.3500001)  # just beyond 0.1 m
    ring = [[3.0 + 0.4 * math.cos(a), 2.5 + 0.4 * math.sin(a)] for a in np.linspace(0, 2 * math.pi, 1000, endpoint=False)]
    assert len(load(edited(**{"object.vertices": ring, "goal": [3.0, 4.2]})).object_vertices) == 1000


@pytest.mark.parametrize("where, data, key", [
    ("scenario", dict(BASE, colour="red"), "colour"),
    ("object", edited(**{"object.colour": "red"}), "colour"),
    (r"obstacles\[0\]", edited(**{"obstacles.0.height": 1.0}), "height"),
    (r"obstacles\[1\]", edited(**{"obstacles.1.radius": 1.0}), "radius"),
])
def test_unknown_keys_are_rejected_at_every_level(where, data, key):
    with pytest.raises(ValueError, match=rf"{where}: unknown key '{key}'"):
        load(data)


@pytest.mark.parametrize("radius", [0.0, -0.15, math.nan])
def test_bad_robot_radius(radius):
    with pytest.raises(ValueError, match="robot_radius"):
        load_scenario(BASE, robot_radius=radius)


def test_robot_radius_is_used_for_overlap():
    # 0.3 m apart: fine for R = 0.15, an overlap for R = 0.2.
    load_scenario(BASE, robot_radius=0.15)
    with pytest.raises(ValueError, match=r"robots\[0\] and robots\[1\] overlap"):
        load_scenario(edited(**{"robots.1": [0.8, 0.5, 0.0]}), robot_radius=0.2)


# ---------------------------------------------------------------------------- random


@pytest.fixture(scope="module")
def drawn() -> list[Scenario]:
    return [random_scenario(np.random.default_rng(seed), robot_radius=R)
            for seed in range(N_RANDOM)]


def test_random_same_seed_same_scenario():
    a = random_scenario(np.random.default_rng(123), robot_radius=R)
    b = random_scenario(np.random.default_rng(123), robot_radius=R)
    assert a == b and pickle.loads(pickle.dumps(a)) == a


def test_random_different_seeds_differ(drawn):
    assert len(set(drawn)) == N_RANDOM
    assert len({s.object_vertices for s in drawn}) == N_RANDOM


def test_random_draws_from_the_generator_only():
    rng = np.random.default_rng(7)
    first = random_scenario(rng, robot_radius=R)
    second = random_scenario(rng, robot_radius=R)  # the generator has moved on
    assert first != second
    np.random.seed(0)  # the global state must not matter
    again = random_scenario(np.random.default_rng(7), robot_radius=R)
    assert again == first


def test_random_scenarios_pass_load_validation_and_round_trip(drawn, tmp_path):
    for scenario in drawn:
        assert load(scenario.to_dict()) == scenario
    path = tmp_path / "drawn.yaml"
    path.write_text(yaml.safe_dump(drawn[0].to_dict()))
    assert load_scenario(path, robot_radius=R) == drawn[0]


def test_random_covers_kinds_obstacle_counts_and_corners(drawn):
    kinds = Counter(s.kind for s in drawn)
    assert set(kinds) == set(RANDOM_KINDS)
    assert set(Counter(len(s.obstacles) for s in drawn)) == set(range(5))
    convex_corners = {len(s.object_vertices) for s in drawn if s.kind == "convex"}
    assert convex_corners == set(range(3, 9))
    assert {type(o) for s in drawn for o in s.obstacles} == {CircleObstacle, PolygonObstacle}
    bent = sum(len(s.corridor) == 3 for s in drawn)
    assert 0 < bent < N_RANDOM and all(len(s.corridor) in (2, 3) for s in drawn)


def test_random_shapes_are_convex_or_really_concave(drawn):
    for s in drawn:
        polygon = Polygon(s.object_vertices)
        hull_area = polygon.convex_hull.area
        if s.kind == "convex":
            assert polygon.area == pytest.approx(hull_area, rel=1e-9)
        else:
            assert polygon.area < 0.97 * hull_area, s.kind
        size = 2 * geometry.circumradius(s.object_vertices, s.object_centroid)
        assert 0.4 - 1e-9 <= size <= 1.0 + 1e-9
        for o in s.obstacles:
            if isinstance(o, PolygonObstacle):
                assert Polygon(o.vertices).area == pytest.approx(
                    Polygon(o.vertices).convex_hull.area, rel=1e-9)


def test_the_wide_generator_draws_bars_crosses_and_stars_and_random_never_does(drawn):
    # The random_wide family's params: every kind, equally likely, and up to 5 obstacles.
    from envs.transport.families import WIDE_PARAMS

    assert not {s.kind for s in drawn} & set(WIDE_KINDS)
    wide = [random_scenario(np.random.default_rng(seed), robot_radius=R, params=WIDE_PARAMS) for seed in range(120)]
    assert {s.kind for s in wide} == set(GENERATOR_KINDS)
    assert max(len(s.obstacles) for s in wide) == 5
    for s in wide:
        polygon = Polygon(s.object_vertices)
        convex = polygon.area == pytest.approx(polygon.convex_hull.area, rel=1e-9)
        assert convex == (s.kind in ("convex", "bar")), s.kind
        assert load(s.to_dict()) == s  # the kind passes load validation (a bar is convex)
        if s.kind == "bar":
            box = polygon.minimum_rotated_rectangle
            edges = np.hypot(*np.diff(np.array(box.exterior.coords), axis=0).T)[:2]
            assert 4.0 - 1e-9 <= edges.max() / edges.min() <= 6.0 + 1e-9
            assert 0.8 - 1e-9 <= 2 * geometry.circumradius(s.object_vertices, s.object_centroid) <= 1.0 + 1e-9
        elif s.kind == "cross":
            assert len(s.object_vertices) == 12
        elif s.kind == "star":
            assert len(s.object_vertices) in (10, 12)
    with pytest.raises(ValueError, match="kinds must be a non-empty subset"):
        RandomScenarioParams(kinds=("bar", "ring"))
    assert load({**BASE, "kind": "bar"}).kind == "bar"  # the 1 m x 0.5 m box is convex: "bar" is accepted
    with pytest.raises(ValueError, match="contradicts"):
        load({**BASE, "kind": "cross"})


def test_random_corridor_invariants(drawn):
    margin = DEFAULT_RANDOM_PARAMS.margin
    width, height = DEFAULT_RANDOM_PARAMS.arena
    for s in drawn:
        centroid = np.array(s.object_centroid)
        rho = geometry.circumradius(s.object_vertices, centroid) + 2 * R + margin
        corridor = np.array(s.corridor)
        assert corridor[0] == pytest.approx(centroid, abs=1e-12)
        assert tuple(corridor[-1]) == s.goal
        assert np.linalg.norm(corridor[-1] - corridor[0]) >= 1.5
        # The corridor buffered by rho lies inside the arena (checking its vertices suffices,
        # the arena being convex).
        assert np.all(corridor >= rho) and np.all(corridor[:, 0] <= width - rho)
        assert np.all(corridor[:, 1] <= height - rho)
        if len(corridor) == 3:
            a, b = corridor[1] - corridor[0], corridor[2] - corridor[1]
            turn = math.acos(np.clip(a @ b / np.linalg.norm(a) / np.linalg.norm(b), -1, 1))
            assert math.radians(20) - 1e-9 <= turn <= math.pi / 2 + 1e-9
        line = LineString(corridor)
        for o in s.obstacles:
            if isinstance(o, CircleObstacle):
                clear = line.distance(Point(o.center)) - o.radius
            else:
                clear = line.distance(Polygon(o.vertices))
            assert clear >= rho + margin - 1e-9
        # The object at every corridor vertex lies in the arena (so along the whole corridor,
        # the arena being convex).
        for x, y in corridor:
            moved = shapely.affinity.translate(Polygon(s.object_vertices), *(np.array((x, y))
                                                                             - centroid))
            assert moved.within(shapely.geometry.box(0, 0, width, height))
        # Robot starts: outside the footprint discs at start and goal, margin clear of the
        # object, and the footprint discs themselves clear of the robots.
        for x, y, _ in s.robots:
            assert math.dist((x, y), centroid) >= rho + R - 1e-9
            assert math.dist((x, y), s.goal) >= rho + R - 1e-9
            assert Polygon(s.object_vertices).distance(Point(x, y)) >= R + margin - 1e-9


def _grid_reachability(s: Scenario, cell: float = 0.05):
    """Independent check on a grid: flood-fill the cells where a robot disc fits (1 cm to
    spare) from robot 0; return (robot cells reached, ring cells, ring cells reached)."""
    width, height = s.arena
    xs = np.arange(cell / 2, width, cell)
    ys = np.arange(cell / 2, height, cell)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    points = shapely.points(gx.ravel(), gy.ravel())
    wall = np.minimum.reduce([gx, gy, width - gx, height - gy]).ravel()
    shapes = [o.shape() for o in s.obstacles]
    body = Polygon(s.object_vertices)
    clearance = wall.copy()
    for shape in shapes + [body]:
        clearance = np.minimum(clearance, shapely.distance(points, shape))
    free = (clearance >= R + 0.01).reshape(gx.shape)
    hull_gap = shapely.distance(points, body.convex_hull).reshape(gx.shape)
    ring = free & (hull_gap > 0) & (hull_gap <= R + DEFAULT_RANDOM_PARAMS.margin)

    def cell_of(x, y):
        return int(round(x / cell - 0.5)), int(round(y / cell - 0.5))

    reached = np.zeros_like(free)
    reached[cell_of(*s.robots[0][:2])] = True
    while True:  # 8-connected dilation restricted to free cells
        grown = reached.copy()
        grown[1:, :] |= reached[:-1, :]
        grown[:-1, :] |= reached[1:, :]
        grown[:, 1:] |= grown[:, :-1].copy()
        grown[:, :-1] |= grown[:, 1:].copy()
        grown &= free
        if np.array_equal(grown, reached):
            break
        reached = grown
    robots_reached = [bool(reached[cell_of(x, y)]) for x, y, _ in s.robots]
    return robots_reached, int(ring.sum()), int((ring & reached).sum())


@pytest.mark.slow
def test_random_robot_starts_reach_every_side_of_the_object(drawn):
    # A grid flood fill, independent of the generator's shapely check, on a fifth of the draws.
    for s in drawn[::5]:
        robots_reached, ring_cells, ring_reached = _grid_reachability(s)
        assert all(robots_reached), s
        assert ring_cells > 0 and ring_reached == ring_cells, s


def test_grid_reachability_detects_a_walled_in_robot():
    # Guards the check above: a robot boxed in by obstacles does not reach the object.
    walls = [{"vertices": [[0.0, 4.0], [2.0, 4.0], [2.0, 4.2], [0.0, 4.2]]},
             {"vertices": [[1.8, 4.2], [2.0, 4.2], [2.0, 6.0], [1.8, 6.0]]}]
    data = edited(obstacles=walls, **{"robots.0": [0.6, 5.0, 0.0]})
    robots_reached, _, _ = _grid_reachability(load(data))
    assert robots_reached == [True, False, False]


@pytest.mark.parametrize("margin, radius", [(0.0, 0.15), (0.05, 0.15), (0.15, 0.1), (0.1, 0.25)])
def test_random_margin_has_no_fixed_bound_and_clearances_follow_the_given_radius(margin, radius):
    # The margin is slack on top of the robot radius given to random_scenario (no robot-size
    # floor of its own): each draw keeps robot discs `radius + margin` clear of the object and
    # obstacles and `2 radius + margin` apart, and passes load validation for that radius.
    params = RandomScenarioParams(margin=margin)
    for seed in range(8):
        s = random_scenario(np.random.default_rng(seed), robot_radius=radius, params=params)
        assert load_scenario(s, robot_radius=radius) == s
        body = Polygon(s.object_vertices)
        shapes = [o.shape() for o in s.obstacles]
        for i, (x, y, _) in enumerate(s.robots):
            assert radius + margin <= x <= s.arena[0] - radius - margin
            assert radius + margin <= y <= s.arena[1] - radius - margin
            assert body.distance(Point(x, y)) >= radius + margin
            assert all(shape.distance(Point(x, y)) >= radius + margin for shape in shapes)
            for j in range(i):
                assert math.dist((x, y), s.robots[j][:2]) >= 2 * radius + margin


def test_random_params_kinds_restrict_the_draw():
    params = RandomScenarioParams(kinds=("L",), max_obstacles=0)
    for seed in range(5):
        s = random_scenario(np.random.default_rng(seed), robot_radius=R, params=params)
        assert s.kind == "L" and s.obstacles == ()


@pytest.mark.parametrize("changes, pattern", [
    ({"margin": -0.01}, r"margin must be finite and >= 0"),
    ({"margin": math.inf}, r"margin must be finite and >= 0"),
    ({"kinds": ("blob",)}, r"kinds must be a non-empty subset"),
    ({"object_size": (1.0, 0.4)}, r"object_size must be a range"),
    ({"convex_corners": (2, 8)}, r"convex_corners must be a range"),
    ({"bend_angle": (0.1, 2.0)}, r"bend_angle must not exceed pi/2"),
    ({"min_goal_distance": 5.0}, r"min_goal_distance <= max_goal_distance"),
    ({"max_tries": 0}, r"max_tries must be an integer >= 1"),
    # The scenario's own ranges bound the draws, so that every draw loads.
    ({"object_mass": (2.0, 1e6)}, r"object_mass must be a range 0\.001 <= low <= high <= 100000"),
    ({"object_mass": (1e-6, 1.0)}, r"object_mass must be a range 0\.001 <= low"),
    ({"object_friction": (0.3, 11.0)}, r"object_friction must be a range 0 <= low <= high <= 10"),
    ({"arena": (6.0, 2000.0)}, r"arena must be 2 numbers in \(0, 1000\]"),
    ({"convex_corners": (3, 1001)}, r"convex_corners must be a range 3 <= low <= high <= 1000"),
    ({"goal_tolerance": 1.5}, r"goal_tolerance \(1\.5 m\) must be below min_goal_distance \(1\.5 m\)"),
])
def test_random_params_validate(changes, pattern):
    with pytest.raises(ValueError, match=pattern):
        RandomScenarioParams(**changes)


def test_random_impossible_and_crowded_params():
    with pytest.raises(ValueError, match="cannot hold a corridor"):
        random_scenario(np.random.default_rng(0), robot_radius=1.0)
    crowded = RandomScenarioParams(arena=(3.0, 3.0), max_tries=20)
    with pytest.raises(RuntimeError, match="no valid scenario in 20 draws"):
        random_scenario(np.random.default_rng(0), robot_radius=R, params=crowded)


def test_generator_reachability_guard_rejects_a_walled_in_robot():
    # The generator's own check (rarely binding with the default params) must reject a start
    # that is cut off from the object, and accept the same start once the wall has a gap.
    from envs.transport import generator as module

    params = DEFAULT_RANDOM_PARAMS
    body = Polygon(BASE["object"]["vertices"])
    walls = [Polygon([(0.0, 4.0), (2.0, 4.0), (2.0, 4.2), (0.0, 4.2)]),
             Polygon([(1.8, 4.2), (2.0, 4.2), (2.0, 6.0), (1.8, 6.0)])]
    robots = [(0.6, 5.0, 0.0), (1.0, 0.5, 0.0), (1.5, 0.5, 0.0)]
    with pytest.raises(module._Rejected, match="cut off"):
        module._check_reachable(params, R, body, walls, robots)
    gap = 2 * R + params.margin + 0.02
    opened = [Polygon([(0.0, 4.0), (2.0 - gap - 0.2, 4.0), (2.0 - gap - 0.2, 4.2), (0.0, 4.2)]),
              walls[1]]
    module._check_reachable(params, R, body, opened, robots)


# A typed Scenario (how the generator hands over its draw) gets the dict's checks, field by field.
TYPED_BAD = [
    ({"name": ""}, r"name must be a non-empty string"),
    ({"arena": (6.0, -1.0)}, r"arena\[1\] must be > 0"),
    ({"object_vertices": ((2.5, 1.0), (3.5, 1.0), (3.5, 1.0))}, r"object.vertices vertex 2 repeats"),
    ({"object_mass": math.nan}, r"object.mass must be finite"),
    ({"object_friction": -0.1}, r"object.friction must be >= 0"),
    ({"kind": "L"}, r"kind 'L' contradicts object.vertices, which is convex"),
    ({"obstacles": (CircleObstacle((5.0, 5.0), -0.3),)}, r"obstacles\[0\].radius must be > 0"),
    ({"obstacles": (CircleObstacle((5.0, "x"), 0.3),)}, r"obstacles\[0\].center\[1\] must be a number"),
    ({"obstacles": ({"center": [5.0, 5.0], "radius": 0.3},)},
     r"obstacles\[0\] must be a CircleObstacle or a PolygonObstacle, got dict"),
    ({"obstacles": (CircleObstacle((3.0, 1.25), 0.3),)}, r"obstacles\[0\] intersects the object"),
    ({"obstacles": (PolygonObstacle(((4.5, 2.5), (5.5, 3.0), (5.5, 2.5), (4.5, 3.0))),)},
     r"obstacles\[0\].vertices is not a simple polygon"),
    ({"robots": ((0.5, 0.5, 0.0), (0.6, 0.5, 0.0), (1.5, 0.5, 0.0))}, r"robots\[0\] and robots\[1\] overlap"),
    ({"robots": ((0.5, 0.5, 0.0),)}, r"exactly 3 poses"),
    ({"goal": (3.0, 5.9)}, r"goal: the object with its centroid at \(3, 5.9\).*extends outside"),
    ({"goal_tolerance": 0.0}, r"goal_tolerance must be > 0"),
    ({"corridor": ((3.1, 1.25), (3.0, 4.0))}, r"corridor\[0\].*must be the object's centroid"),
]


@pytest.mark.parametrize("changes, pattern", TYPED_BAD, ids=[f"{next(iter(c))}-{i}" for i, (c, _) in enumerate(TYPED_BAD)])
def test_a_typed_scenario_gets_every_check_of_the_schema(changes, pattern):
    good = load(BASE)
    with pytest.raises(ValueError, match=pattern):
        load_scenario(dataclasses.replace(good, **changes), robot_radius=R)


def test_a_typed_scenario_is_normalised_like_a_dict():
    # Integers, lists and a clockwise polygon come back as floats, tuples and counter-clockwise,
    # exactly as the same data loaded through the schema.
    raw = Scenario(name="typed", arena=[6, 6], object_vertices=[[2.5, 1.5], [3.5, 1.5], [3.5, 1], [2.5, 1]],
                   object_mass=3, object_friction=0.4, robots=[[0.5, 0.5, 0], [1, 0.5, 0], [1.5, 0.5, 0]],
                   obstacles=(CircleObstacle([5, 5], 0.3),), goal=[3, 4], goal_tolerance=0.1, kind="convex",
                   corridor=[[3, 1.25], [3, 4]])
    typed = load_scenario(raw, robot_radius=R)
    data = {**BASE, "name": "typed", "obstacles": BASE["obstacles"][:1], "corridor": [[3.0, 1.25], [3.0, 4.0]]}
    assert typed == load(data)
    assert repr(typed) == repr(load(data))  # same types, not only equal values
    assert typed.object_vertices[0] == (2.5, 1.0) and geometry.signed_area(typed.object_vertices) == 0.5


def test_a_scenario_is_revalidated_for_the_given_radius():
    scenario = load(BASE)
    assert load_scenario(scenario, robot_radius=R) == scenario
    with pytest.raises(ValueError, match=r"robots\[0\] and robots\[1\] overlap"):
        load_scenario(scenario, robot_radius=0.3)


# --------------------------------------------------------------------------------------------
# Scenario input: numpy arrays in dicts, YAML 1.2 scientific notation


def test_numpy_arrays_and_scalars_load_like_lists():
    data = copy.deepcopy(BASE)
    data["arena"] = np.array(data["arena"])
    data["object"]["vertices"] = np.array(data["object"]["vertices"], dtype=np.float32)
    data["object"]["mass"] = np.float64(3.0)
    data["robots"] = np.array(data["robots"])
    data["obstacles"][0]["center"] = np.array([5.0, 5.0])
    data["obstacles"][0]["radius"] = np.float64(0.3)
    data["obstacles"][1]["vertices"] = np.array(data["obstacles"][1]["vertices"])
    data["goal"] = np.array([3, 4], dtype=np.int64)
    assert load(data) == load(BASE)
    assert all(type(v) is float for v in load(data).goal + load(data).robots[2])


def test_numpy_inputs_get_the_same_errors():
    with pytest.raises(ValueError, match=r"robots must be a list of exactly 3 poses"):
        load(edited(robots=np.zeros((2, 3))))
    with pytest.raises(ValueError, match=r"goal must be a list of 2 numbers"):
        load(edited(goal=np.array(3.0)))  # a 0-d array is a number, not a list
    with pytest.raises(ValueError, match=r"object\.mass must be a number"):
        load(edited(**{"object.mass": np.bool_(True)}))


def test_yaml_scientific_notation_is_a_number(tmp_path):
    text = yaml.safe_dump(edited(**{"object.mass": "MASS", "goal_tolerance": "TOL"}))
    path = tmp_path / "sci.yaml"
    path.write_text(text.replace("MASS", "1e3").replace("TOL", "5E-2"))
    assert yaml.safe_load(path.read_text())["object"]["mass"] == "1e3"  # PyYAML's YAML 1.1 reading
    scenario = load(str(path))
    assert scenario.object_mass == 1000.0 and scenario.goal_tolerance == 0.05


def test_yaml_non_numeric_string_keeps_its_error(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(edited(**{"object.mass": "1e"})))
    with pytest.raises(ValueError, match=r"object\.mass must be a number, got '1e'"):
        load(str(path))


# --------------------------------------------------------------------------------------------
# The scenario-spec resolver shared by every CLI (envs/transport/scenario_spec.py)


def test_resolver_names_paths_and_seed_ranges(tmp_path):
    from envs.transport.scenario_spec import ScenarioSpec, resolve_scenario

    assert resolve_scenario("paper_convex") == ScenarioSpec("paper_convex", "paper_convex", None)
    family = resolve_scenario({"name": "random", "seeds": [3, 6]})
    assert family == ScenarioSpec("random", "random", (3, 4, 5)) and family.is_family
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "box.yaml").write_text(yaml.safe_dump(BASE))
    spec = resolve_scenario("maps/box.yaml", base=tmp_path)
    assert spec == ScenarioSpec(str((tmp_path / "maps" / "box.yaml").resolve()), "box", None) and not spec.is_family
    assert load_scenario(spec.spec, robot_radius=R) == dataclasses.replace(load(BASE), name="box")


@pytest.mark.parametrize("entry,field,message", [
    ("paper_round", "", "'paper_round' is neither a built-in (paper_convex, paper_concave, random, push, "
                           "push_turn, approach, random_wide) nor a file"),
    ({"name": "random", "seeds": [2, 2]}, "seeds", "0 <= start < stop"),
    ({"name": "random", "seeds": [0]}, "seeds", "must be [start, stop]"),
    ({"name": "random", "seeds": [0, 1.5]}, "seeds", "of integers"),
    ({"name": "random", "episodes": 3}, "", "needs 'name' and may have 'seeds'"),
    (3, "", "must be a scenario name or path, got 3"),
])
def test_resolver_errors_name_the_problem(entry, field, message):
    from envs.transport.scenario_spec import ScenarioSpecError, resolve_scenario

    with pytest.raises(ScenarioSpecError) as info:
        resolve_scenario(entry)
    assert info.value.field == field and message in info.value.detail


def test_resolver_reports_an_invalid_file_first_line(tmp_path):
    from envs.transport.scenario_spec import ScenarioSpecError, resolve_scenario

    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(edited(**{"object.mass": -1.0})))
    with pytest.raises(ScenarioSpecError, match=r"is an invalid scenario: object\.mass must be > 0"):
        resolve_scenario(str(path))
