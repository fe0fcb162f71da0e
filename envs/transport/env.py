"""The PettingZoo ParallelEnv (spaces, observations, reward, episode end). See ``TransportEnv``."""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Mapping

import numpy as np
from gymnasium import spaces
from gymnasium.utils import EzPickle, seeding
from pettingzoo import ParallelEnv

from .angles import wrap_angle
from .batch import StepBatch
from .observation import ObservationParams, RangeSensor, agent_layout, state_layout
from .params import PAPER_ROBOT, RobotParams
from . import families
from .generator import RandomScenarioParams
from .randomization import (
    Randomization,
    derived_generator,
    draw_physics,
    nominal_physics,
    randomization_generator,
    resolve_randomization,
)
from .scenario import Scenario, load_scenario
from .snapshot import Snapshot, frozen_array
from .world import PhysicsParams, World

AGENTS = ("robot_0", "robot_1", "robot_2")
ACTION_MODES = ("torque", "velocity")
REAL_ACTION_KINDS = "fiub"
"""NumPy dtype kinds an action may have: float, signed and unsigned int, bool (see
``TransportEnv.validate_action``)."""


@dataclasses.dataclass(frozen=True)
class RewardWeights:
    """Weights of the shared team reward (each signed term is reported as
    ``infos[a]["reward_<term>"]``, see ``REWARD_INFO_KEYS``)."""

    progress: float = 10.0
    """Per metre the object's centroid gets closer to the goal [1/m]: potential-based shaping
    with potential -distance and discount 1 (it leaves the optimal policy unchanged for the
    undiscounted return; a learner discounting by gamma < 1 sees a slightly different task)."""
    success: float = 10.0
    """Once, on the step the object reaches the goal."""
    contact: float = 0.1
    """Per step, per body (each robot, the object) touching an obstacle or a wall at the end of
    the step: 0 to 4 bodies, however many shapes touch (a concave object's convex pieces, a
    decomposed obstacle's parts or a corner's two walls count once)."""
    effort: float = 0.001
    """Per step, times the mean over robots of |action|^2 (actions in [-1, 1]^2, so at most 2).
    Small against progress: full forward for a whole 600-step ``push`` episode costs at most
    1.2 in torque mode, while the push's progress pays 10-20. At 0.01 (v1 before the task
    tiers) the same costs 12, as much as a 1.2 m push pays, and a random policy paid about 24
    per 4000-step episode against a progress of -5 to +9."""

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ValueError(f"RewardWeights.{field.name} must be finite and >= 0, got {value!r}")


REWARD_TERMS = tuple(field.name for field in dataclasses.fields(RewardWeights))
"""The team reward's terms (``RewardWeights``'s fields: progress, success, contact, effort); the
reward is the sum of their signed values."""

REWARD_SPLITS = ("team", "robot")
"""``reward_split`` values: every agent gets the team reward, or its own share (see
``TransportEnv``'s Rewards)."""

REWARD_INFO_KEYS = tuple(f"reward_{term}" for term in (*REWARD_TERMS, "total"))
"""The info keys of the signed reward terms and their sum (``reward_total``, the step's reward):
``reward_progress``, ``reward_success``, ``reward_contact``, ``reward_effort``, ``reward_total``."""

DEFAULT_MAX_CYCLES = families.DEFAULT_MAX_CYCLES["random"]
"""The episode length of fixed scenarios and of the ``random`` family: 400 s at dt = 0.1 s. A careful expert at the paper's 0.08 m/s limit, cruising at 0.8 of it
(0.064 m/s), covers 6.4 m per 100 s: the longest random-scenario approach plus transport in a
6 m x 6 m arena is about 2 x 8 m, i.e. about 250 s plus in-place turns (0.62 rad/s) and
re-forming. 400 s leaves a 1.5x margin; the paper's own run took 99 s."""


class TransportEnv(ParallelEnv, EzPickle):
    """Three differential-drive robots transport a convex or concave object to a goal.

    ## Description
    A top-down pymunk world (gravity 0) built from the paper "Multiple robots motion control to
    transport an object" (Dai, Qian, Lee, Filomat 2018). Three nonholonomic robots (circles of
    radius ``RobotParams.radius``, 0.15 m), driven by wheel torques with the paper's dynamics
    (Eq. 3) through a DC-motor curve and a traction-bounded no-slip constraint (Eq. 1), must
    push/cage a polygon object (convex or concave, with Coulomb ground friction whose force and
    torque share one limit surface) so that its centroid reaches the goal, around static
    obstacles, inside walls. See ``envs/transport/world.py`` and docs/method.md#robot-simulation
    for the physics.

    ## Agents
    ``robot_0`` (the leader, the scenario's first robot), ``robot_1``, ``robot_2``. All agents
    have identical spaces, so one policy can serve all three.

    ## Action Space
    ``Box(-1, 1, (2,), float32)`` per agent. Finite actions outside [-1, 1] are clipped.
    * ``action_mode="torque"``: (right, left) wheel torques, scaled to +-``tau_max`` [N m].
    * ``action_mode="velocity"``: (v, omega) set-points scaled to +-``v_max`` [m/s] and
      +-``omega_max`` [rad/s] (the paper's 0.08 m/s, 0.62 rad/s), realised by the robot's
      firmware velocity servo (PI with set-point weighting: no overshoot, 90 % of a v_max step
      in 37 ms; held inside the motor curve, with anti-windup; see ``World.step``).
    NaN/inf actions, wrong shapes, actions that are not real numbers (str, bytes, complex;
    bools count as 0 and 1), unknown or missing agents raise (see ``step`` and
    ``validate_action``).

    ## Observation Space
    An egocentric float32 vector per agent (robot frame: x forward, y to the left), always finite
    and inside its Box (values are clipped to the bounds). With the default
    ``ObservationParams`` it has 71 entries; ``env.observation_layout`` slices it by name
    (``env.observation_layout.get(obs, "ranges")``) and ``.table()`` renders this table (with
    the field descriptions in full):

    | index | name | unit | low | high | description |
    |---|---|---|---|---|---|
    | 0-1 | own_velocity | m/s, rad/s | [-2, -10] | [2, 10] | own forward speed v and yaw rate omega |
    | 2-3 | object_position | m | -12 | 12 | object centroid in the robot frame |
    | 4-5 | object_heading | - | -1 | 1 | cos, sin of (object rotation - robot heading) |
    | 6-8 | object_velocity | m/s, m/s, rad/s | [-2, -2, -10] | [2, 2, 10] | object centroid velocity in the robot frame, and its yaw rate |
    | 9-40 | object_shape | m | -12 | 12 | 16 object boundary points (x0, y0, x1, y1, ...) in the robot frame |
    | 41-42 | goal_from_object | m | -12 | 12 | goal minus object centroid, in the robot frame |
    | 43-54 | other_robots | m, -, m/s, rad/s | [-12, -12, -1, -1, -2, -10, ...] | [12, 12, 1, 1, 2, 10, ...] | robots i+1, i+2 (mod 3): x, y in the robot frame, cos, sin of the relative heading, v, omega |
    | 55-57 | role | - | 0 | 1 | one-hot: leader (robot_0), follower 1, follower 2 |
    | 58-69 | ranges | m | 0 | 1 | free range from the body's edge to the nearest obstacle or wall, ray k at heading + 2 pi k / 12 |
    | 70 | time_fraction | - | 0 | 1 | elapsed steps / max_cycles |

    ``state()`` / ``state_space`` give a 60-entry world-frame global state for centralised
    critics (``env.state_layout``): robots (x, y, cos, sin, v, omega) x 3, object (x, y, cos,
    sin, vx, vy, omega), 16 boundary points, goal, time fraction.

    ## Rewards
    One shared team reward, the same for every agent, with weights ``RewardWeights``:
    progress (potential-based: weight x decrease of the centroid's distance to the goal; in an
    ``approach`` episode, of the mean gap between the robots' discs and the object), success
    bonus, minus contact (per body, robot or object, touching an obstacle or wall) and minus
    control effort. With ``reward_split="robot"`` each agent gets its own share instead: the
    team's progress and success bonus, minus the contact weight for its own body and for the
    object touching an obstacle or wall, minus the effort weight x its own |action|^2 (for a
    parameter-shared learner that credits each robot with its own penalties; the infos keep
    the team terms). ``infos[a]`` holds each signed term as ``reward_progress``,
    ``reward_success``, ``reward_contact``, ``reward_effort`` and their sum ``reward_total``
    (``REWARD_INFO_KEYS``).

    ## Starting State
    The scenario's robot poses, the object at rest at its vertices. A family (``"random"``,
    ``"push"``, ``"push_turn"``, ``"approach"``: ``envs.transport.families``) draws a new
    scenario on every reset from the env's ``np_random``, with the ``generator`` argument's
    params. ``reset(options={"scenario": spec})`` uses ``spec`` (any ``scenario`` argument) for
    that episode only; the next reset without it returns to the env's scenario. Other option
    keys are not read.

    ## Episode End
    * Termination (all agents, ``infos[a]["is_success"] = True``): the object's centroid is
      within ``goal_tolerance`` of the goal (in an ``approach`` episode: every robot's disc is
      within ``families.APPROACH_TOLERANCE``, 0.05 m, of the object).
    * Truncation (all agents): ``max_cycles`` steps (by default the family's:
      ``families.DEFAULT_MAX_CYCLES``, push 600, push_turn 800, approach 1500; 4000 = 400 s for
      ``random``, ``random_wide`` and fixed scenarios, ``DEFAULT_MAX_CYCLES``).

    ## Infos
    Every entry is a flat number or bool (no nested dicts or strings, so TorchRL's
    ``PettingZooWrapper`` and other array-based wrappers can stack them):
    ``infos[a]`` holds ``is_success`` (bool), ``collisions`` (int: new contacts with obstacles
    or walls since reset, per shape pair), ``contacts`` (int: bodies, robots and the object,
    touching obstacles or walls now, 0-4: what the contact penalty counts) and the reward's
    signed terms ``reward_progress``, ``reward_success``, ``reward_contact``, ``reward_effort``
    and ``reward_total`` (floats, ``REWARD_INFO_KEYS``).
    ``reset()`` gives the same keys, with the terms zero.

    ## Privileged access
    ``env.unwrapped.snapshot()`` returns a read-only ``Snapshot`` of world-frame robot poses and
    velocities, the object's pose, velocity and vertices, obstacles, arena, goal, robot
    parameters and time: the one interface scripted policies (the expert) use. Its
    ``object_mass``, ``object_friction`` and ``robot_params`` are always the NOMINAL values (the
    scenario's and the ``robot`` argument's: what a real system knows); the episode's true
    values are in ``snapshot().randomization`` (a dict of floats, see ``randomization`` below).
    Snapshot and ``state()`` carry no observation noise.

    ## Arguments
    ```python
    from envs import transport_v1
    env = transport_v1.parallel_env(scenario="paper_concave", action_mode="torque", render_mode=None)
    obs, infos = env.reset(seed=0)
    obs, rewards, terminations, truncations, infos = env.step(
        {a: env.action_space(a).sample() for a in env.agents})
    ```
    * ``scenario``: a built-in name (``"paper_convex"``, ``"paper_concave"``, or a family:
      ``"random"``, ``"push"``, ``"push_turn"``, ``"approach"``), a path to a YAML file, a dict
      in the schema of ``envs/transport/scenario.py``, or a ``Scenario``.
    * ``generator``: the family's parameters, used on every reset: a ``RandomScenarioParams``
      (``envs.transport.generator``: arena, object kinds and sizes, obstacle count, clearance
      margin, corridor shape, ...) for ``random`` and ``approach``, a
      ``families.PushScenarioParams`` (the object's distribution, goal distance and turn) for
      ``push`` and ``push_turn``. ``None`` (default) means the family's
      ``families.DEFAULT_PARAMS`` entry; the env keeps it as ``generator_params``. Another
      type raises ``TypeError``; given with a fixed scenario it raises ``ValueError`` (a fixed
      scenario draws nothing).
      Example:
      ``transport_v1.parallel_env(scenario="random", generator=RandomScenarioParams(max_obstacles=0))``.
    * ``action_mode``: ``"torque"`` (default) or ``"velocity"``.
    * ``render_mode``: ``None``, ``"human"`` or ``"rgb_array"`` (pygame-ce, imported lazily;
      frames 722 px on the arena's longer side, in ``envs.transport.palette``'s colours, with
      the time, the ``render_text`` lines and a legend overlaid).
    * ``max_cycles``: truncation step count; ``None`` (default): the family's (see Episode End).
    * ``robot``, ``physics``, ``observation``, ``reward``: parameter dataclasses.
    * ``reward_split``: ``"team"`` (default: every agent gets the team reward) or ``"robot"``
      (each agent its own share, see Rewards).
    * ``randomization``: domain randomization (``envs.transport.randomization``,
      docs/method.md#domain-randomization). ``None`` (default): off, the nominal physics, bit
      for bit as without the argument. ``"default"`` (``DEFAULT_RANDOMIZATION``) or a
      ``Randomization``: every reset draws the episode's object mass and ground friction
      (scales of the scenario's), contact friction, robot mass and inertia (scales of
      ``robot``'s), motor strength (delivered / commanded torque) and the stds of actuation
      noise (Gaussian on the normalised action, then clipped to [-1, 1]; the effort reward
      counts the policy's action, not the noisy one) and observation noise (Gaussian on every
      observation entry but the role one-hot and the time fraction, then clipped to the Box).
      The drawn values are ``snapshot().randomization``, never in ``infos``. Another string
      raises ``ValueError`` naming the accepted ones, another type ``TypeError``.
    Unknown keyword arguments raise ``TypeError``.

    ## Seeding
    The scenarios come from ``self.np_random``, seeded by ``reset(seed=...)``. The same seed
    and actions give bitwise-identical observations and rewards. Pickling (EzPickle) stores the
    constructor arguments: an unpickled env is a fresh env, identical after the same reset.
    Domain randomization draws from a separate generator, so it never shifts the scenario
    stream (``scenario="random"`` gives the same scenarios for a seed with it on or off):
    ``reset(seed=s)`` makes it ``np.random.default_rng([s, RANDOMIZATION_STREAM])``
    (``envs.transport.randomization.randomization_generator``); a reset without a seed
    continues it; an env never seeded derives it once, at its first reset, from a copy of
    ``np_random`` (which therefore gives the numbers it would give without randomization).
    Each reset draws the episode's eight values from it, then one 63-bit integer that seeds the
    episode's noise generator (the per-step actuation and observation noise): so the values of
    later unseeded episodes do not depend on how long earlier ones ran.

    ## Batched form
    ``transport_v1.vector_env(n, **kwargs)`` (``envs.transport.vector.TransportVectorEnv``)
    steps ``n`` of these worlds in one process. This env is its batch of one: both run the same
    step code (``envs.transport.batch.StepBatch``, the substep kernel of
    ``envs.transport.kernel``), so world k of a vector env equals this env reset with seed + k,
    bit for bit.

    ## Version History
    * v0: initial release.
    * v0 (infos flattened): ``infos[a]["reward_terms"]`` (a nested dict) became the flat
      ``reward_progress`` ... ``reward_total`` entries; rewards, observations and dynamics are
      unchanged, so the version number was kept.
    * v1 (physics fidelity): static friction that holds (wheel forces solved with the
      contacts), traction as a solver constraint, a DC-motor curve (top speed 0.70 m/s), one
      limit surface for the object's sliding and turning friction, every contact pair at the
      documented 0.5, a velocity servo without overshoot; scenarios outside the documented
      ranges, non-numeric actions and a goal reached at the start are errors; the AEC form
      raises on the turn a bad action is given; and the optional ``randomization`` argument
      (``Snapshot.randomization``). Dynamics changed, so results are not comparable with v0's,
      and ``envs.transport_v0`` now raises ImportError naming v1.
    * v1 (batched simulation): the step runs through the compiled substep kernel and the
      batched step code, and ``vector_env`` exists. Trajectories, observations and episode ends
      are unchanged bit for bit; the progress reward's goal distance now comes from NumPy's
      hypot instead of Python's, which can differ in the last bit (1e-16 m), so the version
      number was kept.
    * v1 (task tiers): the scenario families ``push``, ``push_turn`` and ``approach`` with
      their own default ``max_cycles`` (``max_cycles`` now defaults to None, the family's);
      ``reset(options={"scenario": ...})``; the contact penalty and ``infos["contacts"]`` count
      bodies touching obstacles or walls instead of shape pairs, and the effort weight fell
      from 0.01 to 0.001. Dynamics, observations and episode ends are unchanged bit for bit
      (the expert's episodes are identical), so the version number was kept; the rewards
      changed, so returns and learned policies from before are not comparable.
    """

    metadata = {
        "name": "transport_v1",
        "render_modes": ["human", "rgb_array"],
        "is_parallelizable": True,
        "render_fps": 10,
    }

    def __init__(
        self,
        scenario: str | os.PathLike | dict | Scenario = "paper_concave",
        action_mode: str = "torque",
        render_mode: str | None = None,
        max_cycles: int | None = None,
        robot: RobotParams = PAPER_ROBOT,
        physics: PhysicsParams = PhysicsParams(),
        observation: ObservationParams = ObservationParams(),
        reward: RewardWeights = RewardWeights(),
        generator: RandomScenarioParams | families.PushScenarioParams | None = None,
        randomization: str | Randomization | None = None,
        reward_split: str = "team",
        _batch: tuple | None = None,
    ):
        EzPickle.__init__(self, scenario=scenario, action_mode=action_mode, render_mode=render_mode,
                          max_cycles=max_cycles, robot=robot, physics=physics, observation=observation,
                          reward=reward, generator=generator, randomization=randomization, reward_split=reward_split)
        if reward_split not in REWARD_SPLITS:
            raise ValueError(f"reward_split must be one of {REWARD_SPLITS}, got {reward_split!r}")
        self.reward_split = reward_split
        if action_mode not in ACTION_MODES:
            raise ValueError(f"action_mode must be one of {ACTION_MODES}, got {action_mode!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or one of {self.metadata['render_modes']}, got {render_mode!r}")
        self.family = scenario if isinstance(scenario, str) and scenario in families.DEFAULT_PARAMS else None
        """The scenario family drawn on every reset (``envs.transport.families``), or None for a
        fixed scenario."""
        if max_cycles is None:
            max_cycles = families.DEFAULT_MAX_CYCLES.get(self.family, DEFAULT_MAX_CYCLES)
        if isinstance(max_cycles, bool) or not (isinstance(max_cycles, (int, np.integer)) and max_cycles >= 1):
            raise ValueError(f"max_cycles must be a positive integer, got {max_cycles!r}")
        for name, value, cls in (("robot", robot, RobotParams), ("physics", physics, PhysicsParams),
                                 ("observation", observation, ObservationParams), ("reward", reward, RewardWeights)):
            if not isinstance(value, cls):
                raise TypeError(f"{name} must be a {cls.__name__}, got {type(value).__name__}")
        self.action_mode = action_mode
        self.render_mode = render_mode
        self.max_cycles = int(max_cycles)
        self.robot = robot
        self.physics = physics
        self.obs_params = observation
        self.reward_weights = reward
        self.scenario_spec = scenario
        self.random_scenarios = self.family is not None
        """Whether every reset draws a new scenario (a family)."""
        if generator is not None and not self.random_scenarios:
            label = repr(scenario) if isinstance(scenario, (str, os.PathLike)) else f"a {type(scenario).__name__}"
            raise ValueError(f"generator params apply only to a scenario family {families.FAMILY_NAMES}; "
                             f"scenario {label} is fixed and draws nothing: drop generator= or pass a family")
        if generator is not None and not isinstance(generator, families.PARAMS_TYPES[self.family]):
            raise TypeError(f"generator for scenario {self.family!r} must be a "
                            f"{families.PARAMS_TYPES[self.family].__name__} or None, got {type(generator).__name__}")
        self.generator_params = families.DEFAULT_PARAMS.get(self.family) if generator is None else generator
        """The family's params (``families.DEFAULT_PARAMS[family]`` unless given; None for a
        fixed scenario)."""
        self.randomization = resolve_randomization(randomization)
        """The domain randomization ranges (a ``Randomization``, the preset's for a name), or
        None when off."""
        self._randomization_rng: np.random.Generator | None = None
        self._noise_rng: np.random.Generator | None = None
        # A fixed scenario is loaded (and validated) once, here.
        self._fixed_scenario = None if self.random_scenarios else load_scenario(scenario, robot_radius=robot.radius)
        self._fixed_support: float | None = None
        """The fixed scenario's object support radius [m], once the first reset computed it."""
        self.possible_agents = list(AGENTS)
        self.agents: list[str] = []
        self.observation_layout = agent_layout(observation)
        self.state_layout = state_layout(observation)
        self._obs_space = spaces.Box(self.observation_layout.low, self.observation_layout.high, dtype=np.float32)
        self.state_space = spaces.Box(self.state_layout.low, self.state_layout.high, dtype=np.float32)
        self._action_spaces = {a: spaces.Box(-1.0, 1.0, (2,), dtype=np.float32) for a in AGENTS}
        self._observation_spaces = {a: self._obs_space for a in AGENTS}
        if action_mode == "torque":
            self._action_scale = np.array([robot.tau_max, robot.tau_max])
        else:
            self._action_scale = np.array([robot.v_max, robot.omega_max])
        # The step's arrays: a batch of one of its own, or row k of a vector env's batch.
        self._batch, self._row = (StepBatch(1), 0) if _batch is None else _batch
        self._batch.attach(self._row, self)
        self._rows = np.array([self._row])
        self.world: World | None = None
        self.scenario: Scenario | None = None
        self._renderer = None
        self.render_text: dict[str, str] = {}
        """Lines the render overlays under the time, ``{label: text}`` (e.g. ``{"phase":
        "transport"}``): set by the caller, since the env knows no policy
        (``controllers.rollout.RenderText`` sets a policy's phase)."""
        self.episode_family: str | None = None
        self._np_random = None
        self._needs_reset = True

    # ------------------------------------------------------------------ spaces
    def observation_space(self, agent: str) -> spaces.Box:
        """The agent's observation space (the same object on every call)."""
        return self._observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Box:
        """The agent's action space (the same object on every call, so seeding it sticks)."""
        return self._action_spaces[agent]

    @property
    def np_random(self) -> np.random.Generator:
        """The env's generator, seeded by ``reset(seed=...)``."""
        if self._np_random is None:
            self._np_random, _ = seeding.np_random()
        return self._np_random

    # ------------------------------------------------------------------ reset / step
    def reset(self, seed: int | None = None, options: dict | None = None):
        """Start an episode: seed the generators (``seed``), then build the scenario: the env's
        (a family draws a new one), or ``options["scenario"]`` for this episode only (see
        ``_scenario_option``). Bad options raise before anything changes."""
        request = self._scenario_option(options)
        if seed is not None:
            self._np_random, _ = seeding.np_random(seed)
            if self.randomization is not None:
                self._randomization_rng = randomization_generator(seed)
        if self.randomization is not None and self._randomization_rng is None:  # never seeded
            self._randomization_rng = derived_generator(self.np_random)
        R = self.robot.radius
        if isinstance(request, Scenario):  # options={"scenario": a fixed spec}
            scenario, family = request, None
        elif isinstance(request, str):  # options={"scenario": a family}: its default params
            scenario, family = families.draw_scenario(request, self.np_random, robot_radius=R), request
        elif self.random_scenarios:
            scenario, family = families.draw_scenario(self.family, self.np_random, robot_radius=R,
                                                      params=self.generator_params), self.family
        else:
            scenario, family = self._fixed_scenario, None
        self.scenario = scenario
        self.episode_family = family
        """The family this episode was drawn from (``envs.transport.families``), None for a fixed scenario."""
        truth = nominal_physics(scenario, self.robot)
        # A fixed scenario's object is the same on every reset (randomization scales its mass
        # and friction, not its shape): its support radius is computed once.
        cached = request is None and not self.random_scenarios
        known = {"object_support_radius": self._fixed_support} if cached else {}
        slot = (self._batch.physics, self._row)
        if self.randomization is None:
            self.world = World(scenario, self.robot, self.physics, batch=slot, **known)
        else:
            truth = draw_physics(self.randomization, self._randomization_rng, truth)
            self._noise_rng = np.random.default_rng(int(self._randomization_rng.integers(2**63)))
            self.world = World(truth.scenario(scenario), truth.robot(self.robot), self.physics,
                               motor_scale=truth.motor_scale, firmware=self.robot, batch=slot, **known)
        if cached:
            self._fixed_support = self.world.object_support_radius
        self._truth = truth
        self._truth_dict = truth.as_dict()
        self._sensor = RangeSensor(scenario)
        self.agents = list(self.possible_agents)
        self._needs_reset = False
        self._batch.begin(self._row, self)
        self._trail: list[np.ndarray] = []
        if self._renderer is not None:
            self._renderer.reset(self)
        observations = self._split(self._batch.observations(self._rows)[0])
        zero = dict.fromkeys(REWARD_INFO_KEYS, 0.0)
        infos = {a: {"is_success": False, **zero, "contacts": self._batch.body_contacts(self._row),
                     "collisions": 0} for a in self.agents}
        return observations, infos

    RESET_OPTIONS = ("scenario",)
    """The keys ``reset(options=...)`` takes."""

    def _scenario_option(self, options) -> Scenario | str | None:
        """What ``reset(options={"scenario": spec})`` asks for, this episode only: a family
        name (returned as is: ``reset`` draws from that family, with its default params, from
        the env's ``np_random``), or any other spec (a fixed built-in name, a YAML path, a
        dict, a ``Scenario``) loaded and validated as the ``scenario`` argument is. None
        without the option. Non-mapping options and invalid scenarios raise; other keys are
        not read (Gymnasium's convention: PettingZoo's API test passes options of its own)."""
        if options is None:
            return None
        if not isinstance(options, Mapping):
            raise TypeError(f"reset options must be a dict, got {type(options).__name__}")
        spec = options.get("scenario")
        if spec is None:
            return None
        if isinstance(spec, str) and spec in families.DEFAULT_PARAMS:
            return spec
        return load_scenario(spec, robot_radius=self.robot.radius)

    def step(self, actions: Mapping):
        """Apply one joint action (one physics advance of ``control_dt`` for all robots).

        Raises (before anything changes, so the env is exactly as it was):
            RuntimeError: before ``reset()``, or after the episode has ended.
            KeyError: an unknown agent, or a live agent missing from ``actions``.
            ValueError: an action with a wrong shape, NaN/inf entries, or entries that are not
                real numbers (``validate_action``; the message names the agent).
        """
        if self._needs_reset or self.world is None:
            raise RuntimeError("step() called before reset(): call env.reset() first")
        if not self.agents:
            raise RuntimeError("step() called after the episode ended (all agents are done): call env.reset()")
        if self._batch.n != 1:
            raise RuntimeError("this env is a world of a vector env: step the vector env (TransportVectorEnv.step)")
        command = self._validate_actions(actions)
        obs, total, success, truncated, info = self._batch.step(command[None])
        success, truncated = bool(success[0]), bool(truncated[0])
        terms = {key: float(info[key][0]) for key in REWARD_INFO_KEYS}
        contacts, collisions = int(info["contacts"][0]), int(info["collisions"][0])
        observations = self._split(obs[0])
        agents = self.agents
        if self.reward_split == "robot":
            rewards = {a: float(self._batch.robot_rewards[0, i]) for i, a in enumerate(self.possible_agents)}
        else:
            rewards = {a: terms["reward_total"] for a in agents}
        terminations = {a: success for a in agents}
        truncations = {a: truncated for a in agents}
        infos = {a: {"is_success": success, **terms, "contacts": contacts, "collisions": collisions} for a in agents}
        if self.render_mode is not None:
            self._trail.append(np.vstack([self._poses[:, :2], self._object_pose[:2]]))
        if success or truncated:
            self.agents = []
        if self.render_mode == "human":
            self.render()
        return observations, rewards, terminations, truncations, infos

    def _validate_actions(self, actions: Mapping) -> np.ndarray:
        """(3, 2) clipped actions, or an error naming the agent and the problem (each agent's
        action checked by ``validate_action``)."""
        if not isinstance(actions, Mapping):
            raise TypeError(f"actions must be a dict agent -> action, got {type(actions).__name__}")
        if len(actions) == 3:  # fast path: all three agents, well-formed real-number actions
            try:
                command = np.array([actions["robot_0"], actions["robot_1"], actions["robot_2"]])
            except (KeyError, TypeError, ValueError):
                command = None
            if (command is not None and command.dtype.kind in REAL_ACTION_KINDS
                    and command.shape == (3, 2) and np.isfinite(command).all()):
                command = np.asarray(command, dtype=float)  # clipped to [-1, 1] (two ufuncs: cheaper than np.clip)
                return np.minimum(np.maximum(command, -1.0, out=command), 1.0, out=command)
        for agent in actions:
            if agent not in self.possible_agents:
                raise KeyError(f"unknown agent {agent!r}; agents are {self.agents}")
        command = np.empty((3, 2))
        for i, agent in enumerate(self.possible_agents):
            if agent not in actions:
                raise KeyError(f"no action for live agent {agent!r}: every live agent must act each step")
            command[i] = self.validate_action(agent, actions[agent])
        return np.clip(command, -1.0, 1.0)

    @staticmethod
    def validate_action(agent: str, action) -> np.ndarray:
        """``agent``'s action as a (2,) float array (not yet clipped), or ValueError naming the
        agent: the action must be 2 finite real numbers, an int or float array (or a list of
        them). Strings and bytes (even "0.5") and complex numbers are rejected:
        ``np.array(["0.5", "1"], dtype=float)`` would parse the text, and a complex action
        would lose its imaginary part. Booleans are accepted as 0 and 1, NumPy's reading: in
        ``step``'s one array of all three actions a bool is already a number, and telling it
        apart would cost a per-agent check on every step; rejecting bools only here would make
        the parallel and AEC forms disagree. ``step`` and the AEC form
        (``envs.transport.aec``) check each action with this one function."""
        try:
            a = np.asarray(action)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{agent}: action is not a numeric array ({exc})") from None
        if a.dtype.kind not in REAL_ACTION_KINDS:
            raise ValueError(f"{agent}: action is not a numeric array of real numbers: {action!r} has "
                             f"dtype {a.dtype} (int, float or bool expected; str, bytes and complex "
                             "are rejected)")
        if a.shape != (2,):
            raise ValueError(f"{agent}: action has shape {a.shape}, expected (2,)")
        a = np.asarray(a, dtype=float)
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{agent}: action {a.tolist()} has NaN or inf entries")
        return a

    # ------------------------------------------------------------------ observation
    @staticmethod
    def _split(obs: np.ndarray) -> dict:
        return {"robot_0": obs[0], "robot_1": obs[1], "robot_2": obs[2]}

    # The episode's state lives in the step batch's row (``envs.transport.batch``).
    @property
    def _steps(self) -> int:
        return int(self._batch.steps[self._row])

    @property
    def _poses(self) -> np.ndarray:
        return self._batch.poses[self._row]

    @property
    def _cos_sin(self) -> tuple[np.ndarray, np.ndarray]:
        return self._batch.cos[self._row], self._batch.sin[self._row]

    @property
    def _v(self) -> np.ndarray:
        return self._batch.v[self._row]

    @property
    def _lateral(self) -> np.ndarray:
        return self._batch.lateral[self._row]

    @property
    def _w(self) -> np.ndarray:
        return self._batch.w[self._row]

    @property
    def _object_pose(self) -> np.ndarray:
        return self._batch.obj_pose[self._row]

    @property
    def _object_vel(self) -> np.ndarray:
        return self._batch.obj_vel[self._row]

    @property
    def _goal(self) -> np.ndarray:
        return self._batch.goal[self._row]

    def state(self) -> np.ndarray:
        """Global world-frame state (see ``state_layout``), float32, inside ``state_space``."""
        if self.world is None:
            raise RuntimeError("state() called before reset()")
        return self._batch.states(self._rows)[0]

    # ------------------------------------------------------------------ privileged view
    def snapshot(self) -> Snapshot:
        """A read-only, world-frame view of the current state (see ``Snapshot``)."""
        if self.world is None:
            raise RuntimeError("snapshot() called before reset()")
        poses = self._poses.copy()
        poses[:, 2] = wrap_angle(np.arctan2(self._cos_sin[1], self._cos_sin[0]))
        sc = self.scenario
        return Snapshot(
            time=self._steps * self.physics.control_dt, step=self._steps, control_dt=self.physics.control_dt,
            action_mode=self.action_mode, agents=tuple(self.possible_agents),
            robot_poses=frozen_array(poses),
            robot_velocities=frozen_array(np.stack([self._v, self._w], axis=1)),
            robot_lateral_velocities=frozen_array(self._lateral),
            robot_object_contact=frozen_array(self.world.robot_object_contact, dtype=bool),
            object_pose=frozen_array(self._object_pose), object_velocity=frozen_array(self._object_vel),
            object_vertices=frozen_array(self.world.object_world_vertices()),
            object_mass=sc.object_mass, object_friction=sc.object_friction, obstacles=sc.obstacles,
            arena=sc.arena, goal=frozen_array(self._goal), goal_tolerance=sc.goal_tolerance,
            robot_params=self.robot, collisions=self.world.collision_count,
            randomization=dict(self._truth_dict),
        )

    # ------------------------------------------------------------------ rendering
    def render(self):
        if self.render_mode is None:
            return None
        if self.world is None:
            raise RuntimeError("render() called before reset()")
        if self._renderer is None:
            from .render import Renderer

            self._renderer = Renderer(self.render_mode, self.metadata["render_fps"])
            self._renderer.reset(self)
        return self._renderer.draw(self)

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
