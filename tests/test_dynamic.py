"""The adaptive integral sliding-mode torque controller (Eqs. 37-44) and the numpy plant."""

import dataclasses

import numpy as np
import pytest

from controllers.dynamic import AdaptiveISMC, DynamicParams, inverse_input_matrix, inverse_torque_matrix
from controllers.presets import PAPER, TUNED
from envs.transport.params import PAPER_ROBOT, PLAUSIBLE_ROBOT
from envs.unicycle import UnicyclePlant, integrate_unicycle

DT = 0.1  # the paper's control period [s]


def velocity_profile(t):
    """A V_d profile per robot (v [m/s], omega [rad/s]) within the paper's limits."""
    return np.array(
        [
            [0.05 * np.sin(0.2 * t) + 0.02, 0.3 * np.sin(0.3 * t)],
            [0.06, -0.2],
            [0.04 * np.cos(0.5 * t), 0.5 * np.cos(0.15 * t)],
        ]
    )


def bounded_disturbance(t, pose, velocity):
    """tau_d: 2 N +- 1 N along the heading and +-0.2 N m of yaw, the same on every robot."""
    return np.tile([2.0 + np.sin(1.3 * t), 0.2 * np.cos(0.7 * t)], (pose.shape[0], 1))


def run_velocity_loop(params, steps, mass_scale=1.0, inertia_scale=1.0, disturbance=None, robot=PAPER_ROBOT):
    plant = UnicyclePlant(robot, 3, substep=0.01, mass_scale=mass_scale, inertia_scale=inertia_scale, disturbance=disturbance)
    plant.reset(np.zeros((3, 3)))
    ctrl = AdaptiveISMC(params, robot=robot, n_robots=3)
    errors, torques, gains = [], [], []
    for k in range(steps):
        v_d = velocity_profile(k * DT)
        tau = ctrl.step(v_d, plant.velocity, DT)
        errors.append(v_d - plant.velocity)
        torques.append(tau)
        gains.append(ctrl.c_hat.copy())
        plant.step(tau, DT)
    return np.array(errors), np.array(torques), np.array(gains)


@pytest.mark.parametrize("robot", [PAPER_ROBOT, PLAUSIBLE_ROBOT], ids=["paper", "plausible"])
def test_inverse_input_matrix_inverts_eq_39(robot):
    r, b, m, inertia = robot.wheel_radius, robot.half_axle, robot.mass, robot.inertia
    a = np.array([[1 / m, 1 / m], [b / inertia, -b / inertia]]) / r
    np.testing.assert_allclose(inverse_input_matrix(robot) @ a, np.eye(2), atol=1e-12)
    # A positive yaw command drives the RIGHT wheel (column 0) forward harder than the left.
    ctrl = AdaptiveISMC(DynamicParams(eta=1.0, gamma=0.0), robot=robot, n_robots=1)
    tau = ctrl.step(np.array([[0.0, 0.1]]), np.zeros((1, 2)), DT)
    assert tau[0, 0] > 0 > tau[0, 1]


@pytest.mark.parametrize("robot", [PAPER_ROBOT, PLAUSIBLE_ROBOT], ids=["paper", "plausible"])
def test_inverse_torque_matrix_inverts_eq_3s_b(robot):
    r, b = robot.wheel_radius, robot.half_axle
    np.testing.assert_allclose(np.array([[1, 1], [b, -b]]) / r @ inverse_torque_matrix(robot), np.eye(2), atol=1e-12)


def test_a_known_load_fed_forward_removes_its_tracking_error():
    # A constant 8 N push load (an object's Coulomb friction) and 0.2 N m of yaw on every robot,
    # on a gentle V_d ramp that never saturates the wheels: fed forward as ``load`` it is
    # cancelled from the first step (the errors are those of the unloaded plant); without it
    # the robots fall behind while the integral builds up.
    force = np.tile([8.0, 0.2], (3, 1))

    def run(loaded, feed):
        plant = UnicyclePlant(PAPER_ROBOT, 3, substep=0.01, disturbance=(lambda t, p, v: force) if loaded else None)
        plant.reset(np.zeros((3, 3)))
        ctrl = AdaptiveISMC(TUNED.dynamic, robot=PAPER_ROBOT, n_robots=3)
        errors, torques = [], []
        for k in range(100):
            v_d = np.tile([min(0.004 * k, 0.06), 0.1 * np.sin(0.1 * k * DT)], (3, 1))
            torques.append(ctrl.step(v_d, plant.velocity, DT, load=force if feed else None))
            errors.append(v_d - plant.velocity)
            plant.step(torques[-1], DT)
        return np.abs(np.array(errors)).max(axis=(0, 1)), np.abs(np.array(torques)).max()

    (free, free_tau), (fed, fed_tau), (unfed, _) = run(False, False), run(True, True), run(True, False)
    assert fed_tau < PAPER_ROBOT.tau_max and free_tau < 0.5 * PAPER_ROBOT.tau_max  # no saturation
    np.testing.assert_allclose(fed, free, rtol=1e-9, atol=1e-12)
    assert unfed[0] > 0.02 and unfed[0] > 5 * fed[0]  # v error [m/s]
    with pytest.raises(ValueError, match="load"):
        AdaptiveISMC(TUNED.dynamic, robot=PAPER_ROBOT, n_robots=3).step(np.zeros((3, 2)), np.zeros((3, 2)), DT,
                                                                        load=np.zeros((3, 3)))


def test_equivalent_control_gives_the_held_torque_error_decay():
    # Without switching (c_hat = 0, gamma = 0) Eq. 41 on the nominal plant gives, with the
    # torque held over dt and a constant V_d, e_{k+1} = (1 - eta dt) e_k exactly.
    params = DynamicParams(eta=3.0, gamma=0.0)
    plant = UnicyclePlant(PAPER_ROBOT, 3, substep=0.01)
    plant.reset(np.zeros((3, 3)))
    ctrl = AdaptiveISMC(params, robot=PAPER_ROBOT, n_robots=3)
    v_d = np.array([[0.05, 0.2], [-0.03, 0.0], [0.0, -0.3]])
    errors = []
    for _ in range(6):
        errors.append(v_d - plant.velocity)
        plant.step(ctrl.step(v_d, plant.velocity, DT), DT)
    errors = np.array(errors)
    np.testing.assert_allclose(errors[1:], 0.7 * errors[:-1], atol=1e-12)


def test_tracks_with_mass_and_inertia_mismatch_and_disturbance():
    # +30% mass and inertia, tau_d of up to 3 N and 0.2 N m, torque held 0.1 s on a 0.01 s plant.
    # Bounds over the last 20 s of 40 s: |e_v| < 1 cm/s and |e_omega| < 5 mrad/s; c_hat stays in
    # [0, c_hat_max]; |tau| <= tau_max.
    errors, torques, gains = run_velocity_loop(TUNED.dynamic, 400, 1.3, 1.3, bounded_disturbance)
    late = np.abs(errors[200:])
    assert late[..., 0].max() < 1e-2
    assert late[..., 1].max() < 5e-3
    assert np.abs(torques).max() <= PAPER_ROBOT.tau_max
    assert np.all(gains >= 0.0) and np.all(gains <= TUNED.dynamic.c_hat_max)
    # The adaptation is what rejects it: with c_hat frozen at 0 the error is 10x larger.
    frozen = dataclasses.replace(TUNED.dynamic, c_hat_initial=0.0, gamma=0.0)
    frozen_errors, _, _ = run_velocity_loop(frozen, 400, 1.3, 1.3, bounded_disturbance)
    assert np.abs(frozen_errors[200:, :, 0]).max() > 10 * late[..., 0].max()


@pytest.mark.parametrize("scale", [0.7, 1.0, 1.3])
def test_tuned_held_torque_loop_is_stable_for_mass_mismatch(scale):
    # Zero-order hold of 0.1 s on the paper's robot with -30%..+30% mass and inertia: over the
    # last 15 s of 30 s, |e_v| < 2 mm/s and |e_omega| < 5 mrad/s.
    errors, torques, _ = run_velocity_loop(TUNED.dynamic, 300, scale, scale)
    late = np.abs(errors[150:])
    assert late[..., 0].max() < 2e-3 and late[..., 1].max() < 5e-3
    assert np.abs(torques).max() <= PAPER_ROBOT.tau_max


def test_paper_gains_leave_the_sign_term_bias():
    # The paper's surface starts at s(0) = e_V(0) and its switching gain c_hat <= c_hat_max is
    # small, so s stays away from 0 for seconds and c_hat sgn(s) acts as a bias: on the surface
    # of Eq. 41, de/dt = -eta e - c_hat sgn(s), so late errors sit near c_hat_max / eta.
    errors, _, gains = run_velocity_loop(PAPER.dynamic, 300)
    bias = PAPER.dynamic.c_hat_max / PAPER.dynamic.eta
    late = np.abs(errors[150:])
    assert late.max() < bias + 1e-3
    assert late[..., 1].max() > 0.5 * bias  # the bias is there on the omega channel of robot 2
    assert gains.max() == pytest.approx(PAPER.dynamic.c_hat_max)


def test_reset_restores_the_initial_state():
    ctrl = AdaptiveISMC(TUNED.dynamic, robot=PAPER_ROBOT, n_robots=3)
    first = [ctrl.step(velocity_profile(k * DT), np.zeros((3, 2)), DT) for k in range(5)]
    assert np.any(ctrl.c_hat != TUNED.dynamic.c_hat_initial)
    ctrl.reset()
    np.testing.assert_array_equal(ctrl.c_hat, TUNED.dynamic.c_hat_initial)
    again = [ctrl.step(velocity_profile(k * DT), np.zeros((3, 2)), DT) for k in range(5)]
    np.testing.assert_array_equal(np.array(first), np.array(again))


def test_leakage_and_projection_bound_c_hat():
    params = DynamicParams(eta=1.0, gamma=100.0, c_hat_max=0.3, leakage=0.5, boundary_layer_v=0.1, boundary_layer_omega=0.1)
    ctrl = AdaptiveISMC(params, robot=PAPER_ROBOT, n_robots=3)
    for _ in range(50):  # the robots never move: s grows without bound
        ctrl.step(np.full((3, 2), 0.05), np.zeros((3, 2)), DT)
    np.testing.assert_allclose(ctrl.c_hat, 0.3)
    for _ in range(20):  # on target: only leakage acts, c_hat <- c_hat (1 - sigma dt) when s = 0
        ctrl.integral[:] = 0.0
        ctrl.step(np.zeros((3, 2)), np.zeros((3, 2)), DT)
    np.testing.assert_allclose(ctrl.c_hat, 0.3 * 0.95**20, rtol=1e-12)


def test_bad_input_raises():
    ctrl = AdaptiveISMC(TUNED.dynamic, robot=PAPER_ROBOT, n_robots=3)
    with pytest.raises(ValueError, match="shape"):
        ctrl.step(np.zeros((2, 2)), np.zeros((3, 2)), DT)
    with pytest.raises(ValueError, match="dt"):
        ctrl.step(np.zeros((3, 2)), np.zeros((3, 2)), 0.0)
    with pytest.raises(ValueError, match="eta"):
        DynamicParams(eta=0.0, gamma=0.01)
    with pytest.raises(ValueError, match="c_hat_initial"):
        DynamicParams(eta=1.0, gamma=0.01, c_hat_initial=2.0, c_hat_max=1.0)
    with pytest.raises(ValueError, match="gamma"):
        DynamicParams(eta=1.0, gamma=-0.01)


def test_integrate_unicycle_is_the_exact_arc():
    pose = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, 0.5]])
    out = integrate_unicycle(pose, np.array([0.1, 0.2]), np.array([np.pi / 10, 0.0]), 10.0)
    # Robot 0: half a circle of radius v/omega = 1/pi m ends at (0, 2/pi) heading pi.
    np.testing.assert_allclose(out[0], [0.0, 2 / np.pi, np.pi], atol=1e-12)
    np.testing.assert_allclose(out[1], [1.0 + 2 * np.cos(0.5), 2.0 + 2 * np.sin(0.5), 0.5], atol=1e-12)


def test_plant_integrates_eq_3_with_mismatch_and_disturbance():
    def constant_disturbance(t, pose, velocity):
        return np.tile([1.0, 0.1], (2, 1))

    plant = UnicyclePlant(PAPER_ROBOT, 2, substep=0.01, mass_scale=1.3, inertia_scale=2.0, disturbance=constant_disturbance)
    plant.reset(np.zeros((2, 3)))
    tau = np.array([[0.5, 0.5], [0.4, -0.4]])
    plant.step(tau, 0.5)
    r, b = PAPER_ROBOT.wheel_radius, PAPER_ROBOT.half_axle
    m, inertia = 1.3 * PAPER_ROBOT.mass, 2.0 * PAPER_ROBOT.inertia
    expected = 0.5 * np.array([[(1.0 / r - 1.0) / m, -0.1 / inertia], [-1.0 / m, (0.8 * b / r - 0.1) / inertia]])
    np.testing.assert_allclose(plant.velocity, expected, atol=1e-12)
    assert plant.time == pytest.approx(0.5)
    # Robot 0 accelerates straight while the disturbing yaw torque turns it: x = a t^2 / 2 to 1e-4.
    assert plant.pose[0, 0] == pytest.approx(0.5 * expected[0, 0] * 0.5, rel=1e-4)
    plant.step(np.full((2, 2), 50.0), 0.1)  # clipped to tau_max = 1 N m
    assert plant.velocity[0, 0] - expected[0, 0] == pytest.approx(0.1 * (2.0 / r - 1.0) / m, rel=1e-12)
    with pytest.raises(ValueError, match="multiple of substep"):
        plant.step(tau, 0.105)
    with pytest.raises(ValueError, match="mass_scale"):
        UnicyclePlant(mass_scale=0.0)
