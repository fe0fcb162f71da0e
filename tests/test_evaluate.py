"""The evaluation command: its JSON schema, determinism, and one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
import yaml

from experiments import evaluate

TOP = {"episodes", "success_rate", "mean_episode_time_s", "mean_tracking_rmse_m", "max_tracking_error_m",
       "mean_reference_rmse_m", "collisions", "mean_control_ms", "per_episode", "policy", "scenario", "action_mode",
       "seed", "command", "model", "task"}
EPISODE = {"seed", "scenario", "kind", "obstacles", "bends", "success", "episode_time_s", "steps", "final_goal_distance_m",
           "tracking_rmse_m", "max_tracking_error_m", "reference_rmse_m", "collisions", "mean_control_ms", "replans",
           "phase"}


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
    assert 0 < res["mean_tracking_rmse_m"] < 0.015 and res["max_tracking_error_m"] >= res["mean_tracking_rmse_m"]
    # over approach and transport; the approach is tracked more tightly than the pushing
    assert 0 < res["mean_reference_rmse_m"] < res["mean_tracking_rmse_m"]
    assert res["model"] is None and res["task"] is None
    assert res["mean_episode_time_s"] == pytest.approx(ep["steps"] * 0.1)
    assert isinstance(res["collisions"], int) and res["mean_control_ms"] > 0
    assert ep["scenario"] == "paper_concave" and ep["phase"] == "transport"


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
