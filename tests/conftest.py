"""Shared fixtures and helpers for the test suite."""

from __future__ import annotations

import os

import pytest

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("MPLBACKEND", "Agg")

from envs.transport.env import ACTION_MODES  # noqa: F401  (re-exported for the tests)

BUILTIN_SCENARIOS = ("paper_convex", "paper_concave", "random")


@pytest.fixture(autouse=True, scope="session")
def _sb3_default_log_folder(tmp_path_factory):
    """An SB3 model that learns without a logger of its own makes a folder for its default
    logger, ``$SB3_LOGDIR`` or a new ``SB3-<date>`` one in the system's temporary folder per
    call: the tests' go under pytest's temporary folder instead."""
    os.environ["SB3_LOGDIR"] = str(tmp_path_factory.mktemp("sb3_logs"))


def open_scenario(**overrides) -> dict:
    """A scenario dict with lots of free space: a 6 m x 6 m arena, a small square object in the
    upper-right corner, robots at the lower left facing +x, no obstacles."""
    scenario = {
        "arena": [6.0, 6.0],
        "object": {"vertices": [[4.8, 4.8], [5.4, 4.8], [5.4, 5.4], [4.8, 5.4]], "mass": 3.0, "friction": 0.4},
        "robots": [[1.0, 1.0, 0.0], [1.0, 2.5, 0.0], [1.0, 4.0, 0.0]],
        "obstacles": [],
        "goal": [3.0, 5.0],
    }
    scenario.update(overrides)
    return scenario


def linear_response(accel0: float, decay: float, n: int, dt: float) -> float:
    """x_n of the semi-implicit recursion x_{k+1} = x_k + dt (accel0 - decay x_k), x_0 = 0: the
    closed form x_n = accel0 / decay (1 - (1 - decay dt)^n) (x_n = n dt accel0 when decay = 0)."""
    if decay == 0:
        return n * dt * accel0
    return accel0 / decay * (1.0 - (1.0 - decay * dt) ** n)


def full_torque_speed(robot, n: int, dt: float, scale: float = 1.0) -> float:
    """Forward speed [m/s] after n substeps of dt [s] at full torque from rest, on the motor
    curve: each wheel delivers scale tau_max (1 - s / s0) - c s at wheel speed s = v / r, so
    m dv/dt = 2 tau / r is linear in v (``linear_response``)."""
    r, m = robot.wheel_radius, robot.mass
    accel0 = 2 * scale * robot.tau_max / (r * m)
    decay = 2 * (scale * robot.tau_max / robot.no_load_speed + robot.viscous_friction) / (r * r * m)
    return linear_response(accel0, decay, n, dt)
