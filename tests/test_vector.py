"""The batched env (``transport_v1.vector_env``): world k equals a single env bit for bit,
through same-step autoresets; seeding; bad actions; spaces, state, snapshots and rendering."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest

from envs import transport_v1
from envs.transport.env import REWARD_INFO_KEYS

AGENTS = ("robot_0", "robot_1", "robot_2")
INFO_KEYS = ("is_success", *REWARD_INFO_KEYS, "contacts", "collisions")


def _compare_with_singles(num_envs: int, steps: int, seed, action_seed: int = 0, **kwargs) -> dict:
    """Step a vector env and ``num_envs`` single envs with the same actions (a single env that
    ended is reset without a seed, as the vector env's autoreset does) and assert that every
    output of world k equals single env k's, bit for bit. Returns counts of what happened."""
    venv = transport_v1.vector_env(num_envs, **kwargs)
    singles = [transport_v1.parallel_env(**kwargs) for _ in range(num_envs)]
    obs, infos = venv.reset(seed=seed)
    seeds = venv._seeds(seed)
    for k, single in enumerate(singles):
        o, inf = single.reset(seed=seeds[k])
        for a in AGENTS:
            assert np.array_equal(obs[a][k], o[a])
            for key in INFO_KEYS:
                assert infos[a][key][k] == inf[a][key], key
    rng = np.random.default_rng(action_seed)
    counts = {"ended": 0, "terminated": 0, "new_scenarios": 0}
    for t in range(steps):
        actions = rng.uniform(-1.2, 1.2, (num_envs, 3, 2))  # some outside [-1, 1]: clipped alike
        obs, rewards, terms, truncs, infos = venv.step({a: actions[:, i] for i, a in enumerate(AGENTS)})
        assert obs["robot_0"].dtype == np.float32 and obs["robot_0"].shape == (num_envs, venv.observation_layout.size)
        for k, single in enumerate(singles):
            o, r, te, tr, inf = single.step({a: actions[k, i] for i, a in enumerate(AGENTS)})
            ended = not single.agents
            assert bool(infos["_final_obs"][k]) == ended
            for a in AGENTS:
                assert rewards[a][k] == r[a] and terms[a][k] == te[a] and truncs[a][k] == tr[a]
                for key in INFO_KEYS:
                    got = (infos["final_info"] if ended else infos)[a][key][k]
                    assert got == inf[a][key], (t, k, key)
            if ended:
                counts["ended"] += 1
                counts["terminated"] += bool(te["robot_0"])
                for a in AGENTS:
                    assert np.array_equal(infos["final_obs"][a][k], o[a])
                last = single.snapshot()
                assert infos["final_snapshot"][k].step == last.step
                assert np.array_equal(infos["final_snapshot"][k].object_pose, last.object_pose)
                before = single.scenario
                o, inf = single.reset()
                counts["new_scenarios"] += single.scenario != before
                for a in AGENTS:
                    for key in INFO_KEYS:
                        assert infos[a][key][k] == inf[a][key], (t, k, key)
            else:
                assert infos["final_snapshot"][k] is None
                for a in AGENTS:
                    assert not infos["final_obs"][a][k].any()
            for a in AGENTS:
                assert np.array_equal(obs[a][k], o[a]), (t, k, a)
            assert np.array_equal(venv.state()[k], single.state())
    return counts


@pytest.mark.parametrize("action_mode", ["torque", "velocity"])
@pytest.mark.parametrize("scenario", ["paper_concave", "random"])
def test_world_k_equals_a_single_env_through_autoresets(scenario, action_mode):
    counts = _compare_with_singles(5, 70, seed=3, scenario=scenario, action_mode=action_mode, max_cycles=25)
    assert counts["ended"] >= 10  # every world truncated twice
    if scenario == "random":
        assert counts["new_scenarios"] == counts["ended"]  # each autoreset draws a new scenario


def test_world_k_equals_a_single_env_under_randomization_and_success():
    """Domain randomization (per-world noise generators) and episodes that end by success (the
    goal tolerance raised so that random pushes reach it)."""
    scenario = transport_v1.parallel_env(scenario="paper_convex")._fixed_scenario
    import dataclasses

    easy = dataclasses.replace(scenario, goal=(1.6, 1.2), goal_tolerance=0.12)
    counts = _compare_with_singles(4, 90, seed=[7, 3, 2**40, 0], scenario=easy, randomization="default",
                                   max_cycles=30, action_seed=5)
    assert counts["ended"] >= 8 and counts["terminated"] >= 1


def test_python_kernel_batch_equals_numba_batch(monkeypatch):
    """The fallback (TRANSPORT_KERNEL=python: a Python loop over worlds) against the compiled
    batch, on random scenarios with autoresets."""
    runs = []
    for kernel in ("numba", "python"):
        monkeypatch.setenv("TRANSPORT_KERNEL", kernel)
        venv = transport_v1.vector_env(3, scenario="random", action_mode="velocity", max_cycles=20)
        assert venv.batch.physics.kernel == kernel
        obs, _ = venv.reset(seed=11)
        rng = np.random.default_rng(1)
        rows = []
        for _ in range(45):
            obs, rew, *_ = venv.step(rng.uniform(-1, 1, (3, 3, 2)))
            rows.append(np.concatenate([obs["robot_0"].ravel(), obs["robot_2"].ravel(), rew["robot_0"]]))
        runs.append(np.array(rows))
    assert np.array_equal(runs[0], runs[1])


def test_seeding_conventions():
    venv = transport_v1.vector_env(3, scenario="random")
    obs_int, _ = venv.reset(seed=5)
    obs_list, _ = venv.reset(seed=[5, 6, 7])
    assert all(np.array_equal(obs_int[a], obs_list[a]) for a in AGENTS)
    single = transport_v1.parallel_env(scenario="random")
    o, _ = single.reset(seed=6)
    assert np.array_equal(obs_int["robot_1"][1], o["robot_1"])
    # Unseeded: each world continues its own generator (world 1 draws its second scenario).
    venv.reset(seed=[5, 6, 7])
    obs_none, _ = venv.reset()
    o2, _ = single.reset()
    assert np.array_equal(obs_none["robot_0"][1], o2["robot_0"])
    assert not np.array_equal(obs_none["robot_0"][1], obs_list["robot_0"][1])
    for bad, error, match in (([1, 2], ValueError, "2 entries, expected num_envs = 3"), (-1, ValueError, "non-negative"),
                              ([0, 1, -3], ValueError, r"seed\[2\]"), (1.5, TypeError, "float"),
                              ("7", TypeError, "str"), (2**63 - 2, ValueError, "2\\*\\*63")):
        with pytest.raises(error, match=match):
            venv.reset(seed=bad)


def vector_rollout() -> np.ndarray:
    """40 steps of 4 random worlds with seeded actions (autoresets included): robot_1's
    observations and rewards."""
    venv = transport_v1.vector_env(4, scenario="random", max_cycles=15)
    venv.reset(seed=21)
    rng = np.random.default_rng(2)
    out = []
    for _ in range(40):
        obs, rew, *_ = venv.step(rng.uniform(-1, 1, (4, 3, 2)))
        out.append(np.concatenate([obs["robot_1"].ravel(), rew["robot_1"]]))
    return np.array(out)


def test_determinism_across_processes(tmp_path):
    code = textwrap.dedent(f"""
        import numpy as np
        from tests.test_vector import vector_rollout
        np.save({str(tmp_path / "child.npy")!r}, vector_rollout())
    """)
    subprocess.run([sys.executable, "-c", code], check=True, cwd=str(__import__("pathlib").Path(__file__).parents[1]))
    assert np.array_equal(vector_rollout(), np.load(tmp_path / "child.npy"))


def test_bad_actions_raise_and_leave_every_world_untouched():
    venv, reference = (transport_v1.vector_env(4, scenario="random") for _ in range(2))
    venv.reset(seed=1)
    reference.reset(seed=1)
    rng = np.random.default_rng(0)
    good = {a: rng.uniform(-1, 1, (4, 2)) for a in AGENTS}
    venv.step(good)
    reference.step(good)
    nan = {a: v.copy() for a, v in good.items()}
    nan["robot_1"][3, 0] = np.nan
    cases = [
        (nan, ValueError, r"robot_1: action .* NaN or inf .*world 3"),
        ({a: good[a] for a in AGENTS[:2]}, KeyError, "no action for live agent 'robot_2'"),
        ({**good, "robot_9": good["robot_0"]}, KeyError, "unknown agent 'robot_9'"),
        ({**good, "robot_0": good["robot_0"][:3]}, ValueError, r"robot_0: actions have shape \(3, 2\), expected"),
        ({**good, "robot_2": np.full((4, 2), "0.5")}, ValueError, "robot_2: actions are not a numeric array of real"),
        (np.zeros((4, 3, 3)), ValueError, r"shape \(4, 3, 3\)"),
        (np.full((4, 3, 2), np.inf), ValueError, "robot_0: .*world 0"),
        ([[0.0, 0.0]] * 3, TypeError, "must be a dict"),
    ]
    for actions, error, match in cases:
        with pytest.raises(error, match=match):
            venv.step(actions)
    again = {a: rng.uniform(-1, 1, (4, 2)) for a in AGENTS}
    got, expected = venv.step(again), reference.step(again)
    for a in AGENTS:
        assert np.array_equal(got[0][a], expected[0][a]) and np.array_equal(got[1][a], expected[1][a])
    assert np.array_equal(venv.state(), reference.state())


def test_array_actions_equal_dict_actions():
    a_env, d_env = (transport_v1.vector_env(3, scenario="paper_concave") for _ in range(2))
    a_env.reset(seed=0)
    d_env.reset(seed=0)
    rng = np.random.default_rng(3)
    for _ in range(10):
        actions = rng.uniform(-1, 1, (3, 3, 2)).astype(np.float32)
        x = a_env.step(actions)
        y = d_env.step({a: actions[:, i] for i, a in enumerate(AGENTS)})
        assert all(np.array_equal(x[0][a], y[0][a]) and np.array_equal(x[1][a], y[1][a]) for a in AGENTS)


def test_spaces_state_snapshot_and_errors():
    venv = transport_v1.vector_env(2, scenario="paper_concave", action_mode="velocity")
    single = transport_v1.parallel_env(scenario="paper_concave", action_mode="velocity")
    for a in AGENTS:
        assert venv.single_observation_space(a) == single.observation_space(a)
        assert venv.single_action_space(a) == single.action_space(a)
        assert venv.observation_space(a).shape == (2, 71) and venv.action_space(a).shape == (2, 2)
    with pytest.raises(RuntimeError, match="before reset"):
        venv.step(np.zeros((2, 3, 2)))
    with pytest.raises(RuntimeError, match="before reset"):
        venv.state()
    venv.reset(seed=4)
    single.reset(seed=5)
    venv.step(np.full((2, 3, 2), 0.5))
    single.step({a: np.full(2, 0.5) for a in AGENTS})
    state = venv.state()
    assert state.shape == (2, 60) and state.dtype == np.float32 and venv.state_space.contains(state)
    snap, ref = venv.snapshot(1), single.snapshot()
    assert np.array_equal(snap.robot_poses, ref.robot_poses) and np.array_equal(snap.object_vertices, ref.object_vertices)
    assert snap.step == ref.step == 1 and venv.snapshot(-1).step == 1
    with pytest.raises(IndexError, match=r"\[0, 2\)"):
        venv.snapshot(2)
    with pytest.raises(RuntimeError, match="world of a vector env"):
        venv.world_env(0).step({a: np.zeros(2) for a in AGENTS})
    for bad in (0, -1, 2.0, True):
        with pytest.raises(ValueError, match="num_envs"):
            transport_v1.vector_env(bad)
    with pytest.raises(ValueError, match="human"):
        transport_v1.vector_env(2, render_mode="human")
    with pytest.raises(ValueError, match="action_mode"):
        transport_v1.vector_env(2, action_mode="force")


def test_render_one_world_and_a_grid(monkeypatch):
    monkeypatch.setenv("SDL_VIDEODRIVER", "dummy")
    venv = transport_v1.vector_env(3, scenario="paper_concave", render_mode="rgb_array")
    assert transport_v1.vector_env(1).render() is None
    venv.reset(seed=0)
    venv.step(np.full((3, 3, 2), 0.3))
    frame = venv.render(1)
    grid = venv.render_grid(columns=2)
    h, w, _ = frame.shape
    assert grid.shape == (2 * h, 2 * w, 3) and np.array_equal(grid[:h, w:], frame)
    assert not grid[h:, w:].any()  # no fourth world
