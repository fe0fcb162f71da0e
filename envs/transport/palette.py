"""The project's one colour scheme: the env's render (``envs.transport.render``, pygame), its
GIFs, and the plots and report (``experiments.plots``, ``experiments.report``, matplotlib).

Colours are 8-bit RGB tuples (what pygame draws with); ``hex_colour`` gives matplotlib's form.
The robots take matplotlib's first three "tab10" colours in agent order, so a robot is the same
colour in a frame and in a plot; the goal is red and the object purple, neither a robot's
colour. Importing this module loads neither pygame nor matplotlib.
"""

from __future__ import annotations

RGB = tuple[int, int, int]

ROBOT_RGB: tuple[RGB, ...] = ((31, 119, 180), (255, 127, 14), (44, 160, 44))
"""robot_0 (the leader) blue, robot_1 orange, robot_2 green (tab:blue, tab:orange, tab:green)."""
OBJECT_RGB: RGB = (148, 103, 189)
"""The transported object (tab:purple)."""
GOAL_RGB: RGB = (214, 39, 40)
"""The goal and its tolerance circle (tab:red)."""
OBSTACLE_RGB: RGB = (140, 140, 140)
"""Static obstacles (grey 0.55)."""
WALL_RGB: RGB = (0, 0, 0)
"""The arena's walls."""
BACKGROUND_RGB: RGB = (250, 250, 250)
"""The arena's floor in the render."""
TEXT_RGB: RGB = (20, 20, 20)
"""Overlay text in the render."""


def hex_colour(rgb: RGB) -> str:
    """``rgb`` (three integers in [0, 255]) as matplotlib's ``"#rrggbb"``."""
    if len(rgb) != 3 or not all(isinstance(c, int) and 0 <= c <= 255 for c in rgb):
        raise ValueError(f"rgb must be three integers in [0, 255], got {rgb!r}")
    return "#{:02x}{:02x}{:02x}".format(*rgb)


ROBOT_COLOURS: tuple[str, ...] = tuple(hex_colour(c) for c in ROBOT_RGB)
"""``ROBOT_RGB`` for matplotlib, one per robot row."""
OBJECT_COLOUR = hex_colour(OBJECT_RGB)
"""``OBJECT_RGB`` for matplotlib."""
GOAL_COLOUR = hex_colour(GOAL_RGB)
"""``GOAL_RGB`` for matplotlib."""
OBSTACLE_COLOUR = hex_colour(OBSTACLE_RGB)
"""``OBSTACLE_RGB`` for matplotlib."""
