"""Kinematic sliding-mode tracking controller with fuzzy switching gains (Eqs. 26-36).

docs/method.md#kinematic-smc restores the equations. For each robot, with reference pose
q_w = (x_w, y_w, theta_w), reference speeds v_w, omega_w and reference acceleration dv_w/dt:

    robot-frame error (Eq. 26)      [x_E, y_E, theta_E] = Rot(-theta_c) (q_w - q_c), theta_E wrapped
    error dynamics (Eq. 27)         dx_E = omega y_E - v + v_w cos theta_E
                                    dy_E = -omega x_E + v_w sin theta_E
                                    dtheta_E = omega_w - omega
    switching functions (Eq. 31)    alpha = arctan(k_0 v_w y_E), s1 = x_E, s2 = theta_E + alpha
    reaching law (Eq. 32)           ds_k/dt = -eps_k sw(s_k) - k_k s_k
    control law (Eq. 34)            omega first, then v (which uses the applied omega)

``sw`` is sgn (the paper) or the boundary-layer saturation sat(s/Phi). k_0 = 1 is the paper's
alpha = arctan(v_w y_E); the project adds k_0 [s/m^2] because with v_w ~ 0.05 m/s the paper's
lateral correction has a time constant of 1/(k_0 v_w^2) = 400 s. Pure functions, no state.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from controllers.fuzzy import FuzzyGainParams, fuzzy_gain
from envs.transport.angles import wrap_angle


@dataclasses.dataclass(frozen=True)
class KinematicParams:
    """Gains of the kinematic sliding-mode controller (Eqs. 31-34).

    Defaults are the paper's Section 5 values (k = 1e-4, eps = 1e-3, sgn, fixed gains). The
    speed limits are the robot's (``RobotParams.v_max`` / ``omega_max``), passed to
    ``kinematic_smc`` by the caller, not part of the gains.
    """

    reaching_gain_s1: float = 1e-4
    """k_1: proportional reaching gain on s1 = x_E [1/s]."""
    reaching_gain_s2: float = 1e-4
    """k_2: proportional reaching gain on s2 = theta_E + alpha [1/s]."""
    switching_gain_s1: float = 1e-3
    """eps_1: fixed switching gain on s1 [m/s]; used when ``fuzzy_s1`` is None."""
    switching_gain_s2: float = 1e-3
    """eps_2: fixed switching gain on s2 [rad/s]; used when ``fuzzy_s2`` is None."""
    fuzzy_s1: FuzzyGainParams | None = None
    """Fuzzy map |s1| [m] -> eps_1 [m/s] (Eq. 36); None keeps ``switching_gain_s1``."""
    fuzzy_s2: FuzzyGainParams | None = None
    """Fuzzy map |s2| [rad] -> eps_2 [rad/s] (Eq. 36); None keeps ``switching_gain_s2``."""
    boundary_layer_s1: float = 0.0
    """Phi_1: boundary-layer width on s1 [m]; 0 uses sgn(s1), > 0 uses sat(s1 / Phi_1)."""
    boundary_layer_s2: float = 0.0
    """Phi_2: boundary-layer width on s2 [rad]; 0 uses sgn(s2), > 0 uses sat(s2 / Phi_2)."""
    lateral_gain: float = 1.0
    """k_0 in alpha = arctan(k_0 v_w y_E) [s/m^2]; 1 is the paper's Eq. 31."""
    denominator_floor: float = 0.1
    """Smallest |1 + x_E d(alpha)/d(y_E)| used in Eq. 34's omega, sign kept [-]."""

    def __post_init__(self) -> None:
        positive = ("reaching_gain_s1", "reaching_gain_s2", "lateral_gain", "denominator_floor")
        non_negative = ("switching_gain_s1", "switching_gain_s2", "boundary_layer_s1", "boundary_layer_s2")
        for name in positive + non_negative:
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise ValueError(f"KinematicParams.{name} must be a finite number, got {value!r}")
            if value < 0 or (name in positive and value == 0):
                bound = "> 0" if name in positive else ">= 0"
                raise ValueError(f"KinematicParams.{name} must be {bound}, got {value!r}")
        if self.denominator_floor >= 1.0:
            raise ValueError(f"KinematicParams.denominator_floor must be < 1, got {self.denominator_floor!r}")
        for name in ("fuzzy_s1", "fuzzy_s2"):
            value = getattr(self, name)
            if value is not None and not isinstance(value, FuzzyGainParams):
                raise ValueError(f"KinematicParams.{name} must be FuzzyGainParams or None, got {value!r}")


def _as_poses(pose: np.ndarray, ref_pose: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    pose = np.asarray(pose, dtype=float)
    ref_pose = np.asarray(ref_pose, dtype=float)
    if pose.shape != ref_pose.shape or pose.shape[-1:] != (3,) or pose.ndim > 2:
        raise ValueError(
            f"pose and ref_pose must both have shape (3,) or (N, 3), got {pose.shape} and {ref_pose.shape}"
        )
    return pose, ref_pose


def tracking_error(pose: np.ndarray, ref_pose: np.ndarray) -> np.ndarray:
    """Robot-frame tracking error (Eq. 26).

    pose, ref_pose: (N, 3) or (3,) rows (x [m], y [m], theta [rad]) of the robot and its
    reference. Returns the same shape, columns x_E [m] (ahead), y_E [m] (left) and theta_E
    [rad] wrapped to (-pi, pi].
    """
    return np.stack(_error_components(pose, ref_pose), axis=-1)


def _error_components(pose: np.ndarray, ref_pose: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x_E, y_E, theta_E) of Eq. 26 as separate arrays."""
    pose, ref_pose = _as_poses(pose, ref_pose)
    diff = ref_pose - pose
    cos_t = np.cos(pose[..., 2])
    sin_t = np.sin(pose[..., 2])
    return (
        cos_t * diff[..., 0] + sin_t * diff[..., 1],
        cos_t * diff[..., 1] - sin_t * diff[..., 0],
        wrap_angle(diff[..., 2]),
    )


def switching_term(s: np.ndarray, gain: float | np.ndarray, boundary_layer: float) -> np.ndarray:
    """gain * sgn(s) when ``boundary_layer`` is 0, else gain * sat(s / boundary_layer) (Eqs. 32, 41)."""
    if boundary_layer > 0.0:
        return gain * np.clip(s / boundary_layer, -1.0, 1.0)
    return gain * np.sign(s)


def kinematic_smc(
    pose: np.ndarray,
    ref_pose: np.ndarray,
    v_ref: np.ndarray,
    omega_ref: np.ndarray,
    vdot_ref: np.ndarray,
    params: KinematicParams,
    *,
    v_max: float,
    omega_max: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Velocity command (v [m/s], omega [rad/s]) of the kinematic sliding-mode law (Eq. 34).

    pose, ref_pose: (N, 3) or (3,) poses (x [m], y [m], theta [rad]); v_ref [m/s],
    omega_ref [rad/s], vdot_ref [m/s^2]: the reference speeds and acceleration, (N,) or scalar.
    v_max [m/s], omega_max [rad/s]: the robot's speed limits (``RobotParams.v_max`` /
    ``omega_max``), > 0. omega is computed first, with the denominator 1 + x_E d(alpha)/d(y_E)
    held at least ``denominator_floor`` in magnitude with its sign kept, and saturated at
    ``omega_max``; v uses that saturated omega and is saturated at ``v_max``. Outputs have
    shape (N,) (or are 0-d arrays for a single (3,) pose).
    """
    for name, limit in (("v_max", v_max), ("omega_max", omega_max)):
        if not (isinstance(limit, (int, float)) and math.isfinite(limit) and limit > 0):
            raise ValueError(f"kinematic_smc: {name} must be a finite number > 0, got {limit!r}")
    x_e, y_e, theta_e = _error_components(pose, ref_pose)
    kv = params.lateral_gain * np.asarray(v_ref, dtype=float)
    arg = kv * y_e
    inv = 1.0 / (1.0 + arg * arg)
    dalpha_dv = params.lateral_gain * y_e * inv
    dalpha_dy = kv * inv
    s1 = x_e
    s2 = theta_e + np.arctan(arg)

    eps1 = params.switching_gain_s1 if params.fuzzy_s1 is None else fuzzy_gain(np.abs(s1), params.fuzzy_s1)
    eps2 = params.switching_gain_s2 if params.fuzzy_s2 is None else fuzzy_gain(np.abs(s2), params.fuzzy_s2)

    denom = 1.0 + dalpha_dy * x_e
    floor = params.denominator_floor
    denom = np.where(np.abs(denom) >= floor, denom, np.where(denom < 0.0, -floor, floor))
    omega = (
        omega_ref
        + dalpha_dv * vdot_ref
        + dalpha_dy * v_ref * np.sin(theta_e)
        + switching_term(s2, eps2, params.boundary_layer_s2)
        + params.reaching_gain_s2 * s2
    ) / denom
    omega = np.clip(omega, -omega_max, omega_max)
    v = (
        v_ref * np.cos(theta_e)
        + omega * y_e
        + switching_term(s1, eps1, params.boundary_layer_s1)
        + params.reaching_gain_s1 * s1
    )
    v = np.clip(v, -v_max, v_max)
    return v, omega


def switching_functions(pose: np.ndarray, ref_pose: np.ndarray, v_ref: np.ndarray, params: KinematicParams) -> np.ndarray:
    """(s1 [m], s2 [rad]) of Eq. 31 per robot, shape (N, 2) or (2,)."""
    x_e, y_e, theta_e = _error_components(pose, ref_pose)
    alpha = np.arctan(params.lateral_gain * np.asarray(v_ref, dtype=float) * y_e)
    return np.stack((x_e, theta_e + alpha), axis=-1)
