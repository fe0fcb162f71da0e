"""The scripted expert solves the paper's runs and random scenarios, through the snapshot only."""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import numpy as np
import pytest

from controllers.expert import ExpertParams, ExpertPolicy
from controllers.planning.strategy import StrategyParams
from envs import transport_v1
from envs.transport.params import PAPER_ROBOT, RobotParams
from envs.transport.scenario import CircleObstacle

FAST_ROBOT = RobotParams(v_max=2 * PAPER_ROBOT.v_max, omega_max=2 * PAPER_ROBOT.omega_max)
"""The paper's robot with both speed limits doubled (0.16 m/s, 1.24 rad/s)."""


def run_expert(scenario: str, mode: str, seed: int = 0, env=None, robot: RobotParams = PAPER_ROBOT,
               params: ExpertParams = ExpertParams()):
    env = env or transport_v1.parallel_env(scenario=scenario, action_mode=mode, robot=robot)
    env.reset(seed=seed)
    policy = ExpertPolicy(env, params)
    info = {}
    while env.agents:
        actions, _ = policy.predict(None)
        _, _, _, _, infos = env.step({a: actions[i] for i, a in enumerate(env.possible_agents)})
        info = infos["robot_0"]
    return env, policy, info


@pytest.mark.parametrize("mode", ["torque", "velocity"])
@pytest.mark.parametrize("scenario", ["paper_convex", "paper_concave"])
def test_expert_solves_the_paper_runs(scenario, mode):
    env, policy, info = run_expert(scenario, mode)
    assert info["is_success"]
    snap = env.snapshot()
    assert snap.step < env.max_cycles and snap.collisions == 0
    assert policy.replans == 0 and [p.kind for p in policy.plans] == [
        "same_edge" if scenario == "paper_convex" else "notch"]
    errors = np.array(policy.transport_errors)
    # Transport-phase tracking: issue 15's goal is every robot at 5 mm RMS or less (the paper's
    # Figs. 7-9 show about 5 mm for the leader); measured 0.2-1.2 mm, with peaks of 1.3-5.3 mm.
    assert np.all(np.sqrt(np.mean(errors**2, axis=0)) <= 0.005)
    assert errors.max() < 0.01
    # The approach really happened: the robots started away from their proper points.
    assert np.hypot(*(np.array(env.scenario.robots)[:, :2] - policy.plans[0].proper_points).T).min() > 0.5


def test_the_load_feed_forward_is_what_keeps_the_followers_on_their_reference():
    # Torque mode, paper_convex: without the feed-forward of the object's Coulomb load the
    # followers stand still against its static friction for the first 1-2 s of the push and
    # fall about 4 cm behind (round 3's 10.6 mm RMS); with it they stay within a few mm.
    _, fed, info = run_expert("paper_convex", "torque")
    _, unfed, unfed_info = run_expert("paper_convex", "torque", params=ExpertParams(load_feedforward=0.0))
    assert info["is_success"] and unfed_info["is_success"]
    followers = [i for i, role in enumerate(fed.plans[0].roles) if role != 0]
    assert np.array(fed.transport_errors)[:, followers].max() < 0.01
    assert np.array(unfed.transport_errors)[:, followers].max() > 0.03
    # velocity mode ignores it: the env's wheel servo carries the load
    _, v_fed, _ = run_expert("paper_convex", "velocity")
    _, v_unfed, _ = run_expert("paper_convex", "velocity", params=ExpertParams(load_feedforward=0.0))
    np.testing.assert_array_equal(np.array(v_fed.transport_errors), np.array(v_unfed.transport_errors))


@pytest.mark.parametrize("mode", ["velocity", "torque"])
@pytest.mark.parametrize("scenario", ["paper_convex", "paper_concave"])
def test_doubled_speed_limits_reach_the_expert_and_its_controllers(scenario, mode):
    # With v_max = 0.16 m/s and omega_max = 1.24 rad/s every reference, the kinematic SMC's
    # saturation and the velocity-mode action scale are the robot's: the expert solves both paper
    # runs in both modes, with the same single plan, clearly sooner than at the paper's limits
    # (measured 42.7 s against 61.3 s convex, 62.3 s against 100.4 s concave, in both modes;
    # the references' acceleration bounds keep it from halving).
    # Torque mode needs no more than tau_max = 1 N m for it: the robots' top speed is not the
    # limit, the 0.02 m/s^2 transport acceleration is.
    base_env, base, base_info = run_expert(scenario, mode)
    env, policy, info = run_expert(scenario, mode, robot=FAST_ROBOT)
    assert base_info["is_success"] and info["is_success"]
    snap = env.snapshot()
    assert snap.robot_params == FAST_ROBOT and snap.collisions == 0 and policy.replans == 0
    assert [p.kind for p in policy.plans] == [p.kind for p in base.plans]
    assert snap.time < 0.8 * base_env.snapshot().time
    # The commands really use the doubled limits: above the paper's 0.08 m/s, never above 0.16.
    speeds = np.abs(np.array([row["command"][:, 0] for row in policy.log]))
    assert speeds.max() > 1.2 * PAPER_ROBOT.v_max and speeds.max() <= FAST_ROBOT.v_max + 1e-12


@pytest.mark.slow
def test_expert_solves_a_sample_of_unseen_random_scenarios():
    # Seeds 5000-5009 were never used in development (docs/expert.md: 0-299 were). An episode is
    # deterministic (same seed, same result), so the count is exact.
    solved = [bool(run_expert("random", "torque", seed)[2].get("is_success", False)) for seed in range(5000, 5010)]
    assert solved == [True] * 10, solved


class SnapshotOnly:
    """An env stand-in that offers nothing but ``snapshot()``: any other attribute is an error."""

    def __init__(self, env):
        object.__setattr__(self, "_env", env)

    def snapshot(self):
        return self._env.snapshot()

    @property
    def unwrapped(self):
        return self

    def __getattr__(self, name):
        raise AttributeError(f"the expert read env.{name}, which is not the snapshot interface")


def test_expert_reads_nothing_but_the_snapshot():
    env = transport_v1.parallel_env(scenario="paper_concave", action_mode="torque")
    twin = transport_v1.parallel_env(scenario="paper_concave", action_mode="torque")
    for e in (env, twin):
        e.reset(seed=0)
    fenced, plain = ExpertPolicy(SnapshotOnly(env)), ExpertPolicy(twin)
    for _ in range(600):  # approach and the start of transport
        a, _ = fenced.predict(None)
        b, _ = plain.predict(None)
        assert np.array_equal(a, b)
        env.step({n: a[i] for i, n in enumerate(env.possible_agents)})
        twin.step({n: b[i] for i, n in enumerate(twin.possible_agents)})
    assert fenced.phase == "transport"


def test_expert_imports_no_simulator():
    code = "import sys, controllers.expert; assert 'pymunk' not in sys.modules and 'pygame' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_predict_has_sb3_shape_and_resets_on_episode_start():
    env = transport_v1.parallel_env(scenario="paper_convex", action_mode="velocity")
    obs, _ = env.reset(seed=0)
    policy = ExpertPolicy(env)
    batch = np.stack([obs[a] for a in env.possible_agents])
    actions, state = policy.predict(batch, state="kept", episode_start=np.array([True, True, True]))
    assert actions.shape == (3, 2) and actions.dtype == np.float32 and np.all(np.abs(actions) <= 1)
    assert state == "kept" and policy.phase == "approach" and len(policy.plans) == 1
    for _ in range(5):
        env.step({a: actions[i] for i, a in enumerate(env.possible_agents)})
        actions, _ = policy.predict(batch)
    env.reset(seed=0)
    policy.predict(batch, episode_start=True)
    assert len(policy.plans) == 1 and len(policy.log) == 1


def test_expert_params_are_validated():
    with pytest.raises(ValueError, match="preset"):
        ExpertParams(preset="fast")
    with pytest.raises(ValueError, match="drift_distance"):
        ExpertParams(drift_distance=0.0)
    with pytest.raises(ValueError, match="load_feedforward"):
        ExpertParams(load_feedforward=float("nan"))
    with pytest.raises(ValueError, match="strategy"):
        ExpertParams(strategy={"resolution": 0.05})
    with pytest.raises(ValueError, match="StrategyParams.resolution"):
        ExpertParams(strategy=StrategyParams(resolution=0.0))
    with pytest.raises(TypeError, match="snapshot"):
        ExpertPolicy(object())


def test_expert_replans_when_the_object_is_shoved_off_its_reference():
    # Mid-transport, the object is knocked 0.3 m sideways (a disturbance no plan foresaw): the
    # expert notices the drift, plans again from where things are, and still succeeds.
    env = transport_v1.parallel_env(scenario="paper_concave", action_mode="velocity")
    env.reset(seed=0)
    policy = ExpertPolicy(env)
    shoved = False
    info = {}
    while env.agents:
        actions, _ = policy.predict(None)
        _, _, _, _, infos = env.step({a: actions[i] for i, a in enumerate(env.possible_agents)})
        info = infos["robot_0"]
        if not shoved and policy.phase == "transport" and env.snapshot().time > 70.0:
            body = env.unwrapped.world.object_body
            body.position = (body.position.x + 0.3, body.position.y)
            shoved = True
    assert shoved and info["is_success"]
    assert policy.replans >= 1 and any("object drift" in why for _, why in policy.replan_reasons)
    assert len(policy.plans) >= 2


@pytest.mark.parametrize("hold", [None, 0.05])
def test_the_reference_hold_waits_for_a_robot_that_does_not_move(hold):
    # Robots that never move: the paper's time-indexed approach reference runs away from them;
    # with reference_hold its clock stops once a robot lags by more than the hold distance.
    env = transport_v1.parallel_env(scenario="paper_convex", action_mode="velocity")
    expert = ExpertPolicy(env, ExpertParams(reference_hold=hold))
    env.reset(seed=0)
    still = {a: np.zeros(2, np.float32) for a in env.possible_agents}
    errors = []
    for _ in range(150):
        rows = expert.reference(env.unwrapped.snapshot())
        errors.append(np.hypot(*(env.unwrapped.snapshot().robot_poses[:, :2] - rows[:, :2]).T).max())
        env.step(still)
    assert expert.phase == "approach"
    if hold is None:
        assert max(errors) > 0.3
    else:
        # the clock stops one step after the error passes the hold: at most one step's travel beyond it
        assert hold < max(errors) <= hold + PAPER_ROBOT.v_max * 0.1 + 1e-9
    with pytest.raises(ValueError, match="ExpertParams.reference_hold must be None or finite and > 0"):
        ExpertParams(reference_hold=0.0)


def test_backing_off_stops_short_of_walls_and_obstacles():
    """A back-off drives the robots next to the object straight away from it, unless that way
    runs into a wall or an obstacle (round 5 drove a leader into the wall on velocity-mode
    seed 291): the robot stops where, ``backoff_clearance`` further on, its disc would touch."""
    env = transport_v1.parallel_env(scenario="paper_convex")
    env.reset(seed=0)
    policy = ExpertPolicy(env)
    R, v_back = PAPER_ROBOT.radius, policy.params.backoff_speed * PAPER_ROBOT.v_max
    square = ((5.2, 3.0), (5.6, 3.0), (5.6, 3.4), (5.2, 3.4))
    snap = env.unwrapped.snapshot()

    def command(poses, obstacles=()):
        return policy.backoff_command(dataclasses.replace(snap, robot_poses=np.asarray(poses, dtype=float),
                                                          object_vertices=square, obstacles=tuple(obstacles),
                                                          arena=(6.0, 6.0)))[0]

    # robot 0 right of the object facing the right wall, robot 1 left of it facing the object
    # (so it reverses away), robot 2 far off (stands still)
    v = command([[5.77, 3.2, 0.0], [5.05, 3.2, 0.0], [2.0, 2.0, 0.0]])
    assert v == pytest.approx([v_back, -v_back, 0.0])
    # 0.18 m from the wall: 5 cm further its disc would be 0.13 m from it, so robot 0 stops
    v = command([[5.82, 3.2, 0.0], [5.05, 3.2, 0.0], [2.0, 2.0, 0.0]])
    assert v == pytest.approx([0.0, -v_back, 0.0])
    # an obstacle behind robot 1 stops it too
    disc = CircleObstacle((4.82, 3.2), 0.04)  # 4 cm from robot 1's disc now, -1 cm after 5 cm more
    v = command([[5.77, 3.2, 0.0], [5.05, 3.2, 0.0], [2.0, 2.0, 0.0]], [disc])
    assert v == pytest.approx([v_back, 0.0, 0.0])
    with pytest.raises(ValueError, match="backoff_clearance"):
        ExpertParams(backoff_clearance=0.0)
