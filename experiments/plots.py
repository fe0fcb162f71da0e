"""Matplotlib helpers for the env figures (Figs. 6-13 of the paper, from the pymunk env).

Everything here draws on a given ``matplotlib.axes.Axes`` or writes a PNG; nothing runs a
simulation. Colours come from ``envs.transport.palette`` (the render's too: a robot is the same
colour in a frame and in a plot). ``figure_module()`` selects the Agg backend before pyplot is imported, so the
plots work on a machine without a display.
"""

from __future__ import annotations

import pathlib
from collections.abc import Sequence

import numpy as np

from envs.transport.palette import GOAL_COLOUR, OBJECT_COLOUR, OBSTACLE_COLOUR, ROBOT_COLOURS

ROBOT_ROLES = ("leader", "follower 1", "follower 2")
"""Role names by robot row (agent order ``robot_0``, ``robot_1``, ``robot_2``, as in the paper's
robot numbering; the expert pins ``robot_0`` as the leader)."""
PHASE_STYLES = {"approach": "--", "transport": "-", "backoff": ":", "calculate": ":"}
"""Line style of a robot's path by the expert's phase."""


def figure_module():
    """``matplotlib.pyplot`` with the Agg (file-only) backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def role_name(row: int) -> str:
    """``"leader"``, ``"follower 1"``, ... for robot row ``row``."""
    return ROBOT_ROLES[row] if row < len(ROBOT_ROLES) else f"robot {row}"


def object_outline(initial_vertices: np.ndarray, initial_centroid: np.ndarray, pose: np.ndarray) -> np.ndarray:
    """(N, 2) world corners of the object at ``pose`` = (x, y, phi) [m, m, rad]: the initial
    corners rotated by phi (the rotation since the start) about the centroid, which moves to (x, y)."""
    x, y, phi = (float(c) for c in pose)
    c, s = np.cos(phi), np.sin(phi)
    rel = np.asarray(initial_vertices, dtype=float) - np.asarray(initial_centroid, dtype=float)
    return rel @ np.array([[c, s], [-s, c]]) + np.array([x, y])


def phase_runs(phases: Sequence[str]) -> list[tuple[str, int, int]]:
    """Maximal runs of equal phase as (phase, first index, last index + 1)."""
    runs: list[tuple[str, int, int]] = []
    start = 0
    for k in range(1, len(phases) + 1):
        if k == len(phases) or phases[k] != phases[start]:
            runs.append((phases[start], start, k))
            start = k
    return runs


def draw_world(ax, obstacles, arena: tuple[float, float], goal: np.ndarray, goal_tolerance: float) -> None:
    """Filled obstacles (circles and polygons), the arena walls and the goal with its tolerance circle."""
    from matplotlib.patches import Circle, Polygon, Rectangle

    for obstacle in obstacles:
        if hasattr(obstacle, "radius"):
            patch = Circle(obstacle.center, obstacle.radius)
        else:
            patch = Polygon(np.asarray(obstacle.vertices), closed=True)
        patch.set(facecolor=OBSTACLE_COLOUR, edgecolor="0.25", zorder=1)
        ax.add_patch(patch)
    ax.add_patch(Rectangle((0.0, 0.0), arena[0], arena[1], fill=False, edgecolor="black", linewidth=2.5, zorder=1))
    ax.add_patch(Circle(goal, goal_tolerance, fill=False, edgecolor=GOAL_COLOUR, linestyle="--", zorder=2))
    ax.plot(*goal, marker="*", color=GOAL_COLOUR, markersize=12, linestyle="none", label="goal (tolerance circle)", zorder=5)


def draw_outline(ax, vertices: np.ndarray, fill: str | None = None, **style) -> None:
    """The closed polygon ``vertices`` (N, 2), filled with colour ``fill`` when given."""
    closed = np.vstack([vertices, vertices[:1]])
    ax.plot(closed[:, 0], closed[:, 1], **style)
    if fill is not None:
        ax.fill(closed[:, 0], closed[:, 1], color=fill, zorder=style.get("zorder", 2) - 0.5)


def draw_robot_paths(ax, poses: np.ndarray, phases: Sequence[str], radius: float) -> None:
    """Each robot's path (K, N, 3 poses) in its colour: dashed while approaching, solid while
    transporting, dotted while backing off; its disc (radius [m]) at the start (outline, with a
    marker) and at the end (shaded)."""
    from matplotlib.patches import Circle

    for i in range(poses.shape[1]):
        colour = ROBOT_COLOURS[i % len(ROBOT_COLOURS)]
        for phase, a, b in phase_runs(phases):
            seg = poses[a:min(b + 1, len(poses)), i, :2]  # overlap one sample: the path stays joined
            ax.plot(seg[:, 0], seg[:, 1], PHASE_STYLES.get(phase, "-"), color=colour, linewidth=1.6, zorder=3)
        ax.add_patch(Circle(poses[0, i, :2], radius, fill=False, edgecolor=colour, linewidth=1.0, zorder=3))
        ax.add_patch(Circle(poses[-1, i, :2], radius, facecolor=colour, alpha=0.25, edgecolor=colour, zorder=3))
        ax.plot(*poses[0, i, :2], marker="o", color=colour, markersize=5, linestyle="none", zorder=4,
                label=f"robot_{i} ({role_name(i)})")


def plot_trajectories(path: pathlib.Path, *, title: str, poses: np.ndarray, phases: Sequence[str],
                      object_poses: np.ndarray, initial_vertices: np.ndarray, initial_centroid: np.ndarray,
                      transport_index: int | None, proper_points: np.ndarray | None, obstacles,
                      arena: tuple[float, float], goal: np.ndarray, goal_tolerance: float, radius: float) -> None:
    """PNG like the paper's Figs. 6 and 13: robot paths, object outlines (start, transport start,
    end) and centroid path, obstacles, walls, goal and the first plan's proper points."""
    from matplotlib.lines import Line2D

    plt = figure_module()
    height = 7.0
    fig, ax = plt.subplots(figsize=(height * arena[0] / arena[1] + 3.2, height))
    draw_world(ax, obstacles, arena, goal, goal_tolerance)
    draw_robot_paths(ax, poses, phases, radius)
    outline = lambda k: object_outline(initial_vertices, initial_centroid, object_poses[k])
    draw_outline(ax, outline(0), fill="0.88", color="0.45", linestyle="--", linewidth=1.2, label="object at start", zorder=2)
    if transport_index is not None:
        draw_outline(ax, outline(transport_index), color=OBJECT_COLOUR, linestyle="-.", linewidth=1.2,
                     label="object at transport start", zorder=2)
    draw_outline(ax, outline(len(object_poses) - 1), color="black", linewidth=2.0, label="object at end", zorder=4)
    ax.plot(object_poses[:, 0], object_poses[:, 1], color="black", linestyle=":", linewidth=1.2,
            label="object centroid path", zorder=3)
    if proper_points is not None:
        for i, point in enumerate(proper_points):
            colour = ROBOT_COLOURS[i % len(ROBOT_COLOURS)]
            ax.plot(*point, marker="X", color=colour, markeredgecolor="black", markersize=10, linestyle="none", zorder=6)
            ax.annotate(role_name(i), point, xytext=(6, 6), textcoords="offset points", fontsize=9, color=colour,
                        fontweight="bold", zorder=7)
    handles, _ = ax.get_legend_handles_labels()
    handles += [Line2D([], [], color="0.3", linestyle="--", label="robot path, approach"),
                Line2D([], [], color="0.3", linestyle="-", label="robot path, transport"),
                Line2D([], [], color="0.3", marker="X", linestyle="none", label="proper points (first plan)"),
                Line2D([], [], color="0.3", marker="o", markersize=12, alpha=0.3, linestyle="none", label="robots at end")]
    if any(p in ("backoff", "calculate") for p in phases):
        handles.append(Line2D([], [], color="0.3", linestyle=":", label="robot path, backing off"))
    ax.legend(handles=handles, fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    frame_arena(ax, arena, title)
    fig.tight_layout()
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def plot_tracking(path: pathlib.Path, *, title: str, time: np.ndarray, pose_error: np.ndarray,
                  velocity_error: np.ndarray, transport_starts: Sequence[float], paper_scale: Sequence[float]) -> None:
    """PNG like the paper's Figs. 7-12: per robot (rows) the robot-frame errors x_E, y_E [m] and
    theta_E [rad] (left) and v_d - v [m/s], omega_d - omega [rad/s] (right) against ``time`` (K,)
    [s]; NaN rows leave gaps. ``transport_starts`` [s] are marked; ``paper_scale`` per robot is
    the paper's reported error scale, quoted in each row's title."""
    plt = figure_module()
    n = pose_error.shape[1]
    fig, axes = plt.subplots(n, 2, figsize=(11, 2.6 * n + 0.6), sharex=True, squeeze=False)
    for i in range(n):
        left, right = axes[i]
        for j, (label, colour) in enumerate((("x_E (m)", "tab:blue"), ("y_E (m)", "tab:orange"), ("θ_E (rad)", "tab:green"))):
            left.plot(time, pose_error[:, i, j], color=colour, linewidth=1.1, label=label)
        for j, (label, colour) in enumerate((("v_d − v (m/s)", "tab:purple"), ("ω_d − ω (rad/s)", "tab:brown"))):
            right.plot(time, velocity_error[:, i, j], color=colour, linewidth=1.1, label=label)
        left.set_title(f"robot_{i} ({role_name(i)}): tracking errors (paper: within about ±{paper_scale[i]:g})", fontsize=9)
        right.set_title(f"robot_{i} ({role_name(i)}): velocity errors", fontsize=9)
        left.set_ylabel("error (m, rad)")
        right.set_ylabel("error (m/s, rad/s)")
        for ax in (left, right):
            for start in transport_starts[1:]:
                ax.axvline(start, color="0.4", linestyle=":", linewidth=1.0)
            ax.axhline(0.0, color="0.6", linewidth=0.6)
            ax.grid(True, alpha=0.3)
            if i == 0:
                ax.legend(fontsize=8, loc="best", ncol=3)
    for ax in axes[-1]:
        ax.set_xlabel("time since transport start (s)")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def frame_arena(ax, arena: tuple[float, float], title: str, margin: float = 0.1) -> None:
    """Equal-aspect axes over the arena plus ``margin`` [m], labelled in metres, with a light grid."""
    ax.set_xlim(-margin, arena[0] + margin)
    ax.set_ylim(-margin, arena[1] + margin)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, fontsize=10)
    ax.grid(True, alpha=0.25)
