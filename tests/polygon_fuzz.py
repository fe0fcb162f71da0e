"""Random polygons for the fuzz test (``tests/test_polygon_fuzz.py``), run in a subprocess.

``python -m tests.polygon_fuzz COUNT SEED`` draws COUNT polygons from ``default_rng(SEED)``
(stars of up to 500 vertices, near-degenerate slivers, collinear runs, repeated and nearly
repeated points, spikes, shuffled rings, tiny and huge scales), uses each as the object (even
cases) or as a polygon obstacle (odd cases) of a scenario, and for each prints one line: ``CASE i`` before the attempt
(flushed, so that an abort names the case), then ``REJECTED i <message>`` when the scenario
raises ValueError at load, or ``OK i`` when the env resets and runs ``STEPS`` control steps
with finite observations, rewards, state and world. Anything else (another exception, a
non-finite value) prints ``FAIL i <why>``; an abort kills the process after its ``CASE`` line.
``python -m tests.polygon_fuzz --scenario PATH`` runs the one scenario of the JSON file PATH
the same way (case number 0).
"""

from __future__ import annotations

import json
import math
import sys

import numpy as np

STEPS = 4
"""Control steps run on every accepted scenario."""
ARENA = (10.0, 10.0)
OBJECT_CENTRE = np.array([3.0, 3.0])
OBSTACLE_CENTRE = np.array([7.0, 7.0])
GOAL = [3.0, 6.0]
SIZE = 1.2
"""Circumradius [m] of a drawn polygon about its place (OBJECT_CENTRE or OBSTACLE_CENTRE) at
scale 1; most draws are scaled by 0.3-1, a fifth by 10^-3.5 to 1, 3% by 1.5-5 (too large)."""
ROBOT_GAP = 0.01
"""Gap between a robot's disc and the drawn polygon's circumcircle at the start [m]."""


def star(rng: np.random.Generator, n: int, alternate: bool) -> np.ndarray:
    """n points at sorted random (or even) angles with random or alternating radii."""
    if rng.random() < 0.5:
        angles = np.linspace(0.0, 2 * math.pi, n, endpoint=False)
    else:
        angles = np.sort(rng.uniform(0.0, 2 * math.pi, n))
    if alternate:
        radii = np.where(np.arange(n) % 2 == 0, 1.0, rng.uniform(0.05, 0.9))
    else:
        radii = rng.uniform(0.05, 1.0, n)
    return np.column_stack([radii * np.cos(angles), radii * np.sin(angles)])


def collinear_runs(rng: np.random.Generator) -> np.ndarray:
    """A rectangle or an L with many points along its edges (some nearly collinear)."""
    if rng.random() < 0.5:
        corners = np.array([[-1, -0.6], [1, -0.6], [1, 0.6], [-1, 0.6]], dtype=float)
    else:
        corners = np.array([[-1, -1], [1, -1], [1, -0.4], [-0.4, -0.4], [-0.4, 1], [-1, 1]], dtype=float)
    points = []
    for a, b in zip(corners, np.roll(corners, -1, axis=0)):
        k = int(rng.integers(1, 60))
        t = np.sort(rng.uniform(0, 1, k)) if rng.random() < 0.5 else np.linspace(0, 1, k, endpoint=False)
        t[0] = 0.0
        run = a + t[:, None] * (b - a)
        normal = np.array([-(b - a)[1], (b - a)[0]])
        run = run + rng.normal(0, 1, (k, 1)) * normal * rng.choice([0.0, 1e-15, 1e-12, 1e-9])
        points.append(run)
    return np.vstack(points)


def sliver(rng: np.random.Generator) -> np.ndarray:
    """A triangle or quad of tiny height (area near or below the degenerate limit)."""
    height = 10.0 ** rng.uniform(-12, -4)
    if rng.random() < 0.5:
        return np.array([[-1.0, 0.0], [1.0, 0.0], [rng.uniform(-1, 1), height]])
    return np.array([[-1.0, 0.0], [1.0, 0.0], [1.0, height], [-1.0, height * rng.uniform(0.5, 2)]])


def with_duplicates(rng: np.random.Generator, base: np.ndarray) -> np.ndarray:
    """``base`` with a few vertices repeated exactly or within 1e-15 to 1e-7 m."""
    points = list(base)
    for _ in range(int(rng.integers(1, 4))):
        i = int(rng.integers(len(points)))
        jitter = rng.choice([0.0, 1e-15, 1e-12, 1e-10, 1e-8, 1e-7])
        points.insert(i + 1, points[i] + rng.normal(0, 1, 2) * jitter)
    return np.array(points)


def with_spike(rng: np.random.Generator, base: np.ndarray) -> np.ndarray:
    """``base`` with a spike out of one edge: zero width (invalid), or 1e-12 to 1e-3 m wide."""
    i = int(rng.integers(len(base)))
    a, b = base[i], base[(i + 1) % len(base)]
    mid = 0.5 * (a + b)
    edge = b - a
    outward = np.array([edge[1], -edge[0]]) / (np.hypot(*edge) + 1e-300)
    width = rng.choice([0.0, 1e-12, 1e-9, 1e-6, 1e-3])
    tangent = edge / (np.hypot(*edge) + 1e-300)
    tip = mid + outward * rng.uniform(0.05, 0.5)
    spike = [mid - tangent * width, tip, mid + tangent * width] if width else [mid, tip, mid]
    return np.vstack([base[:i + 1], spike, base[i + 1:]])


def draw(rng: np.random.Generator) -> np.ndarray:
    """One polygon of any family, centred near the origin, circumradius about 1 (before the
    scale draw)."""
    family = int(rng.integers(8))
    if family == 0:
        poly = star(rng, int(rng.integers(3, 501)), alternate=True)
    elif family == 1:
        poly = star(rng, int(rng.integers(3, 501)), alternate=False)
    elif family == 2:
        poly = collinear_runs(rng)
    elif family == 3:
        poly = sliver(rng)
    elif family == 4:
        poly = with_duplicates(rng, star(rng, int(rng.integers(3, 200)), alternate=bool(rng.random() < 0.5)))
    elif family == 5:
        poly = with_spike(rng, star(rng, int(rng.integers(3, 60)), alternate=bool(rng.random() < 0.5)))
    elif family == 6:  # a shuffled ring: self-intersecting unless tiny
        poly = star(rng, int(rng.integers(3, 40)), alternate=False)
        poly = poly[rng.permutation(len(poly))]
    else:  # the 500-vertex alternating star with repeated points, or a very fine regular one
        poly = star(rng, 500, alternate=True) if rng.random() < 0.5 else star(rng, int(rng.integers(200, 501)), alternate=False)
        poly = with_duplicates(rng, poly) if rng.random() < 0.5 else poly
    scale = SIZE * (10.0 ** rng.uniform(-3.5, 0.0) if rng.random() < 0.2 else rng.uniform(0.3, 1.0))
    if rng.random() < 0.03:
        scale = SIZE * rng.uniform(1.5, 5.0)  # too large for its place: rejected
    return poly * scale


def scenario_for(poly: np.ndarray, as_obstacle: bool) -> dict:
    """``poly`` as the object at ``OBJECT_CENTRE`` (and a square obstacle), or as an obstacle
    at ``OBSTACLE_CENTRE`` (and a square object); robots just off the polygon's circumcircle."""
    square = np.array([[-0.3, -0.3], [0.3, -0.3], [0.3, 0.3], [-0.3, 0.3]])
    radius = float(np.hypot(poly[:, 0], poly[:, 1]).max()) if len(poly) else 0.0
    reach = max(radius, 0.3 * math.sqrt(2)) + 0.15 + ROBOT_GAP
    obj, obstacle = (square + OBJECT_CENTRE, poly + OBSTACLE_CENTRE) if as_obstacle else (poly + OBJECT_CENTRE, square + OBSTACLE_CENTRE)
    robots = []
    for k, centre in enumerate((OBJECT_CENTRE, OBJECT_CENTRE, OBSTACLE_CENTRE)):
        angle = (0.3 + 2.1 * k) % (2 * math.pi)
        x, y = centre + reach * np.array([math.cos(angle), math.sin(angle)])
        robots.append([float(x), float(y), angle + math.pi])
    return {"arena": list(ARENA),
            "object": {"vertices": obj.tolist(), "mass": 3.0, "friction": 0.4},
            "robots": robots, "obstacles": [{"vertices": obstacle.tolist()}], "goal": GOAL}


def run_case(env_factory, scenario: dict, rng: np.random.Generator) -> str:
    """"REJECTED <message>", "OK", or "FAIL <why>" for one scenario."""
    try:
        env = env_factory(scenario)
    except ValueError as error:
        return "REJECTED " + str(error).splitlines()[0]
    env.reset(seed=0)
    for _ in range(STEPS):
        actions = {a: np.clip(np.array([1.0, 1.0]) + rng.normal(0, 0.3, 2), -1, 1) for a in env.agents}
        obs, rewards, _, _, _ = env.step(actions)
        values = [*obs.values(), np.array(list(rewards.values())), env.state(),
                  *env.world.object_state(), *env.world.robot_state()]
        if not all(np.isfinite(v).all() for v in values):
            return "FAIL non-finite state"
    return "OK"


def report(i: int, scenario: dict, rng: np.random.Generator) -> None:
    """Print case ``i``'s ``CASE`` line, run it, print its result line."""
    from envs import transport_v1

    print(f"CASE {i}", flush=True)
    try:
        result = run_case(lambda sc: transport_v1.parallel_env(scenario=sc), scenario, rng)
    except Exception as error:  # noqa: BLE001 (reported, the test fails on it)
        result = f"FAIL {type(error).__name__}: {error}"
    print(f"{result.split(' ')[0]} {i} {result.partition(' ')[2]}".rstrip(), flush=True)


def main(count: int, seed: int) -> None:
    rng = np.random.default_rng(seed)
    for i in range(count):
        poly = draw(rng)
        report(i, scenario_for(poly, as_obstacle=bool(i % 2)), rng)


if __name__ == "__main__":
    if sys.argv[1] == "--scenario":
        with open(sys.argv[2], encoding="utf-8") as handle:
            report(0, json.load(handle), np.random.default_rng(0))
    else:
        main(int(sys.argv[1]), int(sys.argv[2]))
