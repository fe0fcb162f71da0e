"""The evaluation command: its JSON schema, determinism, and one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
import yaml

from controllers.policy import FORWARD_ACTIONS, ForwardPolicy, ZeroPolicy
from controllers.rollout import StepLimit, rollout
from envs import transport_v1
from envs.transport.env import ACTION_MODES
from envs.transport.params import PAPER_ROBOT
from experiments import evaluate
from experiments.machine import machine_record

TOP = {"episodes", "success_rate", "mean_goal_distance_covered", "mean_episode_time_s", "mean_tracking_rmse_m", "max_tracking_error_m",
       "mean_reference_rmse_m", "collisions", "mean_control_ms", "mean_phase_time_s", "per_episode", "policy", "scenario",
       "action_mode", "seed", "command", "model", "task", "machine"}
EPISODE = {"seed", "scenario", "kind", "obstacles", "bends", "success", "episode_time_s", "steps", "initial_goal_distance_m",
           "final_goal_distance_m", "goal_distance_covered",
           "tracking_rmse_m", "max_tracking_error_m", "reference_rmse_m", "collisions", "mean_control_ms", "replans",
           "phase", "phase_time_s"}


def run(tmp_path, *args, name="out.json"):
    out = tmp_path / name
    code = evaluate.main([*args, "--out", str(out), "--quiet"])
    return code, (json.loads(out.read_text()) if out.exists() else None)


def without_timing(results: dict) -> dict:
    strip = lambda d: {k: v for k, v in d.items() if k not in ("mean_control_ms", "command")}
    return {**strip(results), "per_episode": [strip(e) for e in results["per_episode"]]}


def test_expert_results_follow_the_schema(tmp_path):
    code, res = run(tmp_path, "--policy", "expert", "--scenario", "paper_concave", "--episodes", "1")
    assert code == 0
    assert set(res) == TOP and res["episodes"] == 1 and len(res["per_episode"]) == 1
    ep = res["per_episode"][0]
    assert set(ep) == EPISODE
    assert ep["success"] is True and res["success_rate"] == 1.0
    assert res["machine"] == machine_record() and set(res["machine"]["cpu_features"]) == {"numba", "torch", "numpy"}
    # with the load feed-forward the push is tracked to a fraction of a millimetre (5 mm without it)
    assert 0 < res["mean_tracking_rmse_m"] < 0.002 and res["max_tracking_error_m"] >= res["mean_tracking_rmse_m"]
    # over approach and transport: the full-speed approach lags its reference more than the push
    assert res["mean_tracking_rmse_m"] < res["mean_reference_rmse_m"] < 0.01
    assert res["model"] is None and res["task"] is None
    assert res["mean_episode_time_s"] == pytest.approx(ep["steps"] * 0.1)
    assert isinstance(res["collisions"], int) and res["mean_control_ms"] > 0
    assert ep["scenario"] == "paper_concave" and ep["phase"] == "transport"
    # success: the centroid ended inside the 0.1 m goal tolerance, so nearly all the way was covered
    d0, d_end = ep["initial_goal_distance_m"], ep["final_goal_distance_m"]
    assert d0 > 1.0 and d_end <= 0.1 and ep["goal_distance_covered"] == pytest.approx((d0 - d_end) / d0)
    assert 1 - 0.1 / d0 <= ep["goal_distance_covered"] <= 1.0
    assert res["mean_goal_distance_covered"] == ep["goal_distance_covered"]


@pytest.mark.slow
def test_random_policy_has_no_tracking_and_seeds_follow_the_episode(tmp_path):
    code, res = run(tmp_path, "--policy", "random", "--scenario", "random", "--episodes", "3", "--seed", "40",
                    "--action-mode", "velocity")
    assert code == 0 and res["action_mode"] == "velocity"
    assert [e["seed"] for e in res["per_episode"]] == [40, 41, 42]
    assert res["mean_tracking_rmse_m"] is None and res["max_tracking_error_m"] is None
    assert res["mean_reference_rmse_m"] is None
    assert all(e["tracking_rmse_m"] is None and e["replans"] is None for e in res["per_episode"])
    assert res["success_rate"] == 0.0  # random actions do not transport anything in 400 s
    assert len({e["kind"] + str(e["final_goal_distance_m"]) for e in res["per_episode"]}) == 3


@pytest.mark.slow
def test_same_seed_gives_the_same_numbers(tmp_path):
    args = ("--policy", "expert", "--scenario", "random", "--episodes", "2", "--seed", "7")
    _, first = run(tmp_path, *args, name="a.json")
    _, second = run(tmp_path, *args, name="b.json")
    assert without_timing(first) == without_timing(second)
    _, other = run(tmp_path, "--policy", "expert", "--scenario", "random", "--episodes", "2", "--seed", "8", name="c.json")
    assert without_timing(other) != without_timing(first)


@pytest.mark.slow
def test_scenario_file_and_render(tmp_path):
    scenario = tmp_path / "mine.yaml"
    scenario.write_text(yaml.safe_dump({
        "arena": [4.0, 4.0], "object": {"vertices": [[1.6, 1.6], [2.4, 1.6], [2.4, 2.2], [1.6, 2.2]]},
        "robots": [[0.4, 0.4, 0.0], [0.4, 1.2, 0.0], [0.4, 2.8, 0.0]], "goal": [2.0, 3.0]}))
    gif = tmp_path / "run.gif"
    code, res = run(tmp_path, "--policy", "expert", "--scenario", str(scenario), "--episodes", "1",
                    "--render", str(gif))
    assert code == 0 and res["per_episode"][0]["success"] and gif.stat().st_size > 10_000


@pytest.mark.parametrize("args,message", [
    (["--policy", "dqn"], "unknown policy 'dqn'"),
    (["--policy", "expert", "--scenario", "no/such.yaml"], "neither a built-in"),
    (["--policy", "expert", "--episodes", "0"], "--episodes must be >= 1"),
    (["--policy", "expert", "--episodes", "two"], "invalid int value"),
    (["--policy", "expert", "--model", "missing.zip"], "is not a file"),
    (["--scenario", "paper_convex"], "required: --policy"),
    (["--policy", "expert", "--seed", "-1"], "--seed must be >= 0"),
    (["--policy", "expert", "--render", "run.txt"], "must be a .gif"),
    (["--policy", "random", "--model", "tests/conftest.py"], "takes none"),
    (["--policy", "forward", "--model", "tests/conftest.py"], "policy 'forward' takes none"),
    (["--policy", "zero", "--model", "tests/conftest.py"], "policy 'zero' takes none"),
    (["--policy", "forward", "--model", "x.zip"], "is not a file"),
])
def test_bad_arguments_give_one_line_and_exit_2(tmp_path, capsys, args, message):
    code = evaluate.main([*args, "--out", str(tmp_path / "x.json"), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and message in err and err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "x.json").exists()


def test_invalid_scenario_file_names_the_problem(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("arena: [4.0, 4.0]\nwind: 3\n")
    proc = subprocess.run([sys.executable, "-m", "experiments.evaluate", "--policy", "expert", "--scenario", str(bad),
                           "--out", str(tmp_path / "x.json")], capture_output=True, text=True)
    assert proc.returncode == 2 and "unknown key 'wind'" in proc.stderr and "Traceback" not in proc.stderr
    assert proc.stderr.count("\n") == 1


def test_out_that_is_a_directory_is_refused_before_running(tmp_path, capsys):
    code = evaluate.main(["--policy", "expert", "--out", str(tmp_path), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and "is a directory" in err and err.count("\n") == 1


@pytest.mark.slow
def test_random_policy_episodes_are_reproducible_on_their_own(tmp_path):
    _, two = run(tmp_path, "--policy", "random", "--scenario", "paper_convex", "--episodes", "2", "--seed", "5",
                 name="two.json")
    _, one = run(tmp_path, "--policy", "random", "--scenario", "paper_convex", "--episodes", "1", "--seed", "6",
                 name="one.json")
    assert without_timing(two)["per_episode"][1] == without_timing(one)["per_episode"][0]


# ------------------------------------------------------------------ the anchors: forward and zero
def _displacements(mode: str, policy, steps: int):
    """Each robot's displacement along and across its initial heading [m], its heading change
    [rad] and its final forward speed [m/s] after ``steps`` steps of ``policy`` on paper_convex."""
    env = transport_v1.parallel_env(scenario="paper_convex", action_mode=mode)
    run = rollout(env, policy, 0, [StepLimit(steps)])
    env.close()
    start, end = run.start.robot_poses, run.end.robot_poses
    dx, dy = (end[:, :2] - start[:, :2]).T
    c, s = np.cos(start[:, 2]), np.sin(start[:, 2])
    assert not run.end.robot_object_contact.any() and run.end.collisions == 0  # free driving only
    return dx * c + dy * s, -dx * s + dy * c, end[:, 2] - start[:, 2], run.end.robot_velocities[:, 0]


def test_forward_policy_drives_every_robot_straight_ahead_in_both_modes():
    robot = PAPER_ROBOT
    # velocity mode, (v, omega) = (1, 0): the servo holds v_max = 0.08 m/s, no turn
    t = 3.0
    along, across, turn, speed = _displacements("velocity", ForwardPolicy("velocity"), 30)
    assert np.all((0.95 * robot.v_max * t < along) & (along <= robot.v_max * t))  # 0.2375 of 0.24 m
    assert np.abs(across).max() < 1e-6 and np.abs(turn).max() < 1e-6
    assert speed == pytest.approx(robot.v_max, rel=1e-3)
    # torque mode, (right, left) = (1, 1): both wheels at tau_max, towards the motor curve's top speed
    t = 1.0
    along, across, turn, speed = _displacements("torque", ForwardPolicy("torque"), 10)
    assert np.all((0.5 * robot.top_speed * t < along) & (along <= robot.top_speed * t))  # 0.53 of 0.70 m
    assert np.abs(across).max() < 1e-6 and np.abs(turn).max() < 1e-6
    assert np.all((0.9 * robot.top_speed < speed) & (speed <= robot.top_speed))


@pytest.mark.parametrize("mode", ACTION_MODES)
def test_zero_policy_leaves_the_robots_still(mode):
    along, across, turn, speed = _displacements(mode, ZeroPolicy(), 30)
    assert max(np.abs(along).max(), np.abs(across).max(), np.abs(turn).max(), np.abs(speed).max()) < 1e-6


def test_anchor_actions_and_bad_action_mode():
    assert set(FORWARD_ACTIONS) == set(ACTION_MODES)  # one entry per env action mode
    torque, _ = ForwardPolicy("torque").predict(np.zeros((3, 71), np.float32))
    velocity, state = ForwardPolicy("velocity").predict(np.zeros((3, 71), np.float32), state="kept")
    zero, _ = ZeroPolicy().predict(np.zeros((3, 71), np.float32))
    assert torque.dtype == velocity.dtype == zero.dtype == np.float32 and state == "kept"
    assert torque.tolist() == [[1.0, 1.0]] * 3 and velocity.tolist() == [[1.0, 0.0]] * 3
    assert zero.tolist() == [[0.0, 0.0]] * 3
    with pytest.raises(ValueError, match=r"ForwardPolicy\.action_mode must be one of torque, velocity, got 'thrust'"):
        ForwardPolicy("thrust")


@pytest.mark.parametrize("policy", ["forward", "zero"])
def test_anchor_cli_writes_the_goal_distance_covered_of_the_env(tmp_path, policy):
    """The JSON's d0, d_end and (d0 - d_end) / d0 against the same 40 steps stepped by hand."""
    steps, mode = 40, "torque"  # 40 torque steps forward: the robots reach the object and push it
    code, res = run(tmp_path, "--policy", policy, "--scenario", "paper_convex", "--episodes", "1",
                    "--action-mode", mode, "--max-steps", str(steps))
    assert code == 0 and set(res) == TOP and res["policy"] == policy and res["model"] is None
    ep = res["per_episode"][0]
    assert set(ep) == EPISODE and ep["steps"] == steps and ep["success"] is False
    assert ep["tracking_rmse_m"] is None and ep["replans"] is None

    env = transport_v1.parallel_env(scenario="paper_convex", action_mode=mode)
    env.reset(seed=0)
    goal = np.array(env.unwrapped.scenario.goal)
    d0 = np.linalg.norm(goal - env.unwrapped.snapshot().object_pose[:2])
    action = np.array([1.0, 1.0] if policy == "forward" else [0.0, 0.0], np.float32)
    for _ in range(steps):
        env.step({agent: action for agent in env.agents})
    d_end = np.linalg.norm(goal - env.unwrapped.snapshot().object_pose[:2])
    env.close()
    assert ep["initial_goal_distance_m"] == pytest.approx(d0, abs=1e-12)
    assert ep["final_goal_distance_m"] == pytest.approx(d_end, abs=1e-12)
    assert ep["goal_distance_covered"] == pytest.approx((d0 - d_end) / d0, abs=1e-12)
    assert res["mean_goal_distance_covered"] == ep["goal_distance_covered"]
    if policy == "forward":
        assert ep["goal_distance_covered"] > 0.005  # the object was pushed
    else:
        assert ep["goal_distance_covered"] == 0.0 and d_end == d0  # nothing moved


# ------------------------------------------------------------------ plain SB3 zips (no config.yml)
def _plain_model(tmp_path, algo: str):
    """A tiny SB3 model of ``algo`` on the centralized Gymnasium id, saved as a plain zip."""
    import gymnasium
    import stable_baselines3

    import baselines  # noqa: F401 - registers the ids

    env = gymnasium.make("transport/CentralTransport-v0", scenario="paper_convex", max_cycles=50)
    cls = getattr(stable_baselines3, algo.upper())
    kwargs = {"n_steps": 64, "batch_size": 64, "n_epochs": 1} if algo == "ppo" else {"n_steps": 16}
    model = cls("MlpPolicy", env, seed=0, device="cpu", policy_kwargs={"net_arch": [16]}, **kwargs)
    model.learn(128)
    path = tmp_path / f"my_{algo}.zip"
    model.save(path)
    return path, env


@pytest.mark.parametrize("algo", ["ppo", "a2c"])
def test_plain_sb3_zip_evaluates_with_defaults(tmp_path, algo):
    import numpy as np

    path, env = _plain_model(tmp_path, algo)
    code, res = run(tmp_path, "--model", str(path), "--scenario", "paper_convex", "--episodes", "1", "--max-steps", "20")
    assert code == 0 and set(res) == TOP
    assert (res["policy"], res["task"], res["action_mode"], res["model"]) == (algo, "transport", "torque", str(path))
    assert res["per_episode"][0]["steps"] == 20 and res["success_rate"] == 0.0
    # the same 20 steps through gymnasium and the model itself: the evaluation fed it the same observations
    from baselines.policies import sb3_class

    import gymnasium

    model = sb3_class(algo).load(path, device="cpu")
    env = gymnasium.make("transport/CentralTransport-v0", scenario="paper_convex")  # max_cycles as evaluated
    obs, _ = env.reset(seed=0)
    for _ in range(20):
        action, _ = model.predict(obs, deterministic=True)
        obs, *_ = env.step(np.clip(action, -1.0, 1.0))
    snap = env.unwrapped.parallel.unwrapped.snapshot()
    assert res["per_episode"][0]["final_goal_distance_m"] == pytest.approx(
        float(np.hypot(*(snap.goal - snap.object_pose[:2]))), abs=1e-12)


def test_plain_sb3_zip_errors_name_what_was_expected(tmp_path, capsys):
    path, _ = _plain_model(tmp_path, "a2c")
    cases = [(["--model", str(path), "--wrapper", "shared"], "shapes (213,)/(6,) do not fit this env: --task transport "
                                                              "--wrapper shared expects (71,)/(2,) (they fit --task "
                                                              "transport --wrapper central)"),
             (["--model", str(path), "--task", "track"], "--task track --wrapper central expects ("),
             (["--model", str(path), "--policy", "ppo"], "is a a2c model, not ppo"),
             (["--policy", "expert", "--task", "track"], "--task and --wrapper are for learned models"),
             (["--model", str(path), "--max-steps", "0"], "--max-steps must be >= 1")]
    for args, message in cases:
        code, res = run(tmp_path, *args, "--episodes", "1")
        err = capsys.readouterr().err
        assert code == 2 and res is None and err.count("\n") == 1 and message in err, (args, err)
    not_sb3 = tmp_path / "notes.zip"
    import zipfile

    with zipfile.ZipFile(not_sb3, "w") as archive:
        archive.writestr("readme.txt", "hello")
    code, _ = run(tmp_path, "--model", str(not_sb3))
    assert code == 2 and "is not a Stable-Baselines3 model zip" in capsys.readouterr().err


def test_the_expert_s_time_per_phase_adds_up_to_the_episode():
    result = evaluate.evaluate("expert", "push", 2, 0, progress=False)
    for e in result["per_episode"]:
        phases = e["phase_time_s"]
        assert set(phases) <= {"calculate", "approach", "transport", "backoff"} and phases["transport"] > 0
        assert sum(phases.values()) == pytest.approx(e["episode_time_s"])
    mean = result["mean_phase_time_s"]
    assert mean["transport"] == pytest.approx(np.mean([e["phase_time_s"]["transport"] for e in result["per_episode"]]))
    assert evaluate.evaluate("zero", "push", 1, 0, progress=False, max_steps=5)["mean_phase_time_s"] is None
