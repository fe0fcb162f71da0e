"""The substep kernel's backends (numba, python, public) and the compiled ray casts: bitwise
equal trajectories, the private pymunk API they rely on, and the backend selection."""

from __future__ import annotations

import ctypes

import numpy as np
import pymunk
import pytest

from controllers.expert import ExpertPolicy
from envs import transport_v1
from envs.transport import kernel as kernels
from envs.transport.batch import StepBatch
from envs.transport.compiled import compiled
from envs.transport.world import World

def _world_trajectory(scenario, robot, physics, kernel: str, velocity_mode: bool, steps: int = 200, seed: int = 0):
    """Robot and object states after each of ``steps`` seeded random commands, steered toward
    the object so that the robots push it (contacts begin and end: the friction update's skip
    reads the contact counts between substeps)."""
    world = World(scenario, robot, physics, kernel=kernel)
    assert world.kernel == kernel
    rng = np.random.default_rng(seed)
    scale = np.array([robot.v_max, robot.omega_max]) if velocity_mode else np.full(2, robot.tau_max)
    states = []
    for _ in range(steps):
        command = rng.uniform(-0.3, 1.0, (3, 2)) * scale
        states.append(np.concatenate([*(a.ravel() for a in world.robot_state()), *world.object_state()]))
        world.step(command, velocity_mode=velocity_mode)
    return world, np.array(states)


@pytest.mark.parametrize("velocity_mode", [False, True])
@pytest.mark.parametrize("scenario", ["paper_concave", "random"])
def test_backends_give_bitwise_identical_trajectories(scenario, velocity_mode):
    env = transport_v1.parallel_env(scenario=scenario)
    env.reset(seed=4)
    runs = {k: _world_trajectory(env.scenario, env.robot, env.physics, k, velocity_mode) for k in kernels.KERNELS}
    numba_states = runs["numba"][1]
    for k in ("python", "public"):
        assert np.array_equal(numba_states, runs[k][1]), k
    moved = np.abs(numba_states[-1, :9].reshape(3, 3)[:, :2] - numba_states[0, :9].reshape(3, 3)[:, :2]).max()
    assert moved > 0.05


@pytest.mark.parametrize("action_mode", ["torque", "velocity"])
def test_expert_episode_is_identical_on_every_backend(action_mode, monkeypatch):
    """The expert solving paper_convex (sticking and sliding friction, contact starts
    and ends) through the whole env: observations, rewards and infos equal bit for bit."""
    runs = {}
    for kernel in kernels.KERNELS:
        monkeypatch.setenv("TRANSPORT_KERNEL", kernel)
        env = transport_v1.parallel_env(scenario="paper_convex", action_mode=action_mode, randomization="default")
        assert env.world is None and env._batch.physics.kernel == kernel
        obs, _ = env.reset(seed=2)
        expert = ExpertPolicy(env)
        rows = []
        for _ in range(1500):
            actions = expert.act(env.snapshot())
            obs, rew, term, trunc, infos = env.step({a: actions[i] for i, a in enumerate(env.possible_agents)})
            rows.append(np.concatenate([np.concatenate([obs[a] for a in env.possible_agents]),
                                        [rew["robot_0"], infos["robot_0"]["contacts"]]]))
            if not env.agents:
                break
        runs[kernel] = (np.array(rows), env.snapshot().object_pose.copy(), env.world.collision_count)
    assert np.linalg.norm(runs["numba"][1][:2] - np.array(env.scenario.object_vertices).mean(axis=0)) > 0.5  # it moved
    for kernel in ("python", "public"):
        assert np.array_equal(runs["numba"][0], runs[kernel][0]), kernel
        assert np.array_equal(runs["numba"][1], runs[kernel][1]) and runs["numba"][2] == runs[kernel][2]


def test_body_layout_matches_the_public_api():
    """The probed cpBody offsets read back what pymunk's public API wrote (the numba kernel's
    memory access), for a body in a stepped space too."""
    layout = kernels.body_layout()
    space = pymunk.Space()
    body = pymunk.Body(2.0, 3.0)
    body.position, body.velocity, body.angle, body.angular_velocity = (0.3, -0.7), (1.1, 0.9), 0.25, -1.5
    space.add(body, pymunk.Circle(body, 0.1))
    space.step(0.01)
    body.force, body.torque = (4.0, -6.0), 0.125
    addr = kernels.address(body._body)
    read = lambda offset: ctypes.c_double.from_address(addr + offset).value
    assert (read(layout["p"]), read(layout["p"] + 8)) == tuple(body.position)
    assert (read(layout["v"]), read(layout["v"] + 8)) == tuple(body.velocity)
    assert (read(layout["f"]), read(layout["f"] + 8)) == tuple(body.force)
    assert (read(layout["a"]), read(layout["w"]), read(layout["t"])) == (body.angle, body.angular_velocity, body.torque)


def test_public_backend_touches_no_private_handle(monkeypatch):
    """kernel="public" must not use the cffi handles: it runs with them gone."""
    env = transport_v1.parallel_env(scenario="paper_concave")
    env.reset(seed=0)
    _, reference = _world_trajectory(env.scenario, env.robot, env.physics, "public", False, steps=50)

    def gone(*args, **kwargs):
        raise AssertionError("the public backend used a private pymunk handle")

    monkeypatch.setattr(kernels, "cffi_readers", gone)
    monkeypatch.setattr(kernels, "address", gone)
    _, states = _world_trajectory(env.scenario, env.robot, env.physics, "public", False, steps=50)
    assert np.array_equal(states, reference)


def test_kernel_selection_and_errors(monkeypatch):
    monkeypatch.delenv("TRANSPORT_KERNEL", raising=False)
    assert kernels.resolve_kernel() == "numba" and all(kernels.available(k) for k in kernels.KERNELS)
    monkeypatch.setenv("TRANSPORT_KERNEL", "python")
    assert kernels.resolve_kernel() == "python"
    assert kernels.resolve_kernel("public") == "public"  # an explicit choice wins
    monkeypatch.setenv("TRANSPORT_KERNEL", "cuda")
    with pytest.raises(ValueError, match="TRANSPORT_KERNEL.*'cuda'"):
        transport_v1.parallel_env()
    monkeypatch.setattr(kernels, "_BACKENDS", {"public": kernels._BACKENDS["public"]})
    monkeypatch.setattr(kernels, "KERNEL_PROBLEMS", {"numba": "numba is not installed", "python": "no handles"})
    monkeypatch.delenv("TRANSPORT_KERNEL")
    assert kernels.resolve_kernel() == "public" and not kernels.available("numba")  # the fastest that is left
    with pytest.raises(RuntimeError, match="numba is not installed"):
        kernels.resolve_kernel("numba")


def test_replaced_world_refuses_to_step():
    env = transport_v1.parallel_env(scenario="paper_concave")
    env.reset(seed=0)
    old = env.world
    env.reset(seed=1)
    with pytest.raises(RuntimeError, match="replaced"):
        old.step(np.zeros((3, 2)), velocity_mode=False)
    with pytest.raises(ValueError, match=r"shape \(2, 2\)"):
        env.world.step(np.zeros((2, 2)), velocity_mode=False)


def test_compiled_rays_equal_numpy_rays():
    """The numba ray casts against the NumPy form, for many random poses in random scenarios
    (circles, polygons, none), rays grazing and starting inside obstacles included."""
    rng = np.random.default_rng(0)
    worlds = 24
    batch = StepBatch(worlds)
    envs = [transport_v1.parallel_env(scenario="random", _batch=(batch, k)) for k in range(worlds)]
    for k, env in enumerate(envs):
        env.reset(seed=k)
    assert batch.n_circles.max() > 0 and batch.n_segments.max() > 0 and (batch.n_circles + batch.n_segments).min() == 0
    for _ in range(20):
        poses = np.concatenate([rng.uniform(0.0, 6.0, (worlds, 3, 2)), rng.uniform(-7, 7, (worlds, 3, 1))], axis=2)
        poses[0, 0, 2] = 0.0  # axis-aligned rays: 0/0 and x/0 in the wall test
        batch.poses[:] = poses
        rows = np.arange(worlds)
        expected = batch._ranges_numpy(rows, poses)
        got = np.empty_like(expected)
        compiled()[2](poses, rows, batch.arena, batch.circle_c, batch.circle_r, batch.n_circles, batch.seg_a,
                       batch.seg_d, batch.n_segments, batch.ray_offsets, batch.radius, batch.obs_params.ray_range, got)
        assert np.array_equal(got, expected)
        assert 0 < (expected == 0).sum() and (expected < batch.obs_params.ray_range).mean() > 0.1


def test_replaced_world_cannot_write_into_its_successors_row():
    """Chipmunk fires separate callbacks on a replaced world (e.g. as its space is freed); they
    must land in the old world's own copies, not in the row the new world now holds."""
    env = transport_v1.parallel_env(scenario="paper_convex")
    env.reset(seed=0)
    expert = ExpertPolicy(env)
    while not any(env.world.robot_object_contact):
        actions = expert.act(env.snapshot())
        env.step({a: actions[i] for i, a in enumerate(env.possible_agents)})
    old = env.world
    touching = old._object_touches.copy()
    env.reset(seed=0)
    row = env._batch.physics.touches[0].copy(), env._batch.physics.hazards[0].copy()
    old.space.remove(*old.robot_shapes)  # ends the old contacts: separate callbacks fire
    assert (old._object_touches < touching).any()
    assert np.array_equal(env._batch.physics.touches[0], row[0]) and np.array_equal(env._batch.physics.hazards[0], row[1])


def test_a_batch_row_without_a_world_is_never_stepped():
    """The kernel dereferences each row's addresses: a row no world was bound to raises instead."""
    batch = kernels.PhysicsBatch(2)
    env = transport_v1.parallel_env(scenario="paper_concave")
    env.reset(seed=0)
    World(env.scenario, env.robot, env.physics, batch=(batch, 0))
    with pytest.raises(RuntimeError, match="not been built"):
        batch.step(np.zeros((2, 3, 2)), False)
    batch.step(np.zeros((1, 3, 2)), False, rows=np.array([0]))  # the bound row alone steps
    World(env.scenario, env.robot, env.physics, batch=(batch, 1))
    batch.step(np.zeros((2, 3, 2)), False)
