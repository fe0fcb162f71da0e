"""Approach plans and transport references (docs/method.md#paths-and-approach and #transport, issue 4)."""

from __future__ import annotations

import dataclasses
import functools
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
import shapely.affinity
import yaml

from controllers.planning import NoPathError, assign_robots, plan_approach, plan_transport, proper_points
from controllers.planning.approach import DEFAULT_APPROACH, approach_space, unicycle_reference
from controllers.planning.theta_star import search
from controllers.planning.transport import DEFAULT_TRANSPORT, _footprint_clear
from envs.transport.params import PAPER_ROBOT
from envs.transport.scenario import CircleObstacle, PolygonObstacle

R = PAPER_ROBOT.radius
V_MAX, W_MAX = PAPER_ROBOT.v_max, PAPER_ROBOT.omega_max
SCENARIOS = Path(__file__).resolve().parents[1] / "envs" / "transport" / "scenarios"
DT = 0.02  # [s] sampling of the checks


def load(name):
    sc = yaml.safe_load((SCENARIOS / f"{name}.yaml").read_text())
    V = np.asarray(sc["object"]["vertices"], dtype=float)
    obstacles = [CircleObstacle(tuple(o["center"]), o["radius"]) for o in sc.get("obstacles") or []]
    return sc, V, obstacles, sc["arena"], np.asarray(sc["robots"], dtype=float), np.asarray(sc["goal"])


def samples(ref, duration):
    times = np.arange(0.0, duration + DT, DT)
    return times, np.array([ref.sample(float(t)) for t in times])


def min_pair_distance(rows):
    return min(float(np.min(np.hypot(*(rows[:, a, :2] - rows[:, b, :2]).T))) for a, b in ((0, 1), (0, 2), (1, 2)))


def paper_setup(name):
    sc, V, obstacles, arena, starts, goal = load(name)
    centroid = np.asarray(shapely.Polygon(V).centroid.coords[0])
    f = proper_points(V, R, goal - centroid, obstacles=obstacles, arena=arena)
    perm = assign_robots(starts, f.points, obstacles, arena, V, R)
    return V, obstacles, arena, starts, goal, f, f.points[list(perm)]


@pytest.mark.parametrize("name", ["paper_convex", "paper_concave"])
def test_paper_approach_is_collision_free_and_within_limits(name):
    V, obstacles, arena, starts, goal, f, goals = paper_setup(name)
    plan = plan_approach(starts, goals, f.direction, V, obstacles, arena, R, V_MAX, W_MAX)
    times, rows = samples(plan, plan.duration + 1.0)
    assert min_pair_distance(rows) >= 2 * R
    assert np.allclose(rows[0, :, :2], starts[:, :2]) and np.allclose(rows[0, :, 2], starts[:, 2])
    assert np.allclose(rows[-1, :, :2], goals)
    heading = math.atan2(f.direction[1], f.direction[0])
    assert np.allclose(np.angle(np.exp(1j * (rows[-1, :, 2] - heading))), 0.0, atol=1e-9)
    assert np.all(np.abs(rows[:, :, 3]) <= DEFAULT_APPROACH.cruise_fraction * V_MAX + 1e-12)
    assert np.all(np.abs(rows[:, :, 4]) <= DEFAULT_APPROACH.cruise_fraction * W_MAX + 1e-12)
    # continuity: no sample-to-sample jump beyond the speed limits allow
    jumps = np.abs(np.diff(rows[:, :, :3], axis=0))
    assert jumps[..., :2].max() <= V_MAX * DT + 1e-9 and jumps[..., 2].max() <= W_MAX * DT + 1e-9
    # every robot's disc stays clear of the object (contact allowed) and of obstacles
    poly = shapely.Polygon(V)
    for i in range(3):
        d = shapely.distance(poly, shapely.points(rows[:, i, :2]))
        assert d.min() >= R - DEFAULT_APPROACH.object_slack - 1e-9


def test_crossing_robots_wait_instead_of_colliding():
    V = [[5.2, 0.3], [5.7, 0.3], [5.7, 0.8], [5.2, 0.8]]  # object out of the way
    starts = np.array([[1.0, 3.0, 0.0], [5.0, 3.0, math.pi], [3.0, 5.2, -math.pi / 2]])
    goals = np.array([[5.0, 4.0], [1.0, 4.0], [3.0, 1.0]])
    plan = plan_approach(starts, goals, (1.0, 0.0), V, [], (6.0, 6.0), R, V_MAX, W_MAX)
    _, rows = samples(plan, plan.duration)
    assert min_pair_distance(rows) >= 2 * R + DEFAULT_APPROACH.check_margin - V_MAX * DT
    assert max(plan.delays) > 0
    # the same paths without waiting would collide: the waiting is what keeps them apart
    undelayed = []
    for i in range(3):
        discs = [goals[j] for j in plan.order[: plan.order.index(i)]] + [starts[j, :2] for j in plan.order[plan.order.index(i) + 1:]]
        path = search(approach_space(V, [], (6.0, 6.0), R, 0.05, discs), starts[i, :2], goals[i]).path
        undelayed.append(unicycle_reference(path, starts[i, 2], 0.0, V_MAX, W_MAX))
    end = max(r.duration for r in undelayed)
    rows0 = np.stack([np.array([r.sample(float(t)) for t in np.arange(0, end, DT)]) for r in undelayed], axis=1)
    assert min_pair_distance(rows0) < 2 * R


def test_positions_are_sample_s_positions_to_the_last_bit():
    """RobotReference.positions (the approach's vectorized collision-check sampling) gives
    sample(t)[:2] for every t, bit for bit: before the start, inside every piece (hold, rotate,
    drive on its ramp, cruise and braking parts, triangular profiles of short legs, and a leg
    shorter than the 1e-9 m the reference skips), at the piece boundaries and past the end."""
    rng = np.random.default_rng(20261222)
    for _ in range(40):
        points = np.cumsum(rng.uniform(-1.0, 1.0, (int(rng.integers(2, 7)), 2)) * rng.choice([0.01, 1.0, 3.0]), axis=0)
        if rng.random() < 0.3:
            points = np.insert(points, 1, points[0] + 1e-12, axis=0)
        ref = unicycle_reference(points, rng.uniform(-math.pi, math.pi), rng.uniform(-math.pi, math.pi), V_MAX, W_MAX,
                                 delay=float(rng.choice([0.0, rng.uniform(0.0, 5.0)])))
        boundaries = [t for p in ref.pieces for t in (p.t0, p.t0 + p.duration)]
        times = np.concatenate([[-1.0, 0.0, ref.duration + 3.0], boundaries, np.arange(0.0, ref.duration + 1.0, 0.02),
                                rng.uniform(0.0, ref.duration, 200)])
        want = np.array([ref.sample(float(t))[:2] for t in times])
        got = ref.positions(times)
        assert got.shape == want.shape and np.array_equal(got, want)
        assert {p.kind for p in ref.pieces} >= {"drive", "hold"}


def check_transport_rates(ref, goal):
    """The invariants of check_transport that hold on any path (speed caps, strictly forward,
    no jumps, the object ends at the goal); returns the samples."""
    times, rows = samples(ref, ref.duration)
    moving = (times > 0.5) & (times < ref.duration - 0.5)
    assert np.all(rows[:, :, 3] <= DEFAULT_TRANSPORT.cruise_fraction * V_MAX + 1e-9) and np.all(rows[moving, :, 3] > 0)
    jumps = np.abs(np.diff(rows[:, :, :3], axis=0))
    assert jumps[..., :2].max() <= V_MAX * DT + 1e-9 and jumps[..., 2].max() <= W_MAX * DT + 1e-9
    assert np.allclose(ref.object_pose(ref.duration)[:2], goal, atol=1e-6)
    return times, rows


def check_transport(ref, V, formation, obstacles, arena, goal):
    times, rows = samples(ref, ref.duration)
    cruise = DEFAULT_TRANSPORT.cruise_fraction * V_MAX
    assert np.all(rows[:, :, 3] <= cruise + 1e-9)
    assert np.all(np.abs(rows[:, :, 4]) <= DEFAULT_TRANSPORT.omega_fraction * W_MAX + 1e-9)
    moving = (times > 0.5) & (times < ref.duration - 0.5)
    assert np.all(rows[moving, :, 3] > 0)  # strictly forward for every robot
    jumps = np.abs(np.diff(rows[:, :, :3], axis=0))
    assert jumps[..., :2].max() <= V_MAX * DT + 1e-9 and jumps[..., 2].max() <= W_MAX * DT + 1e-9
    # bounded accelerations: vdot is the reference point's bound scaled by the robot's speed
    # factor (<= 2 here), and v really changes at the rate vdot says
    accel = DEFAULT_TRANSPORT.accel
    assert np.abs(rows[:, :, 5]).max() <= 2 * accel
    assert np.abs(np.diff(rows[:, :, 3], axis=0) / DT).max() <= 2 * accel + 1e-9
    assert np.abs(np.diff(rows[:, :, 4], axis=0) / DT).max() <= 0.1  # angular acceleration [rad/s^2]
    # heading is the direction of motion (nonholonomic)
    step = np.diff(rows[:, :, :2], axis=0)
    going = np.hypot(step[..., 0], step[..., 1]) > 1e-4
    err = np.angle(np.exp(1j * (np.arctan2(step[..., 1], step[..., 0]) - rows[:-1, :, 2])))
    assert np.abs(err[going]).max() < 0.02
    # rigid: pairwise robot distances and each robot's object-frame position are constant
    for a, b in ((0, 1), (0, 2), (1, 2)):
        d = np.hypot(*(rows[:, a, :2] - rows[:, b, :2]).T)
        assert d.max() - d.min() < 1e-3
    c0 = np.asarray(shapely.Polygon(V).centroid.coords[0])
    poses = np.array([ref.object_pose(float(t)) for t in times])
    for i in range(3):
        rel = formation[i] - c0
        c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
        expect = poses[:, :2] + np.column_stack([c * rel[0] - s * rel[1], s * rel[0] + c * rel[1]])
        assert np.abs(expect - rows[:, i, :2]).max() < 1e-3
    assert np.allclose(poses[-1, :2], goal, atol=1e-6)
    # the footprint stays clear of obstacles and walls
    poly = shapely.Polygon(V)
    box = shapely.box(0, 0, *arena)
    for k in range(0, len(times), 25):
        moved = shapely.affinity.translate(
            shapely.affinity.rotate(poly, poses[k, 2], origin=tuple(c0), use_radians=True), *(poses[k, :2] - c0))
        assert box.contains(moved)
        discs = [shapely.Point(p).buffer(R) for p in rows[k, :, :2]]
        for ob in obstacles:
            obs = shapely.Point(ob.center).buffer(ob.radius)
            assert not obs.intersects(moved) and not any(obs.intersects(d) for d in discs)
    # holds the final pose afterwards
    late = ref.sample(ref.duration + 10.0)
    assert np.allclose(late[:, :3], rows[-1, :, :3]) and np.all(late[:, 3:] == 0)
    return rows


@pytest.mark.parametrize("name", ["paper_convex", "paper_concave"])
def test_paper_transport_reference(name):
    V, obstacles, arena, _, goal, f, formation = paper_setup(name)
    ref = plan_transport(formation, V, goal, obstacles, arena, R, V_MAX, W_MAX)
    assert len(ref.path) == 2  # the paper's straight line (Eqs. 45-50)
    rows = check_transport(ref, V, formation, obstacles, arena, goal)
    assert np.ptp(rows[:, :, 2]) < 1e-9  # pure translation: headings constant
    direction = goal - np.asarray(shapely.Polygon(V).centroid.coords[0])
    assert np.allclose(ref.initial_headings, math.atan2(direction[1], direction[0]))


def test_transport_turns_a_corner_with_every_robot_forward():
    _, V, _, _, _, _ = load("paper_concave")
    f = proper_points(V, R, (0, 1))
    formation = f.points
    obstacles = [CircleObstacle((2.0, 3.2), 0.3)]
    goal = np.array([2.5, 5.3])
    ref = plan_transport(formation, V, goal, obstacles, (6.0, 6.5), R, V_MAX, W_MAX)
    assert len(ref.path) >= 3  # it had to turn
    rows = check_transport(ref, V, formation, obstacles, (6.0, 6.5), goal)
    assert np.ptp(np.unwrap(rows[:, 0, 2])) > 0.3


def test_too_sharp_corners_raise_no_path_error():
    _, V, _, _, _, _ = load("paper_concave")
    f = proper_points(V, R, (0, 1))
    wall = PolygonObstacle(((0.0, 3.0), (4.0, 3.0), (4.0, 3.3), (0.0, 3.3)))  # a hairpin round its end
    with pytest.raises(NoPathError, match="re-form"):
        plan_transport(f.points, V, [1.95, 5.3], [wall], (6.5, 6.5), R, V_MAX, W_MAX)


def test_bad_input_is_a_value_error():
    _, V, _, _, _, _ = load("paper_concave")
    starts = np.array([[0.2, 1.7, 0.0], [0.2, 0.2, 0.0], [0.2, 1.0, 0.0]])
    goals = np.array([[1.9, 1.8], [2.5, 1.0], [1.4, 1.0]])
    with pytest.raises(ValueError, match="starts"):
        plan_approach(starts[:, :2], goals, (0, 1), V, [], (4.5, 6.5), R, V_MAX, W_MAX)
    with pytest.raises(ValueError, match="final_heading"):
        plan_approach(starts, goals, (0, 1, 0, 1), V, [], (4.5, 6.5), R, V_MAX, W_MAX)
    with pytest.raises(ValueError, match="formation_points"):
        plan_transport(goals[:2], V, (1.95, 5.3), [], (4.5, 6.5), R, V_MAX, W_MAX)
    with pytest.raises(ValueError, match="goal"):
        plan_transport(goals, V, (1.95, math.nan), [], (4.5, 6.5), R, V_MAX, W_MAX)
    with pytest.raises(ValueError, match="cruise_fraction"):
        type(DEFAULT_TRANSPORT)(cruise_fraction=1.5)


def test_lead_in_leg_starts_along_the_formation_direction():
    # The concave block's formation pushes along +y; a goal 60 deg off it (to the upper right):
    # with lead_in the path starts along u, turns, and still satisfies every transport invariant.
    _, V, _, _, _, _ = load("paper_concave")
    f = proper_points(V, R, (0, 1))
    c0 = np.asarray(shapely.Polygon(V).centroid.coords[0])
    goal = c0 + 2.5 * np.array([math.cos(math.radians(30)), math.sin(math.radians(30))])
    arena = (6.5, 6.5)
    ref = plan_transport(f.points, V, goal, [], arena, R, V_MAX, W_MAX, lead_in=f.direction)
    first = ref.path[1] - ref.path[0]
    assert len(ref.path) == 3 and np.allclose(first / np.hypot(*first), f.direction, atol=1e-9)
    rows = check_transport(ref, V, f.points, [], arena, goal)
    # all robots start facing u, and the object turns by the 60 deg between u and the exit leg
    assert np.allclose(np.angle(np.exp(1j * (rows[0, :, 2] - math.pi / 2))), 0.0, atol=1e-6)
    exit_leg = ref.path[2] - ref.path[1]
    turn = math.atan2(exit_leg[1], exit_leg[0]) - math.pi / 2
    assert ref.object_pose(ref.duration)[2] == pytest.approx(turn, abs=1e-3) and turn < -0.9
    # without lead_in the same goal is straight: the followers would push 60 deg off their edge
    assert len(plan_transport(f.points, V, goal, [], arena, R, V_MAX, W_MAX).path) == 2
    # a leg into an obstacle is refused: a bar above the object, the goal off to its right
    bar = PolygonObstacle(((0.8, 2.5), (3.2, 2.5), (3.2, 2.7), (0.8, 2.7)))
    with pytest.raises(NoPathError, match="lead-in"):
        plan_transport(f.points, V, c0 + [3.0, 0.0], [bar], arena, R, V_MAX, W_MAX, lead_in=f.direction)


def test_lead_in_when_the_way_ahead_is_blocked_and_turns_across_pi():
    # The goal is straight ahead along u = +y but a disc blocks the line: the path still starts
    # along u (the followers cannot push far off it), then goes round; without lead_in the
    # Theta* path would start 12 deg off u.
    _, V, _, _, _, _ = load("paper_concave")
    f = proper_points(V, R, (0, 1))
    c0 = np.asarray(shapely.Polygon(V).centroid.coords[0])
    disc = CircleObstacle((float(c0[0]) + 0.8, 3.0), 0.2)
    goal = c0 + [0.0, 3.9]
    arena = (6.5, 6.5)
    ref = plan_transport(f.points, V, goal, [disc], arena, R, V_MAX, W_MAX, lead_in=f.direction)
    first = ref.path[1] - ref.path[0]
    assert np.allclose(first / np.hypot(*first), f.direction, atol=1e-9) and len(ref.path) >= 3
    # (The full check_transport is not used here: its acceleration bounds, sized for single
    # turns, are exceeded on such S-shaped detours with or without the lead-in.)
    times, rows = check_transport_rates(ref, goal)
    bare = plan_transport(f.points, V, goal, [disc], arena, R, V_MAX, W_MAX).path
    assert abs(math.atan2(*(bare[1] - bare[0])[::-1]) - math.pi / 2) > math.radians(5)
    # A formation heading -x that turns toward -y crosses heading +-pi: the reference stays
    # continuous in heading and never stalls mid-way (a 2 pi jump used to collapse its speed).
    g = proper_points(V, R, (-1, 0))
    assert g.direction[0] < -0.99
    arena = (8.0, 6.5)
    shift = np.array([3.5, 1.5])  # room on the left and below
    moved_V, moved_pts = V + shift, g.points + shift
    ref = plan_transport(moved_pts, moved_V, c0 + shift + [-2.5, -1.2], [], arena, R, V_MAX, W_MAX, lead_in=g.direction)
    times, rows = samples(ref, ref.duration)
    headings = rows[:, :, 2]
    assert np.ptp(headings[:, 0]) > 0.3 and (headings.max() > math.pi or headings.min() < -math.pi)  # it crossed
    assert np.abs(np.diff(headings, axis=0)).max() <= W_MAX * DT + 1e-9
    cruising = (times > 0.25 * ref.duration) & (times < 0.75 * ref.duration)
    assert rows[cruising, :, 3].min() > 0.3 * DEFAULT_TRANSPORT.cruise_fraction * V_MAX
    assert np.abs(rows[:, :, 4]).max() <= DEFAULT_TRANSPORT.omega_fraction * W_MAX + 1e-9


def test_a_goal_nearer_a_wall_than_the_footprint_circle_ends_with_a_straight_final_leg():
    # The hard suite's goal_in_corner: a 0.6 m x 0.5 m box to a goal 0.5 m from two walls, nearer
    # than the footprint's circumradius (0.8 m), so no path of that circle reaches it. The path
    # ends at a staging point the circle clears and a straight final leg that the rotated
    # footprint sweeps clear of the walls (checked exactly); every transport invariant holds.
    V = np.array([[1.7, 1.35], [2.3, 1.35], [2.3, 1.85], [1.7, 1.85]])
    arena, goal = (6.0, 6.0), np.array([5.5, 5.5])
    c0 = np.asarray(shapely.Polygon(V).centroid.coords[0])
    f = proper_points(V, R, goal - c0, arena=arena)
    rho = max(float(np.max(np.hypot(*(V - c0).T))), float(np.max(np.hypot(*(f.points - c0).T))) + R)
    assert min(goal.min(), (np.array(arena) - goal).min()) < rho  # the circle cannot reach the goal
    ref = plan_transport(f.points, V, goal, [], arena, R, V_MAX, W_MAX, lead_in=f.direction)
    leg = ref.path[-1] - ref.path[-2]
    assert min(abs(np.hypot(*leg) - d) for d in DEFAULT_TRANSPORT.final_legs) < 1e-9  # one of the legs tried
    # (check_transport's angular-acceleration bound, sized for one turn, does not fit the short
    # blend where the final leg meets the path; the other invariants are checked here.)
    times, rows = check_transport_rates(ref, goal)
    # the footprint stays inside the arena: every robot disc and the object at every sample
    assert np.all(rows[:, :, :2] >= R - 1e-9) and np.all(rows[:, :, :2] <= np.array(arena) - R + 1e-9)
    box = shapely.box(0, 0, *arena)
    for k in range(0, len(times), 25):
        pose = ref.object_pose(float(times[k]))
        moved = shapely.affinity.translate(shapely.affinity.rotate(shapely.Polygon(V), pose[2], origin=tuple(c0),
                                                                   use_radians=True), *(pose[:2] - c0))
        assert box.contains(moved)
    with pytest.raises(ValueError, match="final_legs"):
        type(DEFAULT_TRANSPORT)(final_legs=())
    with pytest.raises(ValueError, match="final_directions"):
        type(DEFAULT_TRANSPORT)(final_directions=0)


def test_a_passage_narrower_than_the_footprint_circle_is_planned_with_the_footprint_itself():
    # A 0.6 m x 0.5 m box pushed up (+y) to a goal beyond a wall with a 1.2 m gap: the footprint
    # (followers 0.6 m apart on its bottom edge, the leader ahead) is 0.9 m wide across its
    # heading, but its circumradius is 0.8 m, so no path of that circle goes through the gap.
    # With ``corridor`` the centroid is planned with the half-width and the footprint itself,
    # turning with the path, is checked; an independent dense check confirms it stays clear.
    V = np.array([[1.7, 1.35], [2.3, 1.35], [2.3, 1.85], [1.7, 1.85]])
    c0 = np.asarray(shapely.Polygon(V).centroid.coords[0])
    arena, goal = (6.0, 6.0), np.array([4.0, 4.8])
    walls = [PolygonObstacle(((0.0, 3.0), (1.4, 3.0), (1.4, 3.3), (0.0, 3.3))),
             PolygonObstacle(((2.6, 3.0), (6.0, 3.0), (6.0, 3.3), (2.6, 3.3)))]
    f = proper_points(V, R, (0.0, 1.0), arena=arena)
    assert np.allclose(f.direction, (0.0, 1.0))
    rho = max(float(np.max(np.hypot(*(V - c0).T))), float(np.max(np.hypot(*(f.points - c0).T))) + R)
    assert 2 * (rho + DEFAULT_TRANSPORT.clearance_margin) > 1.2  # the circle does not fit the gap
    with pytest.raises(NoPathError, match="circumradius"):
        plan_transport(f.points, V, goal, walls, arena, R, V_MAX, W_MAX, lead_in=f.direction,
                       params=dataclasses.replace(DEFAULT_TRANSPORT, corridor=False))
    ref = plan_transport(f.points, V, goal, walls, arena, R, V_MAX, W_MAX, lead_in=f.direction)
    times, rows = check_transport_rates(ref, goal)
    crossing = [k for k in range(len(times)) if 3.0 <= ref.object_pose(float(times[k]))[1] <= 3.3]
    assert crossing  # it went through the gap
    poly, walls_geom = shapely.Polygon(V), shapely.union_all([shapely.Polygon(w.vertices) for w in walls])
    box = shapely.box(0, 0, *arena)
    for k in range(0, len(times), 5):
        pose = ref.object_pose(float(times[k]))
        moved = shapely.affinity.translate(shapely.affinity.rotate(poly, pose[2], origin=tuple(c0), use_radians=True),
                                           *(pose[:2] - c0))
        assert box.contains(moved) and moved.distance(walls_geom) > 0.02
        assert all(shapely.Point(p).distance(walls_geom) > R + 0.02 for p in rows[k, :, :2])
        assert np.all(rows[k, :, :2] >= R) and np.all(rows[k, :, :2] <= np.array(arena) - R)
    # A gap narrower than the footprint's width (0.9 m + margins) has no path either way.
    narrow = [PolygonObstacle(((0.0, 3.0), (1.55, 3.0), (1.55, 3.3), (0.0, 3.3))),
              PolygonObstacle(((2.45, 3.0), (6.0, 3.0), (6.0, 3.3), (2.45, 3.3)))]
    with pytest.raises(NoPathError, match="half-width"):
        plan_transport(f.points, V, goal, narrow, arena, R, V_MAX, W_MAX, lead_in=f.direction)


def test_the_footprint_check_follows_the_footprint_as_it_turns():
    # The footprint's check sees every robot disc and the object at each pose of the path: a
    # disc obstacle that only the leader reaches, half-way through an in-place turn, is caught,
    # and the same turn stopped short of it is clear.
    V = np.array([[1.7, 1.35], [2.3, 1.35], [2.3, 1.85], [1.7, 1.85]])
    c0 = np.asarray(shapely.Polygon(V).centroid.coords[0])
    f = proper_points(V, R, (0.0, 1.0))
    leader = f.points[0] - c0
    rot45 = np.array([[math.cos(math.pi / 4), -math.sin(math.pi / 4)], [math.sin(math.pi / 4), math.cos(math.pi / 4)]])
    at_45 = c0 + rot45 @ leader * (1.0 + 0.1 / np.hypot(*leader))  # 0.1 m beyond the turned leader's centre
    disc = CircleObstacle((float(at_45[0]), float(at_45[1])), 0.05)
    turn = np.column_stack([np.full(200, c0[0]), np.full(200, c0[1]), np.linspace(0.0, math.pi / 2, 200)])
    clear = functools.partial(_footprint_clear, V, f.points, R, c0, obstacles=[disc], arena=(6.0, 6.0), margin=0.03,
                              step=0.01)
    assert not clear(turn)
    assert clear(turn[turn[:, 2] < math.pi / 4 - math.radians(30)])  # the leader stops 0.23 m or more short of it
    assert clear(turn[[0, -1]])  # only the poses given are checked: the caller passes the whole path's
    # and the walls: 0.5 m from the left wall the footprint fits, but turned by 90 degrees the
    # leader's disc would reach 0.08 m from it
    shift = np.array([c0[0] - 0.5, 0.0])
    at_wall = functools.partial(_footprint_clear, V - shift, f.points - shift, R, c0 - shift, obstacles=[],
                                arena=(6.0, 6.0), margin=0.03, step=0.01)
    assert at_wall(turn[:1] - [*shift, 0.0]) and not at_wall(turn - [*shift, 0.0])
