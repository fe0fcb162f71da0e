"""The pymunk world: robots with the paper's wheel dynamics, the object, obstacles and walls.

Top-down, gravity 0. Units are SI throughout: metres, seconds, kilograms, radians, newtons.

* Robots (docs/method.md#robot-model, Eqs. 1-3): dynamic circle bodies whose centre is the axle
  centre O_i. Each physics substep adds the wheel-torque accelerations of Eq. 3,
  dv/dt = (tau_1 + tau_2) / (r m) along the heading and domega/dt = b (tau_1 - tau_2) / (r I),
  then enforces the no-slip constraint of Eq. 1 by a lateral impulse bounded by wheel-ground
  traction (|J| <= traction m g dt): a robot shoved harder than that slides sideways.
* Object: one dynamic body at the polygon's centroid; a concave polygon is decomposed into convex
  pymunk pieces. Ground friction is the top-down pymunk idiom: a PivotJoint and a GearJoint to the
  static body with max_bias = 0, max_force = mu m g and a torque limit mu m g rho, where rho is
  the polygon's support radius (the mean distance of its area from the centroid, i.e. the torque
  of uniform Coulomb pressure in pure rotation).
* Obstacles and walls: static circles/polygons and four thick wall boxes outside the arena.

Speed: the substep loop is the hot path (10 substeps per 0.1 s control step). It talks to
Chipmunk through pymunk's cffi handles (``pymunk._chipmunk.lib`` and the raw pointers
``Body._body``, ``Space._space``) with plain Python floats, which costs about what setting one
velocity per robot through pymunk's public API does. Those handles are private pymunk API: they
are looked up once, guarded, at import (``FAST_PATH_PROBLEM`` says why they are unavailable,
else is None). Without them ``World(fast=True)`` runs the public-API path, which gives the same
numbers about 2x slower, and ``World.fast`` is False. ``fast=False`` uses only the public API,
in the substep loop and in ``robot_state``; a test checks the two paths give bitwise-identical
trajectories.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pymunk
import shapely
from shapely.geometry import Polygon

from .decomposition import convex_pieces
from .params import GRAVITY, RobotParams
from .scenario import CircleObstacle, Scenario

# Collision types (pymunk Shape.collision_type).
ROBOT, OBJECT, OBSTACLE, WALL = 1, 2, 3, 4


@dataclasses.dataclass(frozen=True)
class PhysicsParams:
    """Time stepping and solver settings."""

    control_dt: float = 0.1
    """Control period [s]: one env step, one joint action (the paper's dt)."""
    substeps: int = 10
    """Physics substeps per control period (10 -> 10 ms substeps)."""
    solver_iterations: int = 10
    """Chipmunk constraint/contact solver iterations per substep."""
    collision_slop: float = 0.001
    """Overlap between shapes that contacts tolerate [m] (pymunk's default, 0.1, assumes pixels
    and would let a robot sink 10 cm into the object)."""
    wall_thickness: float = 0.5
    """Thickness of the static wall boxes outside the arena border [m] (thick, so that a fast
    body cannot tunnel through in one substep)."""
    velocity_servo_time_constant: float = 0.05
    """Velocity action mode: time constant T of the robots' firmware PI velocity loop
    (critically damped, both poles at -1/T; see ``World.step``) [s]."""

    def __post_init__(self) -> None:
        if not (math.isfinite(self.control_dt) and self.control_dt > 0):
            raise ValueError(f"PhysicsParams.control_dt must be positive, got {self.control_dt!r}")
        if isinstance(self.substeps, bool) or not (isinstance(self.substeps, int) and self.substeps >= 1):
            raise ValueError(f"PhysicsParams.substeps must be an integer >= 1, got {self.substeps!r}")
        if isinstance(self.solver_iterations, bool) or not (isinstance(self.solver_iterations, int) and self.solver_iterations >= 1):
            raise ValueError("PhysicsParams.solver_iterations must be an integer >= 1")
        if not (math.isfinite(self.collision_slop) and self.collision_slop >= 0):
            raise ValueError(f"PhysicsParams.collision_slop must be >= 0 [m], got {self.collision_slop!r}")
        if not self.wall_thickness > 0:
            raise ValueError("PhysicsParams.wall_thickness must be positive")
        if not self.velocity_servo_time_constant >= self.control_dt / self.substeps:
            raise ValueError(
                "PhysicsParams.velocity_servo_time_constant must be at least one substep "
                f"({self.control_dt / self.substeps} s) for the discrete servo to be stable"
            )

    @property
    def substep_dt(self) -> float:
        """Length of one physics substep [s]."""
        return self.control_dt / self.substeps


def support_radius(vertices: np.ndarray, samples_per_axis: int = 200) -> float:
    """Mean distance of the polygon's area from its centroid [m] (numerical quadrature on a
    ``samples_per_axis``-square grid of cell centres over the bounding box)."""
    poly = Polygon(vertices)
    c = np.array(poly.centroid.coords[0])
    x0, y0, x1, y1 = poly.bounds
    hx, hy = (x1 - x0) / samples_per_axis, (y1 - y0) / samples_per_axis
    gx, gy = np.meshgrid(x0 + hx * (np.arange(samples_per_axis) + 0.5), y0 + hy * (np.arange(samples_per_axis) + 0.5))
    inside = shapely.contains_xy(poly, gx, gy)
    return float(np.hypot(gx[inside] - c[0], gy[inside] - c[1]).mean())


def _substeps(space, handles, accessors, items, servo, substeps: int, dt: float, lateral_max: float) -> None:
    """The substep loop: wheel dynamics (Eq. 3), the firmware servo in velocity mode, the
    traction-bounded no-slip impulse (Eq. 1), then one Chipmunk step, ``substeps`` times.

    ``accessors`` are (get_angle, get_velocity, get_angular_velocity, set_velocity,
    set_angular_velocity, step) acting on ``handles`` and ``space``: Chipmunk's cffi functions on
    raw pointers (the fast path) or pymunk's public API on Body/Space objects (the reference
    path); the arithmetic is the same, so both give bitwise-identical results (tested).

    Torque mode (``servo`` None): ``items`` rows are (robot, dv, dw), the constant velocity
    increments per substep. Velocity mode: rows are (robot, v_d, w_d) and ``servo`` is
    (kp_v, kp_w, ki_v, ki_w, tau_max, fv, fw, integrals), where ``integrals`` is the per-robot
    [int e_v, int e_w] list carried across control steps (updated in place).
    """
    get_angle, get_vel, get_w, set_vel, set_w, step = accessors
    cos, sin = math.cos, math.sin
    rows = [(handles[i], i, a0, a1) for i, a0, a1 in items]
    if servo is not None:
        kpv, kpw, kiv, kiw, tau_max, fv, fw, integrals = servo
    for _ in range(substeps):
        for h, i, a0, a1 in rows:
            th = get_angle(h)
            vel = get_vel(h)
            vx = vel.x
            vy = vel.y
            w = get_w(h)
            c = cos(th)
            s = sin(th)
            v = vx * c + vy * s
            lat = vy * c - vx * s
            if servo is None:
                v = v + a0
                w = w + a1
            else:
                # PI servo on (v, omega): u = kp e + ki int e, tau = A^-1 u (docs/method.md#velocity-servo),
                # both wheels scaled together at the torque limit; no integration while saturated.
                ev = a0 - v
                ew = a1 - w
                acc = integrals[i]
                t1v = kpv * ev + kiv * acc[0]
                t1w = kpw * ew + kiw * acc[1]
                t1 = t1v + t1w
                t2 = t1v - t1w
                peak = max(abs(t1), abs(t2))
                if peak > tau_max:
                    t1 *= tau_max / peak
                    t2 *= tau_max / peak
                else:
                    acc[0] += ev * dt
                    acc[1] += ew * dt
                v = v + (t1 + t2) * fv
                w = w + (t1 - t2) * fw
            if lat > lateral_max:
                lat -= lateral_max
            elif lat < -lateral_max:
                lat += lateral_max
            else:
                lat = 0.0
            set_vel(h, (v * c - lat * s, v * s + lat * c))
            set_w(h, w)
        step(space, dt)


def _private_chipmunk() -> tuple[tuple | None, str | None]:
    """The fast path's accessors and readers (Chipmunk's cffi functions, which act on the raw
    ``Body._body`` / ``Space._space`` pointers), or None and why they are unavailable."""
    try:
        from pymunk._chipmunk import lib

        for owner, handle in ((pymunk.Space(), "_space"), (pymunk.Body(1.0, 1.0), "_body")):
            if not hasattr(owner, handle):
                raise AttributeError(f"{type(owner).__name__} has no {handle!r}")
        accessors = (lib.cpBodyGetAngle, lib.cpBodyGetVelocity, lib.cpBodyGetAngularVelocity,
                     lib.cpBodySetVelocity, lib.cpBodySetAngularVelocity, lib.cpSpaceStep)
        readers = (lib.cpBodyGetPosition, lib.cpBodyGetAngle, lib.cpBodyGetVelocity,
                   lib.cpBodyGetAngularVelocity)
    except (ImportError, AttributeError) as error:
        return None, (f"pymunk {pymunk.version} lacks the private Chipmunk handles of the fast "
                      f"path ({type(error).__name__}: {error}); World uses the public API")
    return (accessors, readers), None


_FAST, FAST_PATH_PROBLEM = _private_chipmunk()
"""``_FAST``: (substep accessors, ``robot_state`` readers) on raw Chipmunk pointers, or None.
``FAST_PATH_PROBLEM``: None when the fast path is available, else why not (a sentence)."""


def _set_velocity(body, value):
    body.velocity = value


def _set_angular_velocity(body, value):
    body.angular_velocity = value


_PUBLIC = (lambda body: body.angle, lambda body: body.velocity, lambda body: body.angular_velocity,
           _set_velocity, _set_angular_velocity, lambda space, dt: space.step(dt))


class World:
    """The physics of one episode. Rebuilt from its ``Scenario`` on every env reset.

    Args:
        scenario: a validated scenario.
        robot: robot parameters (all three robots share them).
        physics: time stepping settings.
        fast: use the cffi fast path in the substep loop and ``robot_state`` (default) when
            pymunk has its private handles (else the public path, see ``FAST_PATH_PROBLEM``);
            ``False`` uses only pymunk's public API (same numbers, about 2x slower).
    """

    def __init__(self, scenario: Scenario, robot: RobotParams, physics: PhysicsParams, fast: bool = True):
        self.scenario = scenario
        self.robot = robot
        self.physics = physics
        self.fast = bool(fast) and _FAST is not None
        """Whether this world runs the fast path (False when asked not to or unavailable)."""
        space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        space.iterations = physics.solver_iterations
        space.collision_slop = physics.collision_slop
        self.space = space
        self._add_walls()
        self._add_obstacles()
        self._add_object()
        self._add_robots()
        self._install_contact_handlers()

    # ------------------------------------------------------------------ building
    def _add_walls(self) -> None:
        w, h = self.scenario.arena
        t = self.physics.wall_thickness
        boxes = [
            [(-t, -t), (w + t, -t), (w + t, 0.0), (-t, 0.0)],
            [(-t, h), (w + t, h), (w + t, h + t), (-t, h + t)],
            [(-t, 0.0), (0.0, 0.0), (0.0, h), (-t, h)],
            [(w, 0.0), (w + t, 0.0), (w + t, h), (w, h)],
        ]
        for box in boxes:
            shape = pymunk.Poly(self.space.static_body, box)
            shape.collision_type = WALL
            shape.friction = 1.0
            self.space.add(shape)

    def _add_obstacles(self) -> None:
        for obstacle in self.scenario.obstacles:
            if isinstance(obstacle, CircleObstacle):
                shapes = [pymunk.Circle(self.space.static_body, obstacle.radius, tuple(obstacle.center))]
            else:
                shapes = [pymunk.Poly(self.space.static_body, [tuple(p) for p in piece])
                          for piece in convex_pieces(np.array(obstacle.vertices))]
            for shape in shapes:
                shape.collision_type = OBSTACLE
                shape.friction = 1.0
                self.space.add(shape)

    def _add_object(self) -> None:
        sc = self.scenario
        verts = np.array(sc.object_vertices, dtype=float)
        poly = Polygon(verts)
        centroid = np.array(poly.centroid.coords[0])
        local = verts - centroid
        pieces = convex_pieces(local)
        # Moment of inertia of the uniform lamina: sum of the pieces' moments about the centroid.
        area = poly.area
        moment = sum(
            pymunk.moment_for_poly(sc.object_mass * Polygon(p).area / area, [tuple(q) for q in p])
            for p in pieces
        )
        body = pymunk.Body(sc.object_mass, moment)
        body.position = tuple(centroid)
        self.space.add(body)
        self.object_shapes = []
        for piece in pieces:
            shape = pymunk.Poly(body, [tuple(q) for q in piece])
            shape.collision_type = OBJECT
            shape.friction = self.robot.contact_friction
            self.space.add(shape)
            self.object_shapes.append(shape)
        friction_force = sc.object_friction * sc.object_mass * GRAVITY
        self.object_support_radius = support_radius(local)
        pivot = pymunk.PivotJoint(self.space.static_body, body, (0.0, 0.0), (0.0, 0.0))
        pivot.max_bias = 0.0
        pivot.max_force = friction_force
        gear = pymunk.GearJoint(self.space.static_body, body, 0.0, 1.0)
        gear.max_bias = 0.0
        gear.max_force = friction_force * self.object_support_radius
        self.space.add(pivot, gear)
        self.object_body = body
        self.object_local_vertices = local

    def _add_robots(self) -> None:
        rp = self.robot
        self.robot_bodies = []
        self.robot_shapes = []
        for x, y, theta in self.scenario.robots:
            body = pymunk.Body(rp.mass, rp.inertia)
            body.position = (x, y)
            body.angle = theta
            shape = pymunk.Circle(body, rp.radius)
            shape.collision_type = ROBOT
            shape.friction = rp.contact_friction
            self.space.add(body, shape)
            self.robot_bodies.append(body)
            self.robot_shapes.append(shape)
        self._robot_ptrs = [b._body for b in self.robot_bodies] if self.fast else None
        self._servo_integrals = [[0.0, 0.0] for _ in self.robot_bodies]
        self._robot_index = {shape: i for i, shape in enumerate(self.robot_shapes)}

    def _install_contact_handlers(self) -> None:
        """Contact bookkeeping by Chipmunk's begin/separate events, which fire only when a
        contact starts or ends (querying every body's arbiters each step would cost more than
        the rest of the contact handling)."""
        self.contact_pairs: set = set()
        """(robot or object) x (obstacle or wall) shape pairs in contact now, as (id, id)."""
        self.collision_count = 0
        """New robot/object contacts with obstacles or walls since the world was built. Counted
        per pair of pymunk shapes, so one touch of a concave object (several convex pieces), of
        a decomposed polygon obstacle, or of two wall boxes at once in a corner counts each pair."""
        self._object_touches = [0, 0, 0]

        def hazard_begin(arbiter, space, data):
            a, b = arbiter.shapes
            self.contact_pairs.add((id(a), id(b)))
            self.collision_count += 1

        def hazard_separate(arbiter, space, data):
            a, b = arbiter.shapes
            self.contact_pairs.discard((id(a), id(b)))

        def object_begin(arbiter, space, data):
            for shape in arbiter.shapes:
                index = self._robot_index.get(shape)
                if index is not None:
                    self._object_touches[index] += 1

        def object_separate(arbiter, space, data):
            for shape in arbiter.shapes:
                index = self._robot_index.get(shape)
                if index is not None:
                    self._object_touches[index] -= 1

        for mover in (ROBOT, OBJECT):
            for hazard in (OBSTACLE, WALL):
                self.space.on_collision(mover, hazard, begin=hazard_begin, separate=hazard_separate)
        self.space.on_collision(ROBOT, OBJECT, begin=object_begin, separate=object_separate)

    @property
    def robot_object_contact(self) -> list[bool]:
        """Whether each robot touches the object now."""
        return [n > 0 for n in self._object_touches]

    # ------------------------------------------------------------------ stepping
    def step(self, command: np.ndarray, velocity_mode: bool) -> None:
        """Advance one control period with a zero-order-hold command for each robot.

        Args:
            command: (3, 2) float array. Torque mode (``velocity_mode=False``): wheel torques
                (tau_1 right, tau_2 left) [N m], already within +-tau_max. Velocity mode:
                body-velocity set-points (v [m/s], omega [rad/s]), realised by the robot's
                firmware servo: every substep a PI law u = (2/T) e + (1/T^2) int e on the
                velocity error e (critically damped, time constant T =
                ``PhysicsParams.velocity_servo_time_constant``; the integral removes the
                steady-state lag under load, such as pushing the object) is mapped to wheel
                torques through tau = A^-1 u (docs/method.md#velocity-servo); both torques are scaled down
                together if either exceeds tau_max (keeping the commanded curvature), and the
                integral is frozen while saturated (anti-windup).
            velocity_mode: selects the meaning of ``command``.
        """
        rp = self.robot
        dt = self.physics.substep_dt
        r, b, m, inertia = rp.wheel_radius, rp.half_axle, rp.mass, rp.inertia
        lateral_max = rp.traction * GRAVITY * dt  # largest lateral velocity change per substep
        cmd = np.asarray(command, dtype=float).tolist()
        if velocity_mode:
            # Firmware PI servo: u = kp e + ki int e with kp = 2/T, ki = 1/T^2 (critically damped
            # for dV/dt = u, both closed-loop poles at -1/T); tau = A^-1 u = r [[m/2, I/2b], [m/2, -I/2b]] u.
            T = self.physics.velocity_servo_time_constant
            kp, ki = 2.0 / T, 1.0 / T**2
            hv, hw = 0.5 * r * m, 0.5 * r * inertia / b
            items = [(i, vd, wd) for i, (vd, wd) in enumerate(cmd)]
            servo = (hv * kp, hw * kp, hv * ki, hw * ki, rp.tau_max, dt / (r * m), b * dt / (r * inertia),
                     self._servo_integrals)
        else:
            # Eq. 3 with C = 0: constant velocity increments per substep over the control period.
            items = [(i, (t1 + t2) / (r * m) * dt, b * (t1 - t2) / (r * inertia) * dt) for i, (t1, t2) in enumerate(cmd)]
            servo = None
        if self.fast:
            _substeps(self.space._space, self._robot_ptrs, _FAST[0], items, servo, self.physics.substeps, dt, lateral_max)
        else:
            _substeps(self.space, self.robot_bodies, _PUBLIC, items, servo, self.physics.substeps, dt, lateral_max)

    # ------------------------------------------------------------------ reading
    def robot_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Robot poses (3, 3) [x, y, theta], world velocities (3, 2) [m/s] and yaw rates (3,)
        [rad/s]. theta is the body angle, not wrapped."""
        if self.fast:
            get_pos, get_angle, get_vel, get_w = _FAST[1]
            rows = []
            for p in self._robot_ptrs:
                pos, vel = get_pos(p), get_vel(p)
                rows.append((pos.x, pos.y, get_angle(p), vel.x, vel.y, get_w(p)))
        else:
            rows = [(b.position.x, b.position.y, b.angle, b.velocity.x, b.velocity.y, b.angular_velocity)
                    for b in self.robot_bodies]
        data = np.array(rows)
        return data[:, :3], data[:, 3:5], data[:, 5]

    def object_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Object pose (3,) [x, y, phi] of its centroid (phi: rotation since the start [rad])
        and velocity (3,) [vx, vy (m/s), omega (rad/s)]."""
        body = self.object_body
        x, y = body.position
        vx, vy = body.velocity
        return np.array([x, y, body.angle]), np.array([vx, vy, body.angular_velocity])

    def object_world_vertices(self, local: np.ndarray | None = None) -> np.ndarray:
        """Points given in the object's body frame (default: its vertices), in the world frame."""
        local = self.object_local_vertices if local is None else local
        pose, _ = self.object_state()
        c, s = math.cos(pose[2]), math.sin(pose[2])
        return local @ np.array([[c, s], [-s, c]]) + pose[:2]
