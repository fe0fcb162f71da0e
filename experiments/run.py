"""Run an experiment config: train the learned policies, evaluate everything on the same seeds,
and write the results, a report and plots.

    python -m experiments.run experiments/configs/quick.yaml [--out DIR] [--resume] [--jobs N]
                              [--backend local|ray] [--address auto|HOST:PORT]
    python -m experiments.run experiments/configs/quick.yaml --status [--out DIR]

## The config (YAML; paths in it are relative to the config file's folder)

```yaml
name: quick                      # the run folder's prefix (letters, digits, - and _)
action_mode: torque              # torque (default) or velocity, for every policy
scenarios:                       # built-in names, scenario YAML paths, or random with seeds
  - paper_convex
  - {name: random, seeds: [0, 5]}  # evaluation episodes on random scenarios 0..4 (stop excluded)
tasks: [transport, track]        # the benchmark tasks (baselines.tasks.TASKS)
policies:
  - expert                       # the paper's method (the SMC on the planner's references)
  - random                       # anchors: random, forward (every robot full forward), zero
  - {name: ppo, timesteps: 20000}                    # learned: name, timesteps required
  - {name: ppo, wrapper: shared, label: ppo_shared, timesteps: 20000, tasks: [transport],
     hyperparams: my_ppo.yml}
  - {name: sac, timesteps: {random: 50000}}          # per-scenario budgets: only these scenarios
training_seeds: [0, 1]           # one model per learned policy x task x scenario x seed
evaluation: {episodes: 3, seed: 0}   # per fixed scenario: episodes with reset seeds seed, seed+1, ...
randomization: default           # optional: domain randomization of every training and evaluation
```

The config is read into the frozen dataclasses of ``experiments.config`` (``load_config``), all
checked before any work starts; an error names the bad key (exit code 2). A ``scenarios`` entry
is resolved as every command's ``--scenario`` is (``envs.transport.scenario_spec``): a scenario
file must exist and load.
Learned policies are trained on the scenario they are evaluated on: every scenario of the
config, or, when ``timesteps`` maps scenario labels to budgets, those scenarios only. A family
(``random``, ``push``, ...) is trained on scenarios from the training seeds, which never
overlap evaluation seeds (see ``baselines.train``). The fixed policies
(``experiments.evaluate.FIXED_POLICIES``: expert, random, forward, zero) do not learn and have
no task: they are evaluated once per scenario, and their row is repeated for every task.

## The run folder (default ``runs/<name>-<YYYYmmdd-HHMMSS>/``)

* ``config.yml`` (the resolved config) and ``command.txt``;
* ``models/<unit>/``: each trained model with ``baselines.train``'s own outputs;
* ``evals/<unit>.json`` (the ``experiments.evaluate`` results) and ``evals/<unit>.traj.npz``
  (the first episode's trajectory: ``run_episode(trajectory=...)``);
* ``episodes.csv``: one line per evaluated episode;
* ``summary.json``: one row per (scenario, task, policy), see ``experiments.summary``;
* ``REPORT.md`` and ``plots/*.png`` (``experiments.report``);
* ``timing.json``: per session (the first run, each resume) the units' wall time [s], when it
  started and finished, the units it did (or found done) of the config's, ``--jobs``, the
  backend, and the nodes and CPUs the units ran on. It is rewritten after every unit, so a
  stopped session (killed, or its machine gone) keeps its wall time up to its last finished unit,
  with ``"finished": null``; within a unit, the trainings' ``training.json`` records stopped
  sessions up to their checkpoints (``baselines.train``).

Units run in order (training before its evaluation); ``--jobs N`` runs up to N at once in
worker processes. ``--backend ray`` runs them as Ray tasks instead (``experiments.ray_backend``;
the results are the same): on a private local cluster of ``--jobs`` CPUs, or with ``--address``
on a running cluster (docs/cluster.md); a unit whose worker or node dies is retried, and a retry
resumes like ``--resume``. Every result file is written atomically (to a temporary name, then
renamed), so a killed run never leaves a half file. ``--resume`` (with ``--out DIR``, or alone to take the
newest ``runs/<name>-*``) skips finished units, continues interrupted training from its last
checkpoint, and rewrites the summary and report. ``--status`` (with ``--out DIR``, or alone for
the same newest folder) prints where that run stands, unit by unit, and writes nothing
(``experiments.status``): for a long run, which trainings are done, how far the others got and
from which checkpoint a ``--resume`` continues them.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import io
import json
import os
import pathlib
import shlex
import sys
import time
from collections.abc import Iterator

import numpy as np
import yaml

# the project's modules at the top, not in the functions that use them: a run's driver uses the
# code it started with, even when the files change during an hours-long run (Ray, optional, is
# imported for --backend ray only)
from baselines.train import TrainConfig, finished, load_hyperparams, train
from envs.files import atomic_write, progress_bar

from .config import ConfigError, Experiment, Unit, load_config
from .evaluate import evaluate
from .report import write_report
from .status import format_status, run_status
from .summary import summary_rows

BACKENDS = ("local", "ray")
"""Where the units run: ``local`` worker processes (``--jobs``), or ``ray`` tasks
(``experiments.ray_backend``, on a private local cluster or the one ``--address`` names)."""


# ---------------------------------------------------------------------- files
def _npz_bytes(arrays: dict) -> bytes:
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    return buf.getvalue()


# ---------------------------------------------------------------------- units
def run_unit(unit: Unit, exp: Experiment, run_dir: pathlib.Path) -> str:
    """Do one unit (idempotent: a finished unit returns at once); returns a one-line status."""
    if unit.kind == "train":
        return _train_unit(unit, exp, run_dir)
    return _eval_unit(unit, exp, run_dir)


def _train_unit(unit: Unit, exp: Experiment, run_dir: pathlib.Path) -> str:
    out = run_dir / "models" / unit.id
    if finished(out):
        result = json.loads((out / "training.json").read_text())
        return f"done earlier: {result['timesteps']} timesteps"
    p = unit.policy
    hp = load_hyperparams(p.name, unit.task, p.wrapper, p.hyperparams)
    cfg = TrainConfig(p.name, unit.task, unit.scenario.spec, p.budget(unit.scenario.label), unit.seed, p.wrapper,
                      exp.action_mode, hp, randomization=exp.randomization)
    resume = (out / "config.yml").is_file()
    result = train(cfg, out, progress_bar=False, resume=resume,
                   command=f"(experiments.run unit {unit.id})")
    fps = f", SB3 fps {result['fps']:.0f}" if result.get("fps") else ""
    return f"trained {result['timesteps']} timesteps in {result['wall_time_s']:.1f} s{fps}" + (" (resumed)" if resume else "")


def _eval_unit(unit: Unit, exp: Experiment, run_dir: pathlib.Path) -> str:
    path = run_dir / "evals" / f"{unit.id}.json"
    if path.is_file():
        result = json.loads(path.read_text())
        return f"done earlier: success {result['success_rate']:.2f}"
    model = run_dir / "models" / unit.id / "final_model.zip" if unit.kind == "eval" and unit.depends else None
    seeds, trajectory = unit.scenario.seeds, {}
    evaluated = evaluate(unit.policy.name, unit.scenario.spec, len(seeds), seeds[0], exp.action_mode, model=model,
                         progress=False, trajectory=trajectory, randomization=exp.randomization)
    fixed = unit.policy.fixed
    result = {"unit": unit.id, "policy": unit.policy.label, "algo": unit.policy.name,
              "wrapper": None if fixed else unit.policy.wrapper,
              "scenario": unit.scenario.label, "task": unit.task, "training_seed": unit.seed,
              "action_mode": exp.action_mode, "model": None if model is None else str(model.relative_to(run_dir))}
    # the summary figures and per_episode, in evaluate's order; its own labels are replaced by the unit's
    result.update({k: v for k, v in evaluated.items() if k not in ("policy", "scenario", "action_mode", "seed", "model", "task")})
    atomic_write(path.with_name(f"{unit.id}.traj.npz"), _npz_bytes(trajectory))
    atomic_write(path, json.dumps(result, indent=2, allow_nan=False))  # last: marks the unit done
    return (f"success {result['success_rate']:.2f} over {result['episodes']} episodes, goal distance covered "
            f"{result['mean_goal_distance_covered']:.2f}, mean time {result['mean_episode_time_s']:.1f} s")


def _worker_init() -> None:
    """In a worker process: die with the parent (Linux), so a killed run leaves no orphan
    writing into the run folder while a resume runs."""
    try:
        import ctypes
        import signal

        ctypes.CDLL("libc.so.6").prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass
    import torch

    torch.set_num_threads(1)


def _run_units(units: list[Unit], exp: Experiment, run_dir: pathlib.Path, jobs: int, progress: bool,
               backend: str = "local", on_unit=None) -> None:
    """Run ``units`` in order (an evaluation after its training); ``on_unit(k, n)``, if given,
    is called in this process after each one, with the units done so far and their number."""
    bar = progress_bar(len(units), progress, "units", "unit")
    n = len(units)
    k = 0

    def report(unit: Unit, status: str, seconds: float) -> None:
        nonlocal k
        k += 1
        bar.write(f"[{k}/{n}] {unit.kind:<5} {unit.id}: {status} ({seconds:.1f} s)")
        bar.update(1)
        if on_unit is not None:
            on_unit(k, n)

    if backend == "ray":
        from .ray_backend import run_units

        run_units(units, exp, run_dir, report)
    elif jobs <= 1:
        for unit in units:
            tic = time.perf_counter()
            report(unit, run_unit(unit, exp, run_dir), time.perf_counter() - tic)
    else:
        import concurrent.futures as cf
        import multiprocessing

        done: set[str] = set()
        pending = list(units)
        running: dict = {}
        with cf.ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("spawn"), initializer=_worker_init) as pool:
            while pending or running:
                for unit in list(pending):
                    if len(running) >= jobs:
                        break
                    if unit.depends is None or unit.depends in done:
                        pending.remove(unit)
                        running[pool.submit(run_unit, unit, exp, run_dir)] = (unit, time.perf_counter())
                completed, _ = cf.wait(running, return_when=cf.FIRST_COMPLETED)
                for future in completed:
                    unit, tic = running.pop(future)
                    status = future.result()  # a unit's error stops the run (resume continues it)
                    if unit.kind == "train":
                        done.add(unit.id)  # what evaluations wait for
                    report(unit, status, time.perf_counter() - tic)
    bar.close()


@contextlib.contextmanager
def _cluster(backend: str, address: str | None, jobs: int) -> Iterator[dict]:
    """The machines the units run on, described for timing.json: ``backend``, ``nodes``,
    ``cpus`` (local: this machine's; ray: the cluster's, connected while in the block)."""
    if backend == "local":
        if address is not None:
            raise ConfigError("--address needs --backend ray")
        yield {"backend": "local", "nodes": 1, "cpus": os.cpu_count()}
    elif backend == "ray":
        from .ray_backend import connect

        with connect(address, jobs) as cluster:
            yield cluster
    else:
        raise ConfigError(f"--backend must be one of {', '.join(BACKENDS)}, got {backend!r}")


# ---------------------------------------------------------------------- results
def write_results(exp: Experiment, run_dir: pathlib.Path, plots: bool = True) -> list[dict]:
    """episodes.csv, summary.json, REPORT.md and the plots, from the files in ``run_dir``."""
    results = {p.stem: json.loads(p.read_text()) for p in sorted((run_dir / "evals").glob("*.json"))}
    buf = io.StringIO()
    fields = ["unit", "policy", "algo", "wrapper", "scenario", "task", "training_seed", "seed", "kind", "success",
              "goal_distance_covered", "episode_time_s", "steps", "initial_goal_distance_m", "final_goal_distance_m",
              "tracking_rmse_m", "max_tracking_error_m", "reference_rmse_m", "collisions", "replans"]
    writer = csv.DictWriter(buf, fieldnames=fields, extrasaction="ignore", lineterminator="\n")
    writer.writeheader()
    for uid, r in results.items():
        for e in r["per_episode"]:
            # the unit's scenario label, not the episode's scenario name (they differ for YAML files)
            writer.writerow({**e, **{k: r[k] for k in ("unit", "policy", "algo", "wrapper", "scenario", "task", "training_seed")}})
    atomic_write(run_dir / "episodes.csv", buf.getvalue())
    rows = summary_rows(exp, run_dir, results)
    atomic_write(run_dir / "summary.json", json.dumps(rows, indent=2, allow_nan=False))
    write_report(exp, run_dir, rows, results, plots=plots)
    return rows


def _run_folder(exp: Experiment, out: os.PathLike | None, resume: bool, option: str = "--resume") -> pathlib.Path:
    """The run folder (absolute: Ray workers do not start in this folder), checked: to resume,
    a run of the same config; else a path that holds no run. Writes nothing. ``option`` names
    the command-line option in the errors of the first case (``--resume`` or ``--status``)."""
    if resume:
        if out is None:
            candidates = sorted(pathlib.Path("runs").glob(f"{exp.name}-*"))
            if not candidates:
                raise ConfigError(f"{option}: no runs/{exp.name}-* folder (give --out)")
            out = candidates[-1]
        run_dir = pathlib.Path(out)
        saved = run_dir / "config.yml"
        if not saved.is_file():
            raise ConfigError(f"{option}: {str(run_dir)!r} has no config.yml (not a run folder)")
        # compared as written: YAML has no tuples (per-scenario budgets are pairs)
        if yaml.safe_load(saved.read_text()) != yaml.safe_load(yaml.safe_dump(exp.resolved, sort_keys=False)):
            raise ConfigError(f"{option}: the config differs from the one {str(run_dir)!r} was started with")
    else:
        run_dir = pathlib.Path(out) if out is not None else pathlib.Path("runs") / f"{exp.name}-{time.strftime('%Y%m%d-%H%M%S')}"
        if run_dir.exists() and not run_dir.is_dir():
            raise ConfigError(f"--out {str(run_dir)!r} is a file, not a folder")
        if (run_dir / "config.yml").is_file():
            raise ConfigError(f"{str(run_dir)!r} already holds a run: add --resume to continue it")
    return run_dir.absolute()


def run(config: os.PathLike, out: os.PathLike | None = None, resume: bool = False, jobs: int = 1,
        progress: bool = True, command: str | None = None, backend: str = "local",
        address: str | None = None) -> pathlib.Path:
    """Run (or resume) the experiment; returns the run folder (absolute). ``backend`` "local"
    (``jobs`` worker processes) or "ray" (``experiments.ray_backend``: ``address`` None for a
    private local cluster of ``jobs`` CPUs, else the cluster to join)."""
    exp = load_config(config)
    run_dir = _run_folder(exp, out, resume)
    with _cluster(backend, address, jobs) as cluster:  # before the folder is made: a failed connection leaves none
        run_dir.mkdir(parents=True, exist_ok=True)
        if backend == "ray":
            from .ray_backend import check_shared

            check_shared(run_dir, exp)
        if not resume:
            atomic_write(run_dir / "config.yml", yaml.safe_dump(exp.resolved, sort_keys=False))
            atomic_write(run_dir / "command.txt", (command or f"python -m experiments.run {config}") + "\n")
        timing = run_dir / "timing.json"
        earlier = json.loads(timing.read_text()) if timing.is_file() else []
        started, tic = time.strftime("%Y-%m-%d %H:%M:%S"), time.perf_counter()

        def record(done: int, total: int, ended: bool) -> None:
            # this session's entry, rewritten after each unit: a stopped session keeps its wall time
            # up to its last finished unit ("finished": null)
            session = {"wall_time_s": time.perf_counter() - tic, "started": started,
                       "finished": time.strftime("%Y-%m-%d %H:%M:%S") if ended else None,
                       "units_done": done, "units": total, "resumed": resume, "jobs": jobs, **cluster}
            atomic_write(timing, json.dumps(earlier + [session], indent=2))

        units = exp.units()
        _run_units(units, exp, run_dir, jobs, progress, backend, on_unit=lambda k, n: record(k, n, False))
        record(len(units), len(units), True)
    write_results(exp, run_dir)
    return run_dir


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise ConfigError(message)


def main(argv=None) -> int:
    parser = _Parser(description="Run an experiment config (see the module docstring).")
    parser.add_argument("config", type=pathlib.Path)
    parser.add_argument("--out", type=pathlib.Path, default=None, help="run folder (default runs/<name>-<timestamp>)")
    parser.add_argument("--resume", action="store_true", help="continue the run in --out (or the newest runs/<name>-*)")
    parser.add_argument("--jobs", type=int, default=1,
                        help="units run at once (local: worker processes; ray without --address: the private cluster's CPUs)")
    parser.add_argument("--backend", choices=BACKENDS, default="local",
                        help="local: worker processes on this machine; ray: Ray tasks (experiments.ray_backend)")
    parser.add_argument("--address", default=None,
                        help="with --backend ray: the cluster to join (auto: the one `ray start` runs here; HOST:PORT); "
                             "default: a private local cluster")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.add_argument("--status", action="store_true",
                        help="print where the run in --out (or the newest runs/<name>-*) stands, unit by unit "
                             "(experiments.status), and exit; writes nothing")
    raw = sys.argv[1:] if argv is None else list(argv)
    try:
        args = parser.parse_args(raw)
        if args.status:
            given = [a for a in raw if a.startswith("--") and a.split("=")[0] not in ("--status", "--out")]
            if given:
                raise ConfigError(f"--status takes only --out (got {given[0]})")
            exp = load_config(args.config)
            run_dir = _run_folder(exp, args.out, resume=True, option="--status")
            print(format_status(run_status(exp, run_dir), run_dir))
            return 0
        if args.jobs < 1:
            raise ConfigError(f"--jobs must be >= 1, got {args.jobs}")
        run_dir = run(args.config, args.out, args.resume, args.jobs, progress=not args.quiet,
                      command="python -m experiments.run " + shlex.join(raw), backend=args.backend,
                      address=args.address)
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"results: {run_dir / 'summary.json'}\nreport:  {run_dir / 'REPORT.md'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
