"""The named, documented observation layout and its vectorised computation.

Everything here is pure numpy: the env passes in the world state it read from pymunk.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .scenario import CircleObstacle, Scenario


@dataclasses.dataclass(frozen=True)
class ObservationParams:
    """Sizes and bounds of the observation vector."""

    n_shape_points: int = 16
    """Object boundary points in each observation (equally spaced along the perimeter, from the
    object's first corner, counter-clockwise)."""
    n_rays: int = 12
    """Range readings per robot, equally spaced around it, the first along its heading."""
    ray_range: float = 1.0
    """Range sensor reach beyond the robot's body [m]; readings are clipped to [0, ray_range]."""
    position_bound: float = 12.0
    """Bound on every relative position component [m] (values beyond it are clipped)."""
    velocity_bound: float = 2.0
    """Bound on every linear velocity component [m/s] (clipped)."""
    angular_velocity_bound: float = 10.0
    """Bound on every angular velocity [rad/s] (clipped)."""

    def __post_init__(self) -> None:
        if not (isinstance(self.n_shape_points, int) and self.n_shape_points >= 3):
            raise ValueError("ObservationParams.n_shape_points must be an integer >= 3")
        if not (isinstance(self.n_rays, int) and self.n_rays >= 1):
            raise ValueError("ObservationParams.n_rays must be an integer >= 1")
        for name in ("ray_range", "position_bound", "velocity_bound", "angular_velocity_bound"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"ObservationParams.{name} must be finite and positive, got {value!r}")


@dataclasses.dataclass(frozen=True)
class Field:
    """One named block of the observation vector."""

    name: str
    size: int
    unit: str
    high: tuple[float, ...]
    """Per-element upper bound (length ``size``, or 1 to broadcast)."""
    description: str
    nonnegative: bool = False
    """Lower bound 0 instead of -high."""

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        high = np.broadcast_to(np.asarray(self.high, dtype=np.float32), (self.size,)).copy()
        low = np.zeros_like(high) if self.nonnegative else -high
        return low, high


class ObservationLayout:
    """Index map of a flat float32 vector made of named ``Field`` blocks.

    ``layout[name]`` is the slice of that field; ``layout.get(obs, name)`` returns it from an
    observation (or a batch, slicing the last axis). ``layout.table()`` renders the documented
    table (index, name, unit, range).
    """

    def __init__(self, fields: list[Field]):
        self.fields = tuple(fields)
        self._slices = {}
        start = 0
        for f in self.fields:
            self._slices[f.name] = slice(start, start + f.size)
            start += f.size
        self.size = start
        bounds = [f.bounds() for f in self.fields]
        self.low = np.concatenate([lo for lo, _ in bounds])
        self.high = np.concatenate([hi for _, hi in bounds])

    def __getitem__(self, name: str) -> slice:
        try:
            return self._slices[name]
        except KeyError:
            raise KeyError(f"unknown observation field {name!r}; fields are {list(self._slices)}") from None

    def get(self, obs: np.ndarray, name: str) -> np.ndarray:
        """The ``name`` block of ``obs`` (last axis)."""
        return np.asarray(obs)[..., self[name]]

    def table(self) -> str:
        """A Markdown table: index, name, size, unit, low, high, description."""
        lines = ["| index | name | unit | low | high | description |", "|---|---|---|---|---|---|"]
        for f in self.fields:
            s = self._slices[f.name]
            index = f"{s.start}" if f.size == 1 else f"{s.start}-{s.stop - 1}"
            low, high = f.bounds()
            fmt = lambda a: f"{a[0]:g}" if np.all(a == a[0]) else "[" + ", ".join(f"{x:g}" for x in a[:6]) + (", ...]" if len(a) > 6 else "]")
            lines.append(f"| {index} | {f.name} | {f.unit} | {fmt(low)} | {fmt(high)} | {f.description} |")
        return "\n".join(lines)


def agent_layout(p: ObservationParams) -> ObservationLayout:
    """The per-agent observation layout (egocentric: robot frame, x forward, y to the left)."""
    P, V, W = p.position_bound, p.velocity_bound, p.angular_velocity_bound
    return ObservationLayout([
        Field("own_velocity", 2, "m/s, rad/s", (V, W), "own forward speed v and yaw rate omega"),
        Field("object_position", 2, "m", (P,), "object centroid in the robot frame"),
        Field("object_heading", 2, "-", (1.0,), "cos, sin of (object rotation - robot heading)"),
        Field("object_velocity", 3, "m/s, m/s, rad/s", (V, V, W),
              "object centroid velocity in the robot frame, and its yaw rate"),
        Field("object_shape", 2 * p.n_shape_points, "m", (P,),
              f"{p.n_shape_points} object boundary points (x0, y0, x1, y1, ...) in the robot frame"),
        Field("goal_from_object", 2, "m", (P,), "goal minus object centroid, in the robot frame"),
        Field("other_robots", 12, "m, -, m/s, rad/s", (P, P, 1.0, 1.0, V, W) * 2,
              "for robots i+1 and i+2 (mod 3): x, y in the robot frame, cos, sin of the relative "
              "heading, forward speed v, yaw rate omega"),
        Field("role", 3, "-", (1.0,), "one-hot: leader (robot_0), follower 1, follower 2", nonnegative=True),
        Field("ranges", p.n_rays, "m", (p.ray_range,),
              "free range from the body's edge to the nearest obstacle or wall along each ray "
              "(ray k at heading + 2 pi k / n_rays)", nonnegative=True),
        Field("time_fraction", 1, "-", (1.0,), "elapsed steps / max_cycles", nonnegative=True),
    ])


def state_layout(p: ObservationParams) -> ObservationLayout:
    """The global state layout (world frame), for centralised critics."""
    P, V, W = p.position_bound, p.velocity_bound, p.angular_velocity_bound
    return ObservationLayout([
        Field("robots", 18, "m, -, m/s, rad/s", (P, P, 1.0, 1.0, V, W) * 3,
              "per robot: x, y, cos theta, sin theta, v, omega"),
        Field("object", 7, "m, -, m/s, rad/s", (P, P, 1.0, 1.0, V, V, W), "x, y, cos phi, sin phi, vx, vy, omega"),
        Field("object_shape", 2 * p.n_shape_points, "m", (P,), "object boundary points, world frame"),
        Field("goal", 2, "m", (P,), "goal, world frame"),
        Field("time_fraction", 1, "-", (1.0,), "elapsed steps / max_cycles", nonnegative=True),
    ])


def perimeter_points(vertices: np.ndarray, n: int) -> np.ndarray:
    """``n`` points equally spaced along the closed polygon's perimeter, from vertex 0."""
    closed = np.vstack([vertices, vertices[:1]])
    seg = np.diff(closed, axis=0)
    length = np.hypot(seg[:, 0], seg[:, 1])
    cum = np.concatenate([[0.0], np.cumsum(length)])
    s = np.arange(n) * (cum[-1] / n)
    k = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(seg) - 1)
    frac = (s - cum[k]) / length[k]
    return closed[k] + seg[k] * frac[:, None]


class RangeSensor:
    """The range sensor's geometry of one scenario: the arena and the obstacles as circles and
    segments (walls and obstacles only, not the object or the other robots). The ray casts
    themselves run over a whole batch of worlds (``envs.transport.batch.StepBatch._ranges``).

    Attributes: ``width``, ``height`` [m]; ``centers`` (C, 2) and ``radii`` (C,) [m] of the
    circle obstacles; ``seg_a`` (S, 2) start points and ``seg_d`` (S, 2) start-to-end vectors
    [m] of the polygon obstacles' edges."""

    def __init__(self, scenario: Scenario):
        self.width, self.height = scenario.arena
        circles = [o for o in scenario.obstacles if isinstance(o, CircleObstacle)]
        self.centers = np.array([c.center for c in circles], dtype=float).reshape(-1, 2)
        self.radii = np.array([c.radius for c in circles], dtype=float)
        starts, ends = [], []
        for o in scenario.obstacles:
            if not isinstance(o, CircleObstacle):
                v = np.array(o.vertices, dtype=float)
                starts.append(v)
                ends.append(np.roll(v, -1, axis=0))
        self.seg_a = np.concatenate(starts) if starts else np.zeros((0, 2))
        self.seg_d = (np.concatenate(ends) if ends else np.zeros((0, 2))) - self.seg_a
