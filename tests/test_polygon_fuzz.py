"""Fuzz: 1000 seeded random polygons (``tests.polygon_fuzz``: stars of up to 500 vertices,
near-degenerate slivers, collinear runs, repeated points, spikes, shuffled rings, tiny and huge
scales), each as the object or a polygon obstacle. Every one either raises ValueError at
scenario load, naming the field, or builds the world and steps it with finite state; none may
abort the process. They run in a subprocess, so that an abort fails this test instead of
killing pytest (the last ``CASE`` line names the polygon)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from collections import Counter

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COUNT = 1000
FIELD = re.compile(r"object\.vertices[ :]|obstacles\[0\][ .]|robots\[\d\] |goal[ :]")
"""The fields a fuzzed scenario's error may name."""


@pytest.mark.slow
def test_random_polygons_load_or_raise_and_never_abort():
    env = dict(os.environ, PYTHONPATH=ROOT)
    proc = subprocess.run([sys.executable, "-m", "tests.polygon_fuzz", str(COUNT), "20261215"],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=500)
    lines = proc.stdout.splitlines()
    last_case = next((line for line in reversed(lines) if line.startswith("CASE")), "no case")
    assert proc.returncode == 0, f"exit {proc.returncode} at {last_case}: {proc.stderr[-2000:]}"
    results = [line for line in lines if not line.startswith("CASE")]
    assert len(results) == COUNT
    failures = [line for line in results if line.startswith("FAIL")]
    assert not failures, failures[:5]
    outcome = Counter(line.split(" ")[0] for line in results)
    # Both outcomes are well represented (the draw is not all rejects or all easy shapes).
    assert outcome["OK"] >= 400 and outcome["REJECTED"] >= 300, outcome
    for line in results:
        if line.startswith("REJECTED"):
            message = line.split(" ", 2)[2]
            assert FIELD.match(message), line
