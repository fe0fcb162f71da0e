"""The experiment runner (``experiments.run``): a tiny config end to end (summary, episodes,
report and plots), resume after SIGKILL, config errors before any work, the run-folder guards,
and the summary's intervals (``experiments.summary``)."""

from __future__ import annotations

import csv
import json
import math
import pathlib
import re
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import yaml

from baselines.train import load_hyperparams
from experiments import run as runner
from experiments.config import ConfigError, load_config, unit_id
from experiments.machine import features_text, machine_line
from experiments.summary import SUMMARY_KEYS, summary_rows, t_interval, wilson_interval

REPO = pathlib.Path(__file__).resolve().parents[1]
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
PPO_TINY = {  # baselines/hyperparams/ppo.yml's structure at a test's scale
    "n_envs": 1,
    "eval_freq": 150,      # SB3 evaluations at 150 and 300 timesteps: a two-point learning curve
    "eval_episodes": 1,
    "checkpoint_freq": 150,
    "model": {"policy": "MlpPolicy", "learning_rate": 3.0e-4, "n_steps": 64, "batch_size": 32, "n_epochs": 1,
              "gamma": 0.99, "policy_kwargs": {"net_arch": [16, 16], "log_std_init": -0.5}},
    "shared": {"n_envs": 1, "model": {"n_steps": 64, "batch_size": 64}},
}


def write_yaml(path: pathlib.Path, data) -> pathlib.Path:
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def tiny_config(folder: pathlib.Path) -> pathlib.Path:
    """expert + random + a 300-step PPO (transport only: a learned track policy that fails
    costs about 4 s per evaluation episode in the planner) on paper_convex and random 0-1,
    both tasks, one training seed, one episode per fixed scenario."""
    write_yaml(folder / "ppo_tiny.yml", {"transport": PPO_TINY, "track": PPO_TINY})
    return write_yaml(folder / "tiny.yaml", {
        "name": "tiny", "description": "The test suite's end-to-end run.",
        "scenarios": ["paper_convex", {"name": "random", "seeds": [0, 2]}],
        "tasks": ["transport", "track"],
        "policies": ["expert", "random",
                     {"name": "ppo", "timesteps": 300, "hyperparams": "ppo_tiny.yml", "tasks": ["transport"]}],
        "training_seeds": [0],
        "evaluation": {"episodes": 1, "seed": 0},
    })


def fixed_config(folder: pathlib.Path, file: str = "fixed.yaml", **overrides) -> pathlib.Path:
    """Deterministic units only (no training)."""
    data = {"name": "fixed", "scenarios": ["paper_convex", {"name": "random", "seeds": [0, 3]}], "tasks": ["transport"],
            "policies": ["expert", "random"], "evaluation": {"episodes": 1}}
    data.update(overrides)
    return write_yaml(folder / file, data)


def png_size(path: pathlib.Path) -> tuple[int, int]:
    """(width, height) from a PNG's IHDR chunk, after checking the signature."""
    data = path.read_bytes()
    assert data[:8] == PNG_SIGNATURE, f"{path.name} is not a PNG"
    assert data[12:16] == b"IHDR"
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def report_links(run_dir: pathlib.Path) -> list[str]:
    return re.findall(r"!\[[^\]]*\]\(plots/([^)]+)\)", (run_dir / "REPORT.md").read_text())


def read_csv(path: pathlib.Path) -> list[dict]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


# ---------------------------------------------------------------------- end to end
@pytest.mark.slow
def test_tiny_config_end_to_end_and_a_report_that_survives_missing_files(tmp_path):
    config = tiny_config(tmp_path)
    out = tmp_path / "run"
    assert runner.main([str(config), "--out", str(out), "--quiet"]) == 0

    # summary.json: exactly the documented keys, one row per (scenario, task, policy)
    rows = json.loads((out / "summary.json").read_text())
    assert all(set(r) == set(SUMMARY_KEYS) for r in rows)
    keys = [(r["scenario"], r["task"], r["policy"]) for r in rows]
    expected = {(s, t, p) for s in ("paper_convex", "random") for t in ("transport", "track") for p in ("expert", "random")}
    expected |= {("paper_convex", "transport", "ppo"), ("random", "transport", "ppo")}
    assert len(keys) == len(set(keys)) and set(keys) == expected
    by = {k: r for k, r in zip(keys, rows)}
    for r in rows:
        low, high = r["success_ci95"]
        assert 0.0 <= low <= r["success_rate"] <= high <= 1.0
        assert r["episodes"] == (1 if r["scenario"] == "paper_convex" else 2)
        n = r["episodes"]
        wins = round(r["success_rate"] * n)
        assert (low, high) == pytest.approx(wilson_interval(wins, n))  # one seed: the pooled episodes' interval
        assert 0.0 < r["mean_episode_time_s"] <= 400.0 and isinstance(r["collisions"], int) and r["collisions"] >= 0
        if r["algo"] in ("expert", "random"):
            assert r["wrapper"] is None and r["training_steps"] is None and r["training_wall_s"] is None
            assert r["seeds"] == [] and r["units"] == [f"{r['policy']}-{r['scenario']}"]
        else:
            assert r["wrapper"] == "central" and r["seeds"] == [0]
            assert r["training_steps"] >= 300 and r["training_wall_s"] > 0  # PPO rounds up to whole rollouts
            assert r["units"] == [f"ppo-transport-{r['scenario']}-s0"]
    expert = by[("paper_convex", "transport", "expert")]
    assert expert["success_rate"] == 1.0 and 0.0 < expert["tracking_rmse_m"] < 0.05
    # goal distance covered: one episode has no interval, two get the t interval of the pooled episodes
    covered = json.loads((out / "evals" / "expert-paper_convex.json").read_text())["per_episode"][0]["goal_distance_covered"]
    assert expert["mean_goal_distance_covered"] == covered > 0.9 and expert["goal_distance_covered_ci95"] is None
    on_random = by[("random", "transport", "random")]
    values = [e["goal_distance_covered"] for e in json.loads((out / "evals" / "random-random.json").read_text())["per_episode"]]
    assert on_random["mean_goal_distance_covered"] == pytest.approx(np.mean(values))
    assert on_random["goal_distance_covered_ci95"] == pytest.approx(list(t_interval(values, low=-math.inf)))
    assert by[("random", "transport", "expert")]["success_rate"] == 1.0  # random scenarios 0 and 1 (docs: 1.00 on 0-99)
    assert by[("random", "transport", "random")]["success_rate"] == 0.0
    assert by[("random", "transport", "random")]["tracking_rmse_m"] is None
    for s in ("paper_convex", "random"):  # untrained policies have no task: their rows repeat per task
        for p in ("expert", "random"):
            strip = lambda r: {k: v for k, v in r.items() if k != "task"}
            assert strip(by[(s, "transport", p)]) == strip(by[(s, "track", p)])

    # episodes.csv: one line per evaluated episode, with the units' labels and the episode seeds
    lines = read_csv(out / "episodes.csv")
    units = {"expert-paper_convex": [0], "random-paper_convex": [0], "ppo-transport-paper_convex-s0": [0],
             "expert-random": [0, 1], "random-random": [0, 1], "ppo-transport-random-s0": [0, 1]}
    assert sorted((e["unit"], int(e["seed"])) for e in lines) == sorted((u, s) for u, seeds in units.items() for s in seeds)
    for e in lines:
        result = json.loads((out / "evals" / f"{e['unit']}.json").read_text())
        episode = next(x for x in result["per_episode"] if x["seed"] == int(e["seed"]))
        assert e["scenario"] == result["scenario"] and e["policy"] == result["policy"]
        assert e["wrapper"] == ("central" if e["algo"] == "ppo" else "")  # none for expert and random
        assert e["success"] == str(episode["success"]) and int(e["steps"]) == episode["steps"]
    # each unit's trajectory: the first episode, step by step
    for uid in units:
        result = json.loads((out / "evals" / f"{uid}.json").read_text())
        with np.load(out / "evals" / f"{uid}.traj.npz") as traj:
            assert traj["robot_poses"].shape == (result["per_episode"][0]["steps"] + 1, 3, 3)
            assert traj["object_pose"].shape == (result["per_episode"][0]["steps"] + 1, 3)
            assert (traj["tracking_errors"].shape[0] > 0) == uid.startswith("expert")

    # REPORT.md links exactly the plots, and every plot is a real PNG
    plots = {
        "success_rates.png", "learning_paper_convex_transport.png", "learning_random_transport.png",
        "trajectories_paper_convex.png", "trajectories_random.png", "tracking_paper_convex.png", "tracking_random.png",
    }
    assert {p.name for p in (out / "plots").iterdir()} == plots
    assert sorted(report_links(out)) == sorted(plots)
    for name in plots:
        width, height = png_size(out / "plots" / name)
        assert width >= 300 and height >= 200 and (out / "plots" / name).stat().st_size > 10_000, name
    report = (out / "REPORT.md").read_text()
    assert "# Experiment `tiny`" in report and "The test suite's end-to-end run." in report
    assert f"--out {out}" in report and f"* Machine: {machine_line()}\n" in report and "Python " in report
    assert f"* CPU features: {features_text()} (experiments/machine.py)\n" in report
    table = [line for line in report.splitlines() if re.match(r"\| (expert|random|ppo) \|", line)]
    assert len(table) == len(rows)
    assert "| expert | paper_convex | transport | 1.00 [" in report
    assert f"| expert | paper_convex | transport | 1.00 [{expert['success_ci95'][0]:.2f}, 1.00] | {covered:.2f} |" in report
    assert report.count("*How to read:*") == len(plots)
    assert not list(out.rglob("*.tmp"))

    # missing or torn inputs: those plots are left out with a note, the rest is drawn
    (out / "evals" / "expert-paper_convex.traj.npz").unlink()
    (out / "evals" / "expert-random.traj.npz").write_bytes(b"not an npz")
    (out / "models" / "ppo-transport-random-s0" / "eval" / "evaluations.npz").unlink()
    runner.write_results(runner.load_config(config), out)
    left = {p.name for p in (out / "plots").iterdir()}
    assert left == plots - {"learning_random_transport.png", "tracking_paper_convex.png", "tracking_random.png"}
    assert sorted(report_links(out)) == sorted(left)  # the stale PNGs were removed, the links follow
    report = (out / "REPORT.md").read_text()
    assert "paper_convex: no expert trajectory" in report and "random: no expert trajectory" in report
    assert re.search(r"no evaluations\.npz .*: ppo \(random, transport\)", report)
    assert "paper_convex: no tracking errors" in report and "random: no tracking errors" in report


@pytest.mark.slow
def test_forward_and_zero_anchors_run_as_fixed_policies(tmp_path):
    """forward and zero in a config's policies: evaluated once per scenario with no training, in
    the config's action mode (velocity: forward drives at v_max), their rows after the expert."""
    config = fixed_config(tmp_path, scenarios=["paper_convex"], policies=["zero", "forward", "expert"],
                          action_mode="velocity")
    exp = runner.load_config(config)
    assert [p.fixed for p in exp.policies] == [True, True, True]
    out = tmp_path / "run"
    assert runner.main([str(config), "--out", str(out), "--quiet"]) == 0
    assert sorted(p.name for p in (out / "evals").glob("*.json")) == [
        "expert-paper_convex.json", "forward-paper_convex.json", "zero-paper_convex.json"]
    assert not (out / "models").exists() or not any((out / "models").iterdir())
    rows = {r["policy"]: r for r in json.loads((out / "summary.json").read_text())}
    for name in ("forward", "zero"):
        row = rows[name]
        assert set(row) == set(SUMMARY_KEYS) and row["algo"] == name and row["wrapper"] is None
        assert row["training_steps"] is None and row["seeds"] == [] and row["units"] == [f"{name}-paper_convex"]
        assert row["success_rate"] == 0.0 and row["success_ci95"] == pytest.approx(list(wilson_interval(0, 1)))
        assert row["goal_distance_covered_ci95"] is None  # one episode
        result = json.loads((out / "evals" / f"{name}-paper_convex.json").read_text())
        assert result["action_mode"] == "velocity" and result["per_episode"][0]["steps"] == 4000  # timed out
        assert row["mean_goal_distance_covered"] == result["per_episode"][0]["goal_distance_covered"]
    assert rows["zero"]["mean_goal_distance_covered"] == 0.0
    with np.load(out / "evals" / "forward-paper_convex.traj.npz") as traj:
        start, later = traj["robot_poses"][0], traj["robot_poses"][30]
    along = np.sum((later[:, :2] - start[:, :2]) * np.stack([np.cos(start[:, 2]), np.sin(start[:, 2])], 1), axis=1)
    assert along == pytest.approx(0.2375, abs=2e-3)  # 3 s at the 0.08 m/s set-point, less the servo's rise
    with np.load(out / "evals" / "zero-paper_convex.traj.npz") as traj:
        assert np.abs(traj["robot_poses"] - traj["robot_poses"][0]).max() < 1e-6
    # REPORT.md: expert first, then the anchors in FIXED_POLICIES order; the covered column beside success
    report = (out / "REPORT.md").read_text()
    table = [line.split(" | ")[0] for line in report.splitlines() if re.match(r"\| (expert|forward|zero) \|", line)]
    assert table == ["| expert", "| forward", "| zero"]
    assert f"| zero | paper_convex | transport | 0.00 [0.00, {wilson_interval(0, 1)[1]:.2f}] | 0.00 |" in report
    lines = read_csv(out / "episodes.csv")
    assert {e["unit"]: float(e["goal_distance_covered"]) for e in lines} == {
        f"{p}-paper_convex": rows[p]["mean_goal_distance_covered"] for p in ("expert", "forward", "zero")}


def test_the_driver_imports_the_code_it_runs_when_it_starts():
    """Everything of the project a run calls is imported with experiments.run, not when first
    used: an hours-long run's driver then writes its summary and report with the code it started
    with, even when the files change under it (a lazy import of the summary once failed a run at
    its end, hours in). Ray stays optional: it is imported only for --backend ray."""
    code = ("import sys; import experiments.run; "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('experiments', 'baselines', 'ray')))")
    out = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, check=True).stdout
    loaded = set(eval(out))
    wanted = {"experiments.config", "experiments.evaluate", "experiments.plots", "experiments.report",
              "experiments.status", "experiments.summary", "baselines.train"}
    assert wanted <= loaded, sorted(wanted - loaded)
    assert not {m for m in loaded if m == "ray" or m.startswith("ray.") or m == "experiments.ray_backend"}


def test_resume_needs_the_same_config_and_a_new_run_an_empty_folder(tmp_path, capsys):
    config = fixed_config(tmp_path, scenarios=["paper_convex"], policies=["expert"])
    out = tmp_path / "run"
    assert runner.main([str(config), "--out", str(out), "--quiet"]) == 0
    files = lambda: {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    before = files()
    capsys.readouterr()

    assert runner.main([str(config), "--out", str(out), "--quiet"]) == 2
    assert "already holds a run" in capsys.readouterr().err
    changed = fixed_config(tmp_path, "changed.yaml", scenarios=["paper_convex"], policies=["expert"],
                           evaluation={"episodes": 2})
    assert runner.main([str(changed), "--resume", "--out", str(out), "--quiet"]) == 2
    assert "differs" in capsys.readouterr().err
    assert files() == before  # neither touched the run

    empty = tmp_path / "empty"
    empty.mkdir()
    assert runner.main([str(changed), "--resume", "--out", str(empty), "--quiet"]) == 2
    assert "no config.yml" in capsys.readouterr().err and not any(empty.iterdir())


def test_resume_accepts_its_own_config_with_per_scenario_budgets(tmp_path):
    # config.yml writes the budgets' (label, steps) pairs as YAML lists; a resume compares the
    # config as written, so a run with per-scenario budgets can be resumed (it could not be).
    path = tmp_path / "budgets.yaml"
    path.write_text("name: budgets\nscenarios: [paper_convex, paper_concave]\n"
                    "policies:\n  - expert\n  - {name: ppo, timesteps: {paper_convex: 300}}\n")
    exp = load_config(path)
    out = tmp_path / "run"
    out.mkdir()
    (out / "config.yml").write_text(yaml.safe_dump(exp.resolved, sort_keys=False))
    assert runner._run_folder(exp, out, resume=True) == out.absolute()
    changed = tmp_path / "changed.yaml"
    changed.write_text(path.read_text().replace("300", "400"))
    with pytest.raises(ConfigError, match="differs"):
        runner._run_folder(load_config(changed), out, resume=True)


def test_unit_ids_name_the_folders_the_summary_reads(tmp_path):
    """Experiment.units() and the summary name a unit alike (experiments.config.unit_id): a
    fixed policy ``label-scenario``, a learned one ``label-task-scenario-sSEED`` for each task,
    scenario and training seed; a task without a seed (or the reverse) is an error."""
    path = write_yaml(tmp_path / "ids.yaml", {
        "name": "ids", "scenarios": ["paper_convex", {"name": "random", "seeds": [0, 1]}],
        "tasks": ["transport", "track"], "training_seeds": [3, 5],
        "policies": ["expert", {"name": "ppo", "label": "mine", "timesteps": 300}]})
    exp = load_config(path)
    units = exp.units()
    learned = [f"mine-{t}-{sc}-s{s}" for sc in ("paper_convex", "random") for t in ("transport", "track") for s in (3, 5)]
    assert [u.id for u in units if u.kind == "train"] == learned
    assert [u.id for u in units if u.kind == "eval"] == ["expert-paper_convex", *learned[:4], "expert-random", *learned[4:]]
    assert all(u.depends == u.id for u in units if u.kind == "eval" and u.task is not None)
    episode = {"success": True, "episode_time_s": 100.0, "collisions": 0, "goal_distance_covered": 1.0}
    results = {u.id: {"success_rate": 1.0, "mean_tracking_rmse_m": None, "mean_reference_rmse_m": None,
                      "per_episode": [episode]} for u in units if u.kind == "eval"}
    for uid in learned:  # the summary reads each learned unit's training.json from its folder, models/<id>/
        (tmp_path / "models" / uid).mkdir(parents=True)
        (tmp_path / "models" / uid / "training.json").write_text(json.dumps({"timesteps": 300, "wall_time_s": 1.0}))
    del results["mine-track-random-s5"]  # one seed not evaluated: no row for its policy, scenario and task
    rows = summary_rows(exp, tmp_path, results)
    assert {(r["policy"], r["scenario"], r["task"]) for r in rows if r["policy"] == "mine"} == {
        ("mine", "paper_convex", "transport"), ("mine", "paper_convex", "track"), ("mine", "random", "transport")}
    assert {r["units"][0] for r in rows if r["policy"] == "expert"} == {"expert-paper_convex", "expert-random"}
    with pytest.raises(ValueError, match="task and a seed or neither"):
        unit_id("mine", "random", "track")
    with pytest.raises(ValueError, match="task and a seed or neither"):
        unit_id("mine", "random", seed=0)


# ---------------------------------------------------------------------- config errors
def _base(folder: pathlib.Path) -> dict:
    write_yaml(folder / "ppo_tiny.yml", {"transport": PPO_TINY, "track": PPO_TINY})
    return {"name": "bad", "scenarios": ["paper_convex", {"name": "random", "seeds": [0, 2]}],
            "tasks": ["transport", "track"],
            "policies": ["expert", "random", {"name": "ppo", "timesteps": 300, "hyperparams": "ppo_tiny.yml"}],
            "training_seeds": [0], "evaluation": {"episodes": 1}}


def _set(path: list, value):
    """A config edit: set data[path[0]][path[1]]... = value (a None value deletes the key)."""
    def edit(data):
        target = data
        for key in path[:-1]:
            target = target[key]
        if value is None:
            del target[path[-1]]
        else:
            target[path[-1]] = value
        return data
    return edit


BAD_CONFIGS = {
    "unknown top-level key": (_set(["budget"], 5), "'budget'"),
    "unknown policy key": (_set(["policies", 2, "learning_rate"], 0.1), "'policies[2].learning_rate'"),
    "bad policy name": (_set(["policies", 0], "exprt"), "'policies[0].name'"),
    "missing timesteps": (_set(["policies", 2, "timesteps"], None), "'policies[2].timesteps'"),
    "zero timesteps": (_set(["policies", 2, "timesteps"], 0), "'policies[2].timesteps'"),
    "missing scenario file": (_set(["scenarios", 0], "no_such_scenario.yaml"), "'scenarios[0]'"),
    "empty seed range": (_set(["scenarios", 1, "seeds"], [3, 3]), "'scenarios[1].seeds'"),
    "negative seed": (_set(["scenarios", 1, "seeds"], [-1, 2]), "'scenarios[1].seeds'"),
    "one-number seed range": (_set(["scenarios", 1, "seeds"], [4]), "'scenarios[1].seeds'"),
    "training for the expert": (_set(["policies", 0], {"name": "expert", "timesteps": 10}), "'policies[0].timesteps'"),
    "a task the config lacks": (_set(["policies", 2, "tasks"], ["push"]), "'policies[2].tasks'"),
    "missing hyperparameter file": (_set(["policies", 2, "hyperparams"], "none.yml"), "'policies[2].hyperparams'"),
    "label used twice": (_set(["policies", 1], {"name": "random", "label": "expert"}), "'policies[1].label'"),
    "no episodes": (_set(["evaluation", "episodes"], 0), "'evaluation.episodes'"),
    "unknown task": (_set(["tasks"], ["transport", "carry"]), "'tasks'"),
    "unknown randomization preset": (_set(["randomization"], "wild"), "'randomization'"),
}


@pytest.mark.parametrize("case", sorted(BAD_CONFIGS))
def test_bad_config_exits_2_naming_the_key_before_any_work(tmp_path, capsys, case):
    edit, key = BAD_CONFIGS[case]
    config = write_yaml(tmp_path / "bad.yaml", edit(_base(tmp_path)))
    out = tmp_path / "out"
    assert runner.main([str(config), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and key in err and len(err.strip().splitlines()) == 1
    assert not out.exists()  # validated before the run folder is made


def test_unreadable_config_and_bad_jobs_exit_2(tmp_path, capsys):
    assert runner.main([str(tmp_path / "missing.yaml"), "--quiet"]) == 2
    assert "missing.yaml" in capsys.readouterr().err
    (tmp_path / "list.yaml").write_text("- name: x\n")
    assert runner.main([str(tmp_path / "list.yaml"), "--quiet"]) == 2
    assert "mapping" in capsys.readouterr().err
    good = write_yaml(tmp_path / "good.yaml", _base(tmp_path))
    assert runner.main([str(good), "--jobs", "0", "--out", str(tmp_path / "out"), "--quiet"]) == 2
    assert "--jobs" in capsys.readouterr().err and not (tmp_path / "out").exists()


def _same_tier(config, like) -> bool:
    """Whether two experiment configs run the same tier: scenarios (with their evaluation seeds),
    tasks, action mode and training seeds."""
    def tier(c):
        return c.scenarios, c.tasks, c.action_mode, c.training_seeds
    return tier(config) == tier(like)


def _except(keys: tuple[str, ...], hyperparams: dict) -> dict:
    """``hyperparams`` without ``keys``."""
    return {k: v for k, v in hyperparams.items() if k not in keys}


def _track_run(name: str, like, label: str):
    """experiments/configs/<name>.yaml, a track run of its own: ``like``'s tier (_same_tier),
    and as policies the SMC anchor and one learned row labelled ``label``. Returns the config,
    that row's PolicySpec and its resolved hyperparameters."""
    config = runner.load_config(REPO / "experiments" / "configs" / f"{name}.yaml")
    assert [p.label for p in config.policies] == ["expert", label] and _same_tier(config, like)
    row = config.policies[1]
    return config, row, load_hyperparams(row.name, "track", row.wrapper, row.hyperparams)


def test_shipped_configs_are_valid():
    quick = runner.load_config(REPO / "experiments" / "configs" / "quick.yaml")
    assert [s.label for s in quick.scenarios] == ["paper_convex", "paper_concave", "random", "push"]
    assert quick.scenarios[2].seeds == (0, 1, 2) and quick.scenarios[3].seeds == tuple(range(10))
    assert quick.tasks == ("transport",)
    assert [p.label for p in quick.policies] == ["expert", "random", "forward", "ppo"] and quick.training_seeds == (0,)
    assert quick.policies[3].budget("push") == 60000 and quick.policies[3].budget("random") == 30000
    tiers = runner.load_config(REPO / "experiments" / "configs" / "tiers.yaml")
    assert [s.label for s in tiers.scenarios] == ["push", "push_turn", "approach", "random"]
    assert {p.label for p in tiers.policies} == {"expert", "forward", "zero", "random", "ppo", "ppo_shared", "bc",
                                                "bc_ppo"}
    trained = {(u.policy.label, u.scenario.label) for u in tiers.units() if u.kind == "train"}
    assert ("ppo", "random") in trained and ("ppo_shared", "push") in trained and ("bc", "push_turn") not in trained
    assert len([u for u in tiers.units() if u.kind == "train"]) == 21 and tiers.training_seeds == (0, 1, 2)
    assert all(p.budget("push") >= 2_000_000 for p in tiers.policies if p.name in ("ppo", "bc_ppo"))
    # tiers_push_bc re-runs tiers.yaml's push-tier imitation units: the same policies and units
    push_bc = runner.load_config(REPO / "experiments" / "configs" / "tiers_push_bc.yaml")
    same = {p.label: p for p in tiers.policies}
    assert all(same[p.label] == p for p in push_bc.policies) and push_bc.scenarios == tiers.scenarios[:1]
    assert (push_bc.action_mode, push_bc.tasks, push_bc.training_seeds) == (tiers.action_mode, tiers.tasks, (0, 1, 2))
    assert {u.id for u in push_bc.units() if u.kind == "train"} == {
        u.id for u in tiers.units() if u.kind == "train" and u.policy.label in ("bc", "bc_ppo")}
    # tiers_turn_approach_2m: tiers.yaml's push_turn and approach PPO units at the push budget,
    # everything else (scenarios, hyperparameters, seeds, anchors) as tiers.yaml's
    turn = runner.load_config(REPO / "experiments" / "configs" / "tiers_turn_approach_2m.yaml")
    assert turn.scenarios == tiers.scenarios[1:3] and [p.label for p in turn.policies] == ["expert", "forward", "ppo"]
    assert all(same[p.label] == p for p in turn.policies[:2])
    assert (turn.policies[2].name, turn.policies[2].wrapper, turn.policies[2].hyperparams) == (
        same["ppo"].name, same["ppo"].wrapper, same["ppo"].hyperparams)
    assert [turn.policies[2].budget(s) for s in ("push_turn", "approach")] == [same["ppo"].budget("push")] * 2
    assert (turn.action_mode, turn.tasks, turn.training_seeds) == (tiers.action_mode, tiers.tasks, (0, 1, 2))
    assert {u.id for u in turn.units() if u.kind == "train"} == {
        u.id for u in tiers.units() if u.kind == "train" and u.policy.label == "ppo"
        and u.scenario.label in ("push_turn", "approach")}
    # tiers_push_turn_bc: the push tier's imitation rows (the same policies, hyperparameters and
    # budgets) on the push_turn tier, with tiers.yaml's push_turn scenarios and anchors
    turn_bc = runner.load_config(REPO / "experiments" / "configs" / "tiers_push_turn_bc.yaml")
    assert turn_bc.scenarios == tiers.scenarios[1:2] and [p.label for p in turn_bc.policies] == [
        "expert", "forward", "bc", "bc_ppo"]
    assert all(same[p.label] == p for p in turn_bc.policies[:2])
    for row in turn_bc.policies[2:]:
        like = same[row.label]
        assert (row.name, row.wrapper, row.hyperparams, row.budget("push_turn")) == (
            like.name, like.wrapper, like.hyperparams, like.budget("push"))
    assert (turn_bc.action_mode, turn_bc.tasks, turn_bc.training_seeds) == (tiers.action_mode, tiers.tasks, (0, 1, 2))
    # runs of their own that vary one learned row of these (tiers_push_turn_bc_std included),
    # each on one tier with the tiers run's anchors: another hyperparameters file at the same
    # budget (tests/test_tier_models.py checks what the files change), or the same one at twice it
    std = runner.load_config(REPO / "experiments" / "configs" / "tiers_push_turn_bc_std.yaml")
    for name, tier, label, like, factor in (("tiers_push_turn_bc_lr", "push_turn", "bc_ppo_lr", turn_bc.policies[3], 1),
                                            ("tiers_push_turn_bc_std", "push_turn", "bc_ppo_std", turn_bc.policies[3], 1),
                                            ("tiers_push_turn_bc_std_4m", "push_turn", "bc_ppo_std", std.policies[2], 2),
                                            ("tiers_push_turn_4m", "push_turn", "ppo", turn.policies[2], 2),
                                            ("tiers_push_4m", "push", "ppo", same["ppo"], 2)):
        variant = runner.load_config(REPO / "experiments" / "configs" / f"{name}.yaml")
        assert variant.scenarios == tuple(s for s in tiers.scenarios if s.label == tier), name
        assert [p.label for p in variant.policies] == ["expert", "forward", label]
        assert all(same[p.label] == p for p in variant.policies[:2])
        assert (variant.action_mode, variant.tasks, variant.training_seeds) == (tiers.action_mode, tiers.tasks, (0, 1, 2))
        row = variant.policies[2]
        assert (row.name, row.wrapper) == (like.name, like.wrapper), name
        assert (row.hyperparams == like.hyperparams) == (factor == 2), name
        assert row.budget(tier) == factor * like.budget(tier) == factor * 2_000_000, name
    track = runner.load_config(REPO / "experiments" / "configs" / "tiers_track.yaml")
    assert track.tasks == ("track",) and track.action_mode == "velocity" and track.training_seeds == (0, 1, 2)
    assert [s.label for s in track.scenarios] == ["random"] and track.scenarios[0].seeds == tuple(range(20))
    assert [p.label for p in track.policies] == ["expert", "zero", "bc_shared_all", "bc", "bc_shared", "bc_ppo_shared",
                                                 "ppo_shared"]
    assert [p.wrapper for p in track.policies[2:]] == ["shared", "central", "shared", "shared", "shared"]
    resolved = {p.label: load_hyperparams(p.name, "track", p.wrapper, p.hyperparams) for p in track.policies[2:]}
    # the ablation reads the whole observation, every other network the reference fields
    assert [hp.get("observe", "all") for hp in resolved.values()] == ["all"] + ["reference"] * 4
    policies = {p.label: p for p in track.policies}
    for label in ("bc_ppo_shared", "ppo_shared"):
        assert resolved[label]["tracking"]["terminate_distance"] == 0.3
        assert policies[label].budget("random") == 1_500_000
    assert resolved["bc_ppo_shared"]["critic_warmup"] == 3 * 50000
    dr = runner.load_config(REPO / "experiments" / "configs" / "tiers_track_dr.yaml")
    assert dr.randomization == "default" and dr.action_mode == "velocity" and dr.tasks == ("track",)
    sac = runner.load_config(REPO / "experiments" / "configs" / "tiers_track_sac.yaml")
    assert [p.label for p in sac.policies] == ["expert", "sac"] and sac.scenarios == track.scenarios
    sac_hp = load_hyperparams("sac", "track", "central", sac.policies[1].hyperparams)
    assert sac_hp["observe"] == "reference" and sac_hp["tracking"] == resolved["ppo_shared"]["tracking"]
    # SAC on the shared wrapper: the centralized SAC's network and optimizer settings, and
    # ppo_shared's options and budget in robot-steps
    _, sac_shared, sac_shared_hp = _track_run("tiers_track_sac_shared", track, "sac_shared")
    assert sac_shared.wrapper == "shared" and sac_shared.budget("random") == 1_500_000
    assert sac_shared_hp["observe"] == "reference" and sac_shared_hp["tracking"] == resolved["ppo_shared"]["tracking"]
    same_model = ("policy", "learning_rate", "batch_size", "tau", "gamma", "policy_kwargs")
    assert {k: sac_shared_hp["model"][k] for k in same_model} == {k: sac_hp["model"][k] for k in same_model}
    # ... and at the issue's 5M robot-steps: the same but for the budget and the checkpoints'
    # spacing (closer, so that a stopped run resumes near where it stopped)
    _, sac_5m, sac_5m_hp = _track_run("tiers_track_sac_shared_5m", track, "sac_shared")
    assert sac_5m.budget("random") == 5_000_000 and (sac_5m.name, sac_5m.wrapper) == (sac_shared.name, sac_shared.wrapper)
    assert _except(("checkpoint_freq",), sac_5m_hp) == _except(("checkpoint_freq",), sac_shared_hp)
    assert sac_5m_hp["checkpoint_freq"] < sac_shared_hp["checkpoint_freq"]
    # PPO on the centralized wrapper: ppo_shared's options, and its simulated time (a game step
    # is three robot-steps)
    _, central, central_hp = _track_run("tiers_track_central", track, "ppo")
    assert central.wrapper == "central"
    assert central_hp["observe"] == "reference" and central_hp["tracking"] == resolved["ppo_shared"]["tracking"]
    assert 3 * central.budget("random") == policies["ppo_shared"].budget("random")
    # ... and at the simulated time of the 5M robot-steps: the same but for the budget
    # and the training-time evaluations' and checkpoints' spacing
    _, central_5m, central_5m_hp = _track_run("tiers_track_central_5m", track, "ppo")
    assert central_5m.wrapper == "central" and central_5m.budget("random") == -(-5_000_000 // 3)
    spacing = ("eval_freq", "checkpoint_freq")
    assert _except(spacing, central_5m_hp) == _except(spacing, central_hp)
    # ... and with the bonus withheld on waiting steps: that run's row but for held_bonus
    _, withheld, withheld_hp = _track_run("tiers_track_central_5m_withheld", track, "ppo")
    assert (withheld.name, withheld.wrapper, withheld.budget("random")) == (
        central_5m.name, central_5m.wrapper, central_5m.budget("random"))
    assert withheld_hp["tracking"] == {**central_5m_hp["tracking"], "held_bonus": False}
    assert _except(("tracking",), withheld_hp) == _except(("tracking",), central_5m_hp)
    # ppo_shared at the 5M robot-steps: everything else as tiers_track.yaml's row, and the
    # same hyperparameters but for the training-time evaluations' and checkpoints' spacing
    _, long, long_hp = _track_run("tiers_track_5m", track, "ppo_shared")
    assert long.budget("random") == 5_000_000
    assert _except(spacing, long_hp) == _except(spacing, resolved["ppo_shared"])
    assert long.name == policies["ppo_shared"].name and long.wrapper == "shared"
    # ... and so is bc_ppo_shared at 5M robot-steps
    bc_long, bc_long_row, bc_long_hp = _track_run("tiers_track_bc_ppo_5m", track, "bc_ppo_shared")
    assert bc_long_row.budget("random") == 5_000_000
    assert _except(spacing, bc_long_hp) == _except(spacing, resolved["bc_ppo_shared"])
    assert (bc_long_row.name, bc_long_row.wrapper) == (policies["bc_ppo_shared"].name, policies["bc_ppo_shared"].wrapper)
    # the moonshot at 5M robot-steps: tiers_track_dr.yaml's tier and randomization, and the
    # nominal 5M run's BC -> PPO
    dr_long = runner.load_config(REPO / "experiments" / "configs" / "tiers_track_dr_5m.yaml")
    assert _same_tier(dr_long, dr) and dr_long.randomization == dr.randomization == "default"
    assert dr_long.policies == bc_long.policies
    # the track tier in torque mode: tiers_track.yaml's scenarios, seeds, anchors and rows
    # bc_shared, bc_ppo_shared and ppo_shared, but for the action mode and what the networks
    # read (each .yml names its velocity-mode file as its base and changes observe only)
    torque = runner.load_config(REPO / "experiments" / "configs" / "tiers_track_torque.yaml")
    assert (torque.action_mode, torque.scenarios, torque.tasks, torque.training_seeds, torque.randomization) == (
        "torque", track.scenarios, track.tasks, track.training_seeds, track.randomization)
    assert [p.label for p in torque.policies] == ["expert", "zero", "bc_shared", "bc_ppo_shared", "ppo_shared"]
    assert torque.policies[:2] == track.policies[:2]
    torque_rows = {p.label: p for p in torque.policies}
    torque_resolved = {p.label: load_hyperparams(p.name, "track", p.wrapper, p.hyperparams) for p in torque.policies[2:]}
    for row in torque.policies[2:]:
        hp = torque_resolved[row.label]
        assert hp["observe"] == "reference_own_velocity"
        assert _except(("observe",), hp) == _except(("observe",), resolved[row.label])
        velocity = policies[row.label]
        assert (row.name, row.wrapper, row.budget("random")) == (velocity.name, velocity.wrapper,
                                                                 velocity.budget("random"))
    # ... and its ablation of what the clone reads: the torque run's BC row and the velocity-mode
    # BC row's hyperparameters (the six reference fields alone), on the tier's first 5 scenarios
    ablation = runner.load_config(REPO / "experiments" / "configs" / "tiers_track_torque_ablation.yaml")
    assert (ablation.action_mode, ablation.tasks, ablation.training_seeds) == ("torque", track.tasks, track.training_seeds)
    assert [s.label for s in ablation.scenarios] == ["random"] and ablation.scenarios[0].seeds == tuple(range(5))
    assert [p.label for p in ablation.policies] == ["expert", "bc_shared", "bc_shared_reference"]
    assert ablation.policies[:2] == (torque.policies[0], torque.policies[2])
    reference = ablation.policies[2]
    assert (reference.name, reference.wrapper, reference.hyperparams) == (
        policies["bc_shared"].name, policies["bc_shared"].wrapper, policies["bc_shared"].hyperparams)
    assert reference.budget("random") == torque.policies[2].budget("random")
    # ... and its ppo_shared and bc_ppo_shared at the 5M robot-steps, each a run of its own:
    # the torque tier and SMC + ISMC anchor, the torque row's hyperparameters but for the
    # evaluations' and checkpoints' spacing (the velocity-mode 5M runs')
    for name, label, velocity_hp in (("tiers_track_torque_5m", "ppo_shared", long_hp),
                                     ("tiers_track_torque_bc_ppo_5m", "bc_ppo_shared", bc_long_hp)):
        at_5m, row, hp = _track_run(name, torque, label)
        assert at_5m.policies[0] == torque.policies[0] and at_5m.randomization is None
        at_1_5m = torque_rows[label]
        assert row.budget("random") == 5_000_000 and (row.name, row.wrapper) == (at_1_5m.name, at_1_5m.wrapper)
        assert _except(spacing, hp) == _except(spacing, torque_resolved[label]), name
        assert [hp[k] for k in spacing] == [velocity_hp[k] for k in spacing] == [1_000_000] * 2, name
    full = runner.load_config(REPO / "experiments" / "configs" / "full.yaml")
    labels = {p.label: p for p in full.policies}
    assert set(labels) == {"expert", "random", "ppo", "ppo_shared", "sac", "td3", "bc", "bc_ppo"}
    assert labels["ppo_shared"].wrapper == "shared" and full.training_seeds == (0, 1, 2)
    for both in ("ppo", "bc", "bc_ppo"):
        assert labels[both].tasks == ("transport", "track")
    assert labels["sac"].tasks == labels["td3"].tasks == labels["ppo_shared"].tasks == ("transport",)
    assert full.scenarios[1].seeds == tuple(range(20)) and full.scenarios[0].seeds == (0, 1)


# ---------------------------------------------------------------------- summary
def test_wilson_interval_known_values():
    z2 = 1.96**2
    low, high = wilson_interval(0, 10)
    assert low == 0.0 and high == pytest.approx(z2 / (10 + z2))  # 0/n: upper bound z^2 / (n + z^2) = 0.2775
    assert high == pytest.approx(0.2775, abs=1e-4)
    assert wilson_interval(5, 10) == pytest.approx((0.2366, 0.7634), abs=1e-4)
    low, high = wilson_interval(10, 10)  # symmetric to 0/10
    assert high == 1.0 and low == pytest.approx(1 - z2 / (10 + z2))
    assert wilson_interval(0, 0) == (0.0, 1.0)
    low, high = wilson_interval(30, 100)  # narrower with more episodes, and it contains the rate
    assert low < 0.3 < high and high - low < wilson_interval(3, 10)[1] - wilson_interval(3, 10)[0]


def test_t_interval_known_values():
    # mean 0.5, sd 0.1, n = 3: half width t(0.975, 2 dof) * 0.1 / sqrt(3), t = 4.303
    low, high = t_interval([0.4, 0.5, 0.6])
    assert (low, high) == pytest.approx((0.5 - 4.303 * 0.1 / math.sqrt(3), 0.5 + 4.303 * 0.1 / math.sqrt(3)), abs=1e-6)
    low, high = t_interval([0.2, 0.4])  # 2 seeds: t = 12.706, so the interval is clipped to [0, 1]
    assert (low, high) == (0.0, 1.0)
    assert t_interval([0.7, 0.7, 0.7]) == pytest.approx((0.7, 0.7))
    low, high = t_interval([0.9, 1.0, 1.0, 1.0])
    assert high == 1.0 and low == pytest.approx(0.975 - 3.182 * 0.05 / 2)
    # other bounds: not clipped below with low=-inf (a covered fraction can be negative)
    assert t_interval([0.4, 0.5, 0.6], low=-math.inf, high=1.0) == pytest.approx(t_interval([0.4, 0.5, 0.6]))
    low, high = t_interval([-0.2, 0.0, 0.2], low=-math.inf)
    assert (low, high) == pytest.approx((-4.303 * 0.2 / math.sqrt(3), 4.303 * 0.2 / math.sqrt(3)), abs=1e-6)


def test_summary_rows_average_over_training_seeds(tmp_path):
    write_yaml(tmp_path / "ppo_tiny.yml", {"transport": PPO_TINY})
    exp = runner.load_config(write_yaml(tmp_path / "two.yaml", {
        "name": "two", "scenarios": [{"name": "random", "seeds": [0, 4]}],
        "policies": ["expert", {"name": "ppo", "timesteps": 100, "hyperparams": "ppo_tiny.yml"}],
        "training_seeds": [0, 1]}))

    def unit(successes, rmse=None, covered=None):
        covered = [1.0 if s else -0.1 * k for k, s in enumerate(successes)] if covered is None else covered
        episodes = [{"success": s, "episode_time_s": 100.0 + 10 * k, "collisions": k, "goal_distance_covered": c}
                    for k, (s, c) in enumerate(zip(successes, covered))]
        return {"success_rate": float(np.mean(successes)), "mean_tracking_rmse_m": rmse, "mean_reference_rmse_m": rmse,
                "per_episode": episodes}

    results = {"expert-random": unit([True, True, True, False], 0.01),
               "ppo-transport-random-s0": unit([True, False, False, False]),
               "ppo-transport-random-s1": unit([True, True, True, False])}
    for seed, steps, wall in ((0, 128, 3.0), (1, 192, 5.0)):
        folder = tmp_path / "models" / f"ppo-transport-random-s{seed}"
        folder.mkdir(parents=True)
        (folder / "training.json").write_text(json.dumps({"timesteps": steps, "wall_time_s": wall}))
    rows = {r["policy"]: r for r in summary_rows(exp, tmp_path, results)}
    assert list(rows) == ["expert", "ppo"]
    expert, ppo = rows["expert"], rows["ppo"]
    assert expert["success_rate"] == 0.75 and expert["success_ci95"] == pytest.approx(list(wilson_interval(3, 4)))
    assert ppo["success_rate"] == 0.5 and ppo["success_ci95"] == pytest.approx(list(t_interval([0.25, 0.75])))
    assert ppo["episodes"] == 8 and ppo["collisions"] == 2 * (0 + 1 + 2 + 3) and ppo["seeds"] == [0, 1]
    assert ppo["training_steps"] == 160 and ppo["training_wall_s"] == 4.0 and ppo["tracking_rmse_m"] is None
    assert expert["tracking_rmse_m"] == 0.01 and expert["mean_episode_time_s"] == 115.0
    # goal distance covered: the expert's 4 episodes (1, 1, 1, -0.3) pooled, PPO's 2 seed means
    # (1 - 0.6) / 4 = 0.1 and (3 - 0.3) / 4 = 0.675 over seeds, clipped at 1 above only
    assert expert["mean_goal_distance_covered"] == pytest.approx(0.675)
    assert expert["goal_distance_covered_ci95"] == pytest.approx(list(t_interval([1, 1, 1, -0.3], low=-math.inf)))
    low, high = expert["goal_distance_covered_ci95"]
    assert high == 1.0 and low == pytest.approx(0.675 - 3.182 * 0.65 / 2)  # sd 0.65, t(3 dof) = 3.182: below 0
    assert ppo["mean_goal_distance_covered"] == pytest.approx(0.3875)
    half = 12.706 * np.std([0.1, 0.675], ddof=1) / math.sqrt(2)
    assert ppo["goal_distance_covered_ci95"] == pytest.approx([0.3875 - half, 1.0])
    # seeds that agree exactly: not the t interval's zero width, the pooled episodes' Wilson interval
    agreeing = {**results, "ppo-transport-random-s1": unit([True, False, False, False])}
    ppo = {r["policy"]: r for r in summary_rows(exp, tmp_path, agreeing)}["ppo"]
    assert ppo["success_rate"] == 0.25 and ppo["success_ci95"] == pytest.approx(list(wilson_interval(2, 8)))
    pooled = [1.0, -0.1, -0.2, -0.3] * 2  # equal seed means: the pooled episodes' interval, as for success
    assert ppo["mean_goal_distance_covered"] == pytest.approx(0.1)
    assert ppo["goal_distance_covered_ci95"] == pytest.approx(list(t_interval(pooled, low=-math.inf)))
    # an evaluation written before the figure existed: no value and no interval, the rest as before
    old = {uid: {**r, "per_episode": [{k: v for k, v in e.items() if k != "goal_distance_covered"}
                                      for e in r["per_episode"]]} for uid, r in results.items()}
    expert_old = {r["policy"]: r for r in summary_rows(exp, tmp_path, old)}["expert"]
    assert expert_old["mean_goal_distance_covered"] is None and expert_old["goal_distance_covered_ci95"] is None
    assert expert_old["success_ci95"] == expert["success_ci95"]
    del results["ppo-transport-random-s1"]  # a seed not evaluated yet: no row for the policy
    assert [r["policy"] for r in summary_rows(exp, tmp_path, results)] == ["expert"]


# ---------------------------------------------------------------------- resume after a kill (last: it runs
# on the other xdist worker than the end-to-end test)
@pytest.mark.slow
def test_resume_after_sigkill_gives_the_uninterrupted_results(tmp_path):
    config = fixed_config(tmp_path)
    killed = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-m", "experiments.run", str(config), "--out", str(killed), "--quiet"],
                            cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    try:
        while not (killed / "timing.json").is_file():  # written after the first finished unit
            assert proc.poll() is None, f"the run ended before it was killed: {proc.stderr.read().decode()[-2000:]}"
            assert time.monotonic() < deadline, "no unit finished within 60 s"
            time.sleep(0.02)
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        proc.stderr.close()
    finished = {p.name: p.read_bytes() for p in (killed / "evals").glob("*.json")}
    assert 1 <= len(finished) < 4, "killed after every unit was done: nothing left to resume"
    for name, data in finished.items():  # a finished unit's files are whole
        json.loads(data)
        with np.load(killed / "evals" / name.replace(".json", ".traj.npz")) as traj:
            assert traj["robot_poses"].ndim == 3
    assert not (killed / "summary.json").exists() and not (killed / "REPORT.md").exists()

    fresh = tmp_path / "fresh"
    assert runner.main([str(config), "--out", str(fresh), "--quiet"]) == 0
    assert runner.main([str(config), "--resume", "--out", str(killed), "--quiet"]) == 0

    assert json.loads((killed / "summary.json").read_text()) == json.loads((fresh / "summary.json").read_text())
    assert (killed / "episodes.csv").read_text() == (fresh / "episodes.csv").read_text()
    assert len(read_csv(killed / "episodes.csv")) == 2 * (1 + 3)  # expert and random on 1 + 3 episodes
    for name, data in finished.items():  # resume kept the finished units rather than redoing them
        assert (killed / "evals" / name).read_bytes() == data
    stopped, resumed = json.loads((killed / "timing.json").read_text())
    # the killed session, up to its last finished unit: no finish time, the units it had done
    assert stopped["resumed"] is False and stopped["finished"] is None and stopped["units"] == 4
    assert 1 <= stopped["units_done"] <= len(finished) and stopped["wall_time_s"] > 0
    assert time.strptime(stopped["started"], "%Y-%m-%d %H:%M:%S")
    assert resumed["resumed"] is True and resumed["units_done"] == resumed["units"] == 4
    assert time.strptime(resumed["finished"], "%Y-%m-%d %H:%M:%S") >= time.strptime(resumed["started"], "%Y-%m-%d %H:%M:%S")
    total = stopped["wall_time_s"] + resumed["wall_time_s"]
    assert (f"* Wall time of the units: {total:.1f} s in 2 session(s) ({stopped['wall_time_s']:.1f} s (stopped after "
            f"{stopped['units_done']} of 4 units), {resumed['wall_time_s']:.1f} s (resumed)); the last finished "
            f"{resumed['finished']} (timing.json)") in (killed / "REPORT.md").read_text()
    assert sorted(report_links(killed)) == sorted(p.name for p in (killed / "plots").iterdir())


@pytest.mark.slow
def test_a_scenario_yaml_path_runs_end_to_end(tmp_path, capsys):
    """A config naming a scenario by a YAML path (relative to the config's folder): the expert on
    a copy of paper_convex gives the built-in's numbers, under the file's stem."""
    builtin = REPO / "envs" / "transport" / "scenarios" / "paper_convex.yaml"
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "convex_copy.yaml").write_text(builtin.read_text())
    config = fixed_config(tmp_path, scenarios=["paper_convex", "maps/convex_copy.yaml"], policies=["expert"])
    out = tmp_path / "run"
    assert runner.main([str(config), "--out", str(out), "--quiet"]) == 0
    copy = json.loads((out / "evals" / "expert-convex_copy.json").read_text())
    ref = json.loads((out / "evals" / "expert-paper_convex.json").read_text())
    assert copy["scenario"] == "convex_copy" and copy["success_rate"] == 1.0
    for key in ("mean_episode_time_s", "mean_tracking_rmse_m", "collisions"):
        assert copy[key] == ref[key], key
    saved = yaml.safe_load((out / "config.yml").read_text())
    assert saved["scenarios"][1]["name"] == str((tmp_path / "maps" / "convex_copy.yaml").resolve())
    rows = json.loads((out / "summary.json").read_text())
    assert sorted(r["scenario"] for r in rows) == ["convex_copy", "paper_convex"]


def test_per_scenario_budgets_train_only_those_scenarios(tmp_path):
    path = tmp_path / "tiers.yaml"
    path.write_text(
        "name: tiers\nscenarios: [paper_convex, {name: push, seeds: [0, 2]}]\n"
        "policies:\n  - expert\n  - {name: ppo, timesteps: {push: 300}}\n  - {name: sac, timesteps: 200}\n"
        "training_seeds: [0, 1]\n")
    exp = load_config(path)
    train = [u for u in exp.units() if u.kind == "train"]
    assert sorted(u.id for u in train if u.policy.name == "ppo") == ["ppo-transport-push-s0", "ppo-transport-push-s1"]
    assert len([u for u in train if u.policy.name == "sac"]) == 4  # one budget: every scenario
    assert exp.policies[1].budget("push") == 300 and exp.policies[1].budget("paper_convex") is None
    evals = {u.id for u in exp.units() if u.kind == "eval"}
    assert "ppo-transport-push-s0" in evals and not any(e.startswith("ppo-transport-paper_convex") for e in evals)
    path.write_text("name: tiers\nscenarios: [paper_convex]\npolicies:\n  - {name: ppo, timesteps: {push: 300}}\n")
    with pytest.raises(ConfigError, match=r"'policies\[0\].timesteps': 'push' is not a scenario label"):
        load_config(path)
    path.write_text("name: tiers\nscenarios: [push]\npolicies:\n  - {name: ppo, timesteps: {push: 0}}\n")
    with pytest.raises(ConfigError, match=r"timesteps.push.*must be an integer >= 1"):
        load_config(path)


# ---------------------------------------------------------------------- domain randomization
def test_a_randomized_config_randomizes_every_evaluation_and_says_so(tmp_path):
    config = fixed_config(tmp_path, scenarios=["paper_convex"], policies=["expert"], randomization="default")
    plain = fixed_config(tmp_path, "plain.yaml", scenarios=["paper_convex"], policies=["expert"])
    assert load_config(config).resolved["randomization"] == "default"
    assert "randomization" not in load_config(plain).resolved  # a config without it resolves as before
    runs = {}
    for name, path in (("randomized", config), ("plain", plain)):
        assert runner.main([str(path), "--out", str(tmp_path / name), "--quiet"]) == 0
        runs[name] = json.loads((tmp_path / name / "evals" / "expert-paper_convex.json").read_text())
    episode = runs["randomized"]["per_episode"][0]
    assert set(episode["randomization"]) >= {"object_mass", "object_friction", "motor_scale"}
    assert "randomization" not in runs["plain"]["per_episode"][0]
    assert episode["tracking_rmse_m"] != runs["plain"]["per_episode"][0]["tracking_rmse_m"]  # other physics
    report = (tmp_path / "randomized" / "REPORT.md").read_text()
    assert "* Domain randomization: `default`" in report
    assert "Domain randomization" not in (tmp_path / "plain" / "REPORT.md").read_text()
