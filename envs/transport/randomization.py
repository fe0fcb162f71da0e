"""Domain randomization: what the env may perturb per episode, and the pure draw of one episode.

``Randomization`` holds the ranges (all drawn uniformly), ``DEFAULT_RANDOMIZATION`` the
``randomization="default"`` preset, ``draw_physics`` one episode's values and ``EpisodePhysics``
the record it returns (the truth the world simulates; ``Snapshot.randomization`` reports it as
a dict of floats). The env (``TransportEnv``) owns the seeding: ``randomization_generator`` and
``derived_generator`` below.

Nominal and truth. A scenario's ``object_mass`` and ``object_friction`` and the env's
``RobotParams`` are the NOMINAL values: what a real system knows (and what ``Snapshot`` keeps
reporting as ``object_mass``, ``object_friction`` and ``robot_params``). The physical
quantities are randomized by multiplicative scales of those nominal values, so one preset fits
every scenario and robot. Reconciliation with the random generator
(``RandomScenarioParams.object_mass`` 2-4 kg, ``object_friction`` 0.3-0.5): the generator
varies the TASK (the nominal values differ between scenarios and are known to the policy);
the randomization varies the MODEL ERROR between what is known and what is simulated. With
both, ``scenario="random"`` gives true masses 1.4-5.2 kg and true friction 0.195-0.75 under
``DEFAULT_RANDOMIZATION``; the generator's draws are untouched (its stream is not shared).

Pure numpy and dataclasses: no simulator import.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import types

import numpy as np

from .params import RobotParams
from .scenario import Scenario

RANDOMIZATION_STREAM = 0x6472
"""Second entropy word of the randomization generator, ``default_rng([seed, 0x6472])`` ("dr"):
it makes that stream independent of the env's ``np_random`` (``SeedSequence(seed)``), which
draws the random scenarios."""


@dataclasses.dataclass(frozen=True)
class Randomization:
    """Per-episode ranges of domain randomization, each a (low, high) pair drawn uniformly.

    ``*_scale`` fields multiply a nominal value (the scenario's or ``RobotParams``'s) and must
    satisfy 0 < low <= high; the noise fields are standard deviations with 0 <= low <= high.
    low == high fixes a value (``(1.0, 1.0)`` switches a scale off, ``(0.0, 0.0)`` a noise).
    Any length-2 sequence of finite real numbers is accepted and stored as a tuple of floats.
    """

    object_mass_scale: tuple[float, float] = (0.7, 1.3)
    """True object mass / the scenario's ``object_mass`` [-]. +-30 %: a payload's contents are
    rarely weighed. The object's moment of inertia follows (uniform lamina), and so does its
    ground-friction force mu m g."""
    object_friction_scale: tuple[float, float] = (0.65, 1.5)
    """True object-ground Coulomb coefficient / the scenario's ``object_friction`` [-]. Floors
    and boxes differ (dust, humidity, cardboard on tile or concrete): with the paper's 0.4 it
    spans 0.26-0.6."""
    contact_friction_scale: tuple[float, float] = (0.6, 1.2)
    """True ``RobotParams.contact_friction`` / its nominal value [-]: the robot's bumper on the
    object and on obstacles and walls (rubber, plastic, worn surfaces): 0.3-0.6 for the default
    0.5."""
    robot_mass_scale: tuple[float, float] = (0.9, 1.1)
    """True robot mass / ``RobotParams.mass`` [-]: +-10 % for batteries, payload and cabling.
    All three robots share the draw."""
    robot_inertia_scale: tuple[float, float] = (0.8, 1.2)
    """True yaw inertia / ``RobotParams.inertia`` [-], drawn independently of the mass: +-20 %,
    inertia is the least well measured parameter of the model."""
    motor_scale: tuple[float, float] = (0.85, 1.15)
    """Delivered / commanded wheel torque [-] (the torque constant times the gear efficiency, or
    equivalently a wheel-radius error): +-15 % for magnet temperature, battery sag and gearbox
    losses. In velocity mode it scales the firmware servo's delivered torque, so the servo
    saturates at motor_scale x tau_max."""
    actuation_noise_std: tuple[float, float] = (0.0, 0.05)
    """Range of the episode's actuation-noise standard deviation, in normalised action units
    (the action Box is [-1, 1]) [-]: each step every action entry gets independent zero-mean
    Gaussian noise of that std before it is clipped to [-1, 1] (PWM, driver and encoder noise;
    0.05 is 5 % of full scale)."""
    observation_noise_std: tuple[float, float] = (0.0, 0.01)
    """Range of the episode's observation-noise standard deviation, in observation units (m,
    m/s, rad/s, or - for cos/sin and ranges as the entry's unit) [-]: each step every entry
    except the role one-hot and the time fraction (which are known exactly) gets independent
    zero-mean Gaussian noise of that std, then the vector is clipped to its Box. 0.01 is 1 cm
    of position error, the order of a good localisation system."""

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            noise = field.name.endswith("_noise_std")
            try:
                pair = tuple(value) if not isinstance(value, (str, bytes, dict, set, frozenset)) else ()
            except TypeError:
                pair = ()
            ok = len(pair) == 2 and all(isinstance(v, (int, float, np.integer, np.floating))
                                        and not isinstance(v, (bool, np.bool_)) and math.isfinite(v) for v in pair)
            if ok:
                low, high = float(pair[0]), float(pair[1])
                ok = (0.0 <= low if noise else 0.0 < low) and low <= high
            if not ok:
                bound = "0 <= low <= high" if noise else "0 < low <= high"
                raise ValueError(f"Randomization.{field.name} must be a (low, high) pair of finite numbers with "
                                 f"{bound}, got {value!r}")
            object.__setattr__(self, field.name, (low, high))


DEFAULT_RANDOMIZATION = Randomization()
"""The ``randomization="default"`` preset (the field defaults; table in docs/method.md#domain-randomization)."""

RANDOMIZATION_PRESETS = types.MappingProxyType({"default": DEFAULT_RANDOMIZATION})
"""The names ``randomization=`` (and ``experiments.evaluate --randomization``) accepts."""


def resolve_randomization(value) -> Randomization | None:
    """``None`` (off), a preset name of ``RANDOMIZATION_PRESETS``, or a ``Randomization``, as a
    ``Randomization`` or None. An unknown name is a ValueError naming the accepted ones, any
    other type a TypeError."""
    if value is None or isinstance(value, Randomization):
        return value
    if isinstance(value, str):
        if value not in RANDOMIZATION_PRESETS:
            raise ValueError(f"randomization must be None, a Randomization or one of {tuple(RANDOMIZATION_PRESETS)}, "
                             f"got {value!r}")
        return RANDOMIZATION_PRESETS[value]
    raise TypeError(f"randomization must be None, a Randomization or one of {tuple(RANDOMIZATION_PRESETS)}, "
                    f"got a {type(value).__name__}")


@dataclasses.dataclass(frozen=True)
class EpisodePhysics:
    """One episode's true physical values (the nominal ones when randomization is off)."""

    object_mass: float
    """Object mass [kg]."""
    object_friction: float
    """Object-ground Coulomb coefficient [-]."""
    contact_friction: float
    """``RobotParams.contact_friction`` the world uses [-]."""
    robot_mass: float
    """Mass of each robot [kg]."""
    robot_inertia: float
    """Yaw inertia of each robot about its axle centre [kg m^2]."""
    motor_scale: float
    """Delivered / commanded wheel torque [-]."""
    actuation_noise_std: float
    """Std of the Gaussian noise on each normalised action entry, per step [-]."""
    observation_noise_std: float
    """Std of the Gaussian noise on each noisy observation entry, per step [observation units]."""

    def as_dict(self) -> dict[str, float]:
        """The values as a plain dict of floats, in field order (``Snapshot.randomization``)."""
        return {field.name: float(getattr(self, field.name)) for field in dataclasses.fields(self)}

    def scenario(self, nominal: Scenario) -> Scenario:
        """``nominal`` with this episode's object mass and friction (geometry unchanged)."""
        return dataclasses.replace(nominal, object_mass=self.object_mass, object_friction=self.object_friction)

    def robot(self, nominal: RobotParams) -> RobotParams:
        """``nominal`` with this episode's mass, inertia and contact friction (limits unchanged)."""
        return dataclasses.replace(nominal, mass=self.robot_mass, inertia=self.robot_inertia,
                                   contact_friction=self.contact_friction)


def nominal_physics(scenario: Scenario, robot: RobotParams) -> EpisodePhysics:
    """The nominal values: the scenario's and ``robot``'s, motor scale 1, no noise."""
    return EpisodePhysics(object_mass=float(scenario.object_mass), object_friction=float(scenario.object_friction),
                          contact_friction=float(robot.contact_friction), robot_mass=float(robot.mass),
                          robot_inertia=float(robot.inertia), motor_scale=1.0, actuation_noise_std=0.0,
                          observation_noise_std=0.0)


def draw_physics(randomization: Randomization, rng: np.random.Generator, nominal: EpisodePhysics) -> EpisodePhysics:
    """One episode's values: every field of ``randomization`` drawn uniformly from its range, in
    field order, always all eight (so changing one range leaves the others' draws as they
    were), then applied to ``nominal`` (scales multiply, noise stds are taken as drawn).
    Consumes exactly eight ``rng.uniform`` draws."""
    if not isinstance(randomization, Randomization):
        raise TypeError(f"randomization must be a Randomization, got {type(randomization).__name__}")
    r = randomization
    u = {field.name: float(rng.uniform(*getattr(r, field.name))) for field in dataclasses.fields(r)}
    return EpisodePhysics(
        object_mass=nominal.object_mass * u["object_mass_scale"],
        object_friction=nominal.object_friction * u["object_friction_scale"],
        contact_friction=nominal.contact_friction * u["contact_friction_scale"],
        robot_mass=nominal.robot_mass * u["robot_mass_scale"],
        robot_inertia=nominal.robot_inertia * u["robot_inertia_scale"],
        motor_scale=nominal.motor_scale * u["motor_scale"],
        actuation_noise_std=u["actuation_noise_std"],
        observation_noise_std=u["observation_noise_std"],
    )


def randomization_generator(seed) -> np.random.Generator:
    """The randomization stream of ``reset(seed=seed)``: ``default_rng([seed, RANDOMIZATION_STREAM])``,
    independent of the env's ``np_random`` seeded with the same seed."""
    return np.random.default_rng([int(seed), RANDOMIZATION_STREAM])


def derived_generator(parent: np.random.Generator) -> np.random.Generator:
    """A randomization stream for an env never seeded: seeded from a COPY of ``parent`` (the
    env's ``np_random``), so ``parent`` gives exactly the numbers it would have given without
    randomization."""
    seed = int(copy.deepcopy(parent).integers(2**63))
    return randomization_generator(seed)
