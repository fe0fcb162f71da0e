"""``StepBatch``'s array work compiled by numba, where the numba kernel runs
(``envs.transport.kernel``): reading the worlds' states (``derive``), the observations
(``observe``) and the range sensor's ray casts (``ranges``). Each is bitwise equal to its NumPy
form in ``envs.transport.batch`` (the fallback), which tests/test_kernel.py checks: the
arithmetic is the NumPy form's, operation by operation (no fast-math, no fused multiply-add).
Compiled on first use and cached on disk by numba (``cache=True``: in ``__pycache__`` beside
this file, or numba's user cache where that is read-only), so later processes load them.

Ray casts: per ray from (x, y) along (cos a, sin a): the distance to the arena's walls, to each circle
obstacle (the near root of |p + t d - c| = rho, 0 from inside) and to each polygon edge (Cramer's
rule, 0 <= u <= 1, t >= 0), the nearest one less the robot's radius, clipped to
[0, ray_range]. The arithmetic is the NumPy form's, operation by operation, with IEEE division
(x / 0 is +-inf, 0 / 0 nan) and NumPy's ``fmin`` (a nan loses).
"""

from __future__ import annotations

import math


try:
    import numba
except ImportError:  # the NumPy forms run instead (kernel "python" or "public")
    numba = None


def _jit(**options):
    """``numba.njit(cache=True, **options)``, or the plain function where numba is missing (it
    is then never called)."""
    if numba is None:
        return lambda function: function
    return numba.njit(cache=True, **options)


@_jit(inline="always", error_model="numpy")
def _fmin(a, b):
    if a != a:
        return b
    if b != b:
        return a
    return a if a <= b else b

@_jit(error_model="numpy")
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
                t = _fmin((width - x if dx > 0 else x) / abs(dx), (height - y if dy > 0 else y) / abs(dy))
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
                    t = _fmin(t, best)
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
                    t = _fmin(t, best)
                t -= radius
                out[j, i, r] = min(max(t, 0.0), ray_range)

@_jit()
def derive(state, rows, shape_local, poses, cos, sin, v, lateral, w, obj_pose, obj_vel, shape_world):
    for j in range(rows.shape[0]):
        k = rows[j]
        for i in range(3):
            th = state[k, i, 2]
            c = math.cos(th)
            s = math.sin(th)
            poses[k, i, 0] = state[k, i, 0]
            poses[k, i, 1] = state[k, i, 1]
            poses[k, i, 2] = th
            cos[k, i] = c
            sin[k, i] = s
            vx = state[k, i, 3]
            vy = state[k, i, 4]
            v[k, i] = vx * c + vy * s
            lateral[k, i] = vy * c - vx * s
            w[k, i] = state[k, i, 5]
        for q in range(3):
            obj_pose[k, q] = state[k, 3, q]
            obj_vel[k, q] = state[k, 3, 3 + q]
        cp = math.cos(obj_pose[k, 2])
        sp = math.sin(obj_pose[k, 2])
        for p in range(shape_local.shape[1]):
            lx = shape_local[k, p, 0]
            ly = shape_local[k, p, 1]
            shape_world[k, p, 0] = (lx * cp - ly * sp) + obj_pose[k, 0]
            shape_world[k, p, 1] = (lx * sp + ly * cp) + obj_pose[k, 1]

@_jit()
def observe(rows, poses, cos, sin, v, w, obj_pose, obj_vel, shape_world, goal, steps, max_cycles, layout,
            ranges, out):
    shape0, goal0, others0, role0, ranges0, time0 = layout[0], layout[1], layout[2], layout[3], layout[4], layout[5]
    K = shape_world.shape[1]
    for j in range(rows.shape[0]):
        k = rows[j]
        ox = obj_pose[k, 0]
        oy = obj_pose[k, 1]
        gx = goal[k, 0] - ox
        gy = goal[k, 1] - oy
        time = steps[k] / max_cycles
        if time > 1.0:
            time = 1.0
        for i in range(3):
            px = poses[k, i, 0]
            py = poses[k, i, 1]
            c = cos[k, i]
            s = sin[k, i]
            row = out[j, i]
            row[0] = v[k, i]
            row[1] = w[k, i]
            rx = ox - px
            ry = oy - py
            row[2] = c * rx + s * ry
            row[3] = c * ry - s * rx
            rel = obj_pose[k, 2] - poses[k, i, 2]
            row[4] = math.cos(rel)
            row[5] = math.sin(rel)
            # Vectors are shifted by 0 x the pose, as the NumPy form does (the sign of a zero).
            rx = obj_vel[k, 0] - px * 0.0
            ry = obj_vel[k, 1] - py * 0.0
            row[6] = c * rx + s * ry
            row[7] = c * ry - s * rx
            row[8] = obj_vel[k, 2]
            for p in range(K):
                rx = shape_world[k, p, 0] - px
                ry = shape_world[k, p, 1] - py
                row[shape0 + 2 * p] = c * rx + s * ry
                row[shape0 + 2 * p + 1] = c * ry - s * rx
            rx = gx - px * 0.0
            ry = gy - py * 0.0
            row[goal0] = c * rx + s * ry
            row[goal0 + 1] = c * ry - s * rx
            for n in range(2):  # other robots i+1, i+2 (mod 3): x, y, cos, sin, v, omega
                o = (i + 1 + n) % 3
                rx = poses[k, o, 0] - px
                ry = poses[k, o, 1] - py
                base = others0 + 6 * n
                row[base] = c * rx + s * ry
                row[base + 1] = c * ry - s * rx
                dth = poses[k, o, 2] - poses[k, i, 2]
                row[base + 2] = math.cos(dth)
                row[base + 3] = math.sin(dth)
                row[base + 4] = v[k, o]
                row[base + 5] = w[k, o]
            for r in range(3):
                row[role0 + r] = 1.0 if r == i else 0.0
            for r in range(ranges.shape[2]):
                row[ranges0 + r] = ranges[j, i, r]
            row[time0] = time


def compiled():
    """(derive, observe, ranges), numba-compiled (on their first call, or loaded from numba's cache):

    * ``derive(state, rows, shape_local, poses, cos, sin, v, lateral, w, obj_pose, obj_vel,
      shape_world)`` fills the rows' ``StepBatch`` arrays from the kernel's ``state``;
    * ``observe(rows, poses, cos, sin, v, w, obj_pose, obj_vel, shape_world, goal, steps,
      max_cycles, layout, ranges, out)`` writes the rows' float64 observations into ``out``
      (len(rows), 3, D) (``layout``: the starts of object_shape, goal_from_object,
      other_robots, role, ranges, and the time fraction's index);
    * ``ranges(poses, rows, arena, circle_c, circle_r, n_circles, seg_a, seg_d, n_segments,
      offsets, radius, ray_range, out)`` the ray casts (``poses`` indexed by position in rows).
    """
    if numba is None:
        raise RuntimeError("numba is not installed: the NumPy forms of envs.transport.batch run instead")
    return derive, observe, ranges
