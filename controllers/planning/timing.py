"""Time scaling shared by the approach and transport references: the trapezoidal profile."""

from __future__ import annotations

import math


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
