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
    """Wheel-ground Coulomb coefficient of the lateral no-slip constraint (Eq. 1) [-]: the
    wheels hold sideways up to traction * m * g (59 N with the defaults), beyond which the
    robot slides sideways. Not given by the paper (rubber on floor is 0.6-1.0)."""
    contact_friction: float = 0.5
    """Coulomb coefficient of every contact pair [-]: robot-object, robot-robot, and robot or
    object against obstacles and walls (the effective coefficient; the world gives every shape
    sqrt of it, since Chipmunk multiplies the two shapes' coefficients)."""
    no_load_speed: float = 8.0
    """DC-motor no-load wheel speed [rad/s]: the torque a wheel can deliver falls linearly from
    tau_max at rest to zero at this speed (back-EMF at full voltage). Not given by the paper.
    8 rad/s puts the full-torque top speed at 0.70 m/s and the in-place yaw rate at 5.4 rad/s
    (with the viscous loss), below 1 m/s and 2 pi rad/s, while the paper's limits (0.08 m/s,
    0.62 rad/s, at most 1.7 rad/s at a wheel) keep at least 79 % of tau_max available."""
    viscous_friction: float = 0.01
    """Viscous loss of each wheel's drive train [N m s/rad]: tau_loss = c * wheel speed (bearing
    and gearbox drag). Not given by the paper. 0.01 costs 0.8 % of tau_max at 0.08 m/s; >= 0."""

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if isinstance(value, bool) or not (isinstance(value, (int, float)) and math.isfinite(value)
                                               and (value >= 0 if field.name == "viscous_friction" else value > 0)):
                bound = ">= 0" if field.name == "viscous_friction" else "positive"
                raise ValueError(f"RobotParams.{field.name} must be a finite {bound} number, got {value!r}")
        if self.radius < self.half_axle:
            raise ValueError(
                f"RobotParams.radius ({self.radius} m) must cover the half axle ({self.half_axle} m)"
            )

    @property
    def top_speed(self) -> float:
        """Full-torque straight-line top speed on the motor curve [m/s]: the wheel speed s where
        tau_max (1 - s / no_load_speed) = viscous_friction s, times r."""
        return self.wheel_radius * self.tau_max / (self.tau_max / self.no_load_speed + self.viscous_friction)

    @property
    def top_yaw_rate(self) -> float:
        """Full opposite-torque in-place yaw rate on the motor curve [rad/s]: top_speed / b."""
        return self.top_speed / self.half_axle

    @property
    def max_force(self) -> float:
        """Largest forward force, both wheels at tau_max: 2 tau_max / r [N]."""
        return 2.0 * self.tau_max / self.wheel_radius


PAPER_ROBOT = RobotParams()
"""The paper's robot (Section 5) with the project's radius, torque limit and traction."""

PLAUSIBLE_ROBOT = RobotParams(inertia=0.5 * 7.52 * 0.15**2)
"""Same robot with the inertia of a uniform 0.15 m disc (0.085 kg m^2) instead of 2.325."""
