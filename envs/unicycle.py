"""Plain numpy plant of Eqs. 2-3 for controller analysis (not the pymunk env).

State per robot: pose q = (x [m], y [m], theta [rad]) and body velocity V = (v [m/s],
omega [rad/s]). Dynamics (docs/method.md#robot-model):

    x' = v cos theta,  y' = v sin theta,  theta' = omega                        (Eq. 1-2)
    M_true V' + tau_d = B tau,  M_true = diag(mass_scale m, inertia_scale I),
    B = (1/r) [[1, 1], [b, -b]], tau = (tau_1 right wheel, tau_2 left wheel)     (Eq. 3, C = 0)

``step(tau, duration)`` holds tau for ``duration`` (a zero-order hold, like the env's 0.1 s
control period) and integrates with fixed substeps of ``substep`` seconds: per substep the
disturbance is evaluated once, V is advanced exactly (V' is constant), and the pose follows the
exact arc of the substep's mean (v, omega), which is second-order accurate.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from envs.transport.params import PAPER_ROBOT, RobotParams

Disturbance = Callable[[float, np.ndarray, np.ndarray], np.ndarray]
"""tau_d(t [s], pose (N, 3), velocity (N, 2)) -> (N, 2) [N, N m] (force along the heading, yaw torque)."""


def integrate_unicycle(pose: np.ndarray, v: np.ndarray, omega: np.ndarray, dt: float) -> np.ndarray:
    """Pose after driving (v [m/s], omega [rad/s]), held constant, for dt [s] (exact arc, Eq. 1).

    pose: (N, 3) or (3,); v, omega broadcast against pose[..., 0]. Returns a new array.
    """
    pose = np.asarray(pose, dtype=float)
    half_turn = 0.5 * np.asarray(omega, dtype=float) * dt
    chord = np.asarray(v, dtype=float) * dt * np.sinc(half_turn / np.pi)
    mid_heading = pose[..., 2] + half_turn
    out = np.empty(np.broadcast_shapes(pose.shape, np.shape(chord) + (3,)))
    out[..., 0] = pose[..., 0] + chord * np.cos(mid_heading)
    out[..., 1] = pose[..., 1] + chord * np.sin(mid_heading)
    out[..., 2] = pose[..., 2] + 2.0 * half_turn
    return out


class UnicyclePlant:
    """``n_robots`` identical differential-drive robots obeying Eqs. 2-3, integrated in numpy.

    Arguments: robot (the nominal RobotParams; its tau_max clips the applied torque, an
    actuator limit), n_robots, substep [s] (the fixed integration step), mass_scale and
    inertia_scale (true / nominal, the model mismatch a controller built on ``robot`` sees),
    disturbance (a ``Disturbance`` callable or None; randomness inside it must come from a
    caller's numpy Generator). Example::

        plant = UnicyclePlant(PAPER_ROBOT, n_robots=3, substep=0.01, mass_scale=1.3)
        plant.reset(np.zeros((3, 3)))
        plant.step(tau, 0.1)          # tau (3, 2) [N m] held for 0.1 s = 10 substeps
        plant.pose, plant.velocity, plant.time
    """

    def __init__(
        self,
        robot: RobotParams = PAPER_ROBOT,
        n_robots: int = 1,
        *,
        substep: float = 0.01,
        mass_scale: float = 1.0,
        inertia_scale: float = 1.0,
        disturbance: Disturbance | None = None,
    ) -> None:
        if not isinstance(robot, RobotParams):
            raise ValueError(f"robot must be RobotParams, got {type(robot).__name__}")
        if not (isinstance(n_robots, int) and n_robots >= 1):
            raise ValueError(f"n_robots must be a positive int, got {n_robots!r}")
        for name, value in (("substep", substep), ("mass_scale", mass_scale), ("inertia_scale", inertia_scale)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be finite and > 0, got {value!r}")
        if disturbance is not None and not callable(disturbance):
            raise ValueError("disturbance must be callable(t, pose, velocity) or None")
        self.robot = robot
        self.n_robots = n_robots
        self.substep = float(substep)
        self.disturbance = disturbance
        r, b = robot.wheel_radius, robot.half_axle
        true_mass = mass_scale * robot.mass
        true_inertia = inertia_scale * robot.inertia
        # V' = M_true^-1 B tau, as tau @ this matrix: rows are wheels, columns (v', omega').
        self._accel_from_tau = np.array([[1.0 / true_mass, b / true_inertia], [1.0 / true_mass, -b / true_inertia]]) / r
        self._inv_mass = np.array([1.0 / true_mass, 1.0 / true_inertia])
        self.pose = np.zeros((n_robots, 3))
        self.velocity = np.zeros((n_robots, 2))
        self.time = 0.0

    def reset(self, pose: np.ndarray, velocity: np.ndarray | None = None) -> None:
        """Set pose (N, 3) [m, m, rad], velocity (N, 2) [m/s, rad/s] (default at rest), time 0."""
        pose = np.asarray(pose, dtype=float)
        if pose.shape != (self.n_robots, 3) or not np.all(np.isfinite(pose)):
            raise ValueError(f"pose must be finite with shape {(self.n_robots, 3)}, got {pose.shape}")
        velocity = np.zeros((self.n_robots, 2)) if velocity is None else np.asarray(velocity, dtype=float)
        if velocity.shape != (self.n_robots, 2) or not np.all(np.isfinite(velocity)):
            raise ValueError(f"velocity must be finite with shape {(self.n_robots, 2)}, got {velocity.shape}")
        self.pose = pose.copy()
        self.velocity = velocity.copy()
        self.time = 0.0

    def acceleration(self, tau: np.ndarray, tau_d: np.ndarray | None) -> np.ndarray:
        """V' = M_true^-1 (B tau - tau_d) (Eq. 3), (N, 2) [m/s^2, rad/s^2]."""
        accel = tau @ self._accel_from_tau
        if tau_d is not None:
            accel -= tau_d * self._inv_mass
        return accel

    def step(self, tau: np.ndarray, duration: float) -> None:
        """Hold wheel torques tau (N, 2) [N m] for ``duration`` [s], a whole number of substeps."""
        tau = np.asarray(tau, dtype=float)
        if tau.shape != (self.n_robots, 2) or not np.all(np.isfinite(tau)):
            raise ValueError(f"tau must be finite with shape {(self.n_robots, 2)}, got {tau.shape}")
        n_sub = round(duration / self.substep)
        if n_sub < 1 or abs(n_sub * self.substep - duration) > 1e-9 * max(1.0, duration):
            raise ValueError(f"duration ({duration} s) must be a positive multiple of substep ({self.substep} s)")
        limit = self.robot.tau_max
        tau = np.clip(tau, -limit, limit)
        h = self.substep
        start = self.time
        for i in range(n_sub):
            tau_d = None if self.disturbance is None else self.disturbance(self.time, self.pose, self.velocity)
            new_velocity = self.velocity + h * self.acceleration(tau, tau_d)
            mean = 0.5 * (self.velocity + new_velocity)
            self.pose = integrate_unicycle(self.pose, mean[:, 0], mean[:, 1], h)
            self.velocity = new_velocity
            self.time = start + (i + 1) * h
