"""Physical parameters of the robots (pure data, no simulator import).

Every symbol follows docs/method.md#robot-model (the paper's Eqs. 1-3). The defaults are the paper's
Section 5 values; the robot body radius, the torque limit and the traction coefficient are not
given by the paper and are the project's choices, documented per field.

This module is imported by ``controllers`` (through the plant and the expert) as well as by the
pymunk world, so it must never import a simulator.
"""

from __future__ import annotations

import dataclasses
import math

GRAVITY = 9.81
"""Standard gravity [m/s^2], used for every Coulomb friction bound (mu * m * g)."""


@dataclasses.dataclass(frozen=True)
class RobotParams:
    """One differential-drive robot (all three are identical).

    Dynamics (Eq. 3, C = 0):  M dV/dt + tau_d = B tau,  M = diag(mass, inertia),
    B = (1/r) [[1, 1], [b, -b]],  tau = (tau_1 right wheel, tau_2 left wheel).
    """

    half_axle: float = 0.1315
    """b: half the distance between the two drive wheels [m] (paper Section 5)."""
    wheel_radius: float = 0.095
    """r: drive wheel radius [m] (paper Section 5)."""
    mass: float = 7.52
    """m: robot mass [kg] (paper Section 5)."""
    inertia: float = 2.325
    """I: yaw moment of inertia about the axle centre [kg m^2] (paper Section 5; very large
    for a 7.52 kg robot, see docs/method.md#robot-model and the ``PLAUSIBLE_ROBOT`` preset)."""
    radius: float = 0.15
    """R_robot: radius of the robot's circular body [m]. Not given by the paper; 0.15 m covers
    the 2b = 0.263 m axle with 18 mm to spare on each side for the wheels."""
    tau_max: float = 1.0
    """Per-wheel torque limit [N m]. Not given by the paper. 1 N m gives a straight-line force
    of 21 N (2 tau / r), enough for two robots to push a 3 kg object at friction 0.4 (11.8 N)
    with a wide margin, and an angular acceleration of 1.19 rad/s^2 with the paper's inertia."""
    v_max: float = 0.08
    """Linear speed limit [m/s] (paper Section 5)."""
    omega_max: float = 0.62
    """Angular speed limit [rad/s] (paper Section 5)."""
    traction: float = 0.8
    """Wheel-ground Coulomb coefficient bounding the lateral no-slip impulse [-]: the wheels
    hold sideways up to traction * m * g (59 N with the defaults), beyond which the robot
    slides sideways. Not given by the paper (rubber on floor is 0.6-1.0)."""
    contact_friction: float = 0.5
    """Coulomb friction between the robot body and the object, obstacles and walls [-]."""

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise ValueError(f"RobotParams.{field.name} must be a finite positive number, got {value!r}")
        if self.radius < self.half_axle:
            raise ValueError(
                f"RobotParams.radius ({self.radius} m) must cover the half axle ({self.half_axle} m)"
            )

    @property
    def max_force(self) -> float:
        """Largest forward force, both wheels at tau_max: 2 tau_max / r [N]."""
        return 2.0 * self.tau_max / self.wheel_radius


PAPER_ROBOT = RobotParams()
"""The paper's robot (Section 5) with the project's radius, torque limit and traction."""

PLAUSIBLE_ROBOT = RobotParams(inertia=0.5 * 7.52 * 0.15**2)
"""Same robot with the inertia of a uniform 0.15 m disc (0.085 kg m^2) instead of 2.325."""
