"""``python -m experiments.run CONFIG --status``: where a run stands, unit by unit
(``experiments.status``), through a run that finishes, a training stopped after its newest
checkpoint, one not started, and the resume that finishes it; and its argument errors."""

from __future__ import annotations

import csv
import json
import pathlib

import numpy as np
import pytest

from experiments import run as runner
from experiments.config import load_config
from experiments.status import run_status

from .test_experiment_run import PPO_TINY, write_yaml

UNIT = "ppo-transport-push-s0"


def status_config(folder: pathlib.Path, name: str = "status") -> pathlib.Path:
    """The expert and a 320-step PPO (``PPO_TINY``: five 64-step rollouts, checkpoints and
    training-time evaluations at 150 and 300 timesteps) on one push scenario (600 steps at most)."""
    write_yaml(folder / "ppo_tiny.yml", {"transport": PPO_TINY})
    return write_yaml(folder / f"{name}.yaml", {
        "name": name, "scenarios": [{"name": "push", "seeds": [0, 1]}], "tasks": ["transport"],
        "policies": ["expert", {"name": "ppo", "timesteps": 320, "hyperparams": "ppo_tiny.yml"}],
        "training_seeds": [0],
    })


def _files(folder: pathlib.Path) -> dict:
    return {p: (p.stat().st_size, p.stat().st_mtime_ns) for p in folder.rglob("*") if p.is_file()}


def _status(config, out, capsys) -> tuple[dict, list[str]]:
    """--status's rows by (unit, kind), and its printed lines; checks that it wrote nothing."""
    before = _files(out)
    assert runner.main([str(config), "--status", "--out", str(out)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert _files(out) == before
    rows = {(r.unit, r.kind): r for r in run_status(load_config(config), out)}
    assert len(lines) >= 1 + len(rows) and lines[0].startswith(f"{out}: {len(rows)} units, ")
    return rows, lines


def _line(lines: list[str], unit: str, kind: str) -> str:
    found = [line for line in lines if line.split()[:2] == [unit, kind]]
    assert len(found) == 1, lines
    return found[0]


@pytest.mark.slow
def test_status_follows_a_run_through_a_stop_and_the_resume(tmp_path, capsys):
    config, out = status_config(tmp_path), tmp_path / "run"
    assert runner.main([str(config), "--out", str(out), "--quiet"]) == 0
    capsys.readouterr()
    model, evals = out / "models" / UNIT, out / "evals"
    first = json.loads((evals / f"{UNIT}.json").read_text())
    with np.load(model / "eval" / "evaluations.npz") as data:
        assert list(data["timesteps"]) == [150, 300]
        last_eval = (300, float(np.mean(data["successes"][-1])))

    # finished: every unit done, with the training's own figures
    rows, lines = _status(config, out, capsys)
    assert lines[0] == f"{out}: 3 units, 3 done" and len(lines) == 4  # no --resume hint
    result = json.loads((model / "training.json").read_text())
    training = rows[(UNIT, "train")]
    assert (training.state, training.timesteps, training.budget, training.sessions) == ("done", 320, 320, 1)
    assert training.wall_s == result["wall_time_s"] and training.evaluation == last_eval
    assert rows[(UNIT, "eval")].success == (first["success_rate"], 1)
    expert = json.loads((evals / "expert-push.json").read_text())
    assert rows[("expert-push", "eval")].success == (expert["success_rate"], 1) == (1.0, 1)
    assert "320 timesteps" in _line(lines, UNIT, "train") and f"last evaluation {last_eval[1]:.2f} at 300" in lines[1]

    # stopped after its last checkpoint (what a run killed then leaves): no final model, no
    # training.json, its evaluation not made
    for path in (model / "final_model.zip", model / "training.json", evals / f"{UNIT}.json"):
        path.unlink()
    rows, lines = _status(config, out, capsys)
    assert lines[0] == f"{out}: 3 units, 1 done, 1 started, 1 waiting"
    with (model / "logs" / "session_0" / "progress.csv").open(newline="") as f:
        logged = list(csv.DictReader(f))[-1]
    training = rows[(UNIT, "train")]
    assert training.state == "started" and training.timesteps == int(logged["time/total_timesteps"]) == 320
    assert training.checkpoint == 300 and training.evaluation == last_eval
    assert training.fps == float(logged["time/fps"]) > 0
    assert training.logged == (model / "logs" / "session_0" / "progress.csv").stat().st_mtime
    assert "320 of 320 (100.0 %); checkpoint 300; " in _line(lines, UNIT, "train")
    assert rows[(UNIT, "eval")].state == "waiting" and _line(lines, UNIT, "eval").endswith(f"waiting  for {UNIT}")
    assert rows[("expert-push", "eval")].state == "done"
    assert lines[-1].startswith("--resume runs what is left")
    # a torn evaluations.npz (SB3 rewrites it in place while the training runs): no evaluation
    npz = model / "eval" / "evaluations.npz"
    npz.write_bytes(npz.read_bytes()[:100])
    rows, lines = _status(config, out, capsys)
    assert rows[(UNIT, "train")].evaluation is None and rows[(UNIT, "train")].checkpoint == 300
    assert "last evaluation" not in _line(lines, UNIT, "train")

    # never started: the training to do, with its budget
    for path in sorted(model.rglob("*"), reverse=True):
        path.rmdir() if path.is_dir() else path.unlink()
    model.rmdir()
    rows, lines = _status(config, out, capsys)
    assert (rows[(UNIT, "train")].state, rows[(UNIT, "train")].timesteps) == ("to do", None)
    assert _line(lines, UNIT, "train").endswith("to do    budget 320")

    # the resume trains and evaluates it again: the same result as the first time (same seed)
    assert runner.main([str(config), "--resume", "--out", str(out), "--quiet"]) == 0
    capsys.readouterr()
    rows, lines = _status(config, out, capsys)
    assert lines[0] == f"{out}: 3 units, 3 done"
    again = json.loads((evals / f"{UNIT}.json").read_text())
    assert rows[(UNIT, "eval")].success == (first["success_rate"], 1)
    wall = lambda episodes: [{k: v for k, v in e.items() if k != "mean_control_ms"} for e in episodes]  # a wall clock
    assert wall(again["per_episode"]) == wall(first["per_episode"])


def test_status_errors_name_the_problem_and_exit_2(tmp_path, capsys):
    config, out = status_config(tmp_path), tmp_path / "run"
    assert runner.main([str(config), "--status", "--out", str(out)]) == 2
    assert f"--status: {str(out)!r} has no config.yml (not a run folder)" in capsys.readouterr().err
    assert runner.main([str(config), "--status", "--out", str(out), "--jobs", "2"]) == 2
    assert "--status takes only --out (got --jobs)" in capsys.readouterr().err
    out.mkdir()
    (out / "config.yml").write_text("name: other\n")
    assert runner.main([str(config), "--status", "--out", str(out)]) == 2
    assert "--status: the config differs from the one" in capsys.readouterr().err
