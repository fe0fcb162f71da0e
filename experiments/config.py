"""An experiment config as data: frozen dataclasses for its parts, each checking itself, and
``load_config`` to read one from YAML (the format: ``experiments.run``'s module docstring).

Every check raises ``ConfigError`` naming the config key at fault (``policies[2].timesteps``):
a part names its own field, and the loader prefixes where the part sits in the file.
"""

from __future__ import annotations

import contextlib
import dataclasses
import os
import pathlib
import re

from baselines.tasks import TASKS
from baselines.train import ALGOS, SEED_STRIDE, WRAPPERS, load_hyperparams
from baselines.train import ConfigError as TrainConfigError
from envs.files import read_yaml
from envs.transport.env import ACTION_MODES
from envs.transport.randomization import RANDOMIZATION_PRESETS
from envs.transport.scenario_spec import ScenarioSpecError, resolve_scenario

from .evaluate import FIXED_POLICIES

TOP_KEYS = {"name", "description", "action_mode", "scenarios", "tasks", "policies", "training_seeds", "evaluation",
            "randomization"}
"""The keys a config may have (``name``, ``scenarios`` and ``policies`` are required)."""
POLICY_KEYS = {"name", "label", "wrapper", "timesteps", "hyperparams", "tasks"}
"""The keys of a policy mapping."""
_NAME = re.compile(r"^[A-Za-z0-9_-]+$")


class ConfigError(ValueError):
    """A bad experiment config. With ``key``, the message reads ``config key 'KEY': detail``."""

    def __init__(self, detail: str, key: str | None = None):
        self.detail, self.key = detail, key
        super().__init__(detail if key is None else f"config key {key!r}: {detail}")


@contextlib.contextmanager
def _under(prefix: str):
    """Re-raise a keyed ``ConfigError`` from inside with ``prefix`` before its key (a part's
    own field ``seeds`` becomes ``scenarios[1].seeds``; the key "" is the part itself)."""
    try:
        yield
    except ConfigError as exc:
        if exc.key is None:
            raise
        raise ConfigError(exc.detail, f"{prefix}.{exc.key}" if exc.key else prefix) from None


def _int(value, key: str, low: int = 0, high: int | None = None) -> int:
    """``value`` if it is an integer (not a bool) in [low, high), else a ``ConfigError`` for ``key``."""
    if isinstance(value, bool) or not isinstance(value, int) or value < low or (high is not None and value >= high):
        bound = f">= {low}" + (f" and < {high}" if high is not None else "")
        raise ConfigError(f"must be an integer {bound}, got {value!r}", key)
    return value


def _label(value, key: str) -> None:
    if not (isinstance(value, str) and _NAME.match(value)):
        raise ConfigError(f"must be letters, digits, - and _, got {value!r}", key)


def _distinct(values, key: str, allowed: tuple, what: str) -> tuple:
    """``values`` (a list or tuple) as a tuple if it is non-empty, distinct and drawn from ``allowed``."""
    if not (isinstance(values, (list, tuple)) and values and all(v in allowed for v in values)) \
            or len(set(values)) != len(values):
        raise ConfigError(f"must be a non-empty list of distinct tasks {what}, got {values!r}", key)
    return tuple(values)


def _path(spec: str, base: pathlib.Path) -> pathlib.Path:
    """``spec`` relative to the config's folder ``base`` (unless absolute)."""
    return pathlib.Path(spec) if pathlib.Path(spec).is_absolute() else base / spec


@dataclasses.dataclass(frozen=True)
class Evaluation:
    """The ``evaluation`` mapping: the episodes on every scenario without its own seeds."""

    episodes: int = 3
    """Episodes per fixed scenario (>= 1)."""
    seed: int = 0
    """Reset seed of the first episode (>= 0); episode i is reset with ``seed + i``."""

    def __post_init__(self) -> None:
        _int(self.episodes, "episodes", 1)
        _int(self.seed, "seed", 0)

    @property
    def seeds(self) -> tuple[int, ...]:
        """The episodes' reset seeds."""
        return tuple(range(self.seed, self.seed + self.episodes))


@dataclasses.dataclass(frozen=True)
class Scenario:
    """One evaluation scenario: its env spec, file label, and evaluation seeds."""

    spec: str
    """Built-in name or absolute YAML path."""
    label: str
    """The name in unit ids and files: the built-in name, or the YAML file's stem."""
    seeds: tuple[int, ...]
    """Consecutive evaluation reset seeds (the episodes of ``experiments.evaluate``), each in
    [0, SEED_STRIDE^2)."""

    def __post_init__(self) -> None:
        if not isinstance(self.spec, str) or not isinstance(self.label, str):
            raise ConfigError(f"must be a scenario name or path, got {self.spec!r}", "")
        try:
            resolve_scenario(self.spec)
        except ScenarioSpecError as exc:
            raise ConfigError(exc.detail, "") from None
        if not (isinstance(self.seeds, tuple) and self.seeds):
            raise ConfigError(f"must give at least one seed, got {self.seeds!r}", "seeds")
        for s in self.seeds:
            _int(s, "seeds", 0, SEED_STRIDE * SEED_STRIDE)
        if list(self.seeds) != list(range(self.seeds[0], self.seeds[0] + len(self.seeds))):
            raise ConfigError(f"must be consecutive, got {self.seeds!r}", "seeds")

    @classmethod
    def from_entry(cls, entry, base: pathlib.Path, evaluation: Evaluation) -> Scenario:
        """From a ``scenarios`` list entry: a name or path, or ``{name, seeds: [start, stop]}``
        (stop excluded; without seeds, ``evaluation.seeds``), resolved by
        ``envs.transport.scenario_spec.resolve_scenario``. Paths are relative to ``base``; a
        scenario file must load."""
        try:
            resolved = resolve_scenario(entry, base=base)
        except ScenarioSpecError as exc:
            raise ConfigError(exc.detail, exc.field) from None
        return cls(resolved.spec, resolved.label, resolved.seeds if resolved.seeds is not None else evaluation.seeds)


@dataclasses.dataclass(frozen=True)
class PolicySpec:
    """One ``policies`` entry: a fixed policy (``FIXED_POLICIES``: evaluated only) or a learned
    one (``baselines.train.ALGOS``: trained per task, scenario and training seed)."""

    name: str
    """The policy: one of ``FIXED_POLICIES`` and ``ALGOS``."""
    label: str
    """Its name in unit ids and files (letters, digits, - and _; unique in the config). Default:
    ``name``, or ``name_wrapper`` off the central wrapper."""
    wrapper: str = "central"
    """The training wrapper (``baselines.train.WRAPPERS``)."""
    timesteps: int | tuple[tuple[str, int], ...] | None = None
    """Training steps (>= 1; required for a learned policy, None for a fixed one): one budget
    for every scenario, or per scenario label as ``((label, steps), ...)`` (a YAML mapping
    ``{push: 2000000, random: 1000000}``), in which case the policy is trained and evaluated on
    those scenarios only (see ``budget``)."""
    hyperparams: str | None = None
    """Absolute path of a hyperparameter file (None: the built-in ``baselines/hyperparams``)."""
    tasks: tuple[str, ...] = ()
    """The tasks it is trained and evaluated on (learned: non-empty, distinct; fixed: ())."""

    def budget(self, scenario_label: str) -> int | None:
        """The training steps on the scenario labelled ``scenario_label``, or None when the
        policy is not trained (a fixed policy) or not run on that scenario."""
        if not isinstance(self.timesteps, tuple):
            return self.timesteps
        return dict(self.timesteps).get(scenario_label)

    @property
    def fixed(self) -> bool:
        """Whether the policy does not learn (``FIXED_POLICIES``)."""
        return self.name in FIXED_POLICIES

    def __post_init__(self) -> None:
        choices = FIXED_POLICIES + ALGOS
        if self.name not in choices:
            raise ConfigError(f"must be one of {', '.join(choices)}, got {self.name!r}", "name")
        _label(self.label, "label")
        if self.fixed:
            for field, default in (("wrapper", "central"), ("timesteps", None), ("hyperparams", None), ("tasks", ())):
                if getattr(self, field) != default:
                    raise ConfigError(f"policy {self.name} is not trained and takes no {field}", field)
            return
        if self.wrapper not in WRAPPERS:
            raise ConfigError(f"must be one of {WRAPPERS}, got {self.wrapper!r}", "wrapper")
        if self.timesteps is None:
            raise ConfigError(f"is required for learned policy {self.name}", "timesteps")
        if isinstance(self.timesteps, tuple):
            if not self.timesteps:
                raise ConfigError("must be an integer or a non-empty mapping scenario label -> integer", "timesteps")
            for label, steps in self.timesteps:
                _int(steps, f"timesteps.{label}", 1)
        else:
            _int(self.timesteps, "timesteps", 1)
        _distinct(self.tasks, "tasks", TASKS, f"from {TASKS}")
        if self.hyperparams is not None and not pathlib.Path(self.hyperparams).is_file():
            raise ConfigError(f"{self.hyperparams!r} is not a file", "hyperparams")
        for task in self.tasks:
            try:
                load_hyperparams(self.name, task, self.wrapper, self.hyperparams)
            except TrainConfigError as exc:
                raise ConfigError(str(exc), "hyperparams") from None

    @classmethod
    def from_entry(cls, entry, base: pathlib.Path, tasks: tuple[str, ...]) -> PolicySpec:
        """From a ``policies`` list entry: a name, or a mapping of ``POLICY_KEYS``. A learned
        policy's tasks default to the config's ``tasks`` and must be among them; a
        hyperparameter path is relative to ``base``."""
        entry = {"name": entry} if isinstance(entry, str) else entry
        if not isinstance(entry, dict) or "name" not in entry:
            raise ConfigError(f"must be a policy name or a mapping with 'name', got {entry!r}", "")
        unknown = set(entry) - POLICY_KEYS
        if unknown:
            raise ConfigError(f"unknown key (allowed: {', '.join(sorted(POLICY_KEYS))})", sorted(unknown)[0])
        name = entry["name"]
        wrapper = entry.get("wrapper", "central")
        label = entry.get("label", name if wrapper == "central" else f"{name}_{wrapper}")
        if name in FIXED_POLICIES:
            extra = sorted(set(entry) - {"name", "label"})
            if extra:
                raise ConfigError(f"policy {name} is not trained and takes no {extra[0]}", extra[0])
            return cls(name, label)
        ptasks = entry.get("tasks", list(tasks))
        _distinct(ptasks, "tasks", tasks, f"of the config's {list(tasks)}")
        hyper = entry.get("hyperparams")
        if hyper is not None:
            file = _path(hyper, base)
            if not file.is_file():
                raise ConfigError(f"{hyper!r} is not a file", "hyperparams")
            hyper = str(file)
        steps = entry.get("timesteps")
        if isinstance(steps, dict):
            steps = tuple((str(k), v) for k, v in steps.items())
        return cls(name, label, wrapper, steps, hyper, tuple(ptasks))


def unit_id(label: str, scenario: str, task: str | None = None, seed: int | None = None) -> str:
    """A unit's name, its folder under ``models/`` and its ``evals/`` file: ``label-scenario``
    for a fixed policy (no task and seed), ``label-task-scenario-sSEED`` for a learned one."""
    if (task is None) != (seed is None):
        raise ValueError(f"a unit id takes a task and a seed or neither, got task={task!r}, seed={seed!r}")
    return f"{label}-{scenario}" if task is None else f"{label}-{task}-{scenario}-s{seed}"


@dataclasses.dataclass(frozen=True)
class Unit:
    """One piece of work: ``kind`` "train" or "eval"."""

    kind: str
    """Either "train" (a model) or "eval" (a policy's evaluation on a scenario)."""
    id: str
    """Unique name (``unit_id``): ``label-scenario`` (fixed policies) or ``label-task-scenario-sSEED``."""
    policy: PolicySpec
    scenario: Scenario
    task: str | None
    """The learned policy's task (None for fixed policies)."""
    seed: int | None
    """The training seed (None for fixed policies)."""
    depends: str | None = None
    """The id of the unit that must finish first (an evaluation's training)."""


@dataclasses.dataclass(frozen=True)
class Experiment:
    """A whole config, checked (each field is the top-level key of the same name)."""

    name: str
    """The run folder's prefix (letters, digits, - and _)."""
    action_mode: str
    """``envs.transport.env.ACTION_MODES`` entry, for every policy."""
    scenarios: tuple[Scenario, ...]
    """The evaluation scenarios (non-empty; distinct labels)."""
    tasks: tuple[str, ...]
    """The benchmark tasks (``baselines.tasks.TASKS``; non-empty, distinct)."""
    policies: tuple[PolicySpec, ...]
    """The policies (non-empty; distinct labels; learned ones on tasks of ``tasks``)."""
    training_seeds: tuple[int, ...]
    """One model per learned policy x task x scenario x seed (distinct, in [0, SEED_STRIDE))."""
    evaluation: Evaluation = Evaluation()
    """The default evaluation episodes."""
    description: str = ""
    """Free text, kept in the resolved config."""
    randomization: str | None = None
    """Domain randomization for every training and evaluation of the run: a preset name of
    ``envs.transport.randomization.RANDOMIZATION_PRESETS``, or None (off)."""

    def __post_init__(self) -> None:
        _label(self.name, "name")
        if self.randomization is not None and self.randomization not in RANDOMIZATION_PRESETS:
            raise ConfigError(f"must be one of {', '.join(RANDOMIZATION_PRESETS)} (or absent: off), "
                              f"got {self.randomization!r}", "randomization")
        if self.action_mode not in ACTION_MODES:
            raise ConfigError(f"must be {' or '.join(ACTION_MODES)}, got {self.action_mode!r}", "action_mode")
        _distinct(self.tasks, "tasks", TASKS, f"from {TASKS}")
        if not (isinstance(self.training_seeds, tuple) and self.training_seeds) \
                or len(set(map(str, self.training_seeds))) != len(self.training_seeds):
            raise ConfigError(f"must be a non-empty list of distinct integers, got {list(self.training_seeds)!r}",
                              "training_seeds")
        for s in self.training_seeds:
            _int(s, "training_seeds", 0, SEED_STRIDE)
        if not self.scenarios:
            raise ConfigError("must be a non-empty list", "scenarios")
        labels: set[str] = set()
        for i, sc in enumerate(self.scenarios):
            if sc.label in labels:
                raise ConfigError(f"scenario {sc.label!r} is listed twice", f"scenarios[{i}]")
            labels.add(sc.label)
        if not self.policies:
            raise ConfigError("must be a non-empty list", "policies")
        labels = set()
        for i, p in enumerate(self.policies):
            if p.label in labels:
                raise ConfigError(f"{p.label!r} is used twice (give one of them a label)", f"policies[{i}].label")
            labels.add(p.label)
            if not p.fixed:
                with _under(f"policies[{i}]"):
                    _distinct(p.tasks, "tasks", self.tasks, f"of the config's {list(self.tasks)}")
                if isinstance(p.timesteps, tuple):
                    known = {sc.label for sc in self.scenarios}
                    for label, _ in p.timesteps:
                        if label not in known:
                            raise ConfigError(f"{label!r} is not a scenario label of the config ({', '.join(sorted(known))})",
                                              f"policies[{i}].timesteps")

    @property
    def resolved(self) -> dict:
        """The config with defaults filled and paths made absolute (written to config.yml)."""
        return {
            "name": self.name, "description": self.description, "action_mode": self.action_mode,
            "scenarios": [{"name": s.spec, "label": s.label, "seeds": list(s.seeds)} for s in self.scenarios],
            "tasks": list(self.tasks),
            "policies": [dataclasses.asdict(p) | {"tasks": list(p.tasks)} for p in self.policies],
            "training_seeds": list(self.training_seeds),
            "evaluation": dataclasses.asdict(self.evaluation),
        } | ({} if self.randomization is None else {"randomization": self.randomization})

    def units(self) -> list[Unit]:
        """Training units first (policy, task, scenario, seed), then evaluations."""
        train, evals = [], []
        for sc in self.scenarios:
            for p in self.policies:
                if p.fixed:
                    evals.append(Unit("eval", unit_id(p.label, sc.label), p, sc, None, None))
                    continue
                if p.budget(sc.label) is None:
                    continue  # per-scenario budgets without this scenario
                for task in p.tasks:
                    for seed in self.training_seeds:
                        uid = unit_id(p.label, sc.label, task, seed)
                        train.append(Unit("train", uid, p, sc, task, seed))
                        evals.append(Unit("eval", uid, p, sc, task, seed, depends=uid))
        return train + evals


def load_config(path: os.PathLike) -> Experiment:
    """Read and check an experiment config (see ``experiments.run``); paths in it are relative
    to its folder. Raises ``ConfigError`` naming the bad key."""
    path = pathlib.Path(path)
    data = read_yaml(path, "config", ConfigError)
    if not isinstance(data, dict):
        raise ConfigError(f"config {str(path)!r} must be a mapping of keys")
    unknown = set(data) - TOP_KEYS
    if unknown:
        raise ConfigError(f"unknown key (allowed: {', '.join(sorted(TOP_KEYS))})", sorted(unknown)[0])
    for key in ("name", "scenarios", "policies"):
        if key not in data:
            raise ConfigError("is required", key)
    base = path.resolve().parent
    tasks = _distinct(data.get("tasks", ["transport"]), "tasks", TASKS, f"from {TASKS}")
    evaluation = data.get("evaluation", {})
    if not isinstance(evaluation, dict) or set(evaluation) - {"episodes", "seed"}:
        raise ConfigError(f"must be a mapping with keys episodes and seed, got {evaluation!r}", "evaluation")
    with _under("evaluation"):
        evaluation = Evaluation(**evaluation)
    seeds = data.get("training_seeds", [0])
    if not isinstance(seeds, list):
        raise ConfigError(f"must be a non-empty list of distinct integers, got {seeds!r}", "training_seeds")
    parts = {}
    for key, parse in (("scenarios", lambda e: Scenario.from_entry(e, base, evaluation)),
                       ("policies", lambda e: PolicySpec.from_entry(e, base, tasks))):
        if not (isinstance(data[key], list) and data[key]):
            raise ConfigError("must be a non-empty list", key)
        entries = []
        for i, entry in enumerate(data[key]):
            with _under(f"{key}[{i}]"):
                entries.append(parse(entry))
        parts[key] = tuple(entries)
    return Experiment(name=data["name"], action_mode=data.get("action_mode", "torque"), tasks=tasks,
                      training_seeds=tuple(seeds), evaluation=evaluation, description=data.get("description", ""),
                      randomization=data.get("randomization"), **parts)
