"""Observation/reward normalization of the trainings (``normalize`` in the hyperparameters:
SB3's VecNormalize) and the training-time evaluation (``eval_episodes``, ``EVAL_SEED``).

A normalized run saves its statistics as ``X_vecnormalize.pkl`` beside every model ``X.zip``
(final, best, checkpoints), resumes with them, and ``LearnedPolicy`` feeds the model the
observation normalized by them. The expected normalization here is computed from the pickled
``obs_rms`` with the formula written out, not with SB3's ``normalize_obs``.
"""

from __future__ import annotations

import json
import pickle
import shutil

import numpy as np
import pytest
import yaml

from baselines import train as T
from baselines.centralized import CentralTransportEnv
from baselines.policies import LearnedPolicy
from baselines.shared import SharedVecEnv
from envs import transport_v1
from tests.test_baselines_train import AGENTS, built_once, tiny, write_yaml

STEPS = 256  # checkpoints at 64, 128, 192, 256; evaluations (one episode each) at 128 and 256


def normalized_hp(wrapper: str, eval_freq: int | None) -> dict:
    hp = tiny("ppo", "transport", wrapper, eval_freq)
    hp["normalize"] = True
    return hp


def build(wrapper: str, eval_freq: int | None):
    cfg = T.TrainConfig("ppo", "transport", "paper_convex", STEPS if wrapper == "central" else 192, 0, wrapper,
                        "torque", normalized_hp(wrapper, eval_freq))
    return cfg, lambda folder: T.train(cfg, folder / "run", progress_bar=False)


@pytest.fixture(scope="module")
def central(tmp_path_factory):
    cfg, make = build("central", 128)
    return cfg, built_once(tmp_path_factory, "normalize-central", make) / "run"


@pytest.fixture(scope="module")
def shared(tmp_path_factory):
    cfg, make = build("shared", None)
    return cfg, built_once(tmp_path_factory, "normalize-shared", make) / "run"


def stats(path):
    with open(path, "rb") as fh:
        return pickle.load(fh)


def normalize(obs: np.ndarray, saved) -> np.ndarray:
    """(x - mean) / sqrt(var + epsilon), clipped to +-clip_obs (SB3 VecNormalize's formula)."""
    rms = saved.obs_rms
    return np.clip((obs - rms.mean) / np.sqrt(rms.var + saved.epsilon), -saved.clip_obs, saved.clip_obs).astype(np.float32)


# ------------------------------------------------------------------ hyperparameters
def test_normalize_values_resolve_or_are_config_errors(tmp_path):
    track = T.load_hyperparams("ppo", "track", "central", write_yaml_task(tmp_path, "track", {
        "model": {"gamma": 0.95}, "normalize": True}))
    # true: SB3's VecNormalize defaults, gamma the model's
    assert track["normalize"] == {"norm_obs": True, "norm_reward": True, "clip_obs": 10.0, "clip_reward": 10.0,
                                  "gamma": 0.95}
    given = T.load_hyperparams("sac", "transport", "central", write_yaml(tmp_path / "h.yml", {
        "normalize": {"norm_reward": False, "clip_obs": 5}}))
    assert given["normalize"] == {"norm_obs": True, "norm_reward": False, "clip_obs": 5.0, "clip_reward": 10.0,
                                  "gamma": 0.99}  # SAC's default gamma
    off = T.load_hyperparams("ppo", "transport", "central", write_yaml(tmp_path / "h.yml", {"normalize": False}))
    assert off["normalize"] is False
    assert "normalize" not in T.load_hyperparams("ppo", "transport", "central")  # the built-in files: off
    for value, message in (({"bogus": 1}, "transport.normalize: unknown key 'bogus'"),
                           ({"norm_obs": 1}, "norm_obs must be true or false, got 1"),
                           ({"clip_obs": -1.0}, "clip_obs must be a number > 0, got -1.0"),
                           ("yes", "normalize must be false, true or a mapping")):
        with pytest.raises(T.ConfigError, match=message):
            T.load_hyperparams("ppo", "transport", "central", write_yaml(tmp_path / "h.yml", {"normalize": value}))
    with pytest.raises(T.ConfigError, match="normalize is not supported for bc_ppo"):
        T.load_hyperparams("bc_ppo", "transport", "central", write_yaml(tmp_path / "h.yml", {"normalize": True}))
    # A TrainConfig built from a dict checks and resolves it too (config.yml holds every setting).
    with pytest.raises(T.ConfigError, match="hyperparameters of ppo/transport: normalize: unknown key 'bogus'"):
        T.TrainConfig("ppo", "transport", "paper_convex", 64, 0, hyperparams={"normalize": {"bogus": 1}})
    cfg = T.TrainConfig("td3", "transport", "paper_convex", 64, 0, hyperparams={"normalize": {}, "model": {"gamma": 0.9}})
    assert cfg.hyperparams["normalize"]["gamma"] == 0.9 and cfg.hyperparams["normalize"]["norm_reward"] is True


def write_yaml_task(tmp_path, task: str, entry: dict):
    path = tmp_path / f"{task}.yml"
    path.write_text(yaml.safe_dump({task: entry}))
    return path


def test_built_in_files_evaluate_ten_episodes():
    """Every RL entry of the built-in files (bc runs no RL, so no evaluation) evaluates 10
    episodes, the default too."""
    assert T.EVAL_EPISODES == 10
    for algo in T.ALGOS:
        for task in ("transport", "track"):
            for wrapper in T.WRAPPERS:
                assert T.load_hyperparams(algo, task, wrapper)["eval_episodes"] == 10, (algo, task, wrapper)


# ------------------------------------------------------------------ the files of a run
@pytest.mark.slow
def test_normalized_run_saves_its_statistics_beside_every_model(central):
    cfg, out = central
    assert yaml.safe_load((out / "config.yml").read_text())["hyperparams"]["normalize"] == {
        "norm_obs": True, "norm_reward": True, "clip_obs": 10.0, "clip_reward": 10.0, "gamma": 0.99}
    # One env: the reset observation, then one per step, enter the running statistics (SB3's
    # RunningMeanStd starts at a count of 1e-4).
    final = stats(out / "final_model_vecnormalize.pkl")
    assert final.obs_rms.count == pytest.approx(STEPS + 1, abs=1e-3) and final.ret_rms.count == pytest.approx(STEPS, abs=1e-3)
    assert final.obs_rms.mean.shape == (213,) and final.training and final.norm_reward
    for n in (64, 128, 192, 256):
        assert stats(out / "checkpoints" / f"rl_model_{n}_steps_vecnormalize.pkl").obs_rms.count == pytest.approx(n + 1, abs=1e-3)
    # best_model's statistics are those of the evaluation that found it
    with np.load(out / "eval" / "evaluations.npz") as f:
        timesteps, results = f["timesteps"], f["results"].mean(axis=1)
    assert list(timesteps) == [128, 256]
    best_at = int(timesteps[np.argmax(results)])
    assert stats(out / "best_model_vecnormalize.pkl").obs_rms.count == pytest.approx(best_at + 1, abs=1e-3)
    assert not list(out.rglob("*.tmp"))


@pytest.mark.slow
def test_a_run_without_normalize_writes_no_statistics(tmp_path):
    cfg = T.TrainConfig("ppo", "transport", "paper_convex", 64, 0, "central", "torque", tiny("ppo", "transport", "central"))
    T.train(cfg, tmp_path / "run", progress_bar=False)
    assert (tmp_path / "run" / "final_model.zip").is_file() and not list((tmp_path / "run").rglob("*vecnormalize*"))
    assert "normalize" not in yaml.safe_load((tmp_path / "run" / "config.yml").read_text())["hyperparams"]
    assert T.sb3_class("ppo").load(tmp_path / "run" / "final_model.zip").get_vec_normalize_env() is None


# ------------------------------------------------------------------ evaluation adapter
def central_states(cfg, n: int = 5):
    """(base env rows (3, D), the wrapper's observation (3 D,)) of a random-action rollout."""
    env = transport_v1.parallel_env(**cfg.env_kwargs())
    wrapped = CentralTransportEnv(task=cfg.task, **cfg.env_kwargs())
    obs, _ = env.reset(seed=3)
    target, _ = wrapped.reset(seed=3)
    rng = np.random.default_rng(1)
    for _ in range(n):
        yield env, np.stack([obs[a] for a in AGENTS]), target
        noise = rng.uniform(-1, 1, (3, 2)).astype(np.float32)
        obs, *_ = env.step({a: noise[i] for i, a in enumerate(AGENTS)})
        target = wrapped.step(noise.reshape(-1))[0]


@pytest.mark.slow
@pytest.mark.parametrize("model", ["final_model.zip", "best_model.zip", "checkpoints/rl_model_64_steps.zip"])
def test_learned_policy_acts_on_the_normalized_observation_central(central, model):
    cfg, out = central
    path = out / model
    saved = stats(T.vecnormalize_path(path))
    env = transport_v1.parallel_env(**cfg.env_kwargs())
    policy = LearnedPolicy(path, env)
    assert policy.normalization is not None
    differs = 0
    for _, rows, target in central_states(cfg):
        actions, _ = policy.predict(rows)
        expected, _ = policy.model.predict(normalize(target, saved), deterministic=True)
        raw, _ = policy.model.predict(target, deterministic=True)
        assert np.array_equal(actions, np.clip(expected, -1, 1).reshape(3, 2))
        differs += not np.array_equal(actions, np.clip(raw, -1, 1).reshape(3, 2))
    assert differs >= 4  # the normalization changes what the model answers


@pytest.mark.slow
def test_learned_policy_acts_on_the_normalized_observation_shared(shared):
    cfg, out = shared
    saved = stats(out / "final_model_vecnormalize.pkl")
    assert saved.obs_rms.mean.shape == (71,)  # per-robot rows share the statistics
    env = transport_v1.parallel_env(**cfg.env_kwargs())
    policy = LearnedPolicy(out / "final_model.zip", env)
    wrapped = SharedVecEnv(1, task=cfg.task, **cfg.env_kwargs())
    obs, _ = env.reset(seed=3)
    wrapped.seed(3)
    target = wrapped.reset()
    rng = np.random.default_rng(1)
    differs = 0
    for _ in range(5):
        actions, _ = policy.predict(np.stack([obs[a] for a in AGENTS]))
        expected, _ = policy.model.predict(normalize(target, saved), deterministic=True)
        raw, _ = policy.model.predict(target, deterministic=True)
        assert np.array_equal(actions, np.clip(expected, -1, 1))
        differs += not np.array_equal(actions, np.clip(raw, -1, 1))
        noise = rng.uniform(-1, 1, (3, 2)).astype(np.float32)
        obs, *_ = env.step({a: noise[i] for i, a in enumerate(AGENTS)})
        target = wrapped.step(noise)[0]
    assert differs >= 4


@pytest.mark.slow
def test_missing_statistics_is_an_error_naming_the_file(central, tmp_path):
    cfg, done = central
    out = tmp_path / "run"
    shutil.copytree(done, out)
    (out / "final_model_vecnormalize.pkl").unlink()
    env = transport_v1.parallel_env(**cfg.env_kwargs())
    with pytest.raises(T.ConfigError, match="trained with normalize on .* statistics '.*final_model_vecnormalize.pkl' "
                                            "are missing"):
        LearnedPolicy(out / "final_model.zip", env)
    # a config.yml with normalize off ignores a statistics file beside the zip
    config = yaml.safe_load((out / "config.yml").read_text())
    config["hyperparams"]["normalize"] = False
    (out / "config.yml").write_text(yaml.safe_dump(config))
    assert LearnedPolicy(out / "best_model.zip", env).normalization is None


@pytest.mark.slow
def test_a_plain_zip_uses_statistics_beside_it(central, tmp_path):
    cfg, out = central
    lonely = tmp_path / "lonely.zip"
    shutil.copy(out / "final_model.zip", lonely)
    env = transport_v1.parallel_env(**cfg.env_kwargs())
    assert LearnedPolicy(lonely, env).normalization is None  # no statistics: raw observations
    shutil.copy(out / "final_model_vecnormalize.pkl", tmp_path / "lonely_vecnormalize.pkl")
    policy = LearnedPolicy(lonely, env)
    saved = stats(tmp_path / "lonely_vecnormalize.pkl")
    for _, rows, target in central_states(cfg, 2):
        expected, _ = policy.model.predict(normalize(target, saved), deterministic=True)
        assert np.array_equal(policy.predict(rows)[0], np.clip(expected, -1, 1).reshape(3, 2))


# ------------------------------------------------------------------ resume
@pytest.mark.slow
def test_resume_continues_the_running_statistics(central, tmp_path):
    """A run cut after its first checkpoint (the later files removed, as a kill would have left
    it) resumes with that checkpoint's statistics: the count carries on from 65 (the reset and
    64 steps) instead of restarting at 0."""
    _, done = central
    out = tmp_path / "run"
    shutil.copytree(done, out)
    for name in ("final_model.zip", "final_model_vecnormalize.pkl", "best_model.zip", "best_model_vecnormalize.pkl",
                 "training.json"):
        (out / name).unlink()
    for path in (out / "checkpoints").iterdir():
        if not path.name.startswith("rl_model_64_steps"):
            path.unlink()
    first = stats(out / "checkpoints" / "rl_model_64_steps_vecnormalize.pkl")
    assert T.main(["--resume", str(out), "--no-progress"]) == 0
    final = stats(out / "final_model_vecnormalize.pkl")
    # 65 carried, the resumed session's reset, then 192 steps (a fresh start would give 193)
    assert final.obs_rms.count == pytest.approx(first.obs_rms.count + 1 + (STEPS - 64), abs=1e-3)
    assert json.loads((out / "training.json").read_text())["resumed"] is True
    # a checkpoint without its statistics cannot be resumed
    (out / "final_model.zip").unlink()
    (out / "checkpoints" / "rl_model_256_steps_vecnormalize.pkl").unlink()
    with pytest.raises(T.ConfigError, match="cannot resume: '.*rl_model_256_steps_vecnormalize.pkl'"):
        T.train(T.read_config(out), out, progress_bar=False, resume=True)


# ------------------------------------------------------------------ training-time evaluation
class Still:
    """Zero actions (the robots stay): every episode runs to the env's step limit."""

    def __init__(self, venv):
        self.shape = venv.action_space.shape

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        return np.zeros((len(obs),) + self.shape, np.float32), None


@pytest.mark.slow
@pytest.mark.parametrize("wrapper,batched", [("central", False), ("central", True), ("shared", False)])
def test_eval_episodes_are_distinct_random_scenarios(wrapper, batched):
    """The EvalCallback's env (seeded once from EVAL_SEED before each evaluation; here with the
    normalized eval wrapper) plays a new ``random`` scenario in each of its episodes, the same
    ones at every evaluation."""
    from stable_baselines3.common.evaluation import evaluate_policy

    cfg = T.TrainConfig("ppo", "transport", "random", 64, 0, wrapper, "torque", {"normalize": True})
    venv = T._normalized(T.make_vec_env(cfg, 1, T.EVAL_SEED, None, batched=batched), cfg.hyperparams["normalize"],
                         training=False)
    rows = 3 if wrapper == "shared" else 1

    def starts():
        venv.seed(T.EVAL_SEED)
        found = []

        def record(loc, _):
            if not found:
                found.append(loc["observations"][0].copy())
            if loc["i"] == 0 and loc["dones"][0]:
                found.append(loc["new_observations"][0].copy())

        evaluate_policy(Still(venv), venv, n_eval_episodes=3 * rows, callback=record, warn=False)
        return np.stack(found[:3])

    first = starts()
    assert all(not np.array_equal(first[i], first[j]) for i in range(3) for j in range(i))
    assert np.array_equal(starts(), first)
    venv.close()
