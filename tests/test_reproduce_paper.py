"""Smoke tests of ``python -m experiments.reproduce_paper [--env] --short`` with numbers checked."""

import json

import numpy as np
import pytest
from matplotlib import image as mpimg

from controllers.expert import ExpertParams
from experiments import plots, reproduce_paper
from experiments.reproduce_paper import (
    CONVEX, ENV_ROBOT_KEYS, ENV_RUN_KEYS, ENV_SHORT_TRANSPORT_STEPS, START_OFFSETS, ExpertEpisode,
    expert_episode_metrics, formation_line_reference, offset_poses, run_expert_episode, transport_errors,
)

KEYS = {"peak_position_error_m", "steady_position_error_m", "peak_heading_error_rad"}


@pytest.fixture(scope="module")
def short_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    reproduce_paper.main(["--out", str(out), "--short"])
    return out, json.loads((out / "tracking.json").read_text())


@pytest.mark.slow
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


@pytest.mark.slow
def test_on_reference_start_stays_within_the_papers_scale(short_run):
    # Starting at the proper points at rest under a ramped reference, every robot stays within
    # the paper's +-5e-3 (leader and follower 2) in the first 3 s.
    _, report = short_run
    for preset in ("paper", "tuned"):
        for run in ("convex", "concave"):
            for metrics in report["results"][preset][run].values():
                assert metrics["peak_position_error_m"] < 5e-3
                assert metrics["peak_heading_error_rad"] < 5e-3


@pytest.mark.slow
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


# ---------------------------------------------------------------- env mode (--env)


STUCK_DISTANCE = ExpertParams().stuck_distance


@pytest.fixture(scope="module")
def short_env_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce_env")
    reproduce_paper.main(["--env", "--out", str(out), "--short"])
    return out, json.loads((out / "env_tracking.json").read_text())


@pytest.mark.slow
def test_env_mode_writes_both_runs_figures_and_json(short_env_run):
    out, report = short_env_run
    assert report["mode"] == "env"
    assert report["settings"]["action_mode"] == "torque" and report["settings"]["seed"] == 0
    assert "5e-3" in report["settings"]["paper_reported_scale"]
    assert set(report["results"]) == {"convex", "concave"}
    for run, result in report["results"].items():
        assert set(result) == set(ENV_RUN_KEYS)
        assert set(result["robots"]) == {"robot_0", "robot_1", "robot_2"}
        for kind in ("trajectories", "tracking"):
            path = out / f"env_{run}_{kind}.png"
            assert path.stat().st_size > 10_000
            pixels = mpimg.imread(path)
            assert pixels.ndim == 3 and np.ptp(pixels[..., :3]) > 0.5  # not one colour


@pytest.mark.slow
def test_env_short_mode_stops_after_the_stated_transport_steps(short_env_run):
    _, report = short_env_run
    for result in report["results"].values():
        assert 0.0 < result["transport_start_s"] < result["episode_time_s"]
        # The cut comes ENV_SHORT_TRANSPORT_STEPS control steps (0.1 s each) after transport starts.
        assert result["episode_time_s"] - result["transport_start_s"] == pytest.approx(0.1 * ENV_SHORT_TRANSPORT_STEPS)
        assert 1 <= result["transport_steps"] <= ENV_SHORT_TRANSPORT_STEPS
        for metrics in result["robots"].values():
            assert set(metrics) == set(ENV_ROBOT_KEYS)
            # a transport step farther than stuck_distance from its reference would have re-planned
            assert 0.0 < metrics["rms_position_error_m"] <= metrics["peak_position_error_m"] <= STUCK_DISTANCE
            assert np.isfinite(metrics["peak_heading_error_rad"])


def _synthetic_episode(phases, poses, references) -> ExpertEpisode:
    k = len(phases)
    return ExpertEpisode(
        scenario="synthetic", action_mode="velocity", seed=0, time=0.1 * np.arange(k), phases=tuple(phases),
        poses=np.asarray(poses, dtype=float), velocities=np.zeros((k, 3, 2)), commands=np.full((k, 3, 2), 0.02),
        references=np.asarray(references, dtype=float), object_poses=np.zeros((k, 3)), proper_points=None,
        replans=0, success=False, episode_time=0.1 * k, start=None, end=None)


def test_transport_errors_are_in_the_robot_frame_and_transport_only():
    # Robot 0 faces +y; its reference is 0.03 m further along +y and 0.04 m to its right (+x world):
    # x_E = 0.03 ahead, y_E = -0.04 (right is negative left). Robots 1, 2 sit on their references.
    pose = np.array([[1.0, 1.0, np.pi / 2], [0.0, 0.0, 0.0], [2.0, 0.0, 0.3]])
    ref = np.zeros((3, 6))
    ref[:, :3] = pose
    ref[0, :3] = [1.04, 1.03, np.pi / 2 + 0.1]
    phases = ["approach", "transport", "transport", "backoff"]
    refs = np.stack([ref, ref, ref, np.full((3, 6), np.nan)])
    episode = _synthetic_episode(phases, np.stack([pose] * 4), refs)
    pose_error, velocity_error = transport_errors(episode)
    np.testing.assert_allclose(pose_error[1, 0], [0.03, -0.04, 0.1], atol=1e-12)
    np.testing.assert_allclose(pose_error[1:3, 1:], 0.0, atol=1e-12)
    np.testing.assert_allclose(velocity_error[1:3], 0.02)
    assert np.isnan(pose_error[[0, 3]]).all() and np.isnan(velocity_error[[0, 3]]).all()
    metrics = expert_episode_metrics(episode)
    assert metrics["transport_start_s"] == pytest.approx(0.1) and metrics["transport_steps"] == 2
    robot = metrics["robots"]["robot_0"]
    assert robot["rms_position_error_m"] == pytest.approx(0.05) and robot["peak_position_error_m"] == pytest.approx(0.05)
    assert robot["peak_heading_error_rad"] == pytest.approx(0.1)


def test_object_outline_matches_the_env_at_the_end():
    episode = run_expert_episode("paper_concave", "velocity", 0, transport_steps=5)
    start, end = episode.start, episode.end
    assert np.hypot(*(end.object_pose[:2] - start.object_pose[:2])) > 1e-3  # it moved
    # The figures draw the object from its initial corners and the logged (x, y, phi): that has to
    # be the env's own outline.
    np.testing.assert_allclose(plots.object_outline(start.object_vertices, start.object_pose[:2], end.object_pose),
                               end.object_vertices, atol=1e-9)


def test_object_outline_rotates_counter_clockwise_about_the_centroid():
    square = np.array([[1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0]])
    moved = plots.object_outline(square, (1.5, 0.5), (3.0, 4.0, np.pi / 2))
    np.testing.assert_allclose(moved, [[3.5, 3.5], [3.5, 4.5], [2.5, 4.5], [2.5, 3.5]], atol=1e-12)


def test_phase_runs_split_at_every_change():
    assert plots.phase_runs(["a", "a", "b", "a"]) == [("a", 0, 2), ("b", 2, 3), ("a", 3, 4)]
    assert plots.phase_runs([]) == []


def test_env_mode_rejects_bad_action_modes(tmp_path):
    with pytest.raises(ValueError, match="action_mode"):
        reproduce_paper.run_env_mode(tmp_path, "force")
    with pytest.raises(SystemExit):
        reproduce_paper.main(["--out", str(tmp_path), "--action-mode", "velocity"])
