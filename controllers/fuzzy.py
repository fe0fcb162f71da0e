"""Fuzzy tuning of the sliding-mode switching gains (paper Eq. 36, docs/method.md#kinematic-smc).

One single-input single-output fuzzy system per switching function s_k:

    input   s_hat = clip(h_I |s_k|, 0, 1), five triangular sets VS, S, M, B, VB centred at
            0, 0.25, 0.5, 0.75, 1 (half-width 0.25, so neighbouring sets cross at 0.5)
    rules   IF s_hat is VS THEN eps is VS, ..., IF s_hat is VB THEN eps is VB
    output  eps_k = h_O * sum_l c_l mu_l(s_hat) / sum_l mu_l(s_hat)            (Eq. 36)

With output centres equal to the input centres the map is exactly eps_k = h_O s_hat, a
saturated linear gain; the fuzzy layer only shapes the gain through unevenly placed output
centres (small near the surface against chattering, large far away for fast reaching).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

N_SETS = 5
"""Number of triangular fuzzy sets on the scaled input (VS, S, M, B, VB) [-]."""

_INPUT_CENTRES = np.linspace(0.0, 1.0, N_SETS)
_INPUT_CENTRES.flags.writeable = False
_HALF_WIDTH = 1.0 / (N_SETS - 1)

LINEAR_CENTRES = tuple(float(c) for c in _INPUT_CENTRES)
"""Output centres equal to the input centres: the fuzzy map degenerates to h_O * s_hat."""


@dataclasses.dataclass(frozen=True)
class FuzzyGainParams:
    """Scaling and output set centres of one fuzzy gain map (Eq. 36)."""

    input_scale: float
    """h_I: input scaling [1/unit of s]; |s| >= 1/h_I saturates the input at VB."""
    output_scale: float
    """h_O: output scaling [unit of ds/dt]; the largest gain the map returns."""
    output_centres: tuple[float, ...] = LINEAR_CENTRES
    """c_VS..c_VB: output set centres on [0, 1] [-], non-decreasing (keeps the map monotone)."""

    def __post_init__(self) -> None:
        if not (math.isfinite(self.input_scale) and self.input_scale > 0):
            raise ValueError(f"FuzzyGainParams.input_scale must be finite and > 0, got {self.input_scale!r}")
        if not (math.isfinite(self.output_scale) and self.output_scale >= 0):
            raise ValueError(f"FuzzyGainParams.output_scale must be finite and >= 0, got {self.output_scale!r}")
        centres = tuple(float(c) for c in self.output_centres)
        if len(centres) != N_SETS:
            raise ValueError(f"FuzzyGainParams.output_centres needs {N_SETS} values, got {len(centres)}")
        if not all(math.isfinite(c) and 0.0 <= c <= 1.0 for c in centres):
            raise ValueError(f"FuzzyGainParams.output_centres must lie in [0, 1], got {centres}")
        if any(b < a for a, b in zip(centres, centres[1:])):
            raise ValueError(f"FuzzyGainParams.output_centres must be non-decreasing, got {centres}")
        object.__setattr__(self, "output_centres", centres)


def memberships(scaled: np.ndarray) -> np.ndarray:
    """Triangular membership degrees mu_l of scaled inputs in [0, 1] (Eq. 36, Fig. 4).

    Returns an array of shape ``scaled.shape + (5,)``, columns VS, S, M, B, VB.
    """
    scaled = np.asarray(scaled, dtype=float)
    return np.maximum(0.0, 1.0 - np.abs(scaled[..., None] - _INPUT_CENTRES) / _HALF_WIDTH)


def fuzzy_gain(abs_s: np.ndarray, params: FuzzyGainParams) -> np.ndarray:
    """Switching gain eps_k from |s_k| by weighted-average defuzzification (Eq. 36).

    abs_s: |s_k| per robot, any shape, >= 0 [unit of s] (inf gives the VB gain). Returns eps_k of the same shape, in
    [h_O * c_VS, h_O * c_VB] [unit of ds/dt]. Vectorised; no Python loop over robots.
    """
    abs_s = np.asarray(abs_s, dtype=float)
    if abs_s.size and not abs_s.min() >= 0.0:  # also catches NaN
        raise ValueError(f"fuzzy_gain needs |s| >= 0 (not NaN), got min {abs_s.min()!r}")
    mu = memberships(np.minimum(params.input_scale * abs_s, 1.0))
    return params.output_scale * (mu @ np.asarray(params.output_centres)) / mu.sum(axis=-1)
