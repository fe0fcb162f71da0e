"""Time scaling shared by the approach and transport references: the trapezoidal profile."""

from __future__ import annotations

import math

import numpy as np


def trapezoid(distance: float, peak: float, accel: float, t: float = 0.0) -> tuple[float, float, float, float]:
    """Rest-to-rest trapezoidal (or triangular) profile over ``distance`` >= 0.

    Rate at most ``peak``, acceleration magnitude ``accel`` (same units per second). Returns
    ``(position, rate, acceleration, duration)`` at time ``t`` (clamped to ``[0, duration]``).
    """
    if distance <= 0:
        return 0.0, 0.0, 0.0, 0.0
    if peak <= 0 or accel <= 0:
        raise ValueError(f"peak rate and acceleration must be > 0, got {peak!r}, {accel!r}")
    top = min(peak, math.sqrt(distance * accel))
    ramp = top / accel
    cruise = distance / top - ramp
    duration = 2.0 * ramp + cruise
    t = min(max(t, 0.0), duration)
    if t < ramp:
        return 0.5 * accel * t * t, accel * t, accel, duration
    if t <= ramp + cruise:
        return 0.5 * accel * ramp * ramp + top * (t - ramp), top, 0.0, duration
    left = duration - t
    return distance - 0.5 * accel * left * left, accel * left, -accel, duration


def trapezoid_positions(distance: float, peak: float, accel: float, t: np.ndarray) -> np.ndarray:
    """``trapezoid(distance, peak, accel, t)[0]`` for an array of times ``t``, with the same
    operations in the same order (so the same bits); ``distance`` > 0."""
    top = min(peak, math.sqrt(distance * accel))
    ramp = top / accel
    cruise = distance / top - ramp
    duration = 2.0 * ramp + cruise
    t = np.minimum(np.maximum(t, 0.0), duration)
    left = duration - t
    return np.where(t < ramp, 0.5 * accel * t * t,
                    np.where(t <= ramp + cruise, 0.5 * accel * ramp * ramp + top * (t - ramp),
                             distance - 0.5 * accel * left * left))
