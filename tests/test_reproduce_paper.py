"""Smoke test of ``python -m experiments.reproduce_paper --short`` with numbers checked."""

import json

import numpy as np
import pytest

from experiments import reproduce_paper
from experiments.reproduce_paper import CONVEX, START_OFFSETS, formation_line_reference, offset_poses

KEYS = {"peak_position_error_m", "steady_position_error_m", "peak_heading_error_rad"}


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    reproduce_paper.main(["--out", str(out), "--short"])
    return out, json.loads((out / "tracking.json").read_text())


def test_writes_every_preset_run_and_robot(short_run):
    out, report = short_run
    assert report["settings"]["duration_s"] == reproduce_paper.SHORT_DURATION
    results = report["results"]
    assert set(results) == {"paper", "tuned"}
    for preset, runs in results.items():
        assert set(runs) == {"convex", "concave", "convex_offset", "concave_offset"}
        for run, robots in runs.items():
            assert set(robots) == {"robot_0", "robot_1", "robot_2"}
            for metrics in robots.values():
                assert KEYS <= set(metrics)
                assert 0.0 <= metrics["steady_position_error_m"] <= metrics["peak_position_error_m"]
            png = (out / f"{preset}_{run}.png").read_bytes()
            assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000


def test_on_reference_start_stays_within_the_papers_scale(short_run):
    # Starting at the proper points at rest under a ramped reference, every robot stays within
    # the paper's +-5e-3 (leader and follower 2) in the first 3 s.
    _, report = short_run
    for preset in ("paper", "tuned"):
        for run in ("convex", "concave"):
            for metrics in report["results"][preset][run].values():
                assert metrics["peak_position_error_m"] < 5e-3
                assert metrics["peak_heading_error_rad"] < 5e-3


def test_offset_runs_start_at_the_stated_offsets(short_run):
    _, report = short_run
    for i, (along, left, heading) in enumerate(START_OFFSETS):
        metrics = report["results"]["tuned"]["convex_offset"][f"robot_{i}"]
        assert metrics["peak_position_error_m"] >= np.hypot(along, left) - 1e-12
        assert metrics["peak_heading_error_rad"] >= abs(heading) - 1e-12


def test_formation_reference_is_a_rigid_translation():
    reference = formation_line_reference(CONVEX.proper_points, CONVEX.heading, speed=0.05, ramp_time=4.0)
    pose0, v0, _, _ = reference(0.0)
    pose, v, omega, vdot = reference(10.0)
    np.testing.assert_allclose(pose0[:, :2], CONVEX.proper_points)
    shift = pose[:, :2] - pose0[:, :2]
    np.testing.assert_allclose(shift - shift[0], 0.0, atol=1e-12)
    # 6 s at 0.05 m/s plus the ramp's 4 s at a mean 0.025 m/s: 0.4 m along 45 degrees.
    np.testing.assert_allclose(shift[0], 0.4 * np.array([np.sqrt(0.5), np.sqrt(0.5)]), atol=1e-12)
    assert v0[0] == 0.0 and np.all(v == 0.05) and np.all(omega == 0.0) and np.all(vdot == 0.0)
    # The reference speed is the derivative of the distance: check mid-ramp by differences.
    h = 1e-5
    mid = (np.linalg.norm(reference(2.0 + h)[0][0, :2] - reference(2.0 - h)[0][0, :2])) / (2 * h)
    assert mid == pytest.approx(reference(2.0)[1][0], rel=1e-8)
    offset = offset_poses(pose0, START_OFFSETS)
    assert np.hypot(*(offset[1, :2] - pose0[1, :2])) == pytest.approx(np.hypot(*START_OFFSETS[1][:2]))
