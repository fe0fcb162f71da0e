"""The privileged, read-only view of the world for scripted policies (the expert).

``env.unwrapped.snapshot()`` returns a ``Snapshot``. It is the one interface through which a
scripted policy may read the world: it never exposes pymunk objects, and its arrays are
read-only copies, so nothing a policy does to it can change the simulation.

Nominal and true parameters: ``object_mass``, ``object_friction`` and ``robot_params`` are the
NOMINAL values (the scenario's and the env's ``robot`` argument), what a real system knows.
Under domain randomization (``parallel_env(randomization=...)``) the world simulates other,
drawn values; they are in ``randomization`` only, for logging and analysis, and a controller
that is meant to cope with model error must not read them.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .params import RobotParams
from .scenario import Obstacle


@dataclasses.dataclass(frozen=True)
class Snapshot:
    """World-frame state at one instant. Angles in radians, lengths in metres, time in seconds.
    Robot rows are in agent order (row 0 = ``robot_0``, the leader)."""

    time: float
    """Simulated time since reset [s]."""
    step: int
    """Control steps since reset."""
    control_dt: float
    """Control period [s]."""
    action_mode: str
    """``"torque"`` or ``"velocity"``."""
    agents: tuple[str, ...]
    """Agent names, in row order of the robot arrays."""
    robot_poses: np.ndarray
    """(3, 3) [x, y, theta]; theta is the robot heading, wrapped to (-pi, pi]."""
    robot_velocities: np.ndarray
    """(3, 2) body-frame [v (forward speed, m/s), omega (yaw rate, rad/s)]."""
    robot_lateral_velocities: np.ndarray
    """(3,) sideways speed in the robot frame [m/s]: zero unless a robot is sliding."""
    robot_object_contact: np.ndarray
    """(3,) bool: robot touches the object at the end of the last control step."""
    object_pose: np.ndarray
    """(3,) [x, y, phi]: the object's centroid and its rotation since the start [rad]."""
    object_velocity: np.ndarray
    """(3,) [vx, vy (m/s), omega (rad/s)], world frame."""
    object_vertices: np.ndarray
    """(N, 2) the object's corners now, world frame, counter-clockwise."""
    object_mass: float
    """Nominal object mass [kg] (the scenario's; the true one is ``randomization["object_mass"]``)."""
    object_friction: float
    """Nominal object-ground Coulomb coefficient [-] (the true one is
    ``randomization["object_friction"]``)."""
    obstacles: tuple[Obstacle, ...]
    """Static obstacles (``CircleObstacle`` / ``PolygonObstacle``), world frame; the planner
    (``controllers.planning``) takes them as they are."""
    arena: tuple[float, float]
    """(width, height) [m]; walls on the border, origin at the lower-left corner."""
    goal: np.ndarray
    """(2,) target of the object's centroid [m]."""
    goal_tolerance: float
    """Success radius [m]."""
    robot_params: RobotParams
    """Nominal robot physical parameters and limits (the env's ``robot`` argument)."""
    collisions: int
    """New robot/object contacts with obstacles or walls since reset."""
    randomization: dict
    """The episode's true physical values, a plain dict of floats (a fresh copy per snapshot),
    ``envs.transport.randomization.EpisodePhysics``'s fields: ``object_mass`` [kg],
    ``object_friction`` [-], ``contact_friction`` [-], ``robot_mass`` [kg], ``robot_inertia``
    [kg m^2], ``motor_scale`` [-] (delivered / commanded torque), ``actuation_noise_std``
    [action units], ``observation_noise_std`` [observation units]. With randomization off, the
    nominal values (motor_scale 1, noise 0). Never in ``infos``."""


def frozen_array(values, dtype=float) -> np.ndarray:
    """A read-only copy."""
    out = np.array(values, dtype=dtype)
    out.setflags(write=False)
    return out
