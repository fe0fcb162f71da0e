"""The pymunk world: robots with the paper's wheel dynamics, the object, obstacles and walls.

Top-down, gravity 0. Units are SI throughout: metres, seconds, kilograms, radians, newtons.

* Robots (docs/method.md#robot-model, Eqs. 1-3): dynamic circle bodies whose centre is the axle
  centre O_i. Each physics substep turns the wheel torques, after the DC-motor curve
  (docs/method.md#motor-curve), into the body force (tau_1 + tau_2) / r along the heading and
  the torque b (tau_1 - tau_2) / r of Eq. 3, which Chipmunk integrates inside its step. The
  no-slip constraint of Eq. 1 is a groove joint limited to traction m g
  (docs/method.md#traction), solved with the contacts: a robot shoved harder than that slides.
* Object: one dynamic body at the polygon's centroid; a concave polygon is decomposed into convex
  pymunk pieces (``decomposition.convex_pieces``). Ground friction (docs/method.md#ground-friction):
  a PivotJoint and a GearJoint to the static body with max_bias = 0, whose force and torque
  limits are set every substep on the ellipsoidal limit surface with axes mu m g and
  mu m g rho, rho the polygon's support radius (the mean distance of its area from the
  centroid, i.e. the torque of uniform Coulomb pressure in pure rotation).
* Contacts: every shape carries sqrt(contact_friction), so every pair's combined coefficient is
  ``RobotParams.contact_friction``.
* Obstacles and walls: static circles/polygons and four thick wall boxes outside the arena.

Speed: the substep loop is the hot path (10 substeps per 0.1 s control step). It is
``envs.transport.kernel``'s: compiled by numba where numba is installed, else the same source
run by Python on pymunk's cffi handles, or on pymunk's public API (``World(kernel=...)``; all
bitwise identical, which tests check). Every world is a row of a ``kernel.PhysicsBatch``: a
world built alone is a batch of one, and the vector env steps all its worlds with one call.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pymunk
import shapely
from shapely.geometry import Polygon

from . import kernel as kernels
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
    velocity_servo_gain: float = 80.0
    """Velocity action mode: proportional gain kp of the robots' firmware PI velocity loop
    [1/s] (the rate at which a velocity error is closed, as an acceleration per unit error;
    ``World.step``). kp * substep_dt must not exceed 1, so that one substep's correction never
    overshoots."""
    velocity_servo_integral_time: float = 0.15
    """Velocity action mode: integral time Ti of the servo [s] (ki = kp / Ti): the integral
    removes the steady-state lag under a load, such as pushing the object (within about
    1 / 7.3 s = 0.14 s with the defaults)."""
    velocity_servo_setpoint_weight: float = 0.908
    """Velocity action mode: weight w of the set-point in the proportional term, kp (w r - y)
    [-]. The closed loop on dV/dt = u has the poles of s^2 + kp s + kp / Ti (-72.7 and -7.3 /s
    with the defaults) and, from the set-point, the zero -1 / (w Ti): w = 0.908 puts the zero on
    the slow pole, so a step is answered by the fast pole alone (no overshoot, 90 % in 37 ms
    from rest to v_max), while a load is still rejected by the integral. Round 2's plain PI
    (kp = 40 /s, Ti = 0.1 s, w = 1) peaked at 1.10-1.16 of the set-point; see
    docs/method.md#velocity-servo."""

    def __post_init__(self) -> None:
        if not (math.isfinite(self.control_dt) and self.control_dt > 0):
            raise ValueError(f"PhysicsParams.control_dt must be positive, got {self.control_dt!r}")
        if isinstance(self.substeps, bool) or not (isinstance(self.substeps, int) and self.substeps >= 1):
            raise ValueError(f"PhysicsParams.substeps must be an integer >= 1, got {self.substeps!r}")
        if isinstance(self.solver_iterations, bool) or not (isinstance(self.solver_iterations, int) and self.solver_iterations >= 1):
            raise ValueError("PhysicsParams.solver_iterations must be an integer >= 1")
        if not (math.isfinite(self.collision_slop) and self.collision_slop >= 0):
            raise ValueError(f"PhysicsParams.collision_slop must be >= 0 [m], got {self.collision_slop!r}")
        if not (math.isfinite(self.velocity_servo_setpoint_weight) and 0 <= self.velocity_servo_setpoint_weight <= 1):
            raise ValueError("PhysicsParams.velocity_servo_setpoint_weight must be in [0, 1], "
                             f"got {self.velocity_servo_setpoint_weight!r}")
        if not self.wall_thickness > 0:
            raise ValueError("PhysicsParams.wall_thickness must be positive")
        if not (math.isfinite(self.velocity_servo_gain) and 0 < self.velocity_servo_gain * self.substep_dt <= 1):
            raise ValueError(
                f"PhysicsParams.velocity_servo_gain must be positive and at most 1 / substep_dt "
                f"({1 / self.substep_dt} /s) for the discrete servo not to overshoot within a substep, "
                f"got {self.velocity_servo_gain!r}")
        if not (math.isfinite(self.velocity_servo_integral_time) and self.velocity_servo_integral_time > 0):
            raise ValueError(f"PhysicsParams.velocity_servo_integral_time must be positive [s], "
                             f"got {self.velocity_servo_integral_time!r}")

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


class World:
    """The physics of one episode. Rebuilt from its ``Scenario`` on every env reset.

    Args:
        scenario: a validated scenario.
        robot: robot parameters (all three robots share them).
        physics: time stepping settings.
        kernel: the substep backend of a world built alone (``envs.transport.kernel``:
            ``"auto"`` (default) the fastest available, or ``"numba"``, ``"python"``,
            ``"public"``, the last using only pymunk's public API, in ``robot_state`` too; all
            give the same numbers). Ignored with ``batch``.
        motor_scale: delivered torque per torque the motor model gives [-] (1: nominal motors;
            domain randomization draws it to model the spread of torque constants).
        firmware: the robot parameters the velocity servo's gains are computed from (default
            ``robot``); under domain randomization the nominal ones, since firmware is tuned
            for the robot's nominal mass and inertia, not for the drawn ones.
        batch: ``(PhysicsBatch, k)``: the world becomes row k of that batch (the vector env's);
            default a batch of one of its own.
        object_support_radius: the object's ``support_radius`` [m] when the caller knows it
            (an env resetting the same object again); computed when None.
    """

    def __init__(self, scenario: Scenario, robot: RobotParams, physics: PhysicsParams, kernel: str = "auto",
                 *, motor_scale: float = 1.0, firmware: RobotParams | None = None, batch: tuple | None = None,
                 object_support_radius: float | None = None):
        if isinstance(motor_scale, bool) or not (isinstance(motor_scale, (int, float)) and math.isfinite(motor_scale)
                                                  and motor_scale > 0):
            raise ValueError(f"motor_scale must be a finite positive number, got {motor_scale!r}")
        self.scenario = scenario
        self.robot = robot
        self.physics = physics
        self.motor_scale = float(motor_scale)
        if firmware is not None and not isinstance(firmware, RobotParams):
            raise TypeError(f"firmware must be a RobotParams or None, got {type(firmware).__name__}")
        self.firmware = robot if firmware is None else firmware
        """Robot parameters of the velocity servo's gains."""
        self._shape_friction = math.sqrt(robot.contact_friction)
        """Every shape's pymunk friction: Chipmunk multiplies the two shapes' coefficients, so
        sqrt(mu) on every shape makes every contact pair's coefficient ``contact_friction``."""
        physics_batch, row = (kernels.PhysicsBatch(1, kernel), 0) if batch is None else batch
        self.kernel = physics_batch.kernel
        """The substep backend that steps this world (``envs.transport.kernel.KERNELS``)."""
        space = pymunk.Space()
        space.gravity = (0.0, 0.0)
        space.iterations = physics.solver_iterations
        space.collision_slop = physics.collision_slop
        self.space = space
        self._add_walls()
        self._add_obstacles()
        self._add_object(object_support_radius)
        self._add_robots()
        self._install_contact_handlers()
        self._loop_constants()
        self._batch, self._row = physics_batch, row
        physics_batch.bind(row, self)
        # The state the contact callbacks keep lives in the batch row, which the kernel reads.
        self._object_touches = physics_batch.touches[row]
        self._hazards = physics_batch.hazards[row]
        self._rows = np.array([row], dtype=np.int64)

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
            shape.friction = self._shape_friction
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
                shape.friction = self._shape_friction
                self.space.add(shape)

    def _add_object(self, known_support_radius: float | None) -> None:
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
            shape.friction = self._shape_friction
            self.space.add(shape)
            self.object_shapes.append(shape)
        # Ground friction (docs/method.md#ground-friction): a velocity-level pivot at the centroid
        # (translation) and a gear (rotation) to the ground, max_bias 0, whose force and torque
        # limits share one limit surface; the substep kernel (``kernel.make_world_substeps``) sets them every substep.
        friction_force = sc.object_friction * sc.object_mass * GRAVITY
        self.object_support_radius = support_radius(local) if known_support_radius is None else float(known_support_radius)
        self.object_friction_limits = (friction_force, friction_force * self.object_support_radius)
        """(f_max [N], m_max [N m]): the ground friction's force limit mu m g in pure translation
        and its torque limit mu m g rho in pure rotation, the axes of the limit-surface ellipse."""
        pivot = pymunk.PivotJoint(self.space.static_body, body, (0.0, 0.0), (0.0, 0.0))
        pivot.max_bias = 0.0
        pivot.max_force = friction_force
        gear = pymunk.GearJoint(self.space.static_body, body, 0.0, 1.0)
        gear.max_bias = 0.0
        gear.max_force = self.object_friction_limits[1]
        self.space.add(pivot, gear)
        self.object_body = body
        self.object_local_vertices = local
        self.object_friction_joints = (pivot, gear)
        """The ground-friction constraints (pymunk ``PivotJoint``, ``GearJoint``)."""

    def _add_robots(self) -> None:
        rp = self.robot
        self.robot_bodies = []
        self.robot_shapes = []
        self.traction_grooves = []
        """The traction constraints (pymunk ``GrooveJoint``), one per robot."""
        self.traction_rails = []
        """The kinematic bodies that carry the traction grooves, one per robot."""
        for x, y, theta in self.scenario.robots:
            body = pymunk.Body(rp.mass, rp.inertia)
            body.position = (x, y)
            body.angle = theta
            shape = pymunk.Circle(body, rp.radius)
            shape.collision_type = ROBOT
            shape.friction = self._shape_friction
            # Traction (Eq. 1): the axle centre pinned in a groove of a motionless kinematic body
            # that the substep kernel turns to the robot's heading, so the solver cancels the lateral
            # velocity together with the contacts, up to traction m g. The groove runs through
            # the arena's centre and is long enough that the pin never reaches its ends; where
            # the line lies does not matter (max_bias 0: no position correction), only its
            # direction, and the robot side's lever arm is zero.
            rail = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            rail.position = (0.5 * self.scenario.arena[0], 0.5 * self.scenario.arena[1])
            rail.angle = theta
            reach = 4.0 * math.hypot(*self.scenario.arena)
            groove = pymunk.GrooveJoint(rail, body, (-reach, 0.0), (reach, 0.0), (0.0, 0.0))
            groove.max_bias = 0.0
            groove.max_force = rp.traction * rp.mass * GRAVITY
            self.space.add(body, shape, rail, groove)
            self.robot_bodies.append(body)
            self.robot_shapes.append(shape)
            self.traction_grooves.append(groove)
            self.traction_rails.append(rail)
        pivot, gear = self.object_friction_joints
        if self.kernel == "public":
            self.handles = (self.space, self.robot_bodies, self.traction_rails, (self.object_body, pivot, gear))
        else:
            self.handles = (self.space._space, [b._body for b in self.robot_bodies],
                            [b._body for b in self.traction_rails],
                            (self.object_body._body, pivot._constraint, gear._constraint))
        """(space, robots, rails, (object, pivot, gear)) in the kernel's form: raw cffi pointers,
        or pymunk objects for the public backend."""
        self._readers = None if self.kernel == "public" else kernels.cffi_readers()
        self._robot_index = {shape: i for i, shape in enumerate(self.robot_shapes)}

    def _install_contact_handlers(self) -> None:
        """Contact bookkeeping by Chipmunk's begin/separate events, which fire only when a
        contact starts or ends (querying every body's arbiters each step would cost more than
        the rest of the contact handling)."""
        self.contact_pairs: set = set()
        """(robot or object) x (obstacle or wall) shape pairs in contact now, as (id, id)."""

        def hazard_begin(arbiter, space, data):
            a, b = arbiter.shapes  # (mover, hazard), the handler's order
            key = (id(a), id(b))
            self._hazards[1] += 1
            if key not in self.contact_pairs:
                self.contact_pairs.add(key)
                self._hazards[0] = len(self.contact_pairs)
                self._hazards[2 + self._robot_index.get(a, 3)] += 1  # columns: robots 2-4, the object 5

        def hazard_separate(arbiter, space, data):
            a, b = arbiter.shapes
            key = (id(a), id(b))
            if key in self.contact_pairs:
                self.contact_pairs.discard(key)
                self._hazards[0] = len(self.contact_pairs)
                self._hazards[2 + self._robot_index.get(a, 3)] -= 1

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

    def detach(self) -> None:
        """Leave the batch row (called when another world takes it): the contact counts its
        callbacks keep become private copies, so that those callbacks (which Chipmunk may still
        fire, e.g. as the old space is freed) never write into the new world's row; ``step``
        then raises."""
        self._object_touches = self._object_touches.copy()
        self._hazards = self._hazards.copy()

    @property
    def collision_count(self) -> int:
        """New robot/object contacts with obstacles or walls since the world was built. Counted
        per pair of pymunk shapes, so one touch of a concave object (several convex pieces), of
        a decomposed polygon obstacle, or of two wall boxes at once in a corner counts each pair."""
        return int(self._hazards[1])

    @property
    def robot_object_contact(self) -> list[bool]:
        """Whether each robot touches the object now."""
        return [n > 0 for n in self._object_touches]

    # ------------------------------------------------------------------ stepping
    def step(self, command: np.ndarray, velocity_mode: bool) -> None:
        """Advance one control period with a zero-order-hold command for each robot.

        Args:
            command: (3, 2) float array. Torque mode (``velocity_mode=False``): commanded wheel
                torques (tau_1 right, tau_2 left) [N m] (the motor envelope clips them to
                +-tau_max and less). Velocity mode:
                body-velocity set-points (v [m/s], omega [rad/s]), realised by the robot's
                firmware servo: every substep a PI law u = kp (w r - y) + ki int (r - y) on the
                velocity y = (v, omega) with set-point r (kp = ``velocity_servo_gain``,
                ki = kp / ``velocity_servo_integral_time``, w = ``velocity_servo_setpoint_weight``
                of ``PhysicsParams``; the integral removes the steady-state lag under load,
                such as pushing the object) is mapped to wheel torques through
                tau = A^-1 u (docs/method.md#velocity-servo); both torques are scaled down
                together into the motor envelope if either leaves it (keeping the commanded
                curvature), and the integral is frozen while saturated (anti-windup).
            velocity_mode: selects the meaning of ``command``.

        Either way the torques pass through the DC-motor model of ``RobotParams``: the torque a
        wheel turning at s [rad/s] can deliver is tau_max min(1, 1 -+ s / no_load_speed) (less
        in the direction it turns), less the viscous loss ``viscous_friction`` s, times
        ``motor_scale`` before the loss.
        """
        if self._batch.worlds[self._row] is not self:
            raise RuntimeError("this world was replaced in its batch (its env was reset): step the new one")
        command = np.asarray(command, dtype=float)
        if command.shape != (3, 2):
            raise ValueError(f"command has shape {command.shape}, expected (3, 2)")
        self._batch.step(command[None], velocity_mode, self._rows)

    def _loop_constants(self) -> None:
        """The substep kernel's constants row (``kernel.world_constants``), computed once: it
        depends only on the parameters the world was built with."""
        body = self.object_body
        self.constants = kernels.world_constants(self.robot, self.firmware, self.physics, self.motor_scale,
                                                 self.object_friction_limits, body.mass, body.moment)

    # ------------------------------------------------------------------ reading
    def robot_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Robot poses (3, 3) [x, y, theta], world velocities (3, 2) [m/s] and yaw rates (3,)
        [rad/s]. theta is the body angle, not wrapped."""
        data = np.empty((4, 6))
        self.read_state(data)
        return data[:3, :3], data[:3, 3:5], data[:3, 5]

    def read_state(self, out: np.ndarray) -> None:
        """Write the state into ``out`` (4, 6): rows robots 0-2 and the object, columns x [m],
        y [m], angle [rad] (not wrapped), vx, vy [m/s], omega [rad/s] (the kernel's ``out`` rows)."""
        if self._readers is not None:
            get_pos, get_angle, get_vel, get_w = self._readers
            _, robots, _, (obj, _, _) = self.handles
            for j, p in enumerate((*robots, obj)):
                pos, vel = get_pos(p), get_vel(p)
                out[j] = pos.x, pos.y, get_angle(p), vel.x, vel.y, get_w(p)
        else:
            for j, b in enumerate((*self.robot_bodies, self.object_body)):
                out[j] = b.position.x, b.position.y, b.angle, b.velocity.x, b.velocity.y, b.angular_velocity

    def object_state(self) -> tuple[np.ndarray, np.ndarray]:
        """Object pose (3,) [x, y, phi] of its centroid (phi: rotation since the start [rad])
        and velocity (3,) [vx, vy (m/s), omega (rad/s)]."""
        body = self.object_body
        x, y = body.position
        vx, vy = body.velocity
        return np.array([x, y, body.angle]), np.array([vx, vy, body.angular_velocity])

    def max_penetration(self) -> float:
        """Deepest overlap of any contact of a robot or the object now [m] (0 when none): the
        largest -distance over the contact points of their arbiters (Chipmunk reports a
        penetrating contact's distance as negative)."""
        deepest = [0.0]

        def visit(arbiter) -> None:
            for point in arbiter.contact_point_set.points:
                if -point.distance > deepest[0]:
                    deepest[0] = -point.distance

        for body in (*self.robot_bodies, self.object_body):
            body.each_arbiter(visit)
        return deepest[0]

    def object_world_vertices(self, local: np.ndarray | None = None) -> np.ndarray:
        """Points given in the object's body frame (default: its vertices), in the world frame."""
        local = self.object_local_vertices if local is None else local
        pose, _ = self.object_state()
        c, s = math.cos(pose[2]), math.sin(pose[2])
        return local @ np.array([[c, s], [-s, c]]) + pose[:2]
