"""The contact and drive physics against first principles (docs/method.md#ground-friction,
#traction, #motor-curve, #velocity-servo): static friction that holds, traction that holds,
the DC-motor curve, the limit surface shared by sliding and turning, the contact coefficient,
and the velocity servo's step response."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from benchmarks.physics_report import (BLOCK, OLD_SERVO, PUSH, broadside, push_off_centre, rise_time,
                                       step_response, wall_slide, wheel_torque_for_push, world_of)
from envs.transport.params import GRAVITY, PAPER_ROBOT
from envs.transport.scenario import load_scenario
from envs.transport.world import PhysicsParams, World
from tests.conftest import open_scenario

RP = PAPER_ROBOT


# ---------------------------------------------------------------- 1. static friction holds
@pytest.mark.parametrize("mass, fraction", [(3.0, 0.18), (3.0, 0.54), (3.0, 0.89), (1000.0, 0.005)])
def test_static_friction_holds_a_steady_push_below_mu_m_g(mass, fraction):
    # Robot 0 rests against the block's left face (touching, facing +x) and pushes with a
    # fraction of mu m g for 60 s. Before the fix a 3 kg block crept 2-10 mm/s at 0.18-0.89
    # mu m g (359 mm in 60 s at 0.54) and a 1000 kg block 12.5 mm at 0.5 %.
    world = world_of(robots=[[4.8 - RP.radius, 5.1, 0.0], [1.0, 2.5, 0.0], [1.0, 4.0, 0.0]],
                     object={"vertices": BLOCK, "mass": mass, "friction": 0.4})
    start = np.array(world.object_body.position)
    tau = np.zeros((3, 2))
    tau[0] = wheel_torque_for_push(fraction * 0.4 * mass * GRAVITY)
    for _ in range(600):
        world.step(tau, velocity_mode=False)
    assert world.robot_object_contact[0]  # it pushed all along
    assert np.hypot(*(np.array(world.object_body.position) - start)) < 1e-3
    assert abs(world.object_body.angle) < 1e-4


@pytest.mark.parametrize("factor", [1.1, 1.5, 2.5])
def test_above_mu_m_g_the_push_accelerates_the_block_by_the_kinetic_balance(factor):
    # A force on the object's centroid, set before every 10 ms step (one substep per step, so it
    # acts throughout): a = (F - mu m g) / m within 2 %.
    world = world_of(physics=PhysicsParams(control_dt=0.01, substeps=1))
    body = world.object_body
    mu, m = world.scenario.object_friction, world.scenario.object_mass
    force = factor * mu * m * GRAVITY
    steps = 20
    for _ in range(steps):
        body.apply_force_at_local_point((force, 0.0), (0.0, 0.0))
        world.step(np.zeros((3, 2)), velocity_mode=False)
    assert body.velocity.x / (steps * 0.01) == pytest.approx((force - mu * m * GRAVITY) / m, rel=0.02)
    assert abs(body.velocity.y) < 1e-9 and abs(body.angular_velocity) < 1e-9


# ---------------------------------------------------------------- 2. traction holds
@pytest.mark.parametrize("share", [PUSH / (RP.traction * RP.mass * GRAVITY), 0.9])
def test_traction_holds_a_steady_side_push_below_the_limit(share):
    # 18 % of the default 59 N traction (the failure: 837 mm in 60 s), and 90 % of a lowered one.
    traction = PUSH / (share * RP.mass * GRAVITY)
    slide, speed = broadside(traction, 600)
    assert abs(slide) < 5e-3 and abs(speed) < 1e-6


def test_traction_slides_at_the_motor_curve_speed_above_the_limit():
    # Traction at 1/1.5 of the push: the pair slides, and settles where the pusher's motor curve
    # force equals the sliding traction force: per wheel min(0.5, 1 - s / s0) tau_max - c s =
    # traction m g r / 2 at wheel speed s (the envelope binds here).
    traction = PUSH / (1.5 * RP.mass * GRAVITY)
    need = traction * RP.mass * GRAVITY * RP.wheel_radius / 2
    s = (RP.tau_max - need) / (RP.tau_max / RP.no_load_speed + RP.viscous_friction)
    assert RP.tau_max * (1 - s / RP.no_load_speed) < 0.5 * RP.tau_max  # the envelope binds
    slide, speed = broadside(traction, 60)  # 7 s in all: 2.6 m, short of the far wall
    assert speed == pytest.approx(s * RP.wheel_radius, rel=0.01)
    assert slide > 2.0


# ---------------------------------------------------------------- 3. the motor curve
def test_full_torque_reaches_the_motor_curve_top_speed_and_yaw_rate():
    # In a 40 m arena, 30 s of full torque: robot 0 drives straight, robot 1 turns in place.
    world = world_of(arena=[40.0, 6.0], robots=[[1.0, 1.0, 0.0], [30.0, 4.0, 0.0], [1.0, 4.0, 0.0]],
                     object={"vertices": [[38.8, 4.8], [39.4, 4.8], [39.4, 5.4], [38.8, 5.4]], "mass": 3.0})
    tau = np.zeros((3, 2))
    tau[0] = [RP.tau_max, RP.tau_max]
    tau[1] = [RP.tau_max, -RP.tau_max]
    speeds, rates = [], []
    for _ in range(300):
        world.step(tau, velocity_mode=False)
        _, vel, w = world.robot_state()
        speeds.append(np.hypot(*vel[0]))
        rates.append(abs(w[1]))
    assert max(speeds) <= 1.0 and max(rates) <= 2 * math.pi  # the bounds
    assert speeds[-1] == pytest.approx(RP.top_speed, rel=1e-6)
    assert RP.top_speed == pytest.approx(0.7037, abs=1e-4)  # r tau_max / (tau_max / s0 + c)
    # Yaw: I domega/dt = 2 b (tau_max - (tau_max / s0 + c) b omega / r) / r -> time constant 4.5 s
    decay = 2 * RP.half_axle**2 * (RP.tau_max / RP.no_load_speed + RP.viscous_friction) / (RP.wheel_radius**2 * RP.inertia)
    expected = RP.top_yaw_rate * (1 - (1 - decay * 0.01) ** 3000)
    assert rates[-1] == pytest.approx(expected, rel=1e-6)
    assert rates[-1] > 0.99 * RP.top_yaw_rate and RP.top_yaw_rate < 2 * math.pi


def test_the_paper_limits_lie_well_inside_the_motor_curve():
    # At v_max with omega_max (the fastest wheel the expert asks for) the motor still has 79 %
    # of tau_max; the top speed is 8.8 v_max.
    fastest = (RP.v_max + RP.half_axle * RP.omega_max) / RP.wheel_radius
    assert 1 - fastest / RP.no_load_speed > 0.78
    assert RP.top_speed > 8 * RP.v_max and RP.top_yaw_rate > 8 * RP.omega_max


def test_the_motor_curve_parameters_are_validated():
    for name, bad in (("no_load_speed", 0.0), ("no_load_speed", math.inf), ("viscous_friction", -0.1),
                      ("viscous_friction", math.nan), ("no_load_speed", True)):
        with pytest.raises(ValueError, match=f"RobotParams.{name}"):
            dataclasses.replace(RP, **{name: bad})
    assert dataclasses.replace(RP, viscous_friction=0.0).top_speed == pytest.approx(RP.no_load_speed * RP.wheel_radius)


# ---------------------------------------------------------------- 4. the limit surface
@pytest.mark.parametrize("lever", [0.05, 0.1, 0.2])
def test_an_off_centre_push_turns_the_object_as_the_limit_surface_predicts(lever):
    # Quasi-static sliding on the ellipse (F / f_max)^2 + (M / m_max)^2 = 1 with maximum
    # dissipation: the twist is along the normal at the wrench (F, -F d), so
    # omega / v = -d f_max^2 / m_max^2 = -d / rho^2 (rho = m_max / f_max, the support radius).
    world, (vx, vy, omega) = push_off_centre(lever)
    rho = world.object_support_radius
    assert world.object_friction_limits[1] == pytest.approx(world.object_friction_limits[0] * rho, rel=1e-12)
    assert omega / vx == pytest.approx(-lever / rho**2, rel=0.01)
    assert abs(vy) < 1e-3 * vx
    # With independent limits (the old model) a push below f_max could not slide the block at
    # all, and above it the turning friction would stay at m_max: here the sliding force is
    # below f_max, since force and torque share the budget.
    pivot, gear = world.object_friction_joints
    assert pivot.max_force < world.object_friction_limits[0] and 0 < gear.max_force < world.object_friction_limits[1]


def test_a_central_push_slides_without_turning():
    _, (vx, vy, omega) = push_off_centre(0.0, seconds=5.0)
    assert vx > 0.015 and abs(omega) < 1e-9 and abs(vy) < 1e-9


@pytest.mark.parametrize("share, moves", [(0.6, False), (0.8, True)])
def test_force_and_torque_share_one_budget_at_rest(share, moves):
    # A wrench of share x f_max with share x m_max: inside the box of independent limits either
    # way, but 2 x 0.8^2 = 1.28 > 1 lies outside the ellipse (the block breaks away), 2 x 0.6^2
    # = 0.72 inside (it holds).
    world = world_of(physics=PhysicsParams(control_dt=0.01, substeps=1))
    body = world.object_body
    f_max, m_max = world.object_friction_limits
    start = np.array(body.position)
    for _ in range(100):
        body.apply_force_at_local_point((share * f_max, 0.0), (0.0, 0.0))
        body.torque = share * m_max
        world.step(np.zeros((3, 2)), velocity_mode=False)
    moved = np.hypot(*(np.array(body.position) - start))
    if moves:
        assert moved > 1e-3 and body.angle > 1e-3
    else:
        assert moved < 1e-9 and abs(body.angle) < 1e-9


# ---------------------------------------------------------------- 5. the contact coefficient
def arbiter_frictions(world: World) -> dict:
    out = {}
    for arbiter_owner in (*world.robot_bodies, world.object_body):
        def record(arbiter):
            kinds = tuple(sorted(type(s.body).__name__ if s.body.body_type == s.body.STATIC else
                                 ("robot" if s in world.robot_shapes else "object") for s in arbiter.shapes))
            out[kinds] = arbiter.friction
        arbiter_owner.each_arbiter(record)
    return out


def test_every_contact_pair_has_the_documented_coefficient():
    # Robot 0 presses on the object, which presses on the top wall, robot 1 on robot 2, which
    # presses on the left wall: Chipmunk's combined coefficient is contact_friction for every pair.
    world = world_of(robots=[[5.1, 4.8 - RP.radius, math.pi / 2], [3 * RP.radius, 2.0, math.pi], [RP.radius, 2.0, math.pi]],
                     object={"vertices": [[4.8, 4.8], [5.4, 4.8], [5.4, 5.4], [4.8, 5.4]], "mass": 3.0})
    tau = np.zeros((3, 2))
    tau[0] = tau[1] = RP.tau_max
    for _ in range(40):
        world.step(tau, velocity_mode=False)
    frictions = arbiter_frictions(world)
    assert set(frictions) == {("object", "robot"), ("robot", "robot"), ("Body", "robot"), ("Body", "object")}
    assert all(value == pytest.approx(RP.contact_friction, rel=1e-12) for value in frictions.values())


def test_the_object_slides_along_a_wall_with_the_contact_coefficient():
    # A frictionless-ground block pressed onto the left wall with N = 20 N and pulled along it
    # with T = 15 N: a = (T - mu N) / m, mu = contact_friction = 0.5 (Chipmunk's 0.5 x 0.5 = 0.25
    # would give 3.3 m/s^2 instead of 1.67).
    slide = wall_slide()  # benchmarks/physics_report.py: 30 steps of 10 ms, one substep each
    assert slide["coulomb_m_s2"] == pytest.approx((15.0 - RP.contact_friction * 20.0) / 3.0, rel=1e-12)
    assert slide["acceleration_m_s2"] == pytest.approx(slide["coulomb_m_s2"], rel=0.02)


# ---------------------------------------------------------------- 6. the velocity servo
def test_velocity_steps_peak_within_two_percent_of_the_set_point():
    for target, start in (((RP.v_max, 0.0), (0.0, 0.0)), ((RP.v_max, 0.0), (-RP.v_max, 0.0)),
                          ((0.1 * RP.v_max, 0.0), (0.0, 0.0)), ((0.0, RP.omega_max), (0.0, 0.0)),
                          ((0.0, 0.1 * RP.omega_max), (0.0, 0.0)), ((0.0, RP.omega_max), (0.0, -RP.omega_max))):
        response = step_response(PhysicsParams(), target, start, steps=300)
        assert response.max() <= 1.02, (target, start)
        assert response[-1] == pytest.approx(1.0, abs=1e-3)  # settled within 3 s
    # The plain PI law (weight 1) peaked at 1.07-1.11 v_max: the test sees that.
    assert step_response(OLD_SERVO, (RP.v_max, 0.0)).max() > 1.05


def test_the_servo_is_no_slower_than_the_plain_pi_on_steps_from_rest():
    # 90 % rise times on the same physics, for speed steps from rest (the plain PI's 1.10-1.16
    # peaks were measured on these): as fast or faster (measured 0.037 / 0.027 / 0.019 s against
    # 0.039 / 0.032 / 0.032 s). Steps that keep the motors saturated most of the way (speed
    # reversals, full-rate turns with I = 2.3 kg m^2) are set by the torque until the last 10 %,
    # which the weighted law leaves to its integral: there it is slower, and the test bounds how
    # much (docs/method.md#velocity-servo gives the figures).
    for target in ((RP.v_max, 0.0), (0.5 * RP.v_max, 0.0), (0.1 * RP.v_max, 0.0)):
        new, old = rise_time(step_response(PhysicsParams(), target)), rise_time(step_response(OLD_SERVO, target))
        assert new <= old + 5e-4, target
    for target, start, bound in (((0.0, RP.omega_max), (0.0, 0.0), 1.03), ((0.0, 0.1 * RP.omega_max), (0.0, 0.0), 1.15),
                                 ((RP.v_max, 0.0), (-RP.v_max, 0.0), 1.9), ((0.0, RP.omega_max), (0.0, -RP.omega_max), 1.1)):
        new, old = rise_time(step_response(PhysicsParams(), target, start)), rise_time(step_response(OLD_SERVO, target, start))
        assert new <= bound * old, (target, start, new, old)


def test_the_servo_parameters_are_validated():
    for name, bad in (("velocity_servo_gain", 0.0), ("velocity_servo_gain", 101.0), ("velocity_servo_gain", math.nan),
                      ("velocity_servo_integral_time", 0.0), ("velocity_servo_integral_time", math.inf),
                      ("velocity_servo_setpoint_weight", 1.5), ("velocity_servo_setpoint_weight", -0.1)):
        with pytest.raises(ValueError, match=f"PhysicsParams.{name}"):
            dataclasses.replace(PhysicsParams(), **{name: bad})
    PhysicsParams(velocity_servo_gain=100.0)  # kp dt = 1 is the bound itself


def test_the_servo_gains_come_from_the_firmware_robot():
    # A robot twice as heavy as its firmware believes: the servo's force is computed for the
    # nominal mass, so it accelerates half as fast at first; told the true mass, it matches the
    # nominal robot's response exactly.
    heavy = dataclasses.replace(RP, mass=2 * RP.mass)
    scenario = load_scenario(open_scenario(), robot_radius=RP.radius)
    physics = PhysicsParams(control_dt=0.01, substeps=1)
    command = np.zeros((3, 2))
    command[0] = [0.1 * RP.v_max, 0.0]

    def first_speed(robot, firmware):
        world = World(scenario, robot, physics, firmware=firmware)
        world.step(command, velocity_mode=True)
        return world.robot_state()[1][0, 0]

    nominal = first_speed(RP, None)
    assert first_speed(heavy, RP) == pytest.approx(0.5 * nominal, rel=1e-9)
    assert first_speed(heavy, heavy) == pytest.approx(nominal, rel=1e-9)
    with pytest.raises(TypeError, match="firmware"):
        World(scenario, RP, physics, firmware="nominal")
