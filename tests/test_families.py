"""Scenario families (task tiers): push and push_turn draws, per-family episode lengths, reset
options, and the per-body contact penalty."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from controllers.planning import ranked_formations
from controllers.rollout import rollout
from envs import transport_v1
from envs.transport import families
from envs.transport.families import PUSH_PARAMS, PushScenarioParams, draw_scenario, push_scenario
from envs.transport.formation import PAPER_FORMATION
from envs.transport.params import PAPER_ROBOT
from envs.transport.scenario import load_scenario

R = PAPER_ROBOT.radius


def _draws(name, n=40):
    return [draw_scenario(name, np.random.default_rng(seed), robot_radius=R) for seed in range(n)]


@pytest.mark.parametrize("name", ["push", "push_turn"])
def test_push_draws_start_on_proper_points_facing_u(name):
    turns = []
    for sc in _draws(name):
        poly = shapely.Polygon(sc.object_vertices)
        robots = np.array(sc.robots)
        headings = robots[:, 2]
        assert np.ptp(headings) == 0.0  # one transport heading for all
        u = np.array([math.cos(headings[0]), math.sin(headings[0])])
        gaps = np.array([poly.distance(shapely.Point(x, y)) for x, y, _ in robots]) - R
        # the followers touch the object (their centres R outside an edge); the leader's disc
        # clears it; no two discs closer than k_min
        assert np.all(gaps >= -1e-9) and np.all(gaps[1:] <= 1e-6)
        apart = [math.dist(robots[a, :2], robots[b, :2]) for a, b in ((0, 1), (0, 2), (1, 2))]
        assert min(apart) >= 2 * R + PAPER_FORMATION.k_min - 1e-9
        # the followers are behind the centroid, the leader ahead, along u
        along = (robots[:, :2] - np.array(sc.object_centroid)) @ u
        assert along[0] > 0 and np.all(along[1:] < along[0])
        to_goal = np.array(sc.goal) - np.array(sc.object_centroid)
        distance = float(np.hypot(*to_goal))
        assert PUSH_PARAMS.goal_distance[0] - 1e-9 <= distance <= PUSH_PARAMS.goal_distance[1] + 1e-9
        turns.append(math.degrees(math.atan2(u[0] * to_goal[1] - u[1] * to_goal[0], u @ to_goal)))
        assert sc.obstacles == () and sc.goal_tolerance == 0.1 and sc.name == name
        # the draw is a valid scenario file's content
        assert load_scenario(sc.to_dict(), robot_radius=R) == sc
    turns = np.abs(turns)
    if name == "push":
        assert turns.max() < 1e-6
    else:
        assert turns.max() <= 45 + 1e-6 and turns.max() > 30 and np.median(turns) > 10


def test_push_draws_use_the_expert_s_formation_for_their_direction():
    # The formation the robots stand on is the one the expert's planner ranks first (or ties
    # with it) for the direction u: the approach is done.
    for sc in _draws("push", 20):
        robots = np.array(sc.robots)
        u = np.array([math.cos(robots[0, 2]), math.sin(robots[0, 2])])
        best = ranked_formations(sc.object_vertices, R, direction=u, arena=sc.arena)[0]
        assert best.direction @ u == pytest.approx(1.0, abs=1e-9)


def test_family_draws_are_seeded_and_every_kind_appears():
    a, b = _draws("push", 30), _draws("push", 30)
    assert a == b
    assert len({sc.goal for sc in a}) == 30
    assert {sc.kind for sc in a} == {"convex", "L", "T", "U", "notched"}


def test_random_wide_is_random_with_every_shape_family():
    env = transport_v1.parallel_env(scenario="random_wide")
    kinds = set()
    for seed in range(40):
        env.reset(seed=seed)
        assert env.unwrapped.episode_family == "random_wide" and env.unwrapped.scenario.name == "random_wide"
        kinds.add(env.unwrapped.scenario.kind)
    assert {"bar", "cross", "star"} <= kinds
    twin = transport_v1.parallel_env(scenario="random_wide")
    twin.reset(seed=39)
    assert twin.unwrapped.scenario == env.unwrapped.scenario  # seeded
    # the same seed in `random` draws from the five default kinds only
    assert draw_scenario("random", np.random.default_rng(0), robot_radius=R) != \
        draw_scenario("random_wide", np.random.default_rng(0), robot_radius=R)


def test_push_params_are_checked_and_too_small_arenas_fail_with_the_reason():
    with pytest.raises(ValueError, match="PushScenarioParams.goal_distance"):
        PushScenarioParams(goal_distance=(2.0, 1.0))
    with pytest.raises(ValueError, match="PushScenarioParams.turn"):
        PushScenarioParams(turn=(0.0, 2.0))
    with pytest.raises(ValueError, match="PushScenarioParams.goal_tolerance"):
        PushScenarioParams(goal_tolerance=1.5)
    with pytest.raises(TypeError, match="PushScenarioParams.objects"):
        PushScenarioParams(objects={"arena": (6, 6)})
    tiny = PushScenarioParams(objects=families.RandomScenarioParams(arena=(1.5, 1.5), min_goal_distance=0.5,
                                                                     max_goal_distance=1.0), max_tries=3)
    with pytest.raises(RuntimeError, match="push: no scenario in 3 draws .*footprint"):
        push_scenario(np.random.default_rng(0), robot_radius=R, params=tiny)
    with pytest.raises(ValueError, match="unknown scenario family 'pull'"):
        draw_scenario("pull", np.random.default_rng(0), robot_radius=R)


def test_each_family_has_its_episode_length_and_an_explicit_one_wins():
    for scenario, cycles in (("push", 600), ("push_turn", 800), ("random", 4000), ("random_wide", 4000),
                             ("paper_convex", 4000)):
        assert transport_v1.parallel_env(scenario=scenario).unwrapped.max_cycles == cycles
    assert transport_v1.parallel_env(scenario="push", max_cycles=50).unwrapped.max_cycles == 50
    env = transport_v1.parallel_env(scenario="push", max_cycles=5)
    env.reset(seed=0)
    for step in range(5):
        _, _, term, trunc, _ = env.step({a: np.zeros(2, np.float32) for a in env.agents})
    assert trunc["robot_0"] and not term["robot_0"]


def _push_only(obs, forward):
    return {a: np.array(forward, np.float32) for a in obs}


@pytest.mark.parametrize("mode,forward", [("torque", (1.0, 1.0)), ("velocity", (1.0, 0.0))])
def test_the_expert_solves_push_and_full_forward_moves_the_object_along_u(mode, forward):
    from controllers.expert import ExpertPolicy

    env = transport_v1.parallel_env(scenario="push", action_mode=mode)
    expert = ExpertPolicy(env)
    for seed in range(4):
        run = rollout(env, expert, seed, [])
        assert run.success and run.steps < 600
    env.reset(seed=7)
    sc = env.unwrapped.scenario
    u = np.array([math.cos(sc.robots[0][2]), math.sin(sc.robots[0][2])])
    start = env.unwrapped.snapshot().object_pose[:2].copy()
    for _ in range(60):  # or until the goal is reached (in torque mode they speed up to 0.7 m/s)
        if env.agents:
            env.step(_push_only(env.agents, forward))
    moved = (env.unwrapped.snapshot().object_pose[:2] - start) @ u
    assert moved > 0.3  # 6 s of full forward push the object along u (0.48 m at 0.08 m/s)


def test_reset_options_set_this_episode_s_scenario_only():
    env = transport_v1.parallel_env(scenario="random")
    env.reset(seed=3, options={"scenario": "paper_convex"})
    assert env.unwrapped.scenario.name == "paper_convex"
    assert env.unwrapped.max_cycles == 4000
    env.reset(seed=3)
    assert env.unwrapped.scenario.name == "random"
    drawn = env.unwrapped.scenario
    # a family name draws from that family with the env's generator (seeded by the reset)
    env.reset(seed=3, options={"scenario": "push"})
    assert env.unwrapped.scenario == draw_scenario("push", np.random.default_rng(3), robot_radius=R)
    fixed = transport_v1.parallel_env(scenario="paper_concave")
    fixed.reset(seed=0, options={"scenario": drawn})
    assert fixed.unwrapped.scenario == drawn
    fixed.reset(seed=0)
    assert fixed.unwrapped.scenario.name == "paper_concave"


def test_bad_reset_options_raise_and_change_nothing_and_other_keys_are_not_read():
    env = transport_v1.parallel_env(scenario="random")
    obs, _ = env.reset(seed=5)
    state = env.state().copy()
    generator = env.unwrapped.np_random.bit_generator.state
    with pytest.raises(TypeError, match="reset options must be a dict"):
        env.reset(seed=9, options=["push"])
    with pytest.raises(ValueError, match="neither a built-in name"):
        env.reset(seed=9, options={"scenario": "no_such_scenario"})
    assert np.array_equal(env.state(), state)
    assert env.unwrapped.np_random.bit_generator.state == generator
    env.reset(seed=9, options={"scenery": "push"})  # other keys are not read
    assert env.unwrapped.scenario.name == "random"
    vec = transport_v1.vector_env(2, scenario="random")
    vec.reset(seed=0, options={"scenario": "push"})
    assert [w.scenario.name for w in vec._envs] == ["push", "push"]


def test_the_contact_penalty_counts_bodies_not_shape_pairs():
    # A robot driven diagonally into the arena's corner touches two wall boxes: two shape
    # pairs, one body. The penalty is one contact weight per body.
    spec = {"arena": [3.0, 3.0], "object": {"vertices": [[1.5, 1.5], [2.0, 1.5], [2.0, 2.0], [1.5, 2.0]]},
            "robots": [[0.3, 0.3, -0.75 * math.pi], [2.5, 0.5, 0.0], [0.5, 2.5, 0.0]], "goal": [2.2, 2.2]}
    env = transport_v1.parallel_env(scenario=spec, action_mode="velocity")
    env.reset(seed=0)
    pairs = bodies = 0
    for _ in range(40):
        _, rewards, _, _, infos = env.step({"robot_0": np.array([1.0, 0.0], np.float32),
                                            "robot_1": np.zeros(2, np.float32), "robot_2": np.zeros(2, np.float32)})
        pairs = max(pairs, len(env.unwrapped.world.contact_pairs))
        bodies = max(bodies, infos["robot_0"]["contacts"])
        assert infos["robot_0"]["reward_contact"] == -0.1 * infos["robot_0"]["contacts"]
    assert pairs == 2 and bodies == 1
    assert infos["robot_0"]["collisions"] == 2  # new shape-pair contacts since reset, as before


def _shapely_gaps(env):
    snap = env.unwrapped.snapshot()
    poly = shapely.Polygon(snap.object_vertices)
    return np.array([poly.distance(shapely.Point(x, y)) for x, y, _ in snap.robot_poses]) - R


def test_approach_succeeds_when_the_robots_gather_and_pays_for_closing_the_gap():
    from controllers.expert import ExpertPolicy

    env = transport_v1.parallel_env(scenario="approach")
    assert env.unwrapped.max_cycles == 1500
    expert = ExpertPolicy(env)
    obs, _ = env.reset(seed=2)
    sc = env.unwrapped.scenario
    assert sc.name == "approach" and sc.obstacles == ()
    expert.reset()
    before = _shapely_gaps(env)
    assert before.max() > families.APPROACH_TOLERANCE
    for step in range(1500):
        actions, _ = expert.predict(np.stack([obs[a] for a in env.possible_agents]))
        obs, rewards, term, trunc, infos = env.step(dict(zip(env.possible_agents, actions)))
        gaps = _shapely_gaps(env)
        info = infos["robot_0"]
        # the progress term is 10 x the decrease of the mean robot-object gap (exact, to rounding)
        assert info["reward_progress"] == pytest.approx(10.0 * (before.mean() - gaps.mean()), abs=1e-9)
        assert term["robot_0"] == bool(np.all(gaps <= families.APPROACH_TOLERANCE + 1e-12))
        before = gaps
        if term["robot_0"] or trunc["robot_0"]:
            break
    assert term["robot_0"] and info["reward_success"] == 10.0 and info["is_success"]
    # the object has not been brought to its goal: gathering, not transport, ended the episode
    assert np.hypot(*(np.array(sc.goal) - env.unwrapped.snapshot().object_pose[:2])) > sc.goal_tolerance


@pytest.mark.parametrize("scenario", ["push", "approach"])
def test_a_vector_env_s_worlds_equal_single_envs_on_the_families(scenario):
    n, steps = 3, 60
    vec = transport_v1.vector_env(n, scenario=scenario)
    obs, _ = vec.reset(seed=10)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (steps, n, 3, 2)).astype(np.float32)
    vec_rewards = []
    for t in range(steps):
        _, rewards, _, _, _ = vec.step({a: actions[t, :, i] for i, a in enumerate(vec.possible_agents)})
        vec_rewards.append(rewards["robot_0"].copy())
    for k in range(n):
        env = transport_v1.parallel_env(scenario=scenario)
        env.reset(seed=10 + k)
        for t in range(steps):
            if not env.agents:
                env.reset()  # the vector env's same-step autoreset continues the world's generator
            _, rewards, _, _, _ = env.step({a: actions[t, k, i] for i, a in enumerate(env.possible_agents)})
            assert rewards["robot_0"] == vec_rewards[t][k]


def _corner_env(**kwargs):
    spec = {"arena": [3.0, 3.0], "object": {"vertices": [[1.5, 1.5], [2.0, 1.5], [2.0, 2.0], [1.5, 2.0]]},
            "robots": [[0.3, 0.3, -0.75 * math.pi], [2.5, 0.5, 0.0], [0.5, 2.5, 0.0]], "goal": [2.2, 2.2]}
    return transport_v1.parallel_env(scenario=spec, action_mode="velocity", **kwargs)


def test_the_robot_split_credits_each_robot_with_its_own_penalties():
    team, split = _corner_env(), _corner_env(reward_split="robot")
    team.reset(seed=0)
    split.reset(seed=0)
    for step in range(40):
        actions = {"robot_0": np.array([1.0, 0.0], np.float32), "robot_1": np.array([0.5, 0.5], np.float32),
                   "robot_2": np.zeros(2, np.float32)}
        _, r_team, _, _, i_team = team.step(actions)
        _, r_split, _, _, i_split = split.step(actions)
        info = i_team["robot_0"]
        assert i_split["robot_0"] == info  # the same episode, the same team terms in the infos
        shared = info["reward_progress"] + info["reward_success"]
        world = split.unwrapped.world
        movers = {a for a, _ in world.contact_pairs}
        obj = float(any(m not in {id(r) for r in world.robot_shapes} for m in movers))
        own_contact = [float(id(world.robot_shapes[i]) in movers) + obj for i in range(3)]
        w = split.unwrapped.reward_weights
        for i, a in enumerate(split.possible_agents):
            effort = w.effort * float(np.sum(actions[a].astype(float) ** 2))
            assert r_split[a] == pytest.approx(shared - w.contact * own_contact[i] - effort, abs=1e-12)
            assert r_team[a] == info["reward_total"]
    assert own_contact[0] == 1.0 and r_split["robot_0"] < r_split["robot_2"]
    with pytest.raises(ValueError, match="reward_split must be one of"):
        transport_v1.parallel_env(reward_split="agent")


def test_a_vector_env_splits_rewards_as_its_single_envs_do():
    n, steps = 2, 40
    vec = transport_v1.vector_env(n, scenario="push", reward_split="robot")
    vec.reset(seed=3)
    rng = np.random.default_rng(1)
    actions = rng.uniform(-1, 1, (steps, n, 3, 2)).astype(np.float32)
    got = []
    for t in range(steps):
        _, rewards, _, _, _ = vec.step({a: actions[t, :, i] for i, a in enumerate(vec.possible_agents)})
        got.append({a: r.copy() for a, r in rewards.items()})
    for k in range(n):
        env = transport_v1.parallel_env(scenario="push", reward_split="robot")
        env.reset(seed=3 + k)
        for t in range(steps):
            if not env.agents:
                env.reset()
            _, rewards, _, _, _ = env.step({a: actions[t, k, i] for i, a in enumerate(env.possible_agents)})
            assert all(rewards[a] == got[t][a][k] for a in env.possible_agents)
