"""Adaptive integral sliding-mode wheel-torque controller (Eqs. 37-44, docs/method.md#ismc).

For each robot, with the commanded body velocity V_d = (v_d, omega_d) from the kinematic law
and the measured V = (v, omega):

    e_V = V_d - V                                                   (Eq. 37)
    s   = e_V + eta * integral_0^t e_V                              (Eq. 38)
    tau = A^-1 [dV_d/dt + eta e_V + c_hat sw(s)] + B^-1 tau_d_hat  (Eq. 41, + a known load)
    dc_hat/dt = gamma ||s||_1 - sigma c_hat,  c_hat in [0, c_hat_max]  (Eq. 43, restored)

with A^-1 = r [[m/2, I/(2b)], [m/2, -I/(2b)]] (Eq. 39 inverted), so tau column 0 is tau_1
(RIGHT wheel) and column 1 is tau_2 (LEFT wheel). ``sw`` is sgn or the boundary-layer
saturation sat(s / Phi). dV_d/dt is a first-order low-pass of the finite difference of V_d.
tau_d_hat is the optional known part of Eq. 3's disturbance tau_d (``step(..., load=)``: a
force along the heading [N] and a yaw moment [N m], e.g. the Coulomb load of a pushed object),
mapped to wheel torques by B^-1 = (r/2) [[1, 1/b], [1, -1/b]] (Eq. 3's B inverted); without
it the integral and the adaptive gain must absorb the whole load.
Guards the paper leaves out: projection of c_hat to [0, c_hat_max] plus optional leakage
sigma, per-wheel torque limit tau_max, and conditional integration (the integral of e_V is
frozen for a robot whose torque saturated this step) against wind-up.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from envs.transport.params import RobotParams


@dataclasses.dataclass(frozen=True)
class DynamicParams:
    """Gains and guards of the adaptive integral sliding-mode controller (Eqs. 38-43)."""

    eta: float
    """eta: integral constant of the sliding surface, Eq. 38 [1/s]; also the velocity-error
    decay rate on the surface. Needs eta * dt < 1 for the held torque of period dt."""
    gamma: float
    """gamma: adaptation rate of c_hat, Eq. 43 [1/s] (c_hat per unit ||s||_1 per second)."""
    c_hat_initial: float = 0.0
    """c_hat(0): initial switching gain [m/s^2 on v, rad/s^2 on omega]."""
    c_hat_max: float = 1.0
    """Upper projection bound of c_hat [m/s^2 | rad/s^2]."""
    leakage: float = 0.0
    """sigma: leakage rate pulling c_hat back to 0 [1/s]; 0 relies on the projection alone."""
    boundary_layer_v: float = 0.0
    """Phi_v: boundary layer on the v channel of s [m/s]; 0 uses sgn."""
    boundary_layer_omega: float = 0.0
    """Phi_omega: boundary layer on the omega channel of s [rad/s]; 0 uses sgn."""
    vdot_filter_time: float = 0.0
    """Time constant of the low-pass on the finite difference of V_d [s]; 0 uses it raw."""

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ValueError(f"DynamicParams.{field.name} must be a finite number >= 0, got {value!r}")
        if self.eta == 0:
            raise ValueError("DynamicParams.eta must be > 0 (Eq. 38)")
        if self.c_hat_initial > self.c_hat_max:
            raise ValueError(
                f"DynamicParams.c_hat_initial ({self.c_hat_initial}) must not exceed c_hat_max ({self.c_hat_max})"
            )


def inverse_torque_matrix(robot: RobotParams) -> np.ndarray:
    """B^-1 = (r/2) [[1, 1/b], [1, -1/b]] (inverse of Eq. 3's B), (2, 2): maps a body force
    [N] and yaw moment [N m] to (right, left) wheel torques [N m]."""
    return 0.5 * robot.wheel_radius * np.array([[1.0, 1.0 / robot.half_axle], [1.0, -1.0 / robot.half_axle]])


def inverse_input_matrix(robot: RobotParams) -> np.ndarray:
    """A^-1 = r [[m/2, I/(2b)], [m/2, -I/(2b)]] (inverse of Eq. 39's A = M^-1 B), (2, 2)."""
    half_mass = 0.5 * robot.mass
    yaw = robot.inertia / (2.0 * robot.half_axle)
    return robot.wheel_radius * np.array([[half_mass, yaw], [half_mass, -yaw]])


class AdaptiveISMC:
    """Adaptive integral sliding-mode torque controller for ``n_robots`` robots (Eqs. 37-44).

    ``robot`` (required, keyword-only) gives the plant constants of A^-1 (Eq. 39) and the
    torque limit ``tau_max``: pass the env's ``snapshot().robot_params``.

    State per robot: the integral of e_V [m, rad], c_hat, the previous V_d and the filtered
    dV_d/dt. ``reset()`` clears it. Example::

        ctrl = AdaptiveISMC(TUNED.dynamic, robot=snapshot.robot_params, n_robots=3)
        ctrl.reset()
        tau = ctrl.step(V_d, V, 0.1)   # (3, 2) [N m], column 0 right wheel, column 1 left wheel
    """

    def __init__(self, params: DynamicParams, *, robot: RobotParams, n_robots: int = 1) -> None:
        if not isinstance(params, DynamicParams):
            raise ValueError(f"params must be DynamicParams, got {type(params).__name__}")
        if not isinstance(robot, RobotParams):
            raise ValueError(f"robot must be RobotParams, got {type(robot).__name__}")
        if not (isinstance(n_robots, int) and n_robots >= 1):
            raise ValueError(f"n_robots must be a positive int, got {n_robots!r}")
        self.params = params
        self.robot = robot
        self.n_robots = n_robots
        self._a_inv_t = inverse_input_matrix(robot).T.copy()
        self._b_inv_t = inverse_torque_matrix(robot).T.copy()
        layer = np.array([params.boundary_layer_v, params.boundary_layer_omega])
        self._use_sign = layer == 0.0
        self._inv_layer = np.where(self._use_sign, 0.0, 1.0 / np.where(self._use_sign, 1.0, layer))
        self.integral = np.zeros((n_robots, 2))
        self.c_hat = np.zeros(n_robots)
        self.vdot_d = np.zeros((n_robots, 2))
        self._prev_v_d = np.zeros((n_robots, 2))
        self._started = False
        self.reset()

    def reset(self) -> None:
        """Clear the integral, the V_d history and set c_hat = c_hat_initial."""
        self.integral[:] = 0.0
        self.c_hat[:] = self.params.c_hat_initial
        self.vdot_d[:] = 0.0
        self._prev_v_d[:] = 0.0
        self._started = False

    def step(self, v_desired: np.ndarray, velocity: np.ndarray, dt: float, load: np.ndarray | None = None) -> np.ndarray:
        """Wheel torques (N, 2) [N m] for one control period of length dt [s] (Eq. 41).

        v_desired: V_d rows (v_d [m/s], omega_d [rad/s]); velocity: measured V rows, both
        (N, 2). load: None, or (N, 2) rows of the known disturbance tau_d_hat (force along the
        heading [N], yaw moment [N m]) that the wheels must supply on top of Eq. 41 (B^-1
        tau_d_hat is added before the limit). The torque is meant to be held for dt;
        |tau| <= robot.tau_max per wheel.
        """
        v_desired = np.asarray(v_desired, dtype=float)
        velocity = np.asarray(velocity, dtype=float)
        shape = (self.n_robots, 2)
        if v_desired.shape != shape or velocity.shape != shape:
            raise ValueError(f"V_d and V must have shape {shape}, got {v_desired.shape} and {velocity.shape}")
        if load is not None:
            load = np.asarray(load, dtype=float)
            if load.shape != shape or not np.all(np.isfinite(load)):
                raise ValueError(f"load must be None or finite with shape {shape} [N, N m], got {load.shape}")
        if not (dt > 0 and math.isfinite(dt)):
            raise ValueError(f"dt must be a finite positive time step [s], got {dt!r}")
        p = self.params
        if self._started:
            raw = (v_desired - self._prev_v_d) / dt
            self.vdot_d += (dt / (p.vdot_filter_time + dt)) * (raw - self.vdot_d)
        self._prev_v_d[:] = v_desired
        self._started = True

        e_v = v_desired - velocity
        s = e_v + p.eta * self.integral
        sw = np.where(self._use_sign, np.sign(s), np.clip(s * self._inv_layer, -1.0, 1.0))
        u = self.vdot_d + p.eta * e_v + self.c_hat[:, None] * sw
        tau = u @ self._a_inv_t
        if load is not None:
            tau += load @ self._b_inv_t
        limit = self.robot.tau_max
        unsaturated = np.abs(tau).max(axis=1) <= limit
        np.clip(tau, -limit, limit, out=tau)

        self.integral += (dt * unsaturated)[:, None] * e_v
        self.c_hat += dt * (p.gamma * np.abs(s).sum(axis=1) - p.leakage * self.c_hat)
        np.clip(self.c_hat, 0.0, p.c_hat_max, out=self.c_hat)
        return tau
