"""Named controller presets: the paper's gains and a tuned set (see docs/controllers.md).

``PAPER`` keeps the paper's Section 5 gains (k = 1e-4, eps = 1e-3, gamma = 0.01, sgn, fixed
eps, alpha = arctan(v_w y_E)) and adds the values the paper leaves out (eta, c_hat bounds).
These gains barely correct an initial error: tracking rests on the feed-forward terms.

``TUNED`` converges from a start off the reference (7-9 cm, 0.2-0.4 rad) to under 1 mm in
about 20 s at the paper's limits (docs/controllers.md has the figures):

* kinematic: reaching gains k_1 = 0.8, k_2 = 1.0 1/s (the cascade with the 0.1 s torque hold
  takes a few 1/s), fuzzy switching gains that are small near the surface (output centres
  0, 0.05, 0.2, 0.5, 1 of 0.01 m/s and 0.05 rad/s) inside boundary layers of 5 mm and 0.02 rad
  against chattering, and k_0 = 100 s/m^2 in alpha = arctan(k_0 v_w y_E), so that the lateral
  error decays with a time constant 1/(k_0 v_w^2) = 4 s at v_w = 0.05 m/s instead of 400 s;
* torque: eta = 3 1/s and a switching gain c_hat (from 0.1, kept in [0, 3] m/s^2 | rad/s^2;
  gamma = 2, leakage 0.02 1/s) inside boundary layers of 0.3 m/s and 0.3 rad/s, so the linear gain
  c_hat / Phi <= 10 1/s: the held-torque loop's poles (about 0 and 0.7 at the largest gain on
  the nominal robot) stay inside the unit circle from -30% to +30% mass and inertia, and c_hat
  up to 3 m/s^2 covers a disturbance of up to 22.6 N on the paper's 7.52 kg robot, more than
  the 21 N both wheels can push with. (A first tuning stopped at 1 m/s^2, 7.5 N: in the
  pymunk env a follower pushing an object at an angle to its edge needs more, fell behind its
  reference, and the expert solved 38 of the first 60 random scenarios in torque mode against
  56 of 60 with this bound, measured with ``python -m experiments.evaluate --policy expert
  --scenario random --episodes 60``.)
"""

from __future__ import annotations

import dataclasses
from types import MappingProxyType

from controllers.dynamic import DynamicParams
from controllers.fuzzy import FuzzyGainParams
from controllers.kinematic import KinematicParams


@dataclasses.dataclass(frozen=True)
class ControllerPreset:
    """A named pair of kinematic (Eq. 34) and torque (Eq. 41) controller parameters."""

    name: str
    """Preset name, the key of ``PRESETS``."""
    kinematic: KinematicParams
    """Kinematic sliding-mode gains and limits."""
    dynamic: DynamicParams
    """Adaptive integral sliding-mode gains and guards."""

    def __post_init__(self) -> None:
        if not (isinstance(self.name, str) and self.name):
            raise ValueError(f"ControllerPreset.name must be a non-empty string, got {self.name!r}")
        if not isinstance(self.kinematic, KinematicParams):
            raise ValueError("ControllerPreset.kinematic must be KinematicParams")
        if not isinstance(self.dynamic, DynamicParams):
            raise ValueError("ControllerPreset.dynamic must be DynamicParams")


PAPER = ControllerPreset(
    name="paper",
    kinematic=KinematicParams(),
    dynamic=DynamicParams(eta=2.0, gamma=0.01, c_hat_initial=0.0, c_hat_max=0.05),
)
"""The paper's gains (Section 5); eta = 2 1/s and c_hat in [0, 0.05] are the project's choice."""

TUNED = ControllerPreset(
    name="tuned",
    kinematic=KinematicParams(
        reaching_gain_s1=0.8,
        reaching_gain_s2=1.0,
        fuzzy_s1=FuzzyGainParams(input_scale=1.0 / 0.05, output_scale=0.01, output_centres=(0.0, 0.05, 0.2, 0.5, 1.0)),
        fuzzy_s2=FuzzyGainParams(input_scale=1.0 / 0.3, output_scale=0.05, output_centres=(0.0, 0.05, 0.2, 0.5, 1.0)),
        boundary_layer_s1=0.005,
        boundary_layer_s2=0.02,
        lateral_gain=100.0,
        denominator_floor=0.1,
    ),
    dynamic=DynamicParams(
        eta=3.0,
        gamma=2.0,
        c_hat_initial=0.1,
        c_hat_max=3.0,
        leakage=0.02,
        boundary_layer_v=0.3,
        boundary_layer_omega=0.3,
        vdot_filter_time=0.2,
    ),
)
"""Gains that converge from an offset start; the reasons are in the module docstring."""

PRESETS = MappingProxyType({PAPER.name: PAPER, TUNED.name: TUNED})
"""All named presets, read-only."""


def get_preset(name: str) -> ControllerPreset:
    """The preset called ``name`` ("paper" or "tuned"); ValueError for any other name."""
    try:
        return PRESETS[name]
    except (KeyError, TypeError):
        raise ValueError(f"unknown controller preset {name!r}; choose one of {sorted(PRESETS)}") from None
