"""The privileged, read-only view of the world for scripted policies (the expert).

``env.unwrapped.snapshot()`` returns a ``Snapshot``. It is the one interface through which a
scripted policy may read the world: it never exposes pymunk objects, and its arrays are
read-only copies, so nothing a policy does to it can change the simulation.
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
    """[kg]."""
    object_friction: float
    """Object-ground Coulomb coefficient [-]."""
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
    """Robot physical parameters and limits."""
    collisions: int
    """New robot/object contacts with obstacles or walls since reset."""


def frozen_array(values, dtype=float) -> np.ndarray:
    """A read-only copy."""
    out = np.array(values, dtype=dtype)
    out.setflags(write=False)
    return out
