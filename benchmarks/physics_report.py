"""Physics against first principles: the figures of docs/results.md#physics, measured.

    python -m benchmarks.physics_report [--out docs/results/physics.json]

Measures, on the env's ``World`` (the same code the env steps): how far a resting block moves
in 60 s under a steady push below mu m g; how far a robot pushed broadside moves in 60 s below its
traction limit, and how fast it slides above it (against the motor-curve balance); the
full-torque top speed and yaw rate (against ``RobotParams.top_speed`` / ``top_yaw_rate``); the
omega / v of off-centre pushes (against the limit surface's d / rho^2); a block sliding along a
wall (against (T - mu N) / m); and the velocity servo's step responses, next to round 2's plain
PI law. ``tests/test_physics_fidelity.py`` asserts the same quantities with these helpers.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys

import numpy as np

from envs.files import write_json
from envs.transport.params import GRAVITY, PAPER_ROBOT
from envs.transport.scenario import load_scenario
from envs.transport.world import PhysicsParams, World
from tests.conftest import open_scenario

RP = PAPER_ROBOT
BLOCK = [[4.8, 4.8], [5.4, 4.8], [5.4, 5.4], [4.8, 5.4]]  # 0.6 m square, centroid (5.1, 5.1)


def world_of(robot=RP, physics=PhysicsParams(), **overrides) -> World:
    return World(load_scenario(open_scenario(**overrides), robot_radius=robot.radius), robot, physics)


def wheel_torque_for_push(force: float) -> float:
    """Per-wheel torque [N m] for a straight push of ``force`` [N] at rest (Eq. 3: F = 2 tau / r)."""
    return 0.5 * force * RP.wheel_radius


def broadside(traction: float, steps: int) -> tuple[float, float]:
    """Robot 0 (facing +y) pushes robot 1 (facing +x, touching it from below) sideways with a
    torque action of 0.5 (10.5 N at rest): robot 1's sideways travel [m] after one settling
    second and over the next ``steps`` control steps, and its final sideways speed [m/s]."""
    robot = dataclasses.replace(RP, traction=traction)
    world = world_of(robot=robot, robots=[[3.0, 1.0 - 2 * RP.radius, math.pi / 2], [3.0, 1.0, 0.0], [1.0, 5.0, 0.0]])
    tau = np.zeros((3, 2))
    tau[0] = 0.5 * RP.tau_max
    for _ in range(10):
        world.step(tau, velocity_mode=False)
    y1 = world.robot_bodies[1].position.y
    for _ in range(steps):
        world.step(tau, velocity_mode=False)
    return world.robot_bodies[1].position.y - y1, world.robot_bodies[1].velocity.y


PUSH = 2 * 0.5 * RP.tau_max / RP.wheel_radius  # 10.5 N


def push_off_centre(lever: float, seconds: float = 30.0) -> tuple[World, np.ndarray]:
    """A 1.2 m x 0.6 m, 3 kg block (friction 0.4) pushed along its long body axis through a point
    ``lever`` [m] to the side of the centroid, by a force servoed to hold 0.02 m/s; (world, the
    body-frame [vx, vy, omega] at the end)."""
    world = world_of(arena=[20.0, 20.0], physics=PhysicsParams(control_dt=0.01, substeps=1),
                     object={"vertices": [[9.4, 9.7], [10.6, 9.7], [10.6, 10.3], [9.4, 10.3]], "mass": 3.0,
                             "friction": 0.4})
    body = world.object_body
    f_max = world.object_friction_limits[0]

    def body_twist() -> np.ndarray:
        c, s = math.cos(body.angle), math.sin(body.angle)
        vx, vy = body.velocity
        return np.array([vx * c + vy * s, vy * c - vx * s, body.angular_velocity])

    for _ in range(int(seconds / 0.01)):
        force = f_max + 200.0 * (0.02 - body_twist()[0])
        body.apply_force_at_local_point((force, 0.0), (-0.6, lever))
        world.step(np.zeros((3, 2)), velocity_mode=False)
    return world, body_twist()


def step_response(physics: PhysicsParams, target: tuple[float, float], start=(0.0, 0.0), steps: int = 150):
    """Robot 0's body velocity normalised by ``target``'s nonzero entry, every 10 ms after the
    set-point jumps from ``start`` (held 1.5 s first) to ``target``."""
    world = World(load_scenario(open_scenario(), robot_radius=RP.radius), RP,
                  dataclasses.replace(physics, control_dt=0.01, substeps=1))
    command = np.zeros((3, 2))
    command[0] = start
    for _ in range(150):
        world.step(command, velocity_mode=True)
    command[0] = target
    index = 0 if target[0] else 1
    out = []
    for _ in range(steps):
        world.step(command, velocity_mode=True)
        poses, vel, w = world.robot_state()
        v = vel[0, 0] * math.cos(poses[0, 2]) + vel[0, 1] * math.sin(poses[0, 2])
        out.append((v, w[0])[index] / target[index])
    return np.array(out)


def rise_time(response: np.ndarray, level: float = 0.9) -> float:
    """First time [s] the response reaches ``level``, linearly interpolated between 10 ms samples."""
    k = int(np.argmax(response >= level))
    before = response[k - 1] if k > 0 else 0.0
    return 0.01 * (k + (level - before) / (response[k] - before))


OLD_SERVO = PhysicsParams(velocity_servo_gain=40.0, velocity_servo_integral_time=0.1, velocity_servo_setpoint_weight=1.0)
"""Round 2's servo: the plain PI law, critically damped with T = 50 ms (kp = 2 / T, ki = 1 / T^2)."""


SERVO_STEPS = (("0 -> v_max", (RP.v_max, 0.0), (0.0, 0.0)), ("0 -> 0.5 v_max", (0.5 * RP.v_max, 0.0), (0.0, 0.0)),
               ("0 -> 0.1 v_max", (0.1 * RP.v_max, 0.0), (0.0, 0.0)), ("-v_max -> v_max", (RP.v_max, 0.0), (-RP.v_max, 0.0)),
               ("0 -> omega_max", (0.0, RP.omega_max), (0.0, 0.0)), ("0 -> 0.1 omega_max", (0.0, 0.1 * RP.omega_max), (0.0, 0.0)),
               ("-omega_max -> omega_max", (0.0, RP.omega_max), (0.0, -RP.omega_max)))
"""The servo steps measured: (label, set-point, previous set-point), (v [m/s], omega [rad/s])."""


def block_creep(mass: float, fraction: float, seconds: float = 60.0) -> float:
    """How far [m] a block (friction 0.4) moves in ``seconds`` while robot 0, resting against it,
    pushes with ``fraction`` of mu m g."""
    world = world_of(robots=[[4.8 - RP.radius, 5.1, 0.0], [1.0, 2.5, 0.0], [1.0, 4.0, 0.0]],
                     object={"vertices": BLOCK, "mass": mass, "friction": 0.4})
    start = np.array(world.object_body.position)
    tau = np.zeros((3, 2))
    tau[0] = wheel_torque_for_push(fraction * 0.4 * mass * GRAVITY)
    for _ in range(int(round(seconds / world.physics.control_dt))):
        world.step(tau, velocity_mode=False)
    return float(np.hypot(*(np.array(world.object_body.position) - start)))


def report() -> dict:
    """Every figure of the module docstring, as plain numbers."""
    out: dict = {"creep_60s_m": {f"{m:g} kg at {f:g} mu m g": block_creep(m, f)
                                 for m, f in ((3.0, 0.18), (3.0, 0.54), (3.0, 0.89), (1000.0, 0.005))}}
    below = {}
    for share in (PUSH / (RP.traction * RP.mass * GRAVITY), 0.9):
        slide, speed = broadside(PUSH / (share * RP.mass * GRAVITY), 600)
        below[f"{share:.2f} of traction"] = {"slide_60s_m": slide, "final_speed_m_s": speed}
    traction = PUSH / (1.5 * RP.mass * GRAVITY)
    need = traction * RP.mass * GRAVITY * RP.wheel_radius / 2
    s = (RP.tau_max - need) / (RP.tau_max / RP.no_load_speed + RP.viscous_friction)
    slide, speed = broadside(traction, 60)
    out["traction"] = {"below_limit": below, "at_1.5x_limit": {"slide_6s_m": slide, "speed_m_s": speed,
                                                                "motor_curve_balance_m_s": s * RP.wheel_radius}}
    world = world_of(arena=[40.0, 6.0], robots=[[1.0, 1.0, 0.0], [30.0, 4.0, 0.0], [1.0, 4.0, 0.0]],
                     object={"vertices": [[38.8, 4.8], [39.4, 4.8], [39.4, 5.4], [38.8, 5.4]], "mass": 3.0})
    tau = np.zeros((3, 2))
    tau[0] = [RP.tau_max, RP.tau_max]
    tau[1] = [RP.tau_max, -RP.tau_max]
    for _ in range(300):
        world.step(tau, velocity_mode=False)
    _, vel, w = world.robot_state()
    out["motor_curve"] = {"top_speed_after_30s_m_s": float(np.hypot(*vel[0])), "top_speed_m_s": RP.top_speed,
                          "yaw_rate_after_30s_rad_s": float(abs(w[1])), "top_yaw_rate_rad_s": RP.top_yaw_rate}
    surface = {}
    for lever in (0.05, 0.1, 0.2):
        world, (vx, _, omega) = push_off_centre(lever)
        surface[f"lever {lever} m"] = {"omega_over_v": omega / vx, "limit_surface": -lever / world.object_support_radius**2}
    out["limit_surface"] = surface
    out["wall_slide"] = wall_slide()
    servo = {}
    for label, target, start in SERVO_STEPS:
        now, round2 = step_response(PhysicsParams(), target, start), step_response(OLD_SERVO, target, start)
        servo[label] = {"now_rise_90_s": rise_time(now), "now_peak": float(now.max()),
                        "round2_rise_90_s": rise_time(round2), "round2_peak": float(round2.max())}
    out["velocity_servo"] = servo
    return out


def wall_slide() -> dict:
    """A frictionless-ground block pressed on the left wall with 20 N and pulled along it with
    15 N for 0.3 s: its acceleration against (T - mu N) / m."""
    world = world_of(physics=PhysicsParams(control_dt=0.01, substeps=1),
                     object={"vertices": [[0.0005, 2.0], [0.6005, 2.0], [0.6005, 2.6], [0.0005, 2.6]], "mass": 3.0,
                             "friction": 0.0}, robots=[[3.0, 1.0, 0.0], [3.0, 3.0, 0.0], [3.0, 5.0, 0.0]])
    body = world.object_body
    normal, pull, m = 20.0, 15.0, 3.0
    for _ in range(30):
        body.apply_force_at_local_point((-normal, pull), (0.0, 0.0))
        world.step(np.zeros((3, 2)), velocity_mode=False)
    return {"acceleration_m_s2": body.velocity.y / 0.3, "coulomb_m_s2": (pull - RP.contact_friction * normal) / m}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.physics_report", description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default=None, help="JSON result file")
    args = parser.parse_args(argv)
    result = report()
    print(json.dumps(result, indent=2))
    if args.out:
        write_json(args.out, {"command": "python -m benchmarks.physics_report " + " ".join(sys.argv[1:] if argv is None else argv),
                              **result})
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
