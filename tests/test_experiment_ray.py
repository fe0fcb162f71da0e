"""The Ray backend of the experiment runner (``experiments.ray_backend``): a tiny config gives the
same results on Ray as on the local backend, a unit's error stops the run, a worker killed in the
middle of a training is retried and the retry resumes, and the shared-folder probe.

One private local cluster per test module (``address="local"``: never a cluster already running
on the machine; 2 CPUs, no dashboard): ``ray.init`` costs about 4 s, paid once, and the teardown's
``ray.shutdown`` stops every Ray process the module started."""

from __future__ import annotations

import json
import os
import pathlib
import signal
import threading
import time
import zipfile

import pytest
import ray

from baselines.train import latest_checkpoint
from experiments import ray_backend
from experiments import run as runner

from .test_experiment_run import PPO_TINY, write_yaml

pytestmark = pytest.mark.slow  # every test here needs the local Ray cluster (ray.init, about 5 s)

TIMING_KEYS = {"training_wall_s"}
"""The summary keys that are wall times (they differ between any two runs)."""


@pytest.fixture(scope="module")
def ray_cluster():
    ray.init(address="local", num_cpus=2, include_dashboard=False)
    yield
    ray.shutdown()
    _await_none(lambda: [pid for pid in _descendants(os.getpid()) if "ray" in _cmdline(pid)], 10,
                "Ray processes left after shutdown")


def small_config(folder: pathlib.Path, timesteps: int = 64, fixed: tuple = ("expert",), **hp) -> pathlib.Path:
    """The fixed policies ``fixed`` and a short PPO (``PPO_TINY`` without the evaluations during
    training, updated by ``hp``) on paper_convex, one episode: a training, the evaluation that
    waits for it, and the fixed policies' evaluations."""
    ppo = {k: v for k, v in PPO_TINY.items() if k != "eval_freq"} | hp
    write_yaml(folder / "ppo_small.yml", {"transport": ppo})
    return write_yaml(folder / "small.yaml", {
        "name": "small", "scenarios": ["paper_convex"], "tasks": ["transport"],
        "policies": [*fixed, {"name": "ppo", "timesteps": timesteps, "hyperparams": "ppo_small.yml"}],
        "training_seeds": [0], "evaluation": {"episodes": 1, "seed": 0},
    })


def _strip(rows: list[dict]) -> list[dict]:
    return [{k: v for k, v in r.items() if k not in TIMING_KEYS} for r in rows]


def test_ray_backend_gives_the_local_results(tmp_path, ray_cluster):
    config = small_config(tmp_path)
    local, remote = tmp_path / "local", tmp_path / "ray"
    assert runner.main([str(config), "--out", str(local), "--quiet"]) == 0
    assert runner.main([str(config), "--out", str(remote), "--quiet", "--backend", "ray", "--jobs", "2"]) == 0

    rows = json.loads((remote / "summary.json").read_text())
    assert len(rows) == 2 and _strip(rows) == _strip(json.loads((local / "summary.json").read_text()))
    assert all(r["training_wall_s"] > 0 for r in rows if r["algo"] == "ppo")
    assert (remote / "episodes.csv").read_bytes() == (local / "episodes.csv").read_bytes()
    uid = "ppo-transport-paper_convex-s0"
    with zipfile.ZipFile(local / "models" / uid / "final_model.zip") as a, \
            zipfile.ZipFile(remote / "models" / uid / "final_model.zip") as b:
        assert a.read("policy.pth") == b.read("policy.pth")  # the same weights, bit for bit
    for name in ("expert-paper_convex.traj.npz", f"{uid}.traj.npz"):
        assert (remote / "evals" / name).read_bytes() == (local / "evals" / name).read_bytes()

    (session,) = json.loads((remote / "timing.json").read_text())
    assert (session["backend"], session["nodes"], session["cpus"], session["jobs"]) == ("ray", 1, 2, 2)
    assert json.loads((local / "timing.json").read_text())[0]["backend"] == "local"
    assert "* Backend of the last session: ray, 2 CPUs on 1 node(s), --jobs 2" in (remote / "REPORT.md").read_text()
    assert not list(remote.glob(f"{ray_backend.SENTINEL_PREFIX}*"))  # the probe's sentinel is removed
    assert ray.is_initialized()  # the runner used the connection it found and left it open


def test_a_failing_unit_stops_the_ray_run_with_its_own_error(tmp_path, ray_cluster, capsys):
    config = small_config(tmp_path)
    out = tmp_path / "run"
    out.mkdir()
    (out / "models").write_text("a file where the models folder goes")  # every training fails at its mkdir
    with pytest.raises((FileExistsError, NotADirectoryError)) as raised:  # the worker's exception, not Ray's wrapper
        runner.run(config, out, progress=False, backend="ray")
    assert isinstance(raised.value.__cause__, ray.exceptions.RayTaskError)  # raised in a Ray task
    assert "ppo-transport-paper_convex-s0" in str(raised.value.__cause__)  # with the remote traceback
    assert not (out / "summary.json").exists() and not (out / "timing.json").exists()
    assert not list((out / "evals").glob("ppo-*.json"))  # the trainings' evaluations never ran

    assert runner.main([str(config), "--out", str(tmp_path / "x"), "--address", "auto", "--quiet"]) == 2
    assert "--address needs --backend ray" in capsys.readouterr().err and not (tmp_path / "x").exists()


def test_probe_names_the_host_and_the_reason(tmp_path):
    sentinel = tmp_path / "sentinel"
    why = ray_backend._probe_task(str(sentinel), "abc")
    assert "cannot read" in why and str(sentinel) in why
    sentinel.write_text("other")
    assert "another file" in ray_backend._probe_task(str(sentinel), "abc")
    sentinel.write_text("abc")
    assert ray_backend._probe_task(str(sentinel), "abc") is None
    config = small_config(tmp_path)
    files = ray_backend.config_files(runner.load_config(config))
    assert files == (str(tmp_path / "ppo_small.yml"),)  # built-in scenarios are not files
    assert ray_backend._probe_task(str(sentinel), "abc", files) is None
    (tmp_path / "ppo_small.yml").unlink()
    assert f"has no {tmp_path / 'ppo_small.yml'}" in ray_backend._probe_task(str(sentinel), "abc", files)


def _descendants(root: int) -> list[int]:
    """The processes below ``root`` (from /proc's parent links)."""
    parents = {}
    for entry in pathlib.Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                parents[int(entry.name)] = int((entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                pass
    found, frontier = [], [root]
    while frontier:
        children = [pid for pid, ppid in parents.items() if ppid in frontier]
        found += children
        frontier = children
    return found


def _cmdline(pid: int) -> str:
    try:
        return pathlib.Path(f"/proc/{pid}/cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
    except OSError:
        return ""


def _await_none(find, seconds: float, what: str) -> None:
    """Wait up to ``seconds`` until ``find()`` lists no process; else fail with ``what`` and the
    processes' command lines."""
    deadline = time.monotonic() + seconds
    while left := find():
        assert time.monotonic() < deadline, f"{what}: {[_cmdline(p)[:80] for p in left]}"
        time.sleep(0.1)


def _unit_workers() -> list[int]:
    """The Ray workers below this process (ray.init started the raylet) running a unit, as Ray
    titles them."""
    return [pid for pid in _descendants(os.getpid()) if _cmdline(pid).startswith("ray::_unit_task")]


def test_a_worker_killed_in_a_training_is_retried_and_resumes(tmp_path, ray_cluster, capsys):
    # An earlier test's run that stopped on an error cancels its tasks with ray.cancel(force=True),
    # which kills their workers asynchronously: wait until none is left, so that the one worker
    # found below is this run's.
    _await_none(_unit_workers, 60, "a Ray worker of an earlier test still runs a unit after 60 s")
    config = small_config(tmp_path, timesteps=6000, fixed=(), checkpoint_freq=150)  # ~3 s of training after the first checkpoint, for the kill to land in
    out = tmp_path / "run"
    errors = []
    thread = threading.Thread(target=lambda: _run_catching(errors, config, out))
    thread.start()
    unit = out / "models" / "ppo-transport-paper_convex-s0"
    deadline = time.monotonic() + 120
    killed = None
    try:
        while latest_checkpoint(unit) is None:  # a complete checkpoint: its zip, written last
            assert thread.is_alive() and time.monotonic() < deadline, f"no checkpoint: {errors}"
            time.sleep(0.05)
        workers = _unit_workers()  # the worker training this unit
        assert workers, "no Ray worker running a unit"
        assert len(workers) == 1  # the config's only unit before its evaluation
        os.kill(workers[0], signal.SIGKILL)
        killed = workers[0]
    finally:
        thread.join(300)
    assert not thread.is_alive() and not errors, errors
    assert killed and not (unit / "final_model.zip.tmp").exists()
    result = json.loads((unit / "training.json").read_text())
    assert result["resumed"] is True and result["timesteps"] >= 6000
    # the killed session up to the checkpoint the retry (session 1) went on from, then the retry
    killed, session = result["sessions"]
    assert (killed["session"], killed["start_timesteps"]) == (0, 0) and session["session"] == 1
    assert session["start_timesteps"] == killed["end_timesteps"] >= 150
    assert "(resumed)" in capsys.readouterr().out
    rows = json.loads((out / "summary.json").read_text())
    assert [r["policy"] for r in rows] == ["ppo"] and rows[0]["training_steps"] >= 6000


def _run_catching(errors: list, config: pathlib.Path, out: pathlib.Path) -> None:
    try:
        runner.run(config, out, progress=False, backend="ray")
    except Exception as exc:  # reported by the test's thread
        errors.append(repr(exc))
