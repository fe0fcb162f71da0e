"""The kinematic sliding-mode controller (Eqs. 26-35) and the tuned preset's tracking."""

import dataclasses
import math

import numpy as np
import pytest

from controllers.kinematic import KinematicParams, kinematic_smc, switching_functions, tracking_error
from envs.transport.angles import wrap_angle
from controllers.presets import PAPER, TUNED
from envs.transport.params import PAPER_ROBOT
from envs.unicycle import integrate_unicycle
from experiments.reproduce_paper import simulate_tracking

V_MAX, OMEGA_MAX = PAPER_ROBOT.v_max, PAPER_ROBOT.omega_max


def circle_reference(radius=0.5, speed=0.05, centre=(0.0, 0.5)):
    """Counter-clockwise circle starting at (centre_x, centre_y - radius) heading +x."""
    rate = speed / radius

    def reference(t):
        phase = rate * t
        pose = np.array([[centre[0] + radius * np.sin(phase), centre[1] - radius * np.cos(phase), wrap_angle(phase)]])
        return pose, np.array([speed]), np.array([rate]), np.array([0.0])

    return reference


def figure_eight_reference(size=0.5, period=80.0):
    """Lemniscate of Gerono x = a sin(wt), y = a sin(wt) cos(wt); speed 0.026-0.056 m/s."""
    w = 2.0 * np.pi / period

    def reference(t):
        x, y = size * np.sin(w * t), size * np.sin(w * t) * np.cos(w * t)
        dx, dy = size * w * np.cos(w * t), size * w * np.cos(2 * w * t)
        ddx, ddy = -size * w * w * np.sin(w * t), -2 * size * w * w * np.sin(2 * w * t)
        v = np.hypot(dx, dy)
        pose = np.array([[x, y, np.arctan2(dy, dx)]])
        return pose, np.array([v]), np.array([(dx * ddy - dy * ddx) / v**2]), np.array([(dx * ddx + dy * ddy) / v])

    return reference


def test_tracking_error_by_hand():
    pose = np.array([[1.0, 2.0, np.pi / 2], [0.0, 0.0, 0.0]])
    ref = np.array([[1.0, 3.0, np.pi / 2 + 0.1], [-1.0, 2.0, 2 * np.pi - 0.1]])
    err = tracking_error(pose, ref)
    # Robot 0 faces +y, the reference is 1 m straight ahead; robot 1 faces +x, the reference
    # is 1 m behind and 2 m to the left, heading error 2 pi - 0.1 wraps to -0.1.
    np.testing.assert_allclose(err, [[1.0, 0.0, 0.1], [-1.0, 2.0, -0.1]], atol=1e-12)
    np.testing.assert_allclose(tracking_error(pose[1], ref[1]), err[1], atol=0)


def test_error_dynamics_match_finite_differences():
    # The robot drives the figure-eight, the reference the circle (both analytic); Eq. 27 with
    # their (v, omega) must equal the central difference of the Eq. 26 error.
    robot, ref = figure_eight_reference(size=0.7, period=50.0), circle_reference(radius=0.4, speed=0.06)
    h = 1e-4
    worst = 0.0
    for t in np.linspace(0.5, 40.0, 60):
        e_minus = tracking_error(robot(t - h)[0], ref(t - h)[0])[0]
        e_plus = tracking_error(robot(t + h)[0], ref(t + h)[0])[0]
        numeric = (e_plus - e_minus) / (2 * h)
        numeric[2] = wrap_angle(e_plus[2] - e_minus[2]) / (2 * h)
        x_e, y_e, theta_e = tracking_error(robot(t)[0], ref(t)[0])[0]
        _, v, omega, _ = robot(t)
        _, v_w, omega_w, _ = ref(t)
        analytic = np.array(
            [omega[0] * y_e - v[0] + v_w[0] * np.cos(theta_e), -omega[0] * x_e + v_w[0] * np.sin(theta_e), omega_w[0] - omega[0]]
        )
        worst = max(worst, float(np.abs(numeric - analytic).max()))
    assert worst < 1e-7


def _kinematic_closed_loop(params, reference, offset, duration, dt):
    """Pure kinematic plant (Eq. 1) driven by Eq. 34 at a fine control step dt."""
    pose = reference(0.0)[0] + np.asarray(offset)
    lyapunov, unsaturated = [], []
    for k in range(int(round(duration / dt))):
        ref_pose, v_ref, omega_ref, vdot_ref = reference(k * dt)
        v, omega = kinematic_smc(pose, ref_pose, v_ref, omega_ref, vdot_ref, params, v_max=V_MAX, omega_max=OMEGA_MAX)
        s = switching_functions(pose, ref_pose, v_ref, params)
        lyapunov.append(0.5 * float((s**2).sum()))
        unsaturated.append(bool(np.all(np.abs(v) < V_MAX) and np.all(np.abs(omega) < OMEGA_MAX)))
        pose = integrate_unicycle(pose, v, omega, dt)
    return np.array(lyapunov), np.array(unsaturated)


@pytest.mark.parametrize("preset", [PAPER, TUNED], ids=lambda p: p.name)
@pytest.mark.parametrize("reference", [circle_reference(), figure_eight_reference()], ids=["circle", "eight"])
def test_lyapunov_function_does_not_increase(preset, reference):
    # Eq. 35: V1 = (s1^2 + s2^2)/2 is non-increasing wherever the command is unsaturated. The
    # check ignores V1 below 1e-6: the 0.01 s zero-order hold leaves a floor where the per-step
    # curvature error (~ v_w omega_w dt^2 / 2) balances the k s dt correction (V1 ~ 1e-8 seen).
    v1, unsaturated = _kinematic_closed_loop(preset.kinematic, reference, [[-0.03, 0.03, 0.1]], 20.0, 0.01)
    active = v1[:-1] > 1e-6
    checked = active & unsaturated[:-1]
    assert active.sum() > 500 and checked.sum() > 0.9 * active.sum()
    assert np.all(np.diff(v1)[checked] <= 0.0)
    if preset is TUNED:
        assert v1[-1] < 1e-6 * v1[0]
    else:  # the paper's gains: V1 only falls by a third in 20 s
        assert 0.4 * v1[0] < v1[-1] < 0.8 * v1[0]


def test_denominator_guard_keeps_omega_bounded_and_signed():
    # k_0 = 1, v_w = 1 m/s, y_E = 0: D = 1 + x_E, zero when the robot is 1 m ahead of its reference.
    params = KinematicParams(lateral_gain=1.0, denominator_floor=0.1)
    omega_w = 0.3  # s2 = 0, so the numerator of Eq. 34 is exactly omega_w
    for ahead, expected in ((1.0, 3.0), (1.0 - 1e-9, 3.0), (1.0 + 1e-9, -3.0), (1.05, -3.0), (0.5, 0.6), (1.5, -0.6)):
        pose = np.array([[ahead, 0.0, 0.0]])
        _, omega = kinematic_smc(pose, np.zeros((1, 3)), np.ones(1), np.full(1, omega_w), np.zeros(1), params,
                                 v_max=1e6, omega_max=1e6)
        assert np.isfinite(omega[0])
        assert omega[0] == pytest.approx(expected, rel=1e-6)


def test_commands_saturate_and_accept_single_robot_input():
    rng = np.random.default_rng(3)
    pose = rng.uniform(-2.0, 2.0, (200, 3))
    ref = rng.uniform(-2.0, 2.0, (200, 3))
    params = TUNED.kinematic
    v, omega = kinematic_smc(pose, ref, np.full(200, 0.05), np.zeros(200), np.zeros(200), params,
                             v_max=V_MAX, omega_max=OMEGA_MAX)
    assert v.shape == omega.shape == (200,)
    assert np.abs(v).max() == pytest.approx(V_MAX) and np.abs(omega).max() == pytest.approx(OMEGA_MAX)
    v0, omega0 = kinematic_smc(pose[7], ref[7], 0.05, 0.0, 0.0, params, v_max=V_MAX, omega_max=OMEGA_MAX)
    assert (float(v0), float(omega0)) == (v[7], omega[7])
    # the limits are the caller's (the robot's), not the gains': doubled limits, doubled caps
    v2, omega2 = kinematic_smc(pose, ref, np.full(200, 0.05), np.zeros(200), np.zeros(200), params,
                               v_max=2 * V_MAX, omega_max=2 * OMEGA_MAX)
    assert np.abs(v2).max() == pytest.approx(2 * V_MAX) and np.abs(omega2).max() == pytest.approx(2 * OMEGA_MAX)


def test_on_reference_command_is_the_feed_forward():
    pose = np.array([[0.3, -0.2, 0.4], [1.0, 1.0, -2.0]])
    v, omega = kinematic_smc(pose, pose, np.array([0.05, 0.02]), np.array([0.1, -0.2]), np.array([0.01, 0.0]), TUNED.kinematic,
                             v_max=V_MAX, omega_max=OMEGA_MAX)
    np.testing.assert_allclose(v, [0.05, 0.02], atol=1e-15)
    np.testing.assert_allclose(omega, [0.1, -0.2], atol=1e-15)


def test_bad_input_raises():
    with pytest.raises(ValueError, match="shape"):
        kinematic_smc(np.zeros((3, 3)), np.zeros((2, 3)), 0.05, 0.0, 0.0, PAPER.kinematic, v_max=V_MAX, omega_max=OMEGA_MAX)
    with pytest.raises(ValueError, match="v_max"):
        kinematic_smc(np.zeros(3), np.zeros(3), 0.05, 0.0, 0.0, PAPER.kinematic, v_max=0.0, omega_max=OMEGA_MAX)
    with pytest.raises(ValueError, match="omega_max"):
        kinematic_smc(np.zeros(3), np.zeros(3), 0.05, 0.0, 0.0, PAPER.kinematic, v_max=V_MAX, omega_max=math.inf)
    with pytest.raises(ValueError, match="denominator_floor"):
        KinematicParams(denominator_floor=1.5)
    with pytest.raises(ValueError, match="fuzzy_s1"):
        dataclasses.replace(PAPER.kinematic, fuzzy_s1=0.3)


@pytest.mark.parametrize(
    "reference, duration",
    [(circle_reference(), 40.0), (figure_eight_reference(), 80.0)],
    ids=["circle", "eight"],
)
def test_tuned_preset_converges_from_an_offset_start(reference, duration):
    # Full cascade (Eq. 34 -> Eq. 41 -> plant, torque held 0.1 s over 0.01 s substeps) from
    # 6 cm behind, 8 cm to the left and 0.3 rad off. Bound: over the last quarter of the run the
    # position error stays under 1 mm and the heading error under 5 mrad.
    start = reference(0.0)[0] + np.array([[-0.06, 0.08, 0.3]])
    tuned = simulate_tracking(TUNED, reference, start, duration)
    err = tuned["world_error"][-len(tuned["time"]) // 4 :, 0]
    assert np.hypot(err[:, 0], err[:, 1]).max() < 1e-3
    assert np.abs(err[:, 2]).max() < 5e-3
    # The paper's gains do not correct the same offset: the error stays above 10 cm.
    paper = simulate_tracking(PAPER, reference, start, duration)["world_error"][-1, 0]
    assert np.hypot(paper[0], paper[1]) > 0.1
