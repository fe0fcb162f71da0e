"""The range sensor's ray casts compiled by numba: ``StepBatch``'s sensor where the numba kernel
runs (``envs.transport.kernel``), bitwise equal to its NumPy form (``StepBatch._ranges_numpy``,
the fallback), which tests/test_kernel.py checks on random scenarios.

Per ray from (x, y) along (cos a, sin a): the distance to the arena's walls, to each circle
obstacle (the near root of |p + t d - c| = rho, 0 from inside) and to each polygon edge (Cramer's
rule, 0 <= u <= 1, t >= 0), the nearest one less the robot's radius, clipped to
[0, ray_range]. The arithmetic is the NumPy form's, operation by operation, with IEEE division
(x / 0 is +-inf, 0 / 0 nan) and NumPy's ``fmin`` (a nan loses).
"""

from __future__ import annotations

import math


def _numba_ranges():
    import numba

    @numba.njit(inline="always", error_model="numpy")
    def fmin(a, b):
        if a != a:
            return b
        if b != b:
            return a
        return a if a <= b else b

    @numba.njit(error_model="numpy")
    def ranges(poses, rows, arena, circle_c, circle_r, n_circles, seg_a, seg_d, n_segments, offsets, radius,
               ray_range, out):
        inf = math.inf
        for j in range(rows.shape[0]):
            k = rows[j]
            width = arena[k, 0]
            height = arena[k, 1]
            for i in range(3):
                x = poses[j, i, 0]
                y = poses[j, i, 1]
                th = poses[j, i, 2]
                for r in range(offsets.shape[0]):
                    ang = th + offsets[r]
                    dx = math.cos(ang)
                    dy = math.sin(ang)
                    t = fmin((width - x if dx > 0 else x) / abs(dx), (height - y if dy > 0 else y) / abs(dy))
                    if n_circles[k] > 0:
                        best = inf
                        for c in range(n_circles[k]):
                            px = x - circle_c[k, c, 0]
                            py = y - circle_c[k, c, 1]
                            b = dx * px + dy * py
                            rho = circle_r[k, c]
                            cc = px * px + py * py - rho * rho
                            tc = -b - math.sqrt(b * b - cc)
                            if cc <= 0:
                                tc = 0.0
                            elif not tc >= 0:
                                tc = inf
                            if tc < best:
                                best = tc
                        t = fmin(t, best)
                    if n_segments[k] > 0:
                        best = inf
                        for s in range(n_segments[k]):
                            ax = seg_a[k, s, 0] - x
                            ay = seg_a[k, s, 1] - y
                            ex = seg_d[k, s, 0]
                            ey = seg_d[k, s, 1]
                            den = dx * ey - dy * ex
                            ts = (ax * ey - ay * ex) / den
                            us = (ax * dy - ay * dx) / den
                            if ts >= 0 and us >= 0 and us <= 1 and ts < best:
                                best = ts
                        t = fmin(t, best)
                    t -= radius
                    out[j, i, r] = min(max(t, 0.0), ray_range)

    return ranges


class _Compiled:
    """The compiled ray casts, built on first use, once per process."""

    ranges = None


def numba_ranges():
    """The compiled ``ranges(poses, rows, arena, circle_c, circle_r, n_circles, seg_a, seg_d,
    n_segments, offsets, radius, ray_range, out)`` (compiled on the first call)."""
    if _Compiled.ranges is None:
        _Compiled.ranges = _numba_ranges()
    return _Compiled.ranges
