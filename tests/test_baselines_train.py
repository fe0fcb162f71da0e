"""The training command (``baselines.train``): every algorithm on tiny budgets, what a run
writes, save/load, resuming after a kill, one-line CLI errors, the ``experiments.evaluate``
adapter (``baselines.policies``), and seeded determinism.

Budgets are shrunk from the built-in hyperparameters (a 32x32 network, 64-step PPO rollouts,
SAC/TD3 learning from step 50, one demonstration episode, 2 BC epochs) so a run takes a second
or two; the built-in files are still what is loaded and overridden.
"""

from __future__ import annotations

import fcntl
import json
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import torch
import yaml

from baselines import train as T
from baselines.centralized import CentralTransportEnv
from baselines.policies import LearnedPolicy
from baselines.shared import SharedVecEnv
from envs import transport_v1
from experiments import evaluate

ROOT = pathlib.Path(__file__).resolve().parents[1]
AGENTS = ("robot_0", "robot_1", "robot_2")
DIM = {"transport": 71, "track": 77}


def tiny(algo: str, task: str, wrapper: str, eval_freq: int | None = None) -> dict:
    """The built-in hyperparameters of (algo, task, wrapper), shrunk to a smoke budget."""
    hp = T.load_hyperparams(algo, task, wrapper)
    hp["n_envs"] = 1
    hp["checkpoint_freq"] = 64
    hp.pop("eval_freq", None)
    if eval_freq is not None:
        hp["eval_freq"], hp["eval_episodes"] = eval_freq, 1
    model = hp["model"]
    model["policy_kwargs"] = {**model.get("policy_kwargs", {}), "net_arch": [32, 32]}
    if algo in ("ppo", "bc", "bc_ppo"):
        model.update(n_steps=64, batch_size=64, n_epochs=2)
    if algo in T.OFF_POLICY:
        model.update(learning_starts=50, batch_size=32, buffer_size=2000)
    if algo in ("bc", "bc_ppo"):
        hp["demo_steps"] = 1  # one whole episode (about 700 expert steps on paper_convex)
        hp["bc"] = {**hp["bc"], "epochs": 2}
    return hp


# (algo, wrapper, task, action mode, timesteps): every algorithm and every (wrapper, task) pair
RUNS = {
    "ppo-central-transport": ("ppo", "central", "transport", "torque", 128),
    "ppo-shared-track": ("ppo", "shared", "track", "velocity", 192),
    "sac-central-transport": ("sac", "central", "transport", "torque", 120),
    "sac-shared-track": ("sac", "shared", "track", "velocity", 120),
    "td3-central-track": ("td3", "central", "track", "torque", 120),
    "bc-shared-transport": ("bc", "shared", "transport", "velocity", 1),
    "bc_ppo-central-track": ("bc_ppo", "central", "track", "velocity", 64),
}


def built_once(tmp_path_factory, name: str, build) -> pathlib.Path:
    """``build(folder)`` once per test session, shared by the pytest-xdist workers (xdist's
    recipe for session data: a lock in the session's common temporary folder); returns folder.
    Readers must not write into it."""
    base = tmp_path_factory.getbasetemp()
    root = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base
    folder = root / name
    with open(root / f"{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes
        if not (root / f"{name}.done").is_file():
            shutil.rmtree(folder, ignore_errors=True)  # a failed build elsewhere
            build(folder)
            (root / f"{name}.done").touch()
    return folder


class Runs:
    """Each configuration of ``RUNS`` trained once per test session."""

    def __init__(self, factory):
        self.factory = factory

    def get(self, name: str):
        algo, wrapper, task, mode, steps = RUNS[name]
        eval_freq = 128 if name == "ppo-central-transport" else None  # one evaluation, at the end
        cfg = T.TrainConfig(algo, task, "paper_convex", steps, 0, wrapper, mode, tiny(algo, task, wrapper, eval_freq))
        build = lambda folder: T.train(cfg, folder / "run", progress_bar=False, command="python -m baselines.train (test)")
        out = built_once(self.factory, f"baselines-{name}", build) / "run"
        return cfg, out, json.loads((out / "training.json").read_text())


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    return Runs(tmp_path_factory)


def probe_observations(cfg: T.TrainConfig) -> np.ndarray:
    """Observations the model sees: a few states of a random-action rollout, in the layout of
    the run's wrapper (rows of 3 x D for central, D per robot for shared)."""
    if cfg.wrapper == "central":
        env = CentralTransportEnv(task=cfg.task, **cfg.env_kwargs())
        obs, _ = env.reset(seed=5)
        rows = [obs]
        rng = np.random.default_rng(0)
        for _ in range(4):
            rows.append(env.step(rng.uniform(-1, 1, 6).astype(np.float32))[0])
        return np.stack(rows)
    venv = SharedVecEnv(1, task=cfg.task, **cfg.env_kwargs())
    venv.seed(5)
    rows = [venv.reset()]
    rng = np.random.default_rng(0)
    for _ in range(4):
        rows.append(venv.step(rng.uniform(-1, 1, (3, 2)).astype(np.float32))[0])
    return np.concatenate(rows)


def params(model) -> dict:
    return {k: v.clone() for k, v in model.policy.state_dict().items()}


def same_params(a: dict, b: dict) -> bool:
    return a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


# ------------------------------------------------------------------ smoke training
@pytest.mark.slow
@pytest.mark.parametrize("name", list(RUNS))
def test_tiny_run_writes_its_files_and_a_loadable_model(runs, name, tmp_path):
    cfg, out, result = runs.get(name)
    algo, wrapper, task, mode, steps = RUNS[name]
    cls = T.sb3_class(algo)
    model = cls.load(out / "final_model.zip", device="cpu")
    dim = DIM[task]
    assert model.observation_space.shape == ((3 * dim,) if wrapper == "central" else (dim,))
    assert model.action_space.shape == ((6,) if wrapper == "central" else (2,))

    # What the run wrote (the module docstring's list).
    assert T.read_config(out) == cfg
    assert (out / "command.txt").read_text() == "python -m baselines.train (test)\n"
    assert (out / "logs" / "session_0" / "progress.csv").is_file()
    assert list((out / "monitor").glob("train_s0*.monitor.csv"))
    assert not list(out.rglob("*.tmp"))  # every atomic write was renamed into place
    assert result["timesteps"] >= steps and result["wall_time_s"] > 0
    assert (result["algo"], result["task"], result["wrapper"], result["action_mode"]) == (algo, task, wrapper, mode)
    [session] = result["sessions"]
    assert result["resumed"] is False and session["session"] == 0

    if algo == "bc":
        bc = json.loads((out / "bc.json").read_text())
        # One demonstration episode: no validation split, so its losses are null (JSON has no NaN).
        assert bc["demo_episodes"] == 1 and bc["val_loss"] == [None, None] and bc["initial_val_loss"] is None
        assert len(bc["train_loss"]) == 2 and bc["train_rows"] == 3 * bc["demo_steps"]  # shared: a row per robot
        assert result["timesteps"] == bc["demo_steps"] >= steps and result["bc"]["final_val_loss"] is None
        assert result["fps"] is None and model.num_timesteps == 0 and not (out / "checkpoints").exists()
        assert same_params(params(model), params(cls.load(out / "bc_model.zip", device="cpu")))
    else:
        n_rows = 3 if wrapper == "shared" else 1  # VecEnv rows: timesteps advance by this per step
        rollout = 64 * n_rows if cls.__name__ == "PPO" else n_rows
        assert steps <= model.num_timesteps < steps + rollout and result["timesteps"] == model.num_timesteps
        assert session["start_timesteps"] == 0 and session["end_timesteps"] == model.num_timesteps
        assert result["fps"] > 0
        marks = sorted(int(p.name.split("_")[2]) for p in (out / "checkpoints").glob("rl_model_*_steps.zip"))
        assert marks and all(b - a >= 64 for a, b in zip([0] + marks, marks))
        found = T.latest_checkpoint(out)
        assert found[0] == marks[-1] and cls.load(found[1], device="cpu").num_timesteps == marks[-1]
        assert json.loads(found[1].with_suffix(".json").read_text())["timesteps"] == marks[-1]
        replay = [(out / "checkpoints" / f"rl_model_{n}_steps_replay_buffer.pkl").is_file() for n in marks]
        assert all(replay) if algo in T.OFF_POLICY else not any(replay)
    if algo in ("bc", "bc_ppo"):
        assert (out / "demos.npz").is_file() and result["bc"]["demo_success_rate"] == 1.0

    # Training changed the weights: they are not those of a fresh model with the run's seed.
    env = T.make_vec_env(cfg, 1, 0, None)
    assert not same_params(params(model), params(T._new_model(cfg, cfg.hyperparams, env)))

    # Save and load give identical deterministic predictions.
    obs = probe_observations(cfg)
    assert model.observation_space.contains(obs[0])
    first, _ = model.predict(obs, deterministic=True)
    model.save(tmp_path / "again.zip")
    again = cls.load(tmp_path / "again.zip", device="cpu")
    assert np.array_equal(again.predict(obs, deterministic=True)[0], first)
    assert same_params(params(again), params(model))
    if name == "ppo-central-transport":  # the run's one evaluation (at its end) chose best_model
        with np.load(out / "eval" / "evaluations.npz") as f:
            assert f["timesteps"].tolist() == [128] and f["results"].shape == (1, 1)
    else:  # no evaluation ran: best_model.zip is the final model
        best = cls.load(out / "best_model.zip", device="cpu")
        assert same_params(params(best), params(model))


@pytest.mark.slow
@pytest.mark.parametrize("name", ["ppo-central-transport", "ppo-shared-track", "bc_ppo-central-track"])
def test_learned_policy_feeds_the_model_its_training_layout(runs, name):
    """The evaluation adapter, on the base env's (3, 71) rows, returns what the model answers on
    the wrapper's observation of the same state (for track: with the planner's reference)."""
    cfg, out, _ = runs.get(name)
    env = transport_v1.parallel_env(**cfg.env_kwargs())
    policy = LearnedPolicy(out / "final_model.zip", env, algo=cfg.algo)
    wrapped = (CentralTransportEnv(task=cfg.task, **cfg.env_kwargs()) if cfg.wrapper == "central"
               else SharedVecEnv(1, task=cfg.task, **cfg.env_kwargs()))
    obs, _ = env.reset(seed=2)
    if cfg.wrapper == "central":
        target, _ = wrapped.reset(seed=2)
    else:
        wrapped.seed(2)
        target = wrapped.reset()
    rng = np.random.default_rng(4)
    for step in range(5):
        actions, _ = policy.predict(np.stack([obs[a] for a in AGENTS]), episode_start=step == 0)
        expected, _ = policy.model.predict(target, deterministic=True)
        assert actions.shape == (3, 2) and np.array_equal(actions, np.clip(expected, -1, 1).reshape(3, 2))
        noise = rng.uniform(-1, 1, (3, 2)).astype(np.float32)  # explore other states than the model's own
        obs, *_ = env.step({a: noise[i] for i, a in enumerate(AGENTS)})
        target = wrapped.step(noise.reshape(-1) if cfg.wrapper == "central" else noise)[0]
    if cfg.task == "track":  # the adapter's planner went through the same phases as the wrapper's
        generator = wrapped.parallel.generator if cfg.wrapper == "central" else wrapped.games[0].generator
        assert policy.phase == generator.phase and policy.replans == generator.replans


# ------------------------------------------------------------------ resume after a kill
def write_yaml(path: pathlib.Path, entry: dict) -> pathlib.Path:
    path.write_text(yaml.safe_dump({"transport": entry}))
    return path


@pytest.mark.slow
def test_resume_after_sigkill_continues_from_the_newest_checkpoint(tmp_path, capsys):
    hyper = write_yaml(tmp_path / "tiny.yml", {"n_envs": 1, "checkpoint_freq": 64, "model": {
        "n_steps": 64, "batch_size": 64, "n_epochs": 1, "policy_kwargs": {"net_arch": [32, 32]}}})
    out = tmp_path / "run"
    total = 1500  # ~2 s of training after the first checkpoint (at 64): the kill comes long before the end
    log = open(tmp_path / "stderr.txt", "w")
    proc = subprocess.Popen([sys.executable, "-m", "baselines.train", "--algo", "ppo", "--scenario", "paper_convex",
                             "--timesteps", str(total), "--seed", "1", "--out", str(out), "--hyperparams", str(hyper),
                             "--no-progress"], cwd=ROOT, stdout=subprocess.DEVNULL, stderr=log)
    deadline = time.monotonic() + 90
    try:
        while T.latest_checkpoint(out) is None:
            assert proc.poll() is None, (tmp_path / "stderr.txt").read_text()
            assert time.monotonic() < deadline, "no checkpoint within 90 s"
            time.sleep(0.02)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.kill()
        proc.wait(timeout=30)
        log.close()
    assert proc.returncode == -signal.SIGKILL  # killed mid-run, not finished
    assert not (out / "final_model.zip").exists() and not (out / "training.json").exists()
    start, checkpoint = T.latest_checkpoint(out)
    assert 64 <= start < total
    state = json.loads(checkpoint.with_suffix(".json").read_text())
    prior_wall = state["wall_time_s"]
    # the checkpoint holds the killed session up to it: session 0, from 0, learning for a time
    [killed] = state["sessions"]
    assert (killed["session"], killed["start_timesteps"], killed["end_timesteps"]) == (0, 0, start)
    assert 0 < killed["learn_s"] < prior_wall and killed["fps"] == pytest.approx(start / killed["learn_s"])

    assert T.main(["--resume", str(out), "--no-progress"]) == 0
    assert f"{T.sb3_class('ppo').load(out / 'final_model.zip').num_timesteps} timesteps" in capsys.readouterr().out
    model = T.sb3_class("ppo").load(out / "final_model.zip", device="cpu")
    assert total <= model.num_timesteps < total + 64
    result = json.loads((out / "training.json").read_text())
    assert result["resumed"] is True and result["timesteps"] == model.num_timesteps
    assert result["wall_time_s"] > prior_wall
    # The killed session is recorded up to the checkpoint the resume went on from (its work
    # after it was done again); then the resumed one (session 1: logs/session_0 is the killed
    # one's), from that checkpoint to the end. The fps is over both.
    [first, session] = result["sessions"]
    assert first == killed
    assert session["session"] == 1 and session["start_timesteps"] == start > 0
    assert session["end_timesteps"] == model.num_timesteps and session["learn_s"] > 0
    learn_s = killed["learn_s"] + session["learn_s"]
    assert result["fps"] == pytest.approx(model.num_timesteps / learn_s)
    assert (out / "logs" / "session_1").is_dir() and (out / "monitor" / "train_s1_0.monitor.csv").is_file()
    assert T.read_config(out).timesteps == total and T.read_config(out).seed == 1

    # A finished run is left as it is.
    before = {p: (p.stat().st_mtime_ns, p.read_bytes()) for p in out.rglob("*") if p.is_file()}
    assert T.main(["--resume", str(out), "--no-progress"]) == 0
    after = {p: (p.stat().st_mtime_ns, p.read_bytes()) for p in out.rglob("*") if p.is_file()}
    assert after == before and not (out / "logs" / "session_2").exists()

    # --resume takes nothing else: the folder's config.yml says it all.
    capsys.readouterr()
    assert T.main(["--resume", str(out), "--timesteps", "5000"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--resume takes no other options (got --timesteps)" in err


@pytest.mark.slow
def test_off_policy_resume_reloads_the_replay_buffer(runs, tmp_path, monkeypatch):
    """A SAC run cut after its first checkpoint (the later files removed, as a kill would have
    left it) resumes with that checkpoint's model and replay buffer."""
    _, done, _ = runs.get("sac-central-transport")
    out = tmp_path / "run"
    shutil.copytree(done, out)
    for name in ("final_model.zip", "best_model.zip", "training.json"):
        (out / name).unlink()
    for path in (out / "checkpoints").iterdir():
        if not path.name.startswith("rl_model_64_steps"):
            path.unlink()
    loaded = []
    cls = T.sb3_class("sac")
    original = cls.load_replay_buffer

    def spy(self, path, *args, **kwargs):
        original(self, path, *args, **kwargs)
        loaded.append((pathlib.Path(path).name, self.replay_buffer.size()))

    monkeypatch.setattr(cls, "load_replay_buffer", spy)
    result = T.train(T.read_config(out), out, progress_bar=False, resume=True)
    # SB3 (2.9) runs callbacks before it stores the step's transition: 63 of the 64 are kept.
    [(name, size)] = loaded
    assert name == "rl_model_64_steps_replay_buffer.pkl" and 63 <= size <= 64
    # the first session up to the checkpoint at 64 (as its json recorded it), then the resumed one
    assert result["resumed"] is True
    assert [(s["session"], s["start_timesteps"], s["end_timesteps"]) for s in result["sessions"]] == [(0, 0, 64), (1, 64, 120)]
    assert result["sessions"][0] == json.loads((out / "checkpoints" / "rl_model_64_steps.json").read_text())["sessions"][0]
    assert cls.load(out / "final_model.zip", device="cpu").num_timesteps == 120


@pytest.mark.slow
def test_only_the_newest_checkpoint_keeps_its_replay_buffer(tmp_path, monkeypatch):
    """Checkpoints at 32, 64 and 96 timesteps: every model is kept, the replay buffer of the
    newest only (each older one is deleted once a newer checkpoint is complete), and that buffer
    loads into the newest model with the transitions it held."""
    hp = tiny("sac", "transport", "central")
    hp["checkpoint_freq"] = 32
    out = tmp_path / "run"
    seen = []  # the buffers in the folder right after each checkpoint's model is saved
    original = T.atomic_save

    def spy(save, path):
        original(save, path)
        if pathlib.Path(path).name.endswith("_steps.zip"):
            seen.append(sorted(p.name for p in pathlib.Path(path).parent.glob("*_replay_buffer.pkl")))

    monkeypatch.setattr(T, "atomic_save", spy)
    T.train(T.TrainConfig("sac", "transport", "paper_convex", 100, 0, "central", "torque", hp), out, progress_bar=False)
    names = sorted(p.name for p in (out / "checkpoints").iterdir())
    assert [p for p in names if p.endswith("_steps.zip")] == [f"rl_model_{n}_steps.zip" for n in (32, 64, 96)]
    assert [p for p in names if p.endswith(".pkl")] == ["rl_model_96_steps_replay_buffer.pkl"]
    # the new buffer is written before its model, the old one deleted after it
    assert seen == [["rl_model_32_steps_replay_buffer.pkl"],
                    ["rl_model_32_steps_replay_buffer.pkl", "rl_model_64_steps_replay_buffer.pkl"],
                    ["rl_model_64_steps_replay_buffer.pkl", "rl_model_96_steps_replay_buffer.pkl"]]
    monkeypatch.undo()
    model = T.sb3_class("sac").load(out / "checkpoints" / "rl_model_96_steps.zip", device="cpu")
    model.load_replay_buffer(out / "checkpoints" / "rl_model_96_steps_replay_buffer.pkl")
    assert 95 <= model.replay_buffer.size() <= 96  # SB3 stores a step's transition after the callbacks


# ------------------------------------------------------------------ command-line errors
def unknown_key_file(tmp_path):
    return write_yaml(tmp_path / "typo.yml", {"n_envs": 1, "learning_rat": 0.1})


@pytest.mark.parametrize("args,message", [
    (["--algo", "dqn", "--timesteps", "10"], "--algo must be one of ppo, sac, td3, bc, bc_ppo, got 'dqn'"),
    (["--algo", "ppo"], "--timesteps is required"),
    (["--timesteps", "10"], "--algo is required"),
    (["--algo", "ppo", "--timesteps", "0"], "--timesteps must be an integer >= 1, got 0"),
    (["--algo", "ppo", "--timesteps", "ten"], "argument --timesteps: invalid int value: 'ten'"),
    (["--algo", "ppo", "--timesteps", "10", "--task", "carry"], "--task must be one of transport, track"),
    (["--algo", "ppo", "--timesteps", "10", "--wrapper", "joint"], "--wrapper must be one of central, shared"),
    (["--algo", "ppo", "--timesteps", "10", "--seed", "1000"], "--seed must be an integer in [0, 1000)"),
    (["--algo", "ppo", "--timesteps", "10", "--action-mode", "force"], "--action-mode must be torque or velocity"),
    (["--algo", "ppo", "--timesteps", "10", "--scenario", "nowhere.yaml"], "--scenario 'nowhere.yaml' is neither"),
    (["--algo", "ppo", "--timesteps", "10", "--hyperparams", "missing.yml"], "hyperparameter file 'missing.yml'"),
    (["--algo", "ppo", "--timesteps", "10", "--demos", "missing.npz"], "--demos 'missing.npz' is not a file"),
    (["--algo", "ppo", "--timesteps", "10", "--hyperparams", unknown_key_file], "unknown key 'learning_rat' in 'transport'"),
    (["--algo", "ppo", "--timesteps", "10", "--task", "track", "--hyperparams", unknown_key_file],
     "has no entry for task 'track'"),
    (["--algo", "ppo", "--timesteps", "10", "--bogus"], "unrecognized arguments: --bogus"),
])
def test_bad_arguments_print_one_line_and_exit_2(tmp_path, capsys, args, message):
    args = [str(a(tmp_path)) if callable(a) else a for a in args]
    out = tmp_path / "out"
    code = T.main([*args, "--out", str(out), "--no-progress"])
    captured = capsys.readouterr()
    assert code == 2 and captured.out == ""
    assert captured.err.startswith("error: ") and captured.err.count("\n") == 1
    assert message in captured.err
    assert not out.exists()  # rejected before anything was written


def test_out_holding_a_run_and_resume_of_a_non_run_are_errors(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "config.yml").write_text("algo: ppo\n")
    assert T.main(["--algo", "ppo", "--timesteps", "10", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "already holds a run: use --resume" in err
    assert sorted(p.name for p in out.iterdir()) == ["config.yml"]
    assert T.main(["--resume", str(tmp_path), "--no-progress"]) == 2
    assert "has no config.yml: not a training folder" in capsys.readouterr().err
    (tmp_path / "file").write_text("")
    assert T.main(["--algo", "ppo", "--timesteps", "10", "--out", str(tmp_path / "file")]) == 2
    assert "is a file" in capsys.readouterr().err


def test_hyperparameter_files_are_checked():
    for algo in T.ALGOS:  # every built-in file resolves for every task and its wrappers
        for task in ("transport", "track"):
            for wrapper in T.WRAPPERS:
                hp = T.load_hyperparams(algo, task, wrapper)
                assert set(hp) <= T.ENTRY_KEYS - {"shared"} and hp["n_envs"] >= 1 and "model" in hp
    shared = T.load_hyperparams("ppo", "transport", "shared")
    central = T.load_hyperparams("ppo", "transport", "central")
    assert shared["n_envs"] == 2 and shared["model"]["batch_size"] == 512  # the `shared` overrides ...
    assert shared["model"]["learning_rate"] == central["model"]["learning_rate"]  # ... merged into `model`


def test_the_shared_overrides_merge_at_any_depth(tmp_path):
    """``shared`` merges onto the entry as an entry merges onto its ``base``: a nested mapping
    (``model.policy_kwargs``) keeps the keys it does not name."""
    entry = {"n_envs": 8, "model": {"n_steps": 256, "policy_kwargs": {"net_arch": [64], "log_std_init": -1.5}},
             "shared": {"n_envs": 2, "model": {"policy_kwargs": {"net_arch": [32, 32]}}}}
    path = write_yaml(tmp_path / "h.yml", entry)
    shared = T.load_hyperparams("ppo", "transport", "shared", path)
    central = T.load_hyperparams("ppo", "transport", "central", path)
    assert shared["model"] == {"n_steps": 256, "policy_kwargs": {"net_arch": [32, 32], "log_std_init": -1.5}}
    assert central["model"] == {"n_steps": 256, "policy_kwargs": {"net_arch": [64], "log_std_init": -1.5}}
    assert (shared["n_envs"], central["n_envs"]) == (2, 8) and "shared" not in shared and "shared" not in central


def test_bad_hyperparameter_values_are_config_errors(tmp_path):
    cases = [({"n_envs": 0}, "transport.n_envs must be an integer >= 1, got 0"),
             ({"checkpoint_freq": True}, "checkpoint_freq must be an integer >= 1, got True"),
             ({"shared": {"n_stepz": 3}}, "unknown key 'n_stepz' in transport.shared")]
    for entry, message in cases:
        with pytest.raises(T.ConfigError, match=message.replace("(", r"\(")):
            T.load_hyperparams("ppo", "transport", "shared", write_yaml(tmp_path / "h.yml", entry))
    with pytest.raises(T.ConfigError, match=r"transport.bc: BCParams.epochs"):
        T.load_hyperparams("bc", "transport", "central", write_yaml(tmp_path / "h.yml", {"bc": {"epochs": 0}}))
    with pytest.raises(T.ConfigError, match=r"unknown key 'n_stepz' in transport.model \(not an argument of PPO\)"):
        T.load_hyperparams("ppo", "transport", "central", write_yaml(tmp_path / "h.yml", {"model": {"n_stepz": 3}}))
    with pytest.raises(T.ConfigError, match=r"unknown key 'n_epochs' in transport.model \(not an argument of SAC\)"):
        T.load_hyperparams("sac", "transport", "central", write_yaml(tmp_path / "h.yml", {"model": {"n_epochs": 3}}))
    (tmp_path / "broken.yml").write_text("transport: [unclosed\n")
    with pytest.raises(T.ConfigError, match="is not valid YAML"):
        T.load_hyperparams("ppo", "transport", "central", tmp_path / "broken.yml")


def test_a_hyperparameter_entry_extends_its_base(tmp_path):
    """``base``: the named file's entry for the same task, with this entry merged on top (mappings
    key by key at any depth, other values replaced), through a chain of bases, relative to the
    file that names each; every key of every file is checked, and a cycle is an error."""
    (tmp_path / "sub").mkdir()
    root = {"track": {"n_envs": 8, "observe": "reference", "tracking": {"bonus": 1.0, "scale": 0.05},
                      "model": {"learning_rate": 1.0e-4, "n_steps": 256, "policy_kwargs": {"net_arch": [64], "log_std_init": -1.5}},
                      "shared": {"n_envs": 4, "model": {"batch_size": 768}}}}
    (tmp_path / "root.yml").write_text(yaml.safe_dump(root))
    (tmp_path / "sub" / "mid.yml").write_text(yaml.safe_dump({"track": {
        "base": "../root.yml", "observe": "reference_own_velocity", "model": {"policy_kwargs": {"net_arch": [32, 32]}}}}))
    (tmp_path / "leaf.yml").write_text(yaml.safe_dump({"track": {"base": "sub/mid.yml", "tracking": {"scale": 0.1},
                                                                 "shared": {"model": {"n_steps": 128}}}}))
    leaf = T.load_hyperparams("ppo", "track", "shared", tmp_path / "leaf.yml")
    plain = T.load_hyperparams("ppo", "track", "shared", tmp_path / "root.yml")
    assert "base" not in leaf and leaf["observe"] == "reference_own_velocity" and plain["observe"] == "reference"
    assert leaf["tracking"] == {"bonus": 1.0, "scale": 0.1}
    assert leaf["model"] == {"learning_rate": 1.0e-4, "n_steps": 128, "batch_size": 768,
                             "policy_kwargs": {"net_arch": [32, 32], "log_std_init": -1.5}}
    assert leaf["n_envs"] == 4 and T.load_hyperparams("ppo", "track", "central", tmp_path / "leaf.yml")["n_envs"] == 8
    assert {k: v for k, v in leaf.items() if k not in ("observe", "tracking", "model")} == \
        {k: v for k, v in plain.items() if k not in ("observe", "tracking", "model")}
    cases = [({"track": {"base": "nowhere.yml"}}, "track.base 'nowhere.yml' is not a file"),
             ({"track": {"base": 3}}, "track.base must be the path of a hyperparameter file, got 3"),
             ({"track": {"base": "h.yml"}}, "track.base 'h.yml' makes a cycle"),
             ({"track": {"base": "root.yml", "n_stepz": 1}}, "unknown key 'n_stepz' in 'track'"),
             ({"track": {"base": "root.yml", "observe": "ref"}}, "track.observe must be one of"),
             ({"transport": {"base": "root.yml"}}, "has no entry for task 'transport'"),
             ({"track": {"shared": {"base": "root.yml"}}}, r"unknown key 'base' in track.shared \(base and shared")]
    for table, message in cases:
        (tmp_path / "h.yml").write_text(yaml.safe_dump(table))
        task = next(iter(table))
        with pytest.raises(T.ConfigError, match=message):
            T.load_hyperparams("ppo", task, "shared", tmp_path / "h.yml")
    (tmp_path / "a.yml").write_text(yaml.safe_dump({"track": {"base": "b.yml"}}))
    (tmp_path / "b.yml").write_text(yaml.safe_dump({"track": {"base": "a.yml"}}))
    with pytest.raises(T.ConfigError, match=r"a.yml -> .*b.yml -> .*a.yml"):
        T.load_hyperparams("ppo", "track", "shared", tmp_path / "a.yml")


# ------------------------------------------------------------------ experiments.evaluate
def run_evaluate(tmp_path, *args, name="r.json"):
    path = tmp_path / name
    code = evaluate.main([*args, "--scenario", "paper_convex", "--episodes", "1", "--out", str(path), "--quiet"])
    return code, (json.loads(path.read_text()) if path.exists() else None)


@pytest.mark.slow
def test_learned_model_results_have_the_expert_schema(runs, tmp_path):
    cfg, out, _ = runs.get("ppo-central-transport")
    model = out / "final_model.zip"
    code, learned = run_evaluate(tmp_path, "--policy", "ppo", "--model", str(model), name="ppo.json")
    assert code == 0
    code, expert = run_evaluate(tmp_path, "--policy", "expert", name="expert.json")
    assert code == 0
    assert set(learned) == set(expert) and set(learned["per_episode"][0]) == set(expert["per_episode"][0])
    assert (learned["policy"], learned["model"], learned["task"]) == ("ppo", str(model), "transport")
    assert (expert["model"], expert["task"]) == (None, None)
    # A transport model follows no reference: no tracking figures (the expert has them).
    assert learned["mean_tracking_rmse_m"] is None and learned["per_episode"][0]["tracking_rmse_m"] is None
    assert expert["mean_tracking_rmse_m"] is not None
    assert learned["mean_control_ms"] > 0 and learned["per_episode"][0]["steps"] >= 1


@pytest.mark.slow
def test_learned_policy_errors(runs, tmp_path, capsys):
    _, ppo_dir, _ = runs.get("ppo-central-transport")
    _, velocity_dir, _ = runs.get("ppo-shared-track")  # trained in velocity mode
    model = str(ppo_dir / "final_model.zip")
    lonely = tmp_path / "lonely.zip"
    lonely.write_bytes((ppo_dir / "final_model.zip").read_bytes())
    cases = [(["--policy", "sac", "--model", model], "is a ppo model, not sac"),
             (["--policy", "ppo"], "--policy ppo needs --model"),
             (["--policy", "ppo", "--model", str(velocity_dir / "final_model.zip"), "--action-mode", "torque"],
              "was trained in velocity mode; evaluate it with --action-mode velocity"),
             # no config.yml: the flags say the task and wrapper, checked against the model's spaces
             (["--policy", "ppo", "--model", str(lonely), "--wrapper", "shared"],
              "shapes (213,)/(6,) do not fit this env: --task transport --wrapper shared expects (71,)/(2,)"),
             (["--policy", "sac", "--model", str(lonely)], "is a ppo model, not sac"),
             (["--model", model, "--task", "track"], "was trained with --task transport (its config.yml), not track"),
             (["--policy", "expert", "--model", model], "--model is for learned policies")]
    for args, message in cases:
        code, res = run_evaluate(tmp_path, *args)
        err = capsys.readouterr().err
        assert code == 2 and res is None, args
        assert err.count("\n") == 1 and message in err, (args, err)


@pytest.mark.slow
def test_checkpoints_load_with_their_folders_config(runs):
    cfg, out, _ = runs.get("ppo-central-transport")
    _, checkpoint = T.latest_checkpoint(out)
    env = transport_v1.parallel_env(**cfg.env_kwargs())
    policy = LearnedPolicy(checkpoint, env)
    assert policy.config == cfg and policy.model.num_timesteps == int(checkpoint.name.split("_")[2])


# ------------------------------------------------------------------ determinism
@pytest.mark.slow
def test_same_config_and_seed_train_the_same_model(tmp_path):
    def run(seed, name):
        cfg = T.TrainConfig("ppo", "transport", "paper_convex", 128, seed, "central", "torque",
                            tiny("ppo", "transport", "central"))
        T.train(cfg, tmp_path / name, progress_bar=False)
        return T.sb3_class("ppo").load(tmp_path / name / "final_model.zip", device="cpu"), cfg

    first, cfg = run(3, "a")
    second, _ = run(3, "b")
    other, _ = run(4, "c")
    obs = probe_observations(cfg)
    prediction = first.predict(obs, deterministic=True)[0]
    assert np.array_equal(second.predict(obs, deterministic=True)[0], prediction)
    assert same_params(params(first), params(second))
    assert not np.array_equal(other.predict(obs, deterministic=True)[0], prediction)


@pytest.mark.slow
def test_the_command_line_shows_sb3s_progress_bar(tmp_path, capsys):
    """Without --no-progress the CLI runs SB3's progress bar (it needs tqdm and rich, which the
    learn extra installs) and still trains to the budget."""
    hp = write_yaml(tmp_path / "hp.yml", {"n_envs": 1, "model": {"n_steps": 64, "batch_size": 64, "n_epochs": 1}})
    out = tmp_path / "run"
    assert T.main(["--algo", "ppo", "--timesteps", "64", "--out", str(out), "--hyperparams", str(hp)]) == 0
    printed = capsys.readouterr()
    assert "64/64" in printed.out + printed.err  # the bar's final count
    assert json.loads((out / "training.json").read_text())["timesteps"] == 64


def _actor_critic(policy):
    actor = [p.detach().clone() for p in (*policy.mlp_extractor.policy_net.parameters(),
                                          *policy.action_net.parameters(), policy.log_std)]
    critic = [p.detach().clone() for p in (*policy.mlp_extractor.value_net.parameters(),
                                           *policy.value_net.parameters())]
    return actor, critic


def test_frozen_actor_trains_the_critic_alone_and_then_releases_the_actor():
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv

    env = DummyVecEnv([lambda: CentralTransportEnv(scenario="push", max_cycles=64)])
    model = PPO("MlpPolicy", env, n_steps=64, batch_size=32, n_epochs=2, seed=0, device="cpu",
                policy_kwargs={"net_arch": [32, 32]})
    actor0, critic0 = _actor_critic(model.policy)
    with T.frozen_actor(model.policy):
        model.learn(64)
    actor1, critic1 = _actor_critic(model.policy)
    assert all(torch.equal(a, b) for a, b in zip(actor0, actor1))
    assert not all(torch.equal(a, b) for a, b in zip(critic0, critic1))
    assert all(p.requires_grad for p in model.policy.parameters())
    model.learn(64, reset_num_timesteps=False)
    actor2, _ = _actor_critic(model.policy)
    assert not all(torch.equal(a, b) for a, b in zip(actor1, actor2))


def test_critic_warmup_is_checked_and_counts_in_the_budget(tmp_path):
    path = tmp_path / "ppo.yml"
    path.write_text(yaml.safe_dump({"transport": {"critic_warmup": 100}}))
    with pytest.raises(T.ConfigError, match="critic_warmup is for bc_ppo only, not ppo"):
        T.load_hyperparams("ppo", "transport", "central", path)
    path.write_text(yaml.safe_dump({"transport": {"critic_warmup": -1}}))
    with pytest.raises(T.ConfigError, match="critic_warmup must be an integer >= 0"):
        T.load_hyperparams("bc_ppo", "transport", "central", path)
    hp = tiny("bc_ppo", "transport", "central")
    hp.update(critic_warmup=64, eval_freq=None, checkpoint_freq=None)
    cfg = T.TrainConfig("bc_ppo", "transport", "push", 128, 0, hyperparams=hp)
    result = T.train(cfg, tmp_path / "run", progress_bar=False)
    assert result["timesteps"] == 128 and not result["resumed"]
    progress = (tmp_path / "run" / "logs" / "session_0" / "progress.csv").read_text().splitlines()
    assert len(progress) >= 3  # the warm-up's and the fine-tuning's updates, in one log


def test_training_under_domain_randomization(tmp_path):
    """``randomization`` reaches the demonstration and training envs and config.yml; a run
    without it writes config.yml as before (no such key)."""
    with pytest.raises(T.ConfigError, match="--randomization must be one of default, got 'wild'"):
        T.TrainConfig("bc", "transport", "paper_convex", 1, 0, randomization="wild")
    plain = T.TrainConfig("ppo", "transport", "paper_convex", 64, 0)
    assert "randomization" not in plain.to_dict() and "randomization" not in plain.env_kwargs()
    demos = {}
    for name, randomization in (("plain", None), ("randomized", "default")):
        hp = tiny("bc", "transport", "central")
        cfg = T.TrainConfig("bc", "transport", "paper_convex", 1, 0, "central", "velocity", hp,
                            randomization=randomization)
        T.train(cfg, tmp_path / name, progress_bar=False)
        saved = yaml.safe_load((tmp_path / name / "config.yml").read_text())
        assert saved.get("randomization") == randomization and T.read_config(tmp_path / name) == cfg
        with np.load(tmp_path / name / "demos.npz") as f:
            demos[name] = f["observations"]
    # the same seeds: the demonstrations start alike (observation noise aside) and then differ
    assert demos["plain"].shape[1:] == demos["randomized"].shape[1:]
    n = min(len(demos["plain"]), len(demos["randomized"]))
    assert not np.allclose(demos["plain"][:n], demos["randomized"][:n])
    # the training games, single and batched, and the training-time evaluation env
    randomized = T.TrainConfig("ppo", "transport", "paper_convex", 64, 0, randomization="default")
    single, batched = T.make_vec_env(randomized, 1, 0, None), T.make_vec_env(randomized, 2, 0, None)
    evaluation = T.make_vec_env(randomized, 1, 0, None, evaluation=True)
    for env in (single.envs[0].unwrapped.parallel, batched.venv.parallel.world_env(1), evaluation.envs[0].unwrapped.parallel):
        assert env.unwrapped.randomization is not None
    assert T.make_vec_env(plain, 1, 0, None).envs[0].unwrapped.parallel.unwrapped.randomization is None
    assert T.main(["--algo", "ppo", "--timesteps", "8", "--out", str(tmp_path / "cli"), "--randomization", "wild"]) == 2
