"""What a result was computed on: the CPU's name and the instruction sets the numerical libraries
choose their kernels by, for the machine line of a run's ``REPORT.md`` and the ``machine`` entry
of an evaluation's results (``experiments.evaluate``).

Results are bit for bit the same on the same CPU; across CPUs they can differ in the last bits,
which a long contact-rich episode or a training run can amplify
(docs/results.md#determinism-across-cpus). The CPU's model name alone does not tell two machines
apart: two 2-CPU VMs that ``/proc/cpuinfo`` both calls "AMD EPYC" collected different
demonstrations from the same seed (docs/results.md#the-track-tier-in-torque-mode). So
``cpu_features`` records, beside the name, what the code's numerics dispatch on:

* the CPU numba compiles the substep kernel for (``envs.transport.compiled``): LLVM's name for
  the host CPU, e.g. ``znver3`` or ``sapphirerapids``, or ``NUMBA_CPU_NAME`` where it is set;
* torch's CPU capability (``DEFAULT``, ``AVX2`` or ``AVX512``), by which it picks the kernels
  of the networks' layers;
* the highest of numpy's dispatch targets this CPU has (e.g. ``X86_V3`` for AVX2, ``X86_V4``
  for AVX-512), by which numpy picks its ``sin``, ``cos`` and ``arctan2`` loops.

Each is read once per process; one that cannot be read (a library missing or a private name
moved) is given as ``?``, never an error: the record describes a run, it does not gate it.
"""

from __future__ import annotations

import functools
import os
import pathlib
import platform


@functools.cache
def cpu_name() -> str:
    """The CPU's model name (``/proc/cpuinfo``; elsewhere ``platform``'s processor or machine),
    as the report's machine line gives it. Read once per process: the tests ask for it for every
    float they compare."""
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _numba_cpu() -> str:
    try:
        from numba.core import config

        if config.CPU_NAME:
            return str(config.CPU_NAME)
        import llvmlite.binding as llvm

        return str(llvm.get_host_cpu_name())
    except Exception:  # noqa: BLE001 - a description, never a failure (module docstring)
        return "?"


def _torch_capability() -> str:
    try:
        import torch

        return str(torch.backends.cpu.get_cpu_capability())
    except Exception:  # noqa: BLE001
        return "?"


def _numpy_dispatch() -> str:
    """The last of numpy's dispatch targets (listed lowest first) this CPU has, else its
    baseline's last (no dispatch target found)."""
    try:
        from numpy._core import _multiarray_umath as umath

        found = [name for name in umath.__cpu_dispatch__ if umath.__cpu_features__.get(name)]
        return (found or list(umath.__cpu_baseline__) or ["?"])[-1]
    except Exception:  # noqa: BLE001
        return "?"


@functools.cache
def cpu_features() -> dict[str, str]:
    """What the numerical libraries dispatch on here (module docstring): ``numba``, ``torch``
    and ``numpy``, each a short name or ``?``."""
    return {"numba": _numba_cpu(), "torch": _torch_capability(), "numpy": _numpy_dispatch()}


def features_text() -> str:
    """``cpu_features`` as the report's line gives it: ``numba znver3, torch AVX2, numpy X86_V3``."""
    features = cpu_features()
    return f"numba {features['numba']}, torch {features['torch']}, numpy {features['numpy']}"


def machine_line() -> str:
    """The report's machine line: the CPU's name, the CPU count, the OS and Python."""
    return (f"{cpu_name()}, {os.cpu_count()} CPUs, {platform.system()} {platform.release()}, "
            f"Python {platform.python_version()}")


def machine_record() -> dict:
    """The ``machine`` entry of an evaluation's results: ``cpu`` (``cpu_name``), ``cpus``
    (the CPU count) and ``cpu_features``."""
    return {"cpu": cpu_name(), "cpus": os.cpu_count(), "cpu_features": cpu_features()}
