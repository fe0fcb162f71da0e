"""The substep kernel: the physics of every world of a batch, one control step at a time.

One source, three backends. ``make_world_substeps`` writes the substep loop of one world
(the DC-motor curve, the velocity servo, the traction groove's heading, the limit-surface
friction, Chipmunk's step; see ``World`` and docs/method.md#robot-simulation) once, in terms
of nine accessor functions; each backend supplies its own:

* ``"numba"``: the loop compiled by numba (nopython mode), reading and writing Chipmunk's
  ``cpBody`` fields in memory at offsets probed at import (``body_layout``) and calling
  Chipmunk's C functions (``cpSpaceStep``, ``cpBodySetAngle``, ``cpConstraintGetImpulse``,
  ``cpConstraintSetMaxForce``) through their addresses. The whole batch is one compiled call,
  so no Python runs per world or per substep (contact callbacks aside, which fire only when a
  contact begins or ends).
* ``"python"``: the same source run by Python on pymunk's cffi handles (``pymunk._chipmunk.lib``
  on ``Body._body`` and friends): the fallback where numba is missing.
* ``"public"``: the same source on pymunk's public API (``Body.angle`` ...): the reference, for
  tests.

All three give bitwise-identical trajectories (IEEE double arithmetic in the same order; no
fast-math, no fused multiply-add), which tests check. ``"auto"`` (the default) picks the first
available; the environment variable ``TRANSPORT_KERNEL`` (``numba``, ``python`` or ``public``)
overrides it. ``KERNEL_PROBLEMS`` says why a backend is unavailable.

Private API: the cffi handles, the ``cpBody`` field offsets and the C function addresses belong
to pymunk 7.4 (pinned in pyproject.toml); every use is probed here at import and covered by
tests/test_kernel.py.
"""

from __future__ import annotations

import ctypes
import math
import os

import numpy as np

KERNELS = ("numba", "python", "public")
"""The substep backends, fastest first."""

N_CONSTS = 15
"""Entries of a world's constants row (``world_constants``)."""

MAX_NEWTON = 50
"""Newton iterations of the friction return mapping at most (it converges in a few)."""


def make_world_substeps(get_angle, get_vel, get_w, set_force, set_torque, set_angle, get_impulse, set_max_force,
                        space_step):
    """The substep loop of one world, written against the nine accessors (plain functions, or
    numba-compiled ones for the ``numba`` backend).

    The returned ``world_substeps(space, robots, rails, obj, pivot, gear, c, integ, budget,
    touches, cmd, velocity_mode, substeps, dt)`` advances the world ``substeps`` times by
    ``dt`` [s]: for each robot the wheel torques (the command in torque mode, the firmware
    servo in velocity mode) pass through the DC-motor curve and are applied as the body force
    and torque of Eq. 3; the traction groove turns to the heading the robot will have after
    Chipmunk's position update; the object's ground-friction limits are set on the limit
    surface; then one Chipmunk step solves contacts, traction and friction together.

    Handles (``space``, ``robots[i]``, ``rails[i]``, ``obj``, ``pivot``, ``gear``) are whatever
    the accessors take. ``c`` is the world's constants row (``world_constants``). ``cmd[i]`` is
    robot i's (tau_1, tau_2) [N m] in torque mode, its (v_d [m/s], w_d [rad/s]) set-point in
    velocity mode. ``integ[i]`` is robot i's servo integral [int e_v, int e_w] (updated in
    place); ``budget`` the friction joints' current [force limit, torque limit, slid in the
    last substep (1.0) or not (0.0)] (updated in place); ``touches[i]`` robot i's contact count
    with the object (kept by the world's contact callbacks, read between substeps).

    Friction (docs/method.md#ground-friction): the limits follow the ellipsoidal limit surface
    (F / f_max)^2 + (M / m_max)^2 <= 1. From the last substep's speed |v|, yaw rate |omega| and
    friction impulses (j_F, j_M), the frictionless twist s = |v| + j_F / m, r = |omega| + j_M / I.
    If stopping it within one substep needs a wrench inside the ellipse, the object sticks (both
    limits at their maxima). Else it slides, and the limits are the return mapping onto the
    ellipse: the impulses Lambda with post-friction twist (s, r) - M^-1 Lambda along the
    ellipse's normal at Lambda (maximum dissipation), found by Newton's method on the one
    multiplier (monotone from below, a few iterations). The update is skipped after the first
    substep while no robot touches the object and it stuck in the last substep: nothing can
    push it then, so it would stick again with the limits at their maxima.
    """

    def world_substeps(space, robots, rails, obj, pivot, gear, c, integ, budget, touches, cmd, velocity_mode,
                       substeps, dt):
        inv_r = c[0]
        b_r = c[1]
        tau_max = c[2]
        inv_w0 = c[3]
        viscous = c[4]
        scale = c[5]
        kpv = c[6]
        kpw = c[7]
        kiv = c[8]
        kiw = c[9]
        weight = c[10]
        f_max = c[11]
        m_max = c[12]
        inv_m = c[13]
        inv_i = c[14]
        friction = f_max > 0.0
        # Impulse coordinates scaled by the ellipse's axes: u = Lambda_F / (f_max dt), w = Lambda_M / (m_max dt).
        sf = f_max * dt
        sm = m_max * dt
        alpha = inv_m * sf * sf
        beta = inv_i * sm * sm
        inv_a2 = 1.0 / (alpha * alpha) if friction else 0.0
        inv_b2 = 1.0 / (beta * beta) if friction else 0.0
        # Wheel speeds s = (v +- b omega) / r (Eq. 2) enter only as x = s tau_max / s0, the torque
        # the motor's back-EMF takes off the envelope, and the viscous loss c s = x kv.
        ka = inv_r * tau_max * inv_w0
        kb = b_r * tau_max * inv_w0
        kv = viscous / (tau_max * inv_w0)
        for n in range(substeps):
            for i in range(3):
                h = robots[i]
                a0 = cmd[i][0]
                a1 = cmd[i][1]
                th = get_angle(h)
                vx, vy = get_vel(h)
                w = get_w(h)
                cth = math.cos(th)
                sth = math.sin(th)
                v = vx * cth + vy * sth
                x1 = v * ka + w * kb
                x2 = v * ka - w * kb
                # DC-motor envelope: tau in [lo, hi] = [-tau_max min(1, 1 + s / s0), tau_max min(1, 1 - s / s0)].
                if x1 > 0.0:
                    hi1 = tau_max - x1
                    lo1 = -tau_max
                else:
                    hi1 = tau_max
                    lo1 = -tau_max - x1
                if x2 > 0.0:
                    hi2 = tau_max - x2
                    lo2 = -tau_max
                else:
                    hi2 = tau_max
                    lo2 = -tau_max - x2
                if not velocity_mode:
                    t1 = hi1 if a0 > hi1 else lo1 if a0 < lo1 else a0
                    t2 = hi2 if a1 > hi2 else lo2 if a1 < lo2 else a1
                else:
                    # PI servo on (v, omega) with set-point weighting (docs/method.md#velocity-servo):
                    # u = kp (weight r - y) + ki int (r - y), tau = A^-1 u, both wheels scaled together
                    # into the motor envelope; no integration while saturated (anti-windup).
                    acc = integ[i]
                    t1v = kpv * (weight * a0 - v) + kiv * acc[0]
                    t1w = kpw * (weight * a1 - w) + kiw * acc[1]
                    t1 = t1v + t1w
                    t2 = t1v - t1w
                    # The largest k <= 1 that puts k t1 and k t2 inside their envelopes.
                    k = hi1 / t1 if t1 > hi1 else lo1 / t1 if t1 < lo1 else 1.0
                    k2 = hi2 / t2 if t2 > hi2 else lo2 / t2 if t2 < lo2 else 1.0
                    if k2 < k:
                        k = k2
                    if k < 1.0:
                        if k < 0.0:  # a wheel driven past its no-load speed: the envelope excludes 0 too
                            k = 0.0
                        t1 *= k
                        t2 *= k
                    else:
                        acc[0] += (a0 - v) * dt
                        acc[1] += (a1 - w) * dt
                t1 = scale * t1 - kv * x1
                t2 = scale * t2 - kv * x2
                force = (t1 + t2) * inv_r
                set_force(h, force * cth, force * sth)
                set_torque(h, (t1 - t2) * b_r)
                # The groove along the heading Chipmunk's position update (first in its step) will
                # give the robot, so that it constrains the velocity the solver sees.
                set_angle(rails[i], th + w * dt)
            # Skipped after the first substep while no robot touches the object and it stuck in
            # the last substep (a force set on its body from outside acts in the first substep
            # only, since Chipmunk clears forces after each step).
            if friction and (n == 0 or budget[2] != 0.0 or touches[0] != 0 or touches[1] != 0 or touches[2] != 0):
                ovx, ovy = get_vel(obj)
                slide = math.sqrt(ovx * ovx + ovy * ovy) + get_impulse(pivot) * inv_m  # frictionless twist
                spin = abs(get_w(obj)) + get_impulse(gear) * inv_i
                S = slide * sf
                R = spin * sm
                if S * S * inv_a2 + R * R * inv_b2 <= 1.0:  # sticks: hold with the whole budget
                    fb = f_max
                    mb = m_max
                    budget[2] = 0.0
                else:  # slides: return mapping onto the ellipse, u = S / (alpha + lam), z = R / (beta + lam)
                    budget[2] = 1.0
                    lam = 0.0
                    u = 0.0
                    z = 0.0
                    for _ in range(MAX_NEWTON):
                        p = 1.0 / (alpha + lam)
                        q = 1.0 / (beta + lam)
                        u = S * p
                        z = R * q
                        excess = u * u + z * z - 1.0
                        if excess <= 1e-12:
                            break
                        lam += 0.5 * excess / (u * u * p + z * z * q)
                    fb = f_max * u
                    mb = m_max * z
                if fb != budget[0]:
                    set_max_force(pivot, fb)
                    budget[0] = fb
                if mb != budget[1]:
                    set_max_force(gear, mb)
                    budget[1] = mb
            space_step(space, dt)

    return world_substeps


def world_constants(robot, firmware, physics, motor_scale: float, friction_limits, mass: float, moment: float) -> np.ndarray:
    """A world's constants row for ``world_substeps`` (``N_CONSTS`` floats): motor (1/r [1/m],
    b/r [-], tau_max [N m], 1/no_load_speed [s/rad], viscous [N m s/rad], motor_scale [-]); servo
    (kp and ki as wheel-torque gains for v and omega, set-point weight; gains from
    ``firmware``, the robot the servo was tuned for); friction (f_max [N], m_max [N m],
    1/mass [1/kg], 1/moment [1/(kg m^2)])."""
    kp = physics.velocity_servo_gain
    ki = kp / physics.velocity_servo_integral_time
    # Velocity servo: tau = A^-1 u = r [[m/2, I/2b], [m/2, -I/2b]] u, with the firmware's robot.
    hv, hw = 0.5 * firmware.wheel_radius * firmware.mass, 0.5 * firmware.wheel_radius * firmware.inertia / firmware.half_axle
    f_max, m_max = friction_limits
    return np.array([1.0 / robot.wheel_radius, robot.half_axle / robot.wheel_radius, robot.tau_max,
                     1.0 / robot.no_load_speed, robot.viscous_friction, motor_scale,
                     hv * kp, hw * kp, hv * ki, hw * ki, physics.velocity_servo_setpoint_weight,
                     f_max, m_max, 1.0 / mass, 1.0 / moment])


# ---------------------------------------------------------------------- the public backend
def _public_accessors():
    def get_vel(body):
        v = body.velocity
        return v.x, v.y

    def set_force(body, fx, fy):
        body.force = (fx, fy)

    def set_torque(body, value):
        body.torque = value

    def set_angle(body, value):
        body.angle = value

    def set_max_force(constraint, value):
        constraint.max_force = value

    return (lambda body: body.angle, get_vel, lambda body: body.angular_velocity, set_force, set_torque, set_angle,
            lambda constraint: constraint.impulse, set_max_force, lambda space, dt: space.step(dt))


# ---------------------------------------------------------------------- the python (cffi) backend
def _cffi_accessors():
    """Chipmunk's cffi functions on the raw pointers, or raise (ImportError, AttributeError)."""
    import pymunk
    from pymunk._chipmunk import lib

    body = pymunk.Body(1.0, 1.0)
    for owner, handle in ((pymunk.Space(), "_space"), (body, "_body"),
                          (pymunk.PivotJoint(body, pymunk.Body(body_type=pymunk.Body.STATIC), (0, 0)), "_constraint")):
        if not hasattr(owner, handle):
            raise AttributeError(f"{type(owner).__name__} has no {handle!r}")
    get_velocity, set_body_force = lib.cpBodyGetVelocity, lib.cpBodySetForce

    def get_vel(p):
        v = get_velocity(p)
        return v.x, v.y

    def set_force(p, fx, fy):
        set_body_force(p, (fx, fy))

    return (lib.cpBodyGetAngle, get_vel, lib.cpBodyGetAngularVelocity, set_force, lib.cpBodySetTorque,
            lib.cpBodySetAngle, lib.cpConstraintGetImpulse, lib.cpConstraintSetMaxForce, lib.cpSpaceStep)


def cffi_readers():
    """(get_position, get_angle, get_velocity, get_angular_velocity) on raw body pointers (for
    ``World.robot_state``)."""
    from pymunk._chipmunk import lib

    return lib.cpBodyGetPosition, lib.cpBodyGetAngle, lib.cpBodyGetVelocity, lib.cpBodyGetAngularVelocity


def address(handle) -> int:
    """The integer address of a cffi pointer (``Body._body`` ...)."""
    from pymunk._chipmunk import ffi

    return int(ffi.cast("uintptr_t", handle))


# ---------------------------------------------------------------------- the numba backend
def body_layout() -> dict:
    """Byte offsets of ``cpBody``'s p, v, f, a, w and t fields (position, velocity, force,
    angle, angular velocity, torque), found by setting distinctive values through pymunk's
    public API and locating them in the struct's memory; raises RuntimeError when a field is
    not found exactly once (another pymunk layout)."""
    import pymunk

    body = pymunk.Body(1.0, 1.0)
    values = {"p": (1.25, -2.5), "v": (3.75, -5.125), "f": (9.5, -11.25), "a": 0.6875, "w": -7.0625, "t": 13.375}
    body.position, body.velocity, body.force = values["p"], values["v"], values["f"]
    body.angle, body.angular_velocity, body.torque = values["a"], values["w"], values["t"]
    words = np.frombuffer(ctypes.string_at(address(body._body), 512), dtype=np.float64)
    layout = {}
    for name, value in values.items():
        first = value[0] if isinstance(value, tuple) else value
        hits = [int(i) for i in np.flatnonzero(words == first)
                if not isinstance(value, tuple) or (i + 1 < len(words) and words[i + 1] == value[1])]
        if not hits:
            raise RuntimeError(f"cpBody field {name!r} not found in pymunk {pymunk.version}'s struct")
        layout[name] = 8 * hits[0]  # p also appears in the body's transform, after the fields
    if len(set(layout.values())) != len(layout):
        raise RuntimeError(f"cpBody fields overlap in the probed layout {layout}")
    return layout


def _numba_kernel():
    """The compiled batch kernel ``(ptrs, consts, integ, budget, touches, cmds, velocity_mode,
    substeps, dt, out)``, or raise ImportError/RuntimeError/AttributeError."""
    import numba
    from llvmlite import ir
    from numba import types
    from numba.extending import intrinsic
    from pymunk._chipmunk import ffi, lib

    layout = body_layout()
    P, V, F, A, W, T = (layout[k] for k in "pvfawt")

    @intrinsic
    def load(typingctx, addr):
        def codegen(context, builder, signature, args):
            return builder.load(builder.inttoptr(args[0], ir.DoubleType().as_pointer()))
        return types.float64(types.int64), codegen

    @intrinsic
    def store(typingctx, addr, value):
        def codegen(context, builder, signature, args):
            builder.store(args[1], builder.inttoptr(args[0], ir.DoubleType().as_pointer()))
            return context.get_dummy_value()
        return types.void(types.int64, types.float64), codegen

    def c_function(name, restype, *argtypes):
        return ctypes.CFUNCTYPE(restype, *argtypes)(int(ffi.cast("uintptr_t", ffi.addressof(lib, name))))

    i64, f64 = ctypes.c_int64, ctypes.c_double
    c_step = c_function("cpSpaceStep", None, i64, f64)
    c_set_angle = c_function("cpBodySetAngle", None, i64, f64)
    c_impulse = c_function("cpConstraintGetImpulse", f64, i64)
    c_max_force = c_function("cpConstraintSetMaxForce", None, i64, f64)
    jit = numba.njit(inline="always")

    @jit
    def get_angle(p):
        return load(p + A)

    @jit
    def get_vel(p):
        return load(p + V), load(p + V + 8)

    @jit
    def get_w(p):
        return load(p + W)

    @jit
    def set_force(p, fx, fy):
        store(p + F, fx)  # what cpBodySetForce does, but for waking a sleeping body (sleep is off)
        store(p + F + 8, fy)

    @jit
    def set_torque(p, value):
        store(p + T, value)

    @jit
    def set_angle(p, value):
        c_set_angle(p, value)

    @jit
    def get_impulse(p):
        return c_impulse(p)

    @jit
    def set_max_force(p, value):
        c_max_force(p, value)

    @jit
    def space_step(p, dt):
        c_step(p, dt)

    world_substeps = numba.njit(make_world_substeps(get_angle, get_vel, get_w, set_force, set_torque, set_angle,
                                                    get_impulse, set_max_force, space_step))

    @numba.njit
    def batch(ptrs, consts, integ, budget, touches, cmds, velocity_mode, substeps, dt, rows, out):
        for j in range(rows.shape[0]):
            k = rows[j]
            p = ptrs[k]
            world_substeps(p[0], p[1:4], p[4:7], p[7], p[8], p[9], consts[k], integ[k], budget[k], touches[k],
                           cmds[j], velocity_mode, substeps, dt)
            for q in range(4):  # robots 0-2, then the object: x, y, angle, vx, vy, omega
                b = p[1 + q] if q < 3 else p[7]
                row = out[k, q]
                row[0] = load(b + P)
                row[1] = load(b + P + 8)
                row[2] = load(b + A)
                row[3] = load(b + V)
                row[4] = load(b + V + 8)
                row[5] = load(b + W)

    return batch


def _probe():
    backends, problems = {}, {}
    backends["public"] = make_world_substeps(*_public_accessors())
    try:
        backends["python"] = make_world_substeps(*_cffi_accessors())
    except (ImportError, AttributeError) as error:
        problems["python"] = f"pymunk lacks the private cffi handles ({type(error).__name__}: {error})"
    if "python" in problems:
        problems["numba"] = "needs the cffi handles too: " + problems["python"]
    else:
        try:
            import numba  # noqa: F401 (compiled lazily, on first use)

            backends["numba"] = None
        except ImportError as error:
            problems["numba"] = f"numba is not installed ({error})"
    return backends, problems


_BACKENDS, KERNEL_PROBLEMS = _probe()
"""``_BACKENDS``: kernel name -> its ``world_substeps`` (None for numba, compiled on first use by
``numba_batch``); ``KERNEL_PROBLEMS``: kernel name -> why it is unavailable (a sentence)."""


class _Compiled:
    """The numba batch kernel, compiled on first use (about a second), once per process."""

    batch = None
    error: str | None = None


def numba_batch():
    """The compiled numba batch kernel (compiled on the first call), or raise RuntimeError."""
    if _Compiled.batch is None and _Compiled.error is None:
        try:
            _Compiled.batch = _numba_kernel()
        except (ImportError, RuntimeError, AttributeError) as error:
            _Compiled.error = f"{type(error).__name__}: {error}"
    if _Compiled.batch is None:
        raise RuntimeError(f"the numba kernel is unavailable: {_Compiled.error}")
    return _Compiled.batch


def available(kernel: str) -> bool:
    """Whether backend ``kernel`` can run here."""
    return kernel in _BACKENDS


def resolve_kernel(kernel: str = "auto") -> str:
    """The backend to use for ``kernel`` ("auto": ``TRANSPORT_KERNEL`` if set, else the fastest
    available); raises ValueError for an unknown name and RuntimeError for an unavailable one."""
    if kernel == "auto":
        kernel = os.environ.get("TRANSPORT_KERNEL", "auto") or "auto"
        if kernel == "auto":
            return next(k for k in KERNELS if k in _BACKENDS)
    if kernel not in KERNELS:
        raise ValueError(f"kernel must be 'auto' or one of {KERNELS} (also for TRANSPORT_KERNEL), got {kernel!r}")
    if kernel not in _BACKENDS:
        raise RuntimeError(f"kernel {kernel!r} is unavailable: {KERNEL_PROBLEMS[kernel]}")
    return kernel


HAZARD_BODIES = 4
"""Bodies whose contacts with obstacles and walls ``PhysicsBatch.hazards`` counts apart: the
three robots and the object."""


class PhysicsBatch:
    """The kernel's arrays for ``n`` worlds (one pymunk Space each), stepped together.

    A ``World`` is bound to a row (``bind``) when it is built: its handles and constants are
    copied into the row, its servo integrals and friction budget live only in the row, and the
    contact counts its callbacks keep are views of the row. A world built alone gets a batch of
    one.

    Arrays (row k is world k): ``ptrs`` (n, 10) int64 addresses of the space, the three
    robots, the three traction rails, the object, the friction pivot and gear (numba backend
    only); ``consts`` (n, ``N_CONSTS``); ``integ`` (n, 3, 2) servo integrals; ``budget`` (n, 3)
    friction limits and slid flag; ``touches`` (n, 3) robot-object contact counts; ``hazards``
    (n, 6) (robot or object) x (obstacle or wall) shape pairs in contact now, new such
    contacts since the world was built, then the pairs in contact now of robots 0-2 and of the
    object (``HAZARD_BODIES``); ``out`` (n, 4, 6) the state after the last step: rows
    robots 0-2 and the object, columns x [m], y [m], angle [rad], vx, vy [m/s], omega [rad/s].
    """

    def __init__(self, n: int, kernel: str = "auto"):
        self.kernel = resolve_kernel(kernel)
        self.n = int(n)
        self.ptrs = np.zeros((n, 10), dtype=np.int64)
        self.consts = np.zeros((n, N_CONSTS))
        self.integ = np.zeros((n, 3, 2))
        self.budget = np.zeros((n, 3))
        self.touches = np.zeros((n, 3), dtype=np.int64)
        self.hazards = np.zeros((n, 2 + HAZARD_BODIES), dtype=np.int64)
        self.out = np.zeros((n, 4, 6))
        self.worlds: list = [None] * n
        self.timing: tuple[int, float] | None = None
        """(substeps, substep dt [s]), shared by every world of the batch."""
        self.all_rows = np.arange(n, dtype=np.int64)
        self._unbound = self.n
        """Rows no world was ever bound to (their zero addresses must never reach the kernel)."""

    def bind(self, k: int, world) -> None:
        """Make ``world`` row k (its previous world, if any, is dropped): copies its handles and
        constants, resets the row's mutable state and reads its state into ``out[k]``."""
        timing = (world.physics.substeps, world.physics.substep_dt)
        if self.timing is None:
            self.timing = timing
        elif timing != self.timing:
            raise ValueError(f"every world of a batch steps alike: (substeps, dt) {timing} != {self.timing}")
        old = self.worlds[k]
        if old is None:
            self._unbound -= 1
        elif old is not world:
            old.detach()
        self.worlds[k] = world
        self.consts[k] = world.constants
        self.integ[k] = 0.0
        self.budget[k] = (*world.object_friction_limits, 0.0)  # the joints' limits as built; not slid
        self.touches[k] = 0
        self.hazards[k] = 0
        if self.kernel == "numba":
            space, robots, rails, (obj, pivot, gear) = world.handles
            self.ptrs[k] = [address(h) for h in (space, *robots, *rails, obj, pivot, gear)]
        world.read_state(self.out[k])

    def step(self, commands: np.ndarray, velocity_mode: bool, rows: np.ndarray | None = None) -> None:
        """Advance the worlds of ``rows`` (default: all) one control period: ``commands`` (len(rows), 3, 2)
        float64, row j for world rows[j] (see ``World.step`` for the meaning); then ``out`` holds
        their new states."""
        rows = self.all_rows if rows is None else rows
        if self._unbound and any(self.worlds[k] is None for k in np.asarray(rows).tolist()):
            raise RuntimeError("a world of the batch has not been built yet: reset its env first")
        substeps, dt = self.timing
        if self.kernel == "numba":
            numba_batch()(self.ptrs, self.consts, self.integ, self.budget, self.touches,
                          np.ascontiguousarray(commands, dtype=np.float64), bool(velocity_mode), substeps, dt,
                          np.asarray(rows, dtype=np.int64), self.out)
            return
        world_substeps = _BACKENDS[self.kernel]
        for j, k in enumerate(np.asarray(rows).tolist()):
            world = self.worlds[k]
            space, robots, rails, (obj, pivot, gear) = world.handles
            integ, budget = self.integ[k].tolist(), self.budget[k].tolist()
            world_substeps(space, robots, rails, obj, pivot, gear, self.consts[k].tolist(), integ, budget,
                           self.touches[k], commands[j].tolist(), velocity_mode, substeps, dt)
            self.integ[k] = integ
            self.budget[k] = budget
            world.read_state(self.out[k])
