"""Domain randomization (``envs.transport.randomization``, ``parallel_env(randomization=...)``):
reproducible draws from a stream of their own, inside their ranges, reaching the physics, and
off by default."""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import pickle

import numpy as np
import pytest

from envs import transport_v1
from envs.transport.env import RewardWeights
from envs.transport.generator import random_scenario
from envs.transport.params import GRAVITY, PAPER_ROBOT
from envs.transport.randomization import (
    DEFAULT_RANDOMIZATION,
    EpisodePhysics,
    Randomization,
    draw_physics,
    nominal_physics,
    randomization_generator,
)
from envs.transport.scenario import load_scenario
from envs.transport.world import PhysicsParams, World
from experiments import evaluate
from tests.conftest import ACTION_MODES, full_torque_speed, open_scenario
from tests.test_env_determinism import rollout

FIELDS = tuple(f.name for f in dataclasses.fields(Randomization))
KEYS = tuple(f.name for f in dataclasses.fields(EpisodePhysics))
"""object_mass, object_friction, contact_friction, robot_mass, robot_inertia, motor_scale,
actuation_noise_std, observation_noise_std."""


def only(**ranges) -> Randomization:
    """A Randomization that keeps every value nominal (scales 1, noise 0) except ``ranges``."""
    fixed = {name: ((0.0, 0.0) if name.endswith("_noise_std") else (1.0, 1.0)) for name in FIELDS}
    return Randomization(**{**fixed, **ranges})


def drawn(env) -> dict:
    return env.unwrapped.snapshot().randomization


# ---------------------------------------------------------------- the ranges and the draw
def test_default_preset_spans_the_documented_ranges():
    d = DEFAULT_RANDOMIZATION
    assert d.object_mass_scale == (0.7, 1.3)  # +-30 %
    lo, hi = d.object_friction_scale
    assert lo * 0.4 == pytest.approx(0.26) and hi * 0.4 == pytest.approx(0.6)  # the paper's 0.4 -> 0.26-0.6
    for name in FIELDS:
        low, high = getattr(d, name)
        assert isinstance(low, float) and isinstance(high, float) and low < high
    assert transport_v1.parallel_env(randomization="default").randomization is DEFAULT_RANDOMIZATION


@pytest.mark.parametrize("field", FIELDS)
@pytest.mark.parametrize("bad", [(1.2, 1.1), (math.nan, 1.0), (1.0, math.inf), (True, 1.0), (1.0,), (0.5, 1.0, 2.0),
                                 "ab", 1.0, None, ("0.5", 1.0), (-0.1, 0.1), {1.0, 2.0},
                                 {"low": 1.0, "high": 2.0}, np.array([[1.0, 2.0]])])
def test_bad_fields_raise_naming_the_field(field, bad):
    with pytest.raises(ValueError, match=rf"Randomization\.{field} must be a \(low, high\) pair"):
        Randomization(**{field: bad})


@pytest.mark.parametrize("field", [f for f in FIELDS if not f.endswith("_noise_std")])
def test_a_scale_must_be_positive_but_a_noise_may_be_zero(field):
    with pytest.raises(ValueError, match=rf"Randomization\.{field}.*0 < low <= high"):
        Randomization(**{field: (0.0, 1.0)})
    assert Randomization(actuation_noise_std=(0.0, 0.0), observation_noise_std=[0, 0.1]).observation_noise_std == (0.0, 0.1)
    # Lists and numpy numbers are stored as a (hashable) tuple of floats.
    r = Randomization(**{field: [np.float32(0.5), 2]})
    assert getattr(r, field) == (0.5, 2.0) and all(type(v) is float for v in getattr(r, field))
    hash(r)


def test_draws_lie_in_their_ranges_and_vary_over_seeds():
    nominal = nominal_physics(load_scenario("paper_concave", robot_radius=PAPER_ROBOT.radius), PAPER_ROBOT)
    assert nominal.as_dict() == {"object_mass": nominal.object_mass, "object_friction": nominal.object_friction,
                                 "contact_friction": 0.5, "robot_mass": 7.52, "robot_inertia": 2.325,
                                 "motor_scale": 1.0, "actuation_noise_std": 0.0, "observation_noise_std": 0.0}
    base = {"object_mass": nominal.object_mass, "object_friction": nominal.object_friction, "contact_friction": 0.5,
            "robot_mass": 7.52, "robot_inertia": 2.325, "motor_scale": 1.0}
    draws = np.array([list(draw_physics(DEFAULT_RANDOMIZATION, randomization_generator(s), nominal).as_dict().values())
                      for s in range(400)])
    for k, (key, field) in enumerate(zip(KEYS, FIELDS)):
        low, high = getattr(DEFAULT_RANDOMIZATION, field)
        values = draws[:, k] / base[key] if key in base else draws[:, k]
        assert values.min() >= low and values.max() <= high, key
        # uniform: 400 draws cover most of the range, and the mean sits near the middle
        assert values.max() - values.min() > 0.95 * (high - low), key
        assert abs(values.mean() - (low + high) / 2) < 0.05 * (high - low), key
    # The eight values are drawn independently (no two columns move together).
    corr = np.corrcoef(draws.T)
    assert np.abs(corr - np.eye(8)).max() < 0.2


def test_draw_is_eight_uniforms_in_field_order():
    nominal = EpisodePhysics(2.0, 0.4, 0.5, 7.0, 2.0, 1.0, 0.0, 0.0)
    rng = np.random.default_rng(3)
    got = draw_physics(DEFAULT_RANDOMIZATION, rng, nominal)
    u = np.random.default_rng(3).random(8)
    ranges = [getattr(DEFAULT_RANDOMIZATION, f) for f in FIELDS]
    scales = [lo + (hi - lo) * x for (lo, hi), x in zip(ranges, u)]
    expected = [2.0 * scales[0], 0.4 * scales[1], 0.5 * scales[2], 7.0 * scales[3], 2.0 * scales[4], scales[5],
                scales[6], scales[7]]
    assert np.allclose(list(got.as_dict().values()), expected, rtol=1e-15, atol=0)
    # Exactly eight draws consumed: the next number is the ninth uniform.
    assert rng.random() == np.random.default_rng(3).random(9)[8]
    with pytest.raises(TypeError, match="Randomization"):
        draw_physics("default", rng, nominal)


# ---------------------------------------------------------------- seeding
@pytest.mark.parametrize("mode", ACTION_MODES)
def test_same_seed_gives_bitwise_identical_draws_and_trajectories(mode):
    a = transport_v1.parallel_env(scenario="random", action_mode=mode, randomization="default")
    b = transport_v1.parallel_env(scenario="random", action_mode=mode, randomization="default")
    obs_a, rew_a = rollout(a, seed=5, steps=150)
    obs_b, rew_b = rollout(b, seed=5, steps=150)
    assert drawn(a) == drawn(b)
    assert np.array_equal(obs_a, obs_b) and np.array_equal(rew_a, rew_b)
    # It is not the nominal episode: the same seed without randomization differs.
    obs_n, _ = rollout(transport_v1.parallel_env(scenario="random", action_mode=mode), seed=5, steps=150)
    assert not np.array_equal(obs_a, obs_n)
    # Unseeded resets continue the stream identically in both envs, and draw new values.
    first = drawn(a)
    a.reset()
    b.reset()
    assert drawn(a) == drawn(b) != first
    a.reset(seed=5)
    assert drawn(a) == first


def test_different_seeds_give_different_draws():
    env = transport_v1.parallel_env(scenario="paper_convex", randomization="default")
    seen = []
    for seed in range(20):
        env.reset(seed=seed)
        seen.append(tuple(drawn(env).values()))
    assert len(set(seen)) == 20
    for k in range(8):  # every value differs between seeds
        assert len({s[k] for s in seen}) == 20


def test_unseeded_episodes_do_not_depend_on_earlier_episode_lengths():
    short = transport_v1.parallel_env(scenario="paper_convex", randomization="default")
    long = transport_v1.parallel_env(scenario="paper_convex", randomization="default")
    short.reset(seed=2)
    rollout(long, seed=2, steps=40)  # 40 steps of per-step noise drawn
    short.reset()
    long.reset()
    assert drawn(short) == drawn(long)
    assert np.array_equal(rollout(short, seed=None, steps=20)[0], rollout(long, seed=None, steps=20)[0])


def test_scenario_stream_is_unchanged_by_randomization():
    on = transport_v1.parallel_env(scenario="random", randomization="default")
    off = transport_v1.parallel_env(scenario="random")
    for seed in (0, 1, 17):
        on.reset(seed=seed)
        off.reset(seed=seed)
        assert on.scenario == off.scenario
        for _ in range(2):  # unseeded resets continue the same scenario stream
            on.reset()
            off.reset()
            assert on.scenario == off.scenario
    # An env never seeded derives its randomization stream from a copy of np_random: the
    # scenarios are what np_random gives without randomization.
    fresh = transport_v1.parallel_env(scenario="random", randomization="default")
    parent = copy.deepcopy(fresh.np_random)
    fresh.reset()
    assert fresh.scenario == random_scenario(parent, robot_radius=fresh.robot.radius)
    assert 0.7 <= drawn(fresh)["object_mass"] / fresh.scenario.object_mass <= 1.3


# ---------------------------------------------------------------- off = nominal
@pytest.mark.parametrize("mode", ACTION_MODES)
def test_nominal_ranges_give_bitwise_the_unrandomized_env(mode):
    off = transport_v1.parallel_env(scenario="random", action_mode=mode)
    nominal = transport_v1.parallel_env(scenario="random", action_mode=mode, randomization=only())
    a, b = rollout(off, seed=9, steps=300), rollout(nominal, seed=9, steps=300)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    assert drawn(off) == drawn(nominal)


def test_off_reports_the_nominal_values_and_snapshot_keeps_nominal_fields():
    env = transport_v1.parallel_env(scenario="paper_concave")
    assert env.randomization is None
    env.reset(seed=0)
    snap = env.unwrapped.snapshot()
    assert snap.randomization == {"object_mass": snap.object_mass, "object_friction": snap.object_friction,
                                  "contact_friction": 0.5, "robot_mass": 7.52, "robot_inertia": 2.325,
                                  "motor_scale": 1.0, "actuation_noise_std": 0.0, "observation_noise_std": 0.0}
    # With randomization the snapshot's own fields stay the nominal ones.
    dr = transport_v1.parallel_env(scenario="paper_concave", randomization="default")
    dr.reset(seed=0)
    s = dr.unwrapped.snapshot()
    assert (s.object_mass, s.object_friction, s.robot_params) == (snap.object_mass, snap.object_friction, PAPER_ROBOT)
    assert s.randomization["object_mass"] != s.object_mass
    assert dr.scenario.object_mass == snap.object_mass  # env.scenario is the nominal scenario too


def test_snapshot_randomization_is_a_fresh_dict_of_floats_and_never_in_infos():
    env = transport_v1.parallel_env(scenario="random", randomization="default")
    _, infos = env.reset(seed=4)
    d = drawn(env)
    assert type(d) is dict and tuple(d) == KEYS and all(type(v) is float for v in d.values())
    d["object_mass"] = -1.0  # a copy: the env's record is untouched
    assert drawn(env)["object_mass"] > 0
    _, _, _, _, step_infos = env.step({a: np.zeros(2) for a in env.agents})
    for info in (*infos.values(), *step_infos.values()):
        assert not any(isinstance(v, (dict, list, tuple)) for v in info.values())
        assert not set(info) & set(KEYS) and "randomization" not in info
    json.dumps(drawn(env), allow_nan=False)


# ---------------------------------------------------------------- the physics uses the draws
def test_world_is_built_from_the_drawn_values():
    env = transport_v1.parallel_env(scenario="paper_concave", randomization="default")
    env.reset(seed=1)
    d, world = drawn(env), env.world
    assert world.object_body.mass == d["object_mass"]
    reference = World(env.scenario, PAPER_ROBOT, PhysicsParams())  # the nominal object's inertia scales with mass
    assert world.object_body.moment == pytest.approx(reference.object_body.moment * d["object_mass"] / env.scenario.object_mass,
                                                     rel=1e-12)
    assert all(b.mass == d["robot_mass"] and b.moment == d["robot_inertia"] for b in world.robot_bodies)
    # Every shape carries sqrt(mu), so that Chipmunk's product is the drawn coefficient.
    assert all(s.friction ** 2 == pytest.approx(d["contact_friction"], rel=1e-12)
               for s in (*world.robot_shapes, *world.object_shapes))
    pivot = next(c for c in world.space.constraints if type(c).__name__ == "PivotJoint")
    assert pivot.max_force == pytest.approx(d["object_friction"] * d["object_mass"] * GRAVITY, rel=1e-12)
    assert world.motor_scale == d["motor_scale"]


def push_scenario() -> dict:
    """robot_0 1 cm left of a 0.6 m square (3 kg, friction 0.4), facing it; the others far off."""
    return open_scenario(object={"vertices": [[2.0, 2.7], [2.6, 2.7], [2.6, 3.3], [2.0, 3.3]], "mass": 3.0,
                                 "friction": 0.4},
                         robots=[[1.84, 3.0, 0.0], [1.0, 5.5, 0.0], [5.0, 1.0, 0.0]], goal=[4.5, 3.0])


def pushed_distance(randomization, steps: int = 15) -> float:
    env = transport_v1.parallel_env(scenario=push_scenario(), randomization=randomization)
    env.reset(seed=0)
    push = {"robot_0": np.ones(2), "robot_1": np.zeros(2), "robot_2": np.zeros(2)}
    for _ in range(steps):
        env.step(push)
    pose = env.unwrapped.snapshot().object_pose
    return float(np.hypot(pose[0] - 2.3, pose[1] - 3.0))


def test_a_heavier_drawn_object_moves_less_under_the_same_push():
    light = pushed_distance(only(object_mass_scale=(0.5, 0.5)))
    nominal = pushed_distance(only())
    heavy = pushed_distance(only(object_mass_scale=(2.0, 2.0)))
    # 1.5 kg and 3 kg slide (friction 5.9 / 11.8 N against the robot's 21 N); 6 kg (23.5 N)
    # only takes the impact and stops.
    assert light > 1.2 * nominal > 1.2 * 0.1
    assert heavy < 0.5 * nominal
    # The slipperier the floor, the farther it goes (friction scale).
    assert pushed_distance(only(object_friction_scale=(0.5, 0.5))) > 1.2 * nominal


@pytest.mark.parametrize("scale", [0.5, 1.3])
def test_motor_scale_scales_the_torque_mode_acceleration_from_rest(scale):
    def forward_speed(randomization) -> float:
        env = transport_v1.parallel_env(scenario=open_scenario(), randomization=randomization)
        env.reset(seed=0)
        env.step({"robot_0": np.ones(2), "robot_1": np.zeros(2), "robot_2": np.zeros(2)})
        snap = env.unwrapped.snapshot()
        assert not snap.robot_object_contact[0] and snap.collisions == 0
        return float(snap.robot_velocities[0, 0])

    physics = PhysicsParams()
    nominal = forward_speed(None)
    scaled = forward_speed(only(motor_scale=(scale, scale)))
    rp = PAPER_ROBOT
    # Eq. 3 on the motor curve, from rest, over one control step: each wheel delivers
    # k tau_max (1 - s / s0) - c s (tests/test_physics.py: full_torque_speed).
    assert scaled == pytest.approx(full_torque_speed(rp, physics.substeps, physics.substep_dt, scale), rel=1e-9)
    assert nominal == pytest.approx(full_torque_speed(rp, physics.substeps, physics.substep_dt), rel=1e-9)
    assert (scaled < nominal) == (scale < 1)
    # The drawn robot mass enters Eq. 3 too: twice the mass, about half the acceleration.
    heavy = forward_speed(only(robot_mass_scale=(2.0, 2.0)))
    assert heavy == pytest.approx(full_torque_speed(dataclasses.replace(rp, mass=2 * rp.mass), physics.substeps,
                                                    physics.substep_dt), rel=1e-9)


def test_motor_scale_limits_the_velocity_servo():
    """Velocity mode: the servo saturates at motor_scale x tau_max, so a weak motor accelerates
    to the set-point more slowly."""
    def speed_after(randomization, steps=1) -> float:
        env = transport_v1.parallel_env(scenario=open_scenario(), action_mode="velocity", randomization=randomization)
        env.reset(seed=0)
        for _ in range(steps):
            env.step({"robot_0": np.array([1.0, 0.0]), "robot_1": np.zeros(2), "robot_2": np.zeros(2)})
        return float(env.unwrapped.snapshot().robot_velocities[0, 0])

    # At full motor strength (2.8 m/s^2 saturated) the 0.08 m/s set-point is reached within one
    # 0.1 s step; at 0.01 the saturated acceleration is at most 0.028 m/s^2.
    assert 0.07 < speed_after(None) < 0.1
    rp = PAPER_ROBOT
    # Saturated, the servo's wheels deliver what full torque does on the motor curve, k tau_max
    # (1 - s / s0) - c s (tests/conftest.py: full_torque_speed).
    dt = PhysicsParams().substep_dt
    assert speed_after(only(motor_scale=(0.01, 0.01))) == pytest.approx(full_torque_speed(rp, 10, dt, 0.01), rel=1e-9)
    assert speed_after(only(motor_scale=(0.01, 0.01)), steps=10) == pytest.approx(full_torque_speed(rp, 100, dt, 0.01),
                                                                                  rel=1e-9)
    # (the unscaled viscous loss matters for so weak a motor: 0.024 m/s after 1 s, not 0.028)
    assert 0.8 * 0.028 < full_torque_speed(rp, 100, dt, 0.01) < 0.028
    # The integral removes the lag once unsaturated: at 0.3 the set-point is still reached.
    assert speed_after(only(motor_scale=(0.3, 0.3)), steps=20) == pytest.approx(0.08, rel=0.01)


def test_world_rejects_a_bad_motor_scale():
    scenario = load_scenario(open_scenario(), robot_radius=PAPER_ROBOT.radius)
    for bad in (0.0, -1.0, math.nan, math.inf, True, "1"):
        with pytest.raises(ValueError, match="motor_scale must be a finite positive number"):
            World(scenario, PAPER_ROBOT, PhysicsParams(), motor_scale=bad)


# ---------------------------------------------------------------- noise
def test_actuation_noise_perturbs_the_motion_reproducibly():
    noisy = only(actuation_noise_std=(0.05, 0.05))
    a = rollout(transport_v1.parallel_env(scenario="paper_convex", randomization=noisy), seed=3, steps=50)
    b = rollout(transport_v1.parallel_env(scenario="paper_convex", randomization=noisy), seed=3, steps=50)
    off = rollout(transport_v1.parallel_env(scenario="paper_convex"), seed=3, steps=50)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    assert not np.array_equal(a[0], off[0])
    # The effort reward counts the policy's action, not the noisy one: the same in both.
    env = transport_v1.parallel_env(scenario="paper_convex", randomization=noisy)
    env.reset(seed=3)
    _, _, _, _, infos = env.step({a: np.full(2, 0.5) for a in env.agents})
    assert infos["robot_0"]["reward_effort"] == pytest.approx(-RewardWeights().effort * 3 * 0.5 / 3.0)


def test_observation_noise_spares_the_role_and_time_and_stays_in_the_box():
    std = 0.01
    env = transport_v1.parallel_env(scenario="paper_convex", randomization=only(observation_noise_std=(std, std)))
    clean = transport_v1.parallel_env(scenario="paper_convex")
    obs, _ = env.reset(seed=0)
    ref, _ = clean.reset(seed=0)
    L = env.observation_layout
    box = env.observation_space("robot_0")
    diffs = []
    for _ in range(30):
        for agent in env.possible_agents:
            o, r = obs[agent], ref[agent]
            assert o.dtype == np.float32 and np.isfinite(o).all() and box.contains(o)
            assert np.array_equal(o[L["role"]], r[L["role"]]) and o[-1] == r[-1]
            diffs.append((o - r)[L["object_position"]])
        zero = {a: np.zeros(2) for a in env.possible_agents}
        obs, *_ = env.step(zero)
        ref, *_ = clean.step(zero)
    # The world is the same (noise only on what the robots see), so the differences are the noise.
    assert np.array_equal(env.state(), clean.state())
    diffs = np.concatenate(diffs)
    assert np.std(diffs) == pytest.approx(std, rel=0.15) and abs(np.mean(diffs)) < 0.3 * std


# ---------------------------------------------------------------- arguments and pickling
def test_bad_randomization_arguments():
    with pytest.raises(ValueError, match=r"one of \('default',\), got 'strong'"):
        transport_v1.parallel_env(randomization="strong")
    for bad in (1.0, {"object_mass_scale": (1, 2)}, True):
        with pytest.raises(TypeError, match="randomization must be None, a Randomization"):
            transport_v1.parallel_env(randomization=bad)


@pytest.mark.parametrize("randomization", ["default", only(motor_scale=(0.6, 0.9), observation_noise_std=(0.0, 0.02))])
def test_pickling_keeps_the_randomization(randomization):
    env = transport_v1.parallel_env(scenario="random", randomization=randomization)
    rollout(env, seed=1, steps=5)
    clone = pickle.loads(pickle.dumps(env))
    assert clone.randomization == env.randomization is not None
    a, b = rollout(env, seed=8, steps=60), rollout(clone, seed=8, steps=60)
    assert drawn(env) == drawn(clone)
    assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
    aec = pickle.loads(pickle.dumps(transport_v1.env(scenario="paper_convex", randomization=randomization)))
    assert aec.unwrapped.randomization == env.randomization


# ---------------------------------------------------------------- experiments.evaluate
def test_evaluate_accepts_a_randomization_preset(tmp_path):
    out = tmp_path / "dr.json"
    assert evaluate.main(["--policy", "random", "--scenario", "paper_convex", "--episodes", "2", "--max-steps", "3",
                          "--randomization", "default", "--out", str(out), "--quiet"]) == 0
    res = json.loads(out.read_text())
    assert res["randomization"] == "default"
    per = [e["randomization"] for e in res["per_episode"]]
    assert [tuple(p) for p in per] == [KEYS, KEYS] and per[0] != per[1]
    env = transport_v1.parallel_env(scenario="paper_convex", randomization="default")
    env.reset(seed=1)
    assert per[1] == drawn(env)  # episode i is reset with seed + i
    plain = evaluate.evaluate("random", "paper_convex", 1, 0, progress=False, max_steps=3)
    assert "randomization" not in plain and "randomization" not in plain["per_episode"][0]


def test_evaluate_rejects_an_unknown_preset(tmp_path, capsys):
    code = evaluate.main(["--policy", "random", "--randomization", "heavy", "--out", str(tmp_path / "x.json")])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "--randomization" in err and "'default'" in err
    with pytest.raises(evaluate.UsageError, match="--randomization must be one of default, got 'heavy'"):
        evaluate.evaluate("random", "paper_convex", 1, 0, randomization="heavy")


def test_docs_table_shows_the_default_ranges():
    """docs/method.md#domain-randomization lists DEFAULT_RANDOMIZATION's ranges, in field order."""
    import pathlib

    text = (pathlib.Path(__file__).parents[1] / "docs" / "method.md").read_text()
    section = text.split('<a id="domain-randomization"></a>', 1)[1].split("- **Nominal", 1)[0]
    rows = [line.split("|")[2].strip() for line in section.splitlines() if line.startswith("| ") and "---" not in line][1:]
    expected = []
    for name in FIELDS:
        low, high = getattr(DEFAULT_RANDOMIZATION, name)
        scale = name.endswith("_scale") and name != "motor_scale"
        expected.append(f"{'×' if scale else ''}{low:g}-{high:g}")
    assert rows == expected
