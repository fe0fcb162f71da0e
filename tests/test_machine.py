"""experiments.machine: what a result records about the CPU it was computed on."""

from __future__ import annotations

import os
import subprocess
import sys

import torch
from numpy._core import _multiarray_umath as umath

from experiments.machine import cpu_features, cpu_name, features_text, machine_line, machine_record


def test_features_name_what_the_libraries_dispatch_on_here():
    features = cpu_features()
    assert set(features) == {"numba", "torch", "numpy"}
    assert features["torch"] == torch.backends.cpu.get_cpu_capability()
    # numpy: the highest dispatch target this CPU has, and no higher one it has
    targets = list(umath.__cpu_dispatch__)
    found = [name for name in targets if umath.__cpu_features__.get(name)]
    if found:
        assert features["numpy"] == found[-1] and umath.__cpu_features__[features["numpy"]]
    else:
        assert features["numpy"] == list(umath.__cpu_baseline__)[-1]
    if "NUMBA_CPU_NAME" not in os.environ:
        import llvmlite.binding as llvm

        assert features["numba"] == llvm.get_host_cpu_name() and features["numba"] not in ("", "?")
    assert features_text() == f"numba {features['numba']}, torch {features['torch']}, numpy {features['numpy']}"


def test_numba_feature_follows_numba_cpu_name_and_the_record_holds_the_rest():
    code = "from experiments.machine import cpu_features; print(cpu_features()['numba'])"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env={**os.environ, "NUMBA_CPU_NAME": "generic"})
    assert out.stdout.strip() == "generic"
    record = machine_record()
    assert record == {"cpu": cpu_name(), "cpus": os.cpu_count(), "cpu_features": cpu_features()}
    assert machine_line().startswith(f"{cpu_name()}, {os.cpu_count()} CPUs, ")
    assert cpu_name() and "\n" not in cpu_name()
