"""Benchmark of the batched env (``transport_v1.vector_env``) against the single env.

    python -m benchmarks.bench_vector [--scenario random] [--worlds 1 16 64 256 1024] [--steps 200]
        [--memory-worlds 1024] [--out docs/results/bench_vector.json]

Prints, on one core (pinned where the OS allows it), in one run:

* env-steps/s (world-steps per second of wall clock) of ``vector_env(n).step`` for each ``n`` of
  ``--worlds``, with random actions drawn beforehand from a seeded generator (so sampling is not
  timed) and same-step autoresets included; the share of that time spent in the substep kernel;
* the single ``parallel_env`` stepped in a Python loop over the same scenario kind (its
  steps/s, and each batched figure's ratio to it);
* the memory per world [MB]: the resident-set growth of a fresh process that builds and resets
  ``--memory-worlds`` worlds, divided by their number;
* how throughput scales with processes: ``--processes`` copies of the largest batch run at once,
  each pinned to its own core, and their summed env-steps/s against one process alone.

Each figure is the best of ``--repeats`` runs. ``--out`` writes them as JSON (the README's
figures come from that file). Run it on an idle machine: the figures are wall-clock.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import platform
import time

import numpy as np

from benchmarks.bench_env import time_env
from envs import transport_v1
from envs.transport.kernel import resolve_kernel


CORES = sorted(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else []
"""The cores this process may use, read at import (before ``main`` pins itself to the first)."""


def _pin(core: int = 0) -> None:
    """Pin this process to the ``core``-th of ``CORES`` (where the OS allows it)."""
    if CORES:
        os.sched_setaffinity(0, {CORES[core % len(CORES)]})


def time_vector(scenario: str, n: int, steps: int, seed: int) -> dict:
    """env-steps/s of ``vector_env(n)`` over ``steps`` steps, and the kernel's share of the time."""
    venv = transport_v1.vector_env(n, scenario=scenario)
    venv.reset(seed=seed)
    rng = np.random.default_rng(seed)
    actions = rng.uniform(-1.0, 1.0, size=(steps, n, 3, 2))
    venv.step(actions[0])  # compiles the kernel on first use (not timed)
    physics = venv.batch.physics
    step, kernel_time = physics.step, [0.0]

    def timed(*args, **kwargs):
        t = time.perf_counter()
        step(*args, **kwargs)
        kernel_time[0] += time.perf_counter() - t

    physics.step = timed
    start = time.perf_counter()
    for k in range(steps):
        venv.step(actions[k])
    elapsed = time.perf_counter() - start
    return {"env_steps_per_s": n * steps / elapsed, "kernel_share": kernel_time[0] / elapsed}


def _rss_mb() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


def _memory_child(scenario: str, n: int, seed: int, queue) -> None:
    import gc

    gc.collect()
    before = _rss_mb()
    venv = transport_v1.vector_env(n, scenario=scenario)
    venv.reset(seed=seed)
    venv.step(np.zeros((n, 3, 2)))
    gc.collect()
    queue.put((_rss_mb() - before) / n)


def memory_per_world(scenario: str, n: int, seed: int) -> float | None:
    """Resident-set growth per world [MB] of a fresh process building ``n`` worlds (None where
    /proc is missing)."""
    if not os.path.exists("/proc/self/statm"):
        return None
    ctx = mp.get_context("spawn")
    queue = ctx.Queue()
    proc = ctx.Process(target=_memory_child, args=(scenario, n, seed, queue))
    proc.start()
    value = queue.get()
    proc.join()
    return value


def _scaling_child(core: int, scenario: str, n: int, steps: int, seed: int, barrier, queue) -> None:
    if CORES:
        os.sched_setaffinity(0, {core})
    venv = transport_v1.vector_env(n, scenario=scenario)
    venv.reset(seed=seed + core * n)
    rng = np.random.default_rng(seed + core)
    actions = rng.uniform(-1.0, 1.0, size=(steps, n, 3, 2))
    venv.step(actions[0])
    barrier.wait()
    start = time.perf_counter()
    for k in range(steps):
        venv.step(actions[k])
    queue.put(n * steps / (time.perf_counter() - start))


def scaling(scenario: str, n: int, steps: int, seed: int, processes: int) -> list[float]:
    """env-steps/s of each of ``processes`` simultaneous processes, each pinned to a core."""
    ctx = mp.get_context("spawn")
    barrier, queue = ctx.Barrier(processes), ctx.Queue()
    cores = CORES or [0]
    procs = [ctx.Process(target=_scaling_child, args=(cores[c % len(cores)], scenario, n, steps, seed, barrier, queue))
             for c in range(processes)]
    for p in procs:
        p.start()
    rates = [queue.get() for _ in procs]
    for p in procs:
        p.join()
    return rates


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="random", help="built-in scenario name (default random)")
    parser.add_argument("--worlds", type=int, nargs="+", default=[1, 16, 64, 256, 1024])
    parser.add_argument("--steps", type=int, default=200, help="steps per batched measurement")
    parser.add_argument("--single-steps", type=int, default=5000, help="steps of the single-env loop")
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--memory-worlds", type=int, default=1024)
    parser.add_argument("--processes", type=int, default=2, help="processes for the scaling figure (0: skip)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", default=None, help="write the figures as JSON here")
    args = parser.parse_args(argv)
    if min(args.worlds) < 1 or args.steps < 1 or args.single_steps < 1 or args.repeats < 1 or args.memory_worlds < 0 \
            or args.processes < 0:
        parser.error("--worlds, --steps, --single-steps and --repeats must be >= 1; --memory-worlds and "
                     "--processes >= 0")
    _pin()
    single = max(time_env(args.scenario, "torque", args.single_steps, args.seed) for _ in range(args.repeats))
    rows = []
    for n in args.worlds:
        runs = [time_vector(args.scenario, n, args.steps, args.seed) for _ in range(args.repeats)]
        best = max(runs, key=lambda r: r["env_steps_per_s"])
        rows.append({"num_envs": n, **best, "ratio_to_single": best["env_steps_per_s"] / single})
    print(f"scenario {args.scenario}, kernel {resolve_kernel()}, one core, best of {args.repeats}")
    print(f"single env (Python loop)   {single:9.0f} steps/s")
    print(f"{'num_envs':>8} {'env-steps/s':>12} {'x single':>9} {'kernel %':>9}")
    for r in rows:
        print(f"{r['num_envs']:>8} {r['env_steps_per_s']:>12.0f} {r['ratio_to_single']:>9.2f} {100 * r['kernel_share']:>8.0f}%")
    results = {"scenario": args.scenario, "kernel": resolve_kernel(), "steps": args.steps, "repeats": args.repeats,
               "single_env_steps_per_s": single, "vector": rows, "machine": platform.machine(),
               "python": platform.python_version(), "cpus": os.cpu_count(),
               "command": "python -m benchmarks.bench_vector " + " ".join(argv if argv is not None else os.sys.argv[1:])}
    if args.memory_worlds:
        mb = memory_per_world(args.scenario, args.memory_worlds, args.seed)
        results["memory_per_world_mb"] = {"num_envs": args.memory_worlds, "mb": mb}
        if mb is not None:
            print(f"memory per world at {args.memory_worlds} worlds: {mb:.2f} MB")
    if args.processes:
        n = max(args.worlds)
        alone = scaling(args.scenario, n, args.steps, args.seed, 1)[0]
        together = scaling(args.scenario, n, args.steps, args.seed, args.processes)
        results["scaling"] = {"num_envs": n, "processes": args.processes, "one_process": alone,
                              "each_process": together, "total": sum(together)}
        print(f"{args.processes} processes x {n} worlds, one core each: {sum(together):.0f} env-steps/s in all "
              f"({sum(together) / alone:.2f}x one process alone, {alone:.0f})")
    if args.out:
        with open(args.out, "w") as f:
            json.dump(results, f, indent=2)
            f.write("\n")


if __name__ == "__main__":
    main()
