"""Where a run stands, unit by unit, read from its folder without writing to it.

    python -m experiments.run CONFIG --status [--out DIR]

The run folder is found as ``--resume`` finds it (``--out DIR``, else the newest
``runs/<name>-*``) and must have been started with the same config. For each unit of
``Experiment.units`` (trainings before their evaluations):

* a training (``models/<unit>/``, ``baselines.train``'s outputs) is ``done`` when it has its
  ``training.json`` and ``final_model.zip`` (``baselines.train.finished``), then with its
  timesteps, wall time and sessions; ``started`` when its ``config.yml`` is there, then with

  - the timesteps of its newest log row (the last row of the newest
    ``logs/session_<k>/progress.csv``, SB3's ``time/total_timesteps``) against the budget;
  - the newest checkpoint (``checkpoints/rl_model_<N>_steps.zip``): where a ``--resume``
    continues, so the work logged past it is done again;
  - the last training-time evaluation (``eval/evaluations.npz``): its success rate over the
    evaluation episodes (every robot row of the shared wrapper), at its timestep;
  - the rate of that log row's session (SB3's ``time/fps``: env steps per second since the
    session started) and the time left at that rate;
  - when the log was last written, so that a stopped run shows (the folder cannot say whether
    a process still runs);

  else ``to do``.
* an evaluation (``evals/<unit>.json``) is ``done`` with its success rate; else ``to do``, or
  ``waiting`` for its training while that is not done.

Timesteps are counted as the trainings count them (robot-steps for the shared wrapper, game
steps otherwise); BC logs no progress rows, so a started BC shows none.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import pathlib
import re
import time

import numpy as np

from .config import Experiment, Unit
from .report import load_npz

_SESSION = re.compile(r"^session_(\d+)$")


@dataclasses.dataclass(frozen=True)
class UnitStatus:
    """One unit's state, as its files give it (None: not known from the folder)."""

    unit: str
    kind: str
    """``train`` or ``eval`` (``Unit.kind``)."""
    state: str
    """``done``, ``started`` (a training only), ``waiting`` (an evaluation whose training is not
    done) or ``to do``."""
    timesteps: int | None = None
    """A training's env steps: the total when done, else its newest log row's."""
    budget: int | None = None
    """A training's required timesteps (``PolicySpec.budget``)."""
    checkpoint: int | None = None
    """The timesteps of a started training's newest checkpoint."""
    evaluation: tuple[int, float] | None = None
    """A training's last training-time evaluation: (timesteps, success rate)."""
    fps: float | None = None
    """Env steps per second of the newest log row's session (SB3's ``time/fps``)."""
    logged: float | None = None
    """When a started training's newest log was last written [s since the epoch]."""
    wall_s: float | None = None
    """A done training's wall time [s], summed over its sessions."""
    sessions: int | None = None
    """A done training's sessions (1 + the resumes that trained)."""
    success: tuple[float, int] | None = None
    """A done evaluation's (success rate, episodes)."""
    depends: str | None = None
    """The training an evaluation waits for."""


def _last_log_row(folder: pathlib.Path) -> tuple[dict, pathlib.Path] | None:
    """The last row of the newest session's progress.csv that has a timestep count, and the file."""
    sessions = sorted((int(m.group(1)), p) for p in (folder / "logs").glob("session_*")
                      if (m := _SESSION.match(p.name)) and (p / "progress.csv").is_file())
    for _, session in reversed(sessions):
        path = session / "progress.csv"
        with path.open(newline="") as f:
            rows = [r for r in csv.DictReader(f) if r.get("time/total_timesteps")]
        if rows:
            return rows[-1], path
    return None


def _last_evaluation(path: pathlib.Path) -> tuple[int, float] | None:
    """(timesteps, success rate) of the last evaluation in an EvalCallback's evaluations.npz
    (read as the report reads it: SB3 rewrites the file in place, so a running training's may
    be torn, which gives None)."""
    data = load_npz(path)
    if data is None or "successes" not in data or len(data["timesteps"]) == 0 or data["successes"].size == 0:
        return None
    return int(data["timesteps"][-1]), float(np.mean(data["successes"][-1]))


def _training_status(unit: Unit, run_dir: pathlib.Path) -> UnitStatus:
    from baselines.train import finished, latest_checkpoint

    folder = run_dir / "models" / unit.id
    budget = unit.policy.budget(unit.scenario.label)
    if finished(folder):
        result = json.loads((folder / "training.json").read_text())
        return UnitStatus(unit.id, "train", "done", timesteps=result["timesteps"], budget=budget,
                          wall_s=result["wall_time_s"], sessions=len(result.get("sessions", [])) or None,
                          evaluation=_last_evaluation(folder / "eval" / "evaluations.npz"))
    if not (folder / "config.yml").is_file():
        return UnitStatus(unit.id, "train", "to do", budget=budget)
    newest = latest_checkpoint(folder)  # the checkpoint --resume continues from
    row = _last_log_row(folder)
    return UnitStatus(unit.id, "train", "started", budget=budget,
                      timesteps=int(float(row[0]["time/total_timesteps"])) if row else None,
                      checkpoint=newest[0] if newest else None,
                      evaluation=_last_evaluation(folder / "eval" / "evaluations.npz"),
                      fps=float(row[0]["time/fps"]) if row and row[0].get("time/fps") else None,
                      logged=row[1].stat().st_mtime if row else None)


def _evaluation_status(unit: Unit, run_dir: pathlib.Path, trainings: dict[str, UnitStatus]) -> UnitStatus:
    path = run_dir / "evals" / f"{unit.id}.json"
    if path.is_file():
        result = json.loads(path.read_text())
        return UnitStatus(unit.id, "eval", "done", success=(result["success_rate"], result["episodes"]))
    if unit.depends and trainings[unit.depends].state != "done":
        return UnitStatus(unit.id, "eval", "waiting", depends=unit.depends)
    return UnitStatus(unit.id, "eval", "to do")


def run_status(exp: Experiment, run_dir: pathlib.Path) -> list[UnitStatus]:
    """Every unit's status, in ``exp.units()``'s order."""
    trainings: dict[str, UnitStatus] = {}
    rows = []
    for unit in exp.units():
        if unit.kind == "train":
            rows.append(trainings.setdefault(unit.id, _training_status(unit, run_dir)))
        else:
            rows.append(_evaluation_status(unit, run_dir, trainings))
    return rows


def _duration(seconds: float) -> str:
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


def _detail(s: UnitStatus, now: float) -> str:
    """The line's text after the unit, kind and state."""
    if s.kind == "eval":
        if s.state == "done":
            return f"success {s.success[0]:.2f} over {s.success[1]} episodes"
        return f"for {s.depends}" if s.state == "waiting" else ""
    evaluation = "" if s.evaluation is None else f"; last evaluation {s.evaluation[1]:.2f} at {s.evaluation[0]:,}"
    if s.state == "done":
        sessions = "" if s.sessions is None else f" in {s.sessions} session{'s' if s.sessions != 1 else ''}"
        return f"{s.timesteps:,} timesteps, {_duration(s.wall_s)}{sessions}{evaluation}"
    if s.state == "to do":
        return f"budget {s.budget:,}"
    if s.timesteps is None:
        progress = f"no log yet, budget {s.budget:,}"
    else:
        progress = f"{s.timesteps:,} of {s.budget:,} ({100 * s.timesteps / s.budget:.1f} %)"
    parts = [progress, "no checkpoint" if s.checkpoint is None else f"checkpoint {s.checkpoint:,}"]
    if s.fps:
        left = max(s.budget - (s.timesteps or 0), 0) / s.fps
        parts.append(f"{s.fps:,.0f} steps/s, about {_duration(left)} left")
    if s.logged is not None:
        parts.append(f"logged {time.strftime('%Y-%m-%d %H:%M:%S', time.localtime(s.logged))} "
                     f"({_duration(max(now - s.logged, 0.0))} ago)")
    return "; ".join(parts) + evaluation


def format_status(rows: list[UnitStatus], run_dir: pathlib.Path, now: float | None = None) -> str:
    """The status as text: a header line, then one line per unit."""
    now = time.time() if now is None else now
    counts = {state: sum(r.state == state for r in rows) for state in ("done", "started", "waiting", "to do")}
    head = f"{run_dir}: {len(rows)} units, " + ", ".join(f"{n} {state}" for state, n in counts.items() if n)
    width = max(len(r.unit) for r in rows)
    lines = [head] + [f"  {r.unit:<{width}}  {r.kind:<5}  {r.state:<7}  {_detail(r, now)}".rstrip() for r in rows]
    if counts["started"] or counts["to do"] or counts["waiting"]:
        lines.append("--resume runs what is left, each started training from its newest checkpoint.")
    return "\n".join(lines)
