"""Bad input to step() raises, names the agent and the problem, and changes nothing."""

from __future__ import annotations

import numpy as np
import pytest

from envs import transport_v1
from envs.transport.env import TransportEnv
from envs.transport.families import PushScenarioParams
from envs.transport.generator import DEFAULT_RANDOM_PARAMS, RandomScenarioParams
from tests.conftest import open_scenario

GOOD = {"robot_0": np.array([0.3, -0.2]), "robot_1": np.array([0.5, 0.5]), "robot_2": np.array([-0.1, 0.4])}


def with_action(agent, action):
    actions = dict(GOOD)
    actions[agent] = action
    return actions


BAD = [
    ("nan", with_action("robot_1", np.array([np.nan, 0.0])), ValueError, "robot_1.*NaN or inf"),
    ("inf", with_action("robot_2", np.array([0.0, np.inf])), ValueError, "robot_2.*NaN or inf"),
    ("shape", with_action("robot_0", np.zeros(3)), ValueError, r"robot_0.*shape \(3,\)"),
    ("scalar", with_action("robot_0", 0.5), ValueError, r"robot_0.*shape \(\)"),
    ("text", with_action("robot_2", "fast"), ValueError, "robot_2.*not a numeric"),
    # Numbers as text were parsed (np.array(["0.5", "1"], dtype=float)); complex lost its
    # imaginary part.
    ("numeric strings", with_action("robot_0", ["0.5", "1"]), ValueError, "robot_0.*not a numeric.*dtype <U"),
    ("string array", with_action("robot_1", np.array(["0.5", "1"])), ValueError, "robot_1.*not a numeric.*dtype <U"),
    ("bytes", with_action("robot_2", [b"0.5", b"1"]), ValueError, r"robot_2.*not a numeric.*dtype \|S"),
    ("complex", with_action("robot_1", np.array([0.5 + 0.5j, 0.0])), ValueError, "robot_1.*not a numeric.*complex128"),
    ("complex list", with_action("robot_0", [0.5, 1j]), ValueError, "robot_0.*not a numeric.*complex"),
    ("unknown", {**GOOD, "robot_9": np.zeros(2)}, KeyError, "unknown agent 'robot_9'"),
    ("missing", {k: v for k, v in GOOD.items() if k != "robot_1"}, KeyError, "robot_1"),
]


@pytest.mark.parametrize("mode", ["torque", "velocity"])
@pytest.mark.parametrize("name,actions,error,match", BAD, ids=[b[0] for b in BAD])
def test_bad_action_raises_and_leaves_state_untouched(name, actions, error, match, mode):
    env = transport_v1.parallel_env(scenario="paper_concave", action_mode=mode)
    twin = transport_v1.parallel_env(scenario="paper_concave", action_mode=mode)
    for e in (env, twin):
        e.reset(seed=0)
        e.step(GOOD)
    with pytest.raises(error, match=match):
        env.step(actions)
    # The next valid step gives exactly what it would have given.
    a = env.step(GOOD)
    b = twin.step(GOOD)
    for x, y in zip(a[0].values(), b[0].values()):
        assert np.array_equal(x, y)
    assert a[1] == b[1]
    assert env.snapshot().step == 2


def test_step_before_reset_raises():
    env = transport_v1.parallel_env()
    with pytest.raises(RuntimeError, match="before reset"):
        env.step(GOOD)
    with pytest.raises(RuntimeError, match="before reset"):
        env.snapshot()


def test_step_after_episode_end_raises():
    env = transport_v1.parallel_env(scenario="paper_convex", max_cycles=3)
    env.reset(seed=0)
    for _ in range(3):
        _, _, _, truncations, _ = env.step(GOOD)
    assert all(truncations.values()) and env.agents == []
    with pytest.raises(RuntimeError, match="episode ended"):
        env.step(GOOD)
    env.reset()
    assert env.agents == ["robot_0", "robot_1", "robot_2"]


def test_non_dict_actions_rejected():
    env = transport_v1.parallel_env()
    env.reset(seed=0)
    with pytest.raises(TypeError, match="dict"):
        env.step([GOOD["robot_0"]] * 3)


def test_invalid_scenario_raises_at_construction():
    with pytest.raises(ValueError, match="robots"):
        transport_v1.parallel_env(scenario=open_scenario(robots=[[1.0, 1.0, 0.0], [1.1, 1.0, 0.0], [1.0, 4.0, 0.0]]))
    with pytest.raises(ValueError, match="unknown key"):
        transport_v1.parallel_env(scenario={**open_scenario(), "wind": 3})
    with pytest.raises(ValueError):
        transport_v1.parallel_env(scenario="no_such_scenario")


def test_generator_params_are_checked_and_need_the_random_scenario():
    with pytest.raises(TypeError, match="generator for scenario 'random' must be a RandomScenarioParams or None, "
                                        "got dict"):
        transport_v1.parallel_env(scenario="random", generator={"max_obstacles": 0})
    # Each family takes its own params type.
    with pytest.raises(TypeError, match="generator for scenario 'push' must be a PushScenarioParams or None, "
                                        "got RandomScenarioParams"):
        transport_v1.parallel_env(scenario="push", generator=RandomScenarioParams())
    with pytest.raises(TypeError, match="generator for scenario 'random' must be a RandomScenarioParams"):
        transport_v1.parallel_env(scenario="random", generator=PushScenarioParams())
    # Given with a fixed scenario they would be silently unused: an error instead.
    with pytest.raises(ValueError, match="generator params apply only to a scenario family.*'paper_convex'"):
        transport_v1.parallel_env(scenario="paper_convex", generator=RandomScenarioParams())
    with pytest.raises(ValueError, match="generator params apply only.*a dict"):
        transport_v1.parallel_env(scenario=open_scenario(), generator=DEFAULT_RANDOM_PARAMS)
    # Bad params fail in their own dataclass, naming the field.
    with pytest.raises(ValueError, match="RandomScenarioParams.max_obstacles"):
        transport_v1.parallel_env(scenario="random", generator=RandomScenarioParams(max_obstacles=-1))


def test_int_float32_and_list_actions_are_accepted_with_the_same_bits():
    # The fast path no longer converts with dtype=float (which parsed text): real-number
    # actions of any int or float dtype give exactly the float64 step they gave before.
    env = transport_v1.parallel_env(scenario="paper_concave")
    twin = transport_v1.parallel_env(scenario="paper_concave")
    env.reset(seed=0)
    twin.reset(seed=0)
    f32 = {a: np.array([0.3, -0.7], dtype=np.float32) for a in GOOD}
    mixed = {"robot_0": np.array([0.3, -0.7], dtype=np.float32), "robot_1": [float(np.float32(0.3)), float(np.float32(-0.7))],
             "robot_2": np.array([0.3, -0.7], dtype=np.float32).astype(float)}
    a = env.step(f32)
    b = twin.step(mixed)
    assert all(np.array_equal(a[0][k], b[0][k]) for k in GOOD) and a[1] == b[1]
    a = env.step({k: np.array([1, -1], dtype=np.int64) for k in GOOD})
    b = twin.step({k: [1.0, -1.0] for k in GOOD})
    assert all(np.array_equal(a[0][k], b[0][k]) for k in GOOD) and a[1] == b[1]
    a = env.step({k: np.array([3, 0], dtype=np.uint8) for k in GOOD})  # clipped to [1, 0]
    b = twin.step({k: [1.0, 0.0] for k in GOOD})
    assert all(np.array_equal(a[0][k], b[0][k]) for k in GOOD) and a[1] == b[1]
    # Bools are 0 and 1 (NumPy's reading), alone or mixed, in the parallel and the AEC form.
    a = env.step({"robot_0": np.array([True, False]), "robot_1": [1.0, True], "robot_2": [False, 1]})
    b = twin.step({"robot_0": [1.0, 0.0], "robot_1": [1.0, 1.0], "robot_2": [0.0, 1.0]})
    assert all(np.array_equal(a[0][k], b[0][k]) for k in GOOD) and a[1] == b[1]
    assert TransportEnv.validate_action("robot_0", [True, False]).tolist() == [1.0, 0.0]


# ---------------------------------------------------------------------------- AEC


def aec_state(env) -> tuple:
    """What a rejected action must leave alone: the selected agent, the stored actions, the
    world (its snapshot), the cumulative rewards."""
    aec = env.env  # TransportAEC under the order-enforcing wrapper
    snap = env.unwrapped.snapshot()
    stored = {a: np.array(v).tolist() for a, v in aec._actions.items() if v is not None}
    world = (snap.robot_poses.tolist(), snap.robot_velocities.tolist(), snap.object_pose.tolist(),
             snap.object_velocity.tolist(), snap.step)
    return env.agent_selection, stored, world, dict(env._cumulative_rewards)


def aec_run(bad=None, cycles=6, mode="torque"):
    """Steps ``cycles`` full cycles of GOOD on the AEC env; ``bad`` = (cycle, agent, action)
    is tried first on that turn, must raise naming the agent and change nothing. Returns the
    trajectory (observations, rewards, terminations per turn) as bytes and numbers."""
    env = transport_v1.env(scenario="paper_concave", action_mode=mode)
    env.reset(seed=3)
    trajectory = []
    for cycle in range(cycles):
        for agent in list(env.agents):
            assert env.agent_selection == agent
            if bad is not None and bad[:2] == (cycle, agent):
                before = aec_state(env)
                for _ in range(2):  # every retry raises alike, and changes nothing
                    with pytest.raises(ValueError, match=f"^{agent}: "):
                        env.step(bad[2])
                    assert aec_state(env) == before
            env.step(GOOD[agent])
            obs, reward, term, trunc, _ = env.last()
            trajectory.append((env.agent_selection, obs.tobytes(), reward, term, trunc))
    return trajectory


@pytest.mark.parametrize("mode", ["torque", "velocity"])
@pytest.mark.parametrize("agent", ["robot_0", "robot_1", "robot_2"])
def test_aec_nan_raises_on_its_own_turn_and_the_episode_goes_on(agent, mode):
    # Before: the NaN was stored and raised on a later turn, on every retry (episode lost).
    clean = aec_run(mode=mode)
    retried = aec_run(bad=(2, agent, np.array([np.nan, 0.0])), mode=mode)
    assert retried == clean  # bitwise: observations as bytes, rewards as floats


@pytest.mark.parametrize("name,action,match", [
    ("numeric strings", ["0.5", "1"], "not a numeric.*dtype <U"),
    ("bytes", [b"0.5", b"1"], r"not a numeric.*dtype \|S"),
    ("complex", np.array([0.5 + 0.5j, 0.0]), "not a numeric.*complex128"),
    ("shape", np.zeros(3), r"shape \(3,\)"),
    ("inf", [0.0, -np.inf], "NaN or inf"),
    ("text", "fast", "not a numeric"),
], ids=lambda v: v if isinstance(v, str) else None)
def test_aec_rejects_bad_actions_on_their_turn(name, action, match):
    clean = aec_run(cycles=3)
    assert aec_run(bad=(1, "robot_1", action), cycles=3) == clean
    env = transport_v1.env(scenario="paper_convex")
    env.reset(seed=0)
    with pytest.raises(ValueError, match=f"robot_0: .*{match}"):
        env.step(action)


def test_aec_stores_a_copy_of_the_checked_action():
    # Changing the caller's array after its turn cannot poison the joint action.
    env = transport_v1.env(scenario="paper_concave")
    twin = transport_v1.env(scenario="paper_concave")
    for e in (env, twin):
        e.reset(seed=0)
    action = np.array([0.3, -0.2])
    env.step(action)
    action[:] = np.nan
    twin.step(np.array([0.3, -0.2]))
    for e in (env, twin):
        e.step(GOOD["robot_1"])
        e.step(GOOD["robot_2"])
    assert np.array_equal(env.last()[0], twin.last()[0])


def test_aec_dead_agents_step_none():
    env = transport_v1.env(scenario="paper_convex", max_cycles=2)
    env.reset(seed=0)
    for _ in range(6):
        env.step(GOOD[env.agent_selection])
    assert all(env.truncations.values())
    while env.agents:
        assert env.truncations[env.agent_selection]
        env.step(None)
    assert env.agents == []


# ---------------------------------------------------------------------------- extreme scenarios

PUSHED = {"arena": [6.0, 6.0],
          "object": {"vertices": [[2.0, 2.0], [2.6, 2.0], [2.6, 2.6], [2.0, 2.6]], "mass": 3.0, "friction": 0.4},
          "robots": [[1.84, 2.3, 0.0], [2.3, 1.84, np.pi / 2], [2.76, 2.3, np.pi]],  # 1 cm off the box
          "obstacles": [{"center": [4.0, 4.0], "radius": 0.3}], "goal": [4.0, 2.3]}
FAR = [[997.84, 998.3, 0.0], [998.3, 997.84, np.pi / 2], [998.76, 998.3, np.pi]]
EXTREMES = {
    "lightest": {"object": {**PUSHED["object"], "mass": 1e-3}},
    "heaviest": {"object": {**PUSHED["object"], "mass": 1e5}},
    "1000 kg": {"object": {**PUSHED["object"], "mass": 1e3}},
    "frictionless": {"object": {**PUSHED["object"], "friction": 0.0}},
    "heaviest, friction 10": {"object": {**PUSHED["object"], "mass": 1e5, "friction": 10.0}},
    "lightest, friction 10": {"object": {**PUSHED["object"], "mass": 1e-3, "friction": 10.0}},
    "dense": {"object": {"vertices": PUSHED["object"]["vertices"], "density": 2.5e5}},  # 90 t
    "heading 1e300 rad": {"robots": [[1.84, 2.3, 1e300]] + PUSHED["robots"][1:]},
    "1 mm^2 object": {"object": {"vertices": [[2.6, 2.3], [2.601, 2.3], [2.601, 2.301], [2.6, 2.301]], "mass": 3.0}},
    "obstacle radius 1e-300 m": {"obstacles": [{"center": [1.84, 2.8], "radius": 1e-300}]},
    "1 km arena, far corner": {"arena": [1000.0, 1000.0], "robots": FAR, "goal": [990.0, 990.0], "obstacles": [],
                               "object": {"vertices": [[998.0, 998.0], [998.6, 998.0], [998.6, 998.6], [998.0, 998.6]]}},
    "goal_tolerance 1e-300 m": {"goal_tolerance": 1e-300},
}


@pytest.mark.parametrize("mode", ["torque", "velocity"])
@pytest.mark.parametrize("case", sorted(EXTREMES))
def test_scenarios_at_the_ends_of_the_ranges_stay_finite(case, mode):
    # Robots pushing into the object at full command for 5 s: every value stays finite.
    env = transport_v1.parallel_env(scenario={**PUSHED, **EXTREMES[case]}, action_mode=mode)
    env.reset(seed=0)
    for _ in range(50):
        obs, rewards, *_ = env.step({a: np.array([1.0, 0.3]) for a in env.agents})
        assert all(np.isfinite(o).all() for o in obs.values()) and np.isfinite(list(rewards.values())).all()
        assert np.isfinite(env.state()).all()
        assert all(np.isfinite(v).all() for v in (*env.world.object_state(), *env.world.robot_state()))
