"""The world's physics against the paper's model (docs/method.md#robot-model) and Coulomb friction."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from shapely.geometry import Polygon
from shapely.ops import unary_union

from envs import transport_v1
from envs.transport.params import GRAVITY, PAPER_ROBOT
from envs.transport.scenario import load_scenario
from envs.transport.decomposition import convex_pieces
from envs.transport.world import PhysicsParams, World
from tests.conftest import full_torque_speed, linear_response, open_scenario

RP = PAPER_ROBOT


def make_world(robot=RP, **overrides) -> World:
    return World(load_scenario(open_scenario(**overrides), robot_radius=robot.radius), robot, PhysicsParams())


def body_velocity(world: World, i: int) -> tuple[float, float, float]:
    """(forward, lateral, yaw rate) of robot i."""
    poses, vel, w = world.robot_state()
    c, s = math.cos(poses[i, 2]), math.sin(poses[i, 2])
    return vel[i, 0] * c + vel[i, 1] * s, vel[i, 1] * c - vel[i, 0] * s, w[i]


def test_equal_torques_give_forward_acceleration():
    # Inside the motor envelope the wheels deliver the command less the viscous loss c s:
    # Eq. 3 gives m dv/dt = (tau1 + tau2 - 2 c v / r) / r.
    dt = PhysicsParams().substep_dt
    for robot in (RP, dataclasses.replace(RP, viscous_friction=0.0)):
        world = make_world(robot=robot)
        tau = np.zeros((3, 2))
        tau[0] = [0.5, 0.5]
        world.step(tau, velocity_mode=False)  # 0.1 s: 0.14 m/s, well inside the envelope
        v, lat, w = body_velocity(world, 0)
        c, r, m = robot.viscous_friction, robot.wheel_radius, robot.mass
        expected = linear_response((0.5 + 0.5) / (r * m), 2 * c / (r * r * m), 10, dt)
        assert v == pytest.approx(expected, rel=1e-9)
        assert abs(w) < 1e-9 and abs(lat) < 1e-9
        # The robots that got no torque did not move at all.
        assert body_velocity(world, 1) == (0.0, 0.0, 0.0)
    assert v == pytest.approx(0.1 * 1.0 / (RP.wheel_radius * RP.mass), rel=1e-12)  # c = 0: Eq. 3 exactly


def test_opposite_torques_give_yaw_acceleration():
    # I domega/dt = b (tau1 - tau2) / r with tau_i = command - c s_i, s_1 = -s_2 = b omega / r.
    world = make_world()
    tau = np.zeros((3, 2))
    tau[1] = [0.6, -0.6]
    for _ in range(10):
        world.step(tau, velocity_mode=False)
    v, _, w = body_velocity(world, 1)
    b, r, inertia, c = RP.half_axle, RP.wheel_radius, RP.inertia, RP.viscous_friction
    expected = linear_response(b * (0.6 + 0.6) / (r * inertia), 2 * c * b * b / (r * r * inertia), 100,
                               PhysicsParams().substep_dt)
    assert w == pytest.approx(expected, rel=1e-9)
    assert abs(v) < 1e-9
    # tau1 is the right wheel: more torque on the right turns counter-clockwise (omega > 0).
    assert w > 0


def lateral_ratio(robot) -> float:
    """Peak |lateral| / |forward| speed while driving a circle at 0.5 m/s, 1 rad/s."""
    world = make_world(robot=robot, robots=[[3.0, 1.5, 0.0], [0.5, 5.5, 0.0], [1.0, 4.0, 0.0]])
    target = np.zeros((3, 2))
    target[0] = [0.5, 1.0]
    worst = 0.0
    for step in range(40):
        world.step(target, velocity_mode=True)
        v, lat, _ = body_velocity(world, 0)
        if step > 10:
            worst = max(worst, abs(lat) / abs(v))
    return worst


def test_no_lateral_slip_while_turning_at_speed():
    # The traction groove is solved with everything else, so the lateral speed left after a
    # substep is the solver's residue, far below the omega * dt_sub = 1 % of the forward speed
    # that a correction applied between substeps would leave.
    assert lateral_ratio(RP) < 1e-6
    # Without traction the same manoeuvre slides sideways: the constraint is what holds it.
    assert lateral_ratio(dataclasses.replace(RP, traction=1e-4)) > 0.2


def test_a_hard_shove_slides_a_robot_sideways_by_coulomb_traction():
    world = make_world()
    body = world.robot_bodies[0]
    y0 = body.position.y
    shove = 0.5  # [m/s] lateral (the robot faces +x, so +y is its left)
    body.velocity = (0.0, shove)
    world.step(np.zeros((3, 2)), velocity_mode=False)
    decel = RP.traction * GRAVITY
    # Coulomb sliding: Chipmunk moves the bodies first, then solves the velocities, where the
    # traction groove takes traction*g*dt off the lateral speed each substep; so the slide is
    # dt * sum_k max(0, v0 - k a dt), k = 0..9; the continuous-time figure v0^2 / (2 a) is
    # within one substep's travel of it.
    dt = PhysicsParams().substep_dt
    slide = body.position.y - y0
    discrete = dt * sum(max(0.0, shove - k * decel * dt) for k in range(10))
    assert slide == pytest.approx(discrete, rel=1e-6)
    assert abs(slide - shove**2 / (2 * decel)) < shove * dt
    assert abs(body_velocity(world, 0)[1]) < 1e-15
    # A shove below one substep's traction impulse is absorbed within the first substep: the
    # robot moves only that substep's v0 dt.
    world = make_world()
    body = world.robot_bodies[0]
    small = 0.5 * decel * PhysicsParams().substep_dt
    body.velocity = (0.0, small)
    y0 = body.position.y
    world.step(np.zeros((3, 2)), velocity_mode=False)
    assert body.position.y - y0 == pytest.approx(small * dt, rel=1e-9)
    assert abs(body_velocity(world, 0)[1]) < 1e-15


def test_resting_object_stays_put():
    world = make_world()
    start = world.object_state()[0]
    for _ in range(100):
        world.step(np.zeros((3, 2)), velocity_mode=False)
    pose, vel = world.object_state()
    assert np.abs(pose - start).max() < 1e-12 and np.abs(vel).max() < 1e-12


@pytest.mark.parametrize("factor", [0.9, 1.5, 2.5])
def test_push_force_moves_the_object_only_above_mu_m_g(factor):
    world = make_world()
    body = world.object_body
    mu, m = world.scenario.object_friction, world.scenario.object_mass
    force = factor * mu * m * GRAVITY
    dt = world.physics.substep_dt
    x0 = body.position.x
    steps = 20  # 0.2 s: the object moves at most 0.12 m, clear of the wall
    for _ in range(steps):
        body.apply_force_at_local_point((force, 0.0), (0.0, 0.0))
        world.space.step(dt)
    if factor < 1:
        assert abs(body.position.x - x0) < 1e-9 and abs(body.velocity.x) < 1e-9
    else:
        # Kinetic friction mu m g opposes the push: a = (F - mu m g) / m.
        assert body.velocity.x / (steps * dt) == pytest.approx((force - mu * m * GRAVITY) / m, rel=0.03)


def test_object_rotation_friction_uses_support_radius():
    world = make_world()
    body = world.object_body
    sc = world.scenario
    limit = sc.object_friction * sc.object_mass * GRAVITY * world.object_support_radius
    # Square of side 0.6: mean distance of the area from the centre is 0.6 * 0.3826 = 0.2296 m.
    assert world.object_support_radius == pytest.approx(0.6 * 0.38260, rel=0.01)
    for torque, moves in ((0.8 * limit, False), (2.0 * limit, True)):
        world = make_world()
        body = world.object_body
        for _ in range(50):
            body.torque = torque
            world.space.step(world.physics.substep_dt)
        if moves:
            expected = (torque - limit) / body.moment * 0.5
            assert body.angular_velocity == pytest.approx(expected, rel=0.03)
        else:
            assert abs(body.angular_velocity) < 1e-9


SHAPES = {
    "L": [[0, 0], [1, 0], [1, 0.3], [0.3, 0.3], [0.3, 1], [0, 1]],
    "T": [[0, 0.7], [0.35, 0.7], [0.35, 0], [0.65, 0], [0.65, 0.7], [1, 0.7], [1, 1], [0, 1]],
    "U": [[0, 0], [1, 0], [1, 1], [0.7, 1], [0.7, 0.3], [0.3, 0.3], [0.3, 1], [0, 1]],
    "notched": [[0, 0], [1, 0], [1, 0.6], [0.6, 0.6], [0.5, 0.4], [0.4, 0.6], [0, 0.6]],
    "comb": [[0, 0], [1, 0], [1, 1], [0.8, 1], [0.8, 0.4], [0.6, 0.4], [0.6, 1], [0.4, 1], [0.4, 0.4], [0.2, 0.4], [0.2, 1], [0, 1]],
}


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_concave_decomposition_preserves_area_and_centroid(name):
    poly = Polygon(SHAPES[name])
    pieces = convex_pieces(np.array(poly.exterior.coords[:-1]))
    assert len(pieces) >= 2
    areas = np.array([Polygon(p).area for p in pieces])
    centroids = np.array([Polygon(p).centroid.coords[0] for p in pieces])
    assert areas.sum() == pytest.approx(poly.area, rel=1e-9)
    assert np.allclose((areas[:, None] * centroids).sum(0) / areas.sum(), poly.centroid.coords[0], atol=1e-9)
    for p in pieces:  # each piece is convex (pymunk needs it)
        assert Polygon(p).convex_hull.area == pytest.approx(Polygon(p).area, rel=1e-9)
    union = unary_union([Polygon(p) for p in pieces])
    assert union.symmetric_difference(poly).area < 1e-9


def test_concave_object_body_matches_polygon():
    env = transport_v1.parallel_env(scenario="paper_concave")
    env.reset(seed=0)
    world = env.world
    poly = Polygon(env.scenario.object_vertices)
    assert len(world.object_shapes) >= 2
    assert world.object_body.mass == pytest.approx(env.scenario.object_mass)
    assert np.allclose(world.object_body.position, poly.centroid.coords[0], atol=1e-12)
    assert sum(s.area for s in world.object_shapes) == pytest.approx(poly.area, rel=1e-9)


def test_velocity_servo_reaches_set_point():
    world = make_world()
    target = np.zeros((3, 2))
    target[2] = [RP.v_max, -RP.omega_max]
    # 2 s: the turn saturates the motors for 0.5 s (I = 2.3 kg m^2), after which the integral's
    # share of the set-point (1 - w, PhysicsParams.velocity_servo_setpoint_weight) comes in with
    # the servo's slow pole, 7.3 /s.
    for _ in range(20):
        world.step(target, velocity_mode=True)
    v, _, w = body_velocity(world, 2)
    assert v == pytest.approx(RP.v_max, rel=1e-3) and w == pytest.approx(-RP.omega_max, rel=1e-3)


def test_torque_mode_speed_follows_impulse_of_saturated_action():
    env = transport_v1.parallel_env(scenario=open_scenario(), action_mode="torque")
    env.reset(seed=0)
    # Out-of-range finite actions are clipped to [-1, 1] -> tau_max.
    env.step({"robot_0": np.array([5.0, 5.0]), "robot_1": np.zeros(2), "robot_2": np.zeros(2)})
    v = env.snapshot().robot_velocities[0, 0]
    assert v == pytest.approx(full_torque_speed(RP, 10, PhysicsParams().substep_dt), rel=1e-9)
    # Without the motor curve it would be Eq. 3's 2 tau_max / (r m) t; the curve takes 9 % off.
    assert v < 0.95 * 2 * RP.tau_max / (RP.wheel_radius * RP.mass) * 0.1


@pytest.mark.parametrize("target", ["wall", "object"])
def test_contacts_do_not_let_a_robot_sink_in(target):
    # Robot 0 drives at full torque for 3 s into the left wall, or into the object (square
    # 4.8-5.4) from 0.5 m below it. Chipmunk resolves overlap beyond the 1 mm slop at about
    # 6 (overlap - slop) m/s per substep, so 21 N leaves about 6 mm; pymunk's default slop of
    # 0.1 would leave 10 cm.
    robots = [[0.5, 1.0, math.pi], [1.0, 2.5, 0.0], [1.0, 4.0, 0.0]] if target == "wall" else \
        [[5.1, 4.3, math.pi / 2], [1.0, 2.5, 0.0], [1.0, 4.0, 0.0]]
    world = make_world(robots=robots, object={"vertices": [[4.8, 4.8], [5.4, 4.8], [5.4, 5.4], [4.8, 5.4]], "mass": 30.0})
    tau = np.zeros((3, 2))
    tau[0] = [RP.tau_max, RP.tau_max]
    gaps = []
    for _ in range(30):
        world.step(tau, velocity_mode=False)
        x, y = world.robot_bodies[0].position
        gaps.append(x - RP.radius if target == "wall" else world.object_body.position.y - 0.3 - (y + RP.radius))
    # The robot reached the target within the first second and still presses on it at the end
    # (a robot that never got there, gap > 0, fails here) ...
    assert max(gaps[10:]) <= 0.0 and gaps[-1] < 0.0
    # ... without sinking in more than 1 cm.
    assert min(gaps) > -0.01
