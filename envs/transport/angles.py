"""The project's one angle convention: headings and angle differences in (-pi, pi] radians.

Every layer (the env's observations and snapshot, the controllers, the planner, the baselines)
wraps angles with :func:`wrap_angle` from this module, so a heading of exactly +-pi has one
representation everywhere (+pi). Pure numpy; no simulator import, so ``controllers`` may use it.
"""

from __future__ import annotations

import math

import numpy as np

_TWO_PI = 2.0 * math.pi


def wrap_angle(angle):
    """``angle`` [rad] wrapped to (-pi, pi]; a float for a scalar, an array for an array.

    Values already in (-pi, pi] are returned unchanged, bit for bit (so wrapping is idempotent
    and ``wrap_angle(np.arctan2(s, c))`` only maps arctan2's -pi to +pi). Others move by a whole
    number of turns: ``wrap_angle(-pi) == pi``, ``wrap_angle(3 pi) == pi``, ``wrap_angle(-3 pi) == pi``.
    NaN stays NaN. An array argument is never modified; the result is a new array.

    Cost (this project's VM): under 1 us for a scalar, about 4 us for a (3,) array inside the range (the control loop
    calls it every step), the general path only when some value lies outside.
    """
    if isinstance(angle, (float, int)) or np.ndim(angle) == 0:
        x = float(angle)
        if -math.pi < x <= math.pi:
            return x
        y = math.pi - (math.pi - x) % _TWO_PI  # Python's float % is numpy's np.mod, bit for bit
        return y + _TWO_PI if y <= -math.pi else y  # % may round up to 2 pi
    a = np.array(angle, dtype=float)
    if a.size and a.min() > -math.pi and a.max() <= math.pi:  # NaN fails both tests
        return a
    inside = (a > -math.pi) & (a <= math.pi)
    out = np.where(inside, a, math.pi - np.mod(math.pi - a, _TWO_PI))
    return np.where(out <= -math.pi, out + _TWO_PI, out)  # np.mod may round up to 2 pi


def angle_between(a, b) -> float:
    """Unsigned angle between two non-zero 2-vectors [rad], in [0, pi]."""
    return math.acos(max(-1.0, min(1.0, float(a @ b) / float(math.hypot(*a) * math.hypot(*b)))))


__all__ = ["angle_between", "wrap_angle"]
