"""The one colour scheme (envs/transport/palette.py) and the render's frame: its size, its
colours (the plots' too) and its overlay (time, phase, legend)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from envs import transport_v1
from envs.transport import palette


def frame_of(env, **text):
    env.unwrapped.render_text.clear()
    env.unwrapped.render_text.update(text)
    return env.render()


@pytest.fixture
def env():
    env = transport_v1.parallel_env(scenario="paper_convex", render_mode="rgb_array")
    env.reset(seed=0)
    yield env
    env.close()


def test_plots_and_report_take_the_palette():
    from matplotlib.colors import to_rgb

    from experiments import plots, report

    assert plots.ROBOT_COLOURS is palette.ROBOT_COLOURS and report.ROBOT_COLOURS is palette.ROBOT_COLOURS
    # matplotlib's tab10 order: a robot in a plot is the colour it is in a frame
    assert [tuple(round(255 * c) for c in to_rgb(h)) for h in plots.ROBOT_COLOURS] == list(palette.ROBOT_RGB)
    assert palette.ROBOT_COLOURS == ("#1f77b4", "#ff7f0e", "#2ca02c")
    assert palette.GOAL_RGB not in palette.ROBOT_RGB and palette.OBJECT_RGB not in palette.ROBOT_RGB
    with pytest.raises(ValueError, match="three integers"):
        palette.hex_colour((256, 0, 0))


def test_frame_size_and_colours_are_the_palettes(env):
    from envs.transport import render

    frame = frame_of(env)
    assert frame.shape == (722, 722, 3) and frame.dtype == np.uint8  # the longer side 720 px, 1 px margins
    renderer = env.unwrapped._renderer
    snap = env.unwrapped.snapshot()
    assert renderer.scale == pytest.approx(render.MAX_SIDE_PX / max(snap.arena))
    for i, (x, y, th) in enumerate(snap.robot_poses):
        r = 0.5 * env.unwrapped.robot.radius  # halfway along the heading line
        col, row = renderer.to_px((x + r * math.cos(th), y + r * math.sin(th)))
        assert tuple(frame[row, col]) == palette.ROBOT_RGB[i], i
    col, row = renderer.to_px(snap.goal)
    assert tuple(frame[row, col]) == palette.GOAL_RGB


def test_overlay_shows_time_phase_and_legend(env):
    blank = frame_of(env)
    # the legend (top right) holds a swatch of every robot colour
    corner = blank[:160, -260:].reshape(-1, 3)
    for rgb in palette.ROBOT_RGB + (palette.OBJECT_RGB, palette.GOAL_RGB):
        assert (corner == rgb).all(axis=1).sum() >= 50, rgb
    phased = frame_of(env, phase="transport")
    changed = np.argwhere((phased != blank).any(axis=2))
    assert len(changed) > 50 and changed[:, 0].max() < 80 and changed[:, 1].max() < 300  # a line under the time
    env.step({a: np.zeros(2, np.float32) for a in env.agents})
    later = frame_of(env, phase="transport")
    time_rows = np.argwhere((later[:40, :200] != phased[:40, :200]).any(axis=2))
    assert len(time_rows) > 0  # "t = 0.1 s" replaced "t = 0.0 s"


def test_evaluation_gif_frames_are_full_size(tmp_path):
    import imageio.v3 as iio

    from experiments import evaluate

    gif = tmp_path / "run.gif"
    code = evaluate.main(["--policy", "expert", "--scenario", "paper_convex", "--episodes", "1", "--max-steps", "30",
                          "--render", str(gif), "--out", str(tmp_path / "r.json"), "--quiet"])
    assert code == 0
    frames = iio.imread(gif)
    assert frames.shape[0] == 4 and frames.shape[1:3] == (722, 722)  # the reset and steps 10, 20, 30
