"""Every python block of docs/quickstart.md runs as written (in a subprocess, from the repo root)."""

from __future__ import annotations

import os
import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
QUICKSTART = ROOT / "docs" / "quickstart.md"
BLOCKS = re.findall(r"^```python\n(.*?)^```$", QUICKSTART.read_text(), flags=re.S | re.M)

EXPECTED_OUTPUT = {
    0: ("return ",),
    1: ("(6,)",),
    2: ("512 2\n",),
    3: ("6\n",),
    4: ("torch.Size([50, 3, 71])", "torch.Size([50, 3])", "torch.Size([2, 20, 3, 1])"),
    # The SuperSuit bug the page documents: the day it is fixed, this fails and the page changes.
    5: ("SuperSuit cannot be seeded: 'ConcatVecEnv' object has no attribute 'seed'",),
    6: ("(64, 71) (64,)\n", "(8, 213) (8, 6)\n", "1024\n"),
}
"""Lines each block prints (what its comments promise)."""


def test_the_quickstart_has_its_six_sections_as_python_blocks():
    # 1 has one block, 2 has two (gymnasium.make, SubprocVecEnv), 3, 4, 5 and 6 one each.
    assert len(BLOCKS) == 7
    text = "\n".join(BLOCKS)
    for needle in ("transport_v1.parallel_env", "transport_v1.env", 'gymnasium.make("transport/CentralTransport-v0"',
                   '"baselines:transport/CentralTransport-v0"', "vec_env_cls=SubprocVecEnv", "SharedVecEnv",
                   "PettingZooWrapper", "check_env_specs", "concat_vec_envs_v1", "transport_v1.vector_env",
                   "gymnasium.make_vec", "CentralSB3VecEnv"):
        assert needle in text, needle


@pytest.mark.slow
@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_quickstart_block_runs(index, tmp_path):
    script = tmp_path / f"quickstart_block_{index}.py"
    script.write_text(BLOCKS[index])
    env = dict(os.environ, SDL_VIDEODRIVER="dummy", MPLBACKEND="Agg",
               PYTHONPATH=os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])))
    result = subprocess.run([sys.executable, str(script)], cwd=ROOT, env=env, capture_output=True, text=True,
                            timeout=600)  # the suite's limit: a slow runner is not a wrong page
    assert result.returncode == 0, f"block {index}:\n{BLOCKS[index]}\n--- stderr:\n{result.stderr[-3000:]}"
    for line in EXPECTED_OUTPUT.get(index, ()):
        assert line in result.stdout, (line, result.stdout)
