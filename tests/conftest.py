"""Shared fixtures and helpers for the test suite."""

from __future__ import annotations

import os

os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
os.environ.setdefault("MPLBACKEND", "Agg")

from envs.transport.env import ACTION_MODES  # noqa: F401  (re-exported for the tests)

BUILTIN_SCENARIOS = ("paper_convex", "paper_concave", "random")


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
