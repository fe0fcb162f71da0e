"""The Ray backend of the experiment runner (``python -m experiments.run CONFIG --backend ray``):
every unit runs as a Ray task, on a private local cluster or on a running one (``--address``).

* **The task** (``_unit_task``) imports ``experiments.run`` by its module name in the worker and
  calls ``run_unit`` there, with one torch thread. Tasks are submitted from this module, never
  from ``__main__`` (``python -m experiments.run`` makes run.py ``__main__``, and cloudpickle
  would then copy the code by value instead of importing it on the worker). The project must be
  importable on every node: installed, or on ``PYTHONPATH`` (a local cluster also gets the
  driver's working folder on the workers' ``sys.path``).
* **Order**: an evaluation task takes its training's result reference as an argument, so Ray
  starts it only once that training is done; the rest is Ray's scheduling, one CPU per task.
* **Progress**: a ``ray.wait`` loop reports each finished unit through the runner's own progress
  bar. A unit that raises stops the run: the pending tasks are cancelled (their workers killed)
  and the unit's exception is raised again (``--resume`` continues the run). Ray kills the
  workers asynchronously (``ray.cancel(force=True)`` returns at once), so a unit that was
  running may still write a file (atomically) for a moment after the exception is raised.
* **Retries**: a unit whose worker or node dies (killed, out of memory, a node lost) is retried
  up to ``MAX_RETRIES`` times; a retry resumes like ``--resume``: a finished unit's files are
  kept, an interrupted training continues from its last checkpoint, an evaluation starts over
  (every result file is written atomically, so a dead worker leaves no half file). A unit that
  raises is not retried.
* **Files**: the run folder is absolute, and every node must see it at the same path (a shared
  filesystem), and the files the config names too. ``check_shared`` runs a probe task on each
  node with CPUs that reads a sentinel file the driver wrote and looks for those files, and
  stops with a clear error where they are not shared. The driver alone writes the summary, the
  report and timing.json.

Running on a cluster (``ray up``, ``ray start``, token authentication): docs/cluster.md.
"""

from __future__ import annotations

import contextlib
import pathlib
import secrets
import socket
import time
from collections.abc import Callable, Iterator

from envs.files import atomic_write
from envs.transport.scenario import BUILTIN_NAMES

from .config import ConfigError, Experiment, Unit

MAX_RETRIES = 3
"""Ray retries of a unit whose worker or node died (Ray's ``max_retries``; exceptions are not
retried). A retry resumes like ``--resume``."""
SENTINEL_PREFIX = ".shared-check-"
"""Name prefix of the sentinel file ``check_shared`` writes into the run folder (removed after)."""


def import_ray():
    """The ``ray`` module, or a ``ConfigError`` saying how to install it (an optional extra)."""
    try:
        import ray
    except ImportError:
        raise ConfigError("--backend ray needs Ray: pip install 'multirobot-transport[ray]' "
                          "(or pip install 'ray>=2.60,<2.61')") from None
    return ray


# ---------------------------------------------------------------------- tasks (run on the workers)
def _unit_task(unit: Unit, exp: Experiment, run_dir: str, *training) -> tuple[str, float]:
    """One unit on a worker: ``experiments.run.run_unit`` with one torch thread. ``training``:
    the evaluated training's result (Ray resolves the reference before the task starts; only
    the order matters). Returns (status line, wall time of the unit [s])."""
    import torch

    torch.set_num_threads(1)
    from experiments.run import run_unit

    tic = time.perf_counter()
    status = run_unit(unit, exp, pathlib.Path(run_dir))
    return status, time.perf_counter() - tic


def _probe_task(path: str, token: str, files: tuple[str, ...] = ()) -> str | None:
    """On one node: None when the file ``path`` holds ``token`` and every one of ``files`` (the
    config's scenario and hyperparameter files) exists, else why not (with the host)."""
    host = socket.gethostname()
    try:
        text = pathlib.Path(path).read_text()
    except OSError as exc:
        return f"{host} cannot read {path} ({exc.strerror})"
    if text != token:
        return f"{host} sees another file at {path} (a different folder under the same path)"
    missing = [f for f in files if not pathlib.Path(f).is_file()]
    return f"{host} has no {', '.join(missing)} (a file the config names)" if missing else None


# ---------------------------------------------------------------------- the driver
@contextlib.contextmanager
def connect(address: str | None, cpus: int) -> Iterator[dict]:
    """Connect to Ray and yield the cluster's description (``describe``).

    ``address`` None: a private local cluster of ``cpus`` CPUs (``address="local"``: it never
    joins a cluster already running; no dashboard), shut down on exit. Else ``ray.init(address)``
    (``"auto"``: the cluster ``ray start`` runs on this machine; ``HOST:PORT``: its head node),
    disconnected on exit. A process already connected (``ray.is_initialized()``, e.g. a notebook
    or the tests) keeps its connection, which is left open."""
    ray = import_ray()
    owned = not ray.is_initialized()
    if owned:
        try:
            if address is None:
                ray.init(address="local", num_cpus=cpus, include_dashboard=False)
            else:
                ray.init(address=address)
        except ConnectionError as exc:
            raise ConfigError(f"--address {address}: cannot join a Ray cluster ({str(exc).splitlines()[0]}); one with "
                              "token authentication needs RAY_AUTH_MODE=token and its token here "
                              "(docs/cluster.md)") from None
    try:
        yield describe()
    finally:
        if owned:
            ray.shutdown()


def describe() -> dict:
    """The connected cluster: ``backend`` "ray", ``nodes`` (alive), ``cpus`` (their CPUs in
    all). A cluster without CPUs can run no unit: ``ConfigError``."""
    import ray

    nodes = [n for n in ray.nodes() if n["Alive"]]
    cpus = int(sum(n["Resources"].get("CPU", 0) for n in nodes))
    if cpus < 1:
        raise ConfigError("the Ray cluster has no CPUs to run units on")
    return {"backend": "ray", "nodes": len(nodes), "cpus": cpus}


def config_files(exp: Experiment) -> tuple[str, ...]:
    """The files a config names (scenario YAMLs, hyperparameter files; absolute paths), which the
    workers read: every node needs them at the same path."""
    scenarios = [s.spec for s in exp.scenarios if s.spec not in BUILTIN_NAMES]
    return tuple(dict.fromkeys(scenarios + [p.hyperparams for p in exp.policies if p.hyperparams]))


def check_shared(run_dir: pathlib.Path, exp: Experiment) -> None:
    """Check that every alive node with CPUs sees ``run_dir`` (absolute) as the driver does, and
    the files the config names (``config_files``): a probe task pinned to each node reads a
    sentinel file written here. ``ConfigError`` naming the nodes that do not (the folder must be
    on a filesystem shared by all nodes, at the same path). Nodes that join later are not checked."""
    import ray
    from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

    token = secrets.token_hex(16)
    sentinel = run_dir / f"{SENTINEL_PREFIX}{token}"
    atomic_write(sentinel, token)
    try:
        probe = ray.remote(num_cpus=0, max_retries=0)(_probe_task)
        nodes = [n for n in ray.nodes() if n["Alive"] and n["Resources"].get("CPU", 0) > 0]
        refs = [probe.options(scheduling_strategy=NodeAffinitySchedulingStrategy(n["NodeID"], soft=False))
                .remote(str(sentinel), token, config_files(exp)) for n in nodes]
        failed = [f"node {n['NodeManagerAddress']}: {why}" for n, why in zip(nodes, ray.get(refs)) if why]
    finally:
        sentinel.unlink(missing_ok=True)
    if failed:
        raise ConfigError(f"the run folder {str(run_dir)!r} is not shared with every Ray node ({'; '.join(failed)}); "
                          "on several nodes --out must be on a filesystem that every node mounts at the same path "
                          "(see docs/cluster.md)")


def run_units(units: list[Unit], exp: Experiment, run_dir: pathlib.Path,
              report: Callable[[Unit, str, float], None]) -> None:
    """Run ``units`` (trainings before the evaluations that depend on them, as
    ``Experiment.units`` orders them) as Ray tasks on the connected cluster; ``report(unit,
    status, seconds)`` as each one finishes. A unit's error cancels the pending tasks and is
    raised again."""
    import ray

    task = ray.remote(num_cpus=1, max_retries=MAX_RETRIES, retry_exceptions=False)(_unit_task)
    exp_ref = ray.put(exp)
    trainings: dict[str, ray.ObjectRef] = {}
    pending: dict[ray.ObjectRef, Unit] = {}
    for unit in units:
        after = (trainings[unit.depends],) if unit.depends else ()
        ref = task.remote(unit, exp_ref, str(run_dir), *after)
        if unit.kind == "train":
            trainings[unit.id] = ref
        pending[ref] = unit
    try:
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                unit = pending.pop(ref)
                try:
                    status, seconds = ray.get(ref)
                except ray.exceptions.RayTaskError as exc:  # the unit raised: its own exception
                    cause = exc.cause
                    raise (cause if isinstance(cause, Exception) else exc) from exc
                report(unit, status, seconds)
    except BaseException:
        for ref in pending:
            ray.cancel(ref, force=True)  # kills the running ones' workers, asynchronously (see the docstring)
        raise
