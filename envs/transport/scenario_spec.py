"""Scenario specs as command lines and configs give them: the one resolver every CLI uses
(``experiments.evaluate``, ``experiments.run``'s configs, ``baselines.train``,
``experiments.demo``, ``benchmarks.bench_env``).

A spec is one of

* a built-in name, ``BUILTIN_NAMES``: ``paper_convex``, ``paper_concave`` (fixed scenarios
  shipped as ``envs/transport/scenarios/<name>.yaml``) or a family, ``random``, ``push``,
  ``push_turn`` (a new scenario drawn from every reset seed, ``envs.transport.families``);
* a path to a scenario YAML file (the schema of ``envs.transport.scenario``), relative to
  ``base`` when one is given (an experiment config's folder), else to the working directory;
* a mapping ``{name: NAME_OR_PATH, seeds: [start, stop]}``: either of the above with the reset
  seeds start, start + 1, ..., stop - 1 of its episodes (stop excluded). For a
  family these are the scenarios drawn; for a fixed scenario, the episodes' reset seeds.

``resolve_scenario`` checks the spec before any work starts: an unknown name or a missing file
is a ``ScenarioSpecError`` listing the built-ins, and a file must load (``load_scenario``, its
first error line). It returns a ``ScenarioSpec`` whose ``spec`` is what the env's ``scenario=``
argument takes (the name, or the file's absolute path).
"""

from __future__ import annotations

import dataclasses
import os
import pathlib
from typing import Any, Optional

from .params import PAPER_ROBOT
from .scenario import BUILTIN_NAMES, FAMILY_NAMES, load_scenario

FAMILIES = FAMILY_NAMES
"""Built-in names that draw a new scenario from each reset seed (``envs.transport.families``)."""
SPEC_KEYS = ("name", "seeds")
"""The keys of a spec mapping."""


class ScenarioSpecError(ValueError):
    """A bad scenario spec. ``detail`` starts with the spec as given (a CLI prefixes its flag:
    ``--scenario 'x.yaml' is neither ...``); ``field`` is the part at fault: "" for the name or
    path, "seeds" for the seed range (a config prefixes it with where the spec sits)."""

    def __init__(self, detail: str, field: str = ""):
        self.detail, self.field = detail, field
        super().__init__(detail if not field else f"{field}: {detail}")


@dataclasses.dataclass(frozen=True)
class ScenarioSpec:
    """A resolved scenario spec."""

    spec: str
    """The env's ``scenario=`` argument: a built-in name, or a YAML file's absolute path."""
    label: str
    """The name in unit ids, file names and tables: the built-in name, or the file's stem."""
    seeds: Optional[tuple[int, ...]] = None
    """The episodes' reset seeds from the spec's ``seeds: [start, stop]`` (consecutive, >= 0);
    None when it gives none (the caller's default applies)."""

    @property
    def is_family(self) -> bool:
        """Whether each reset seed draws a new scenario (``FAMILIES``)."""
        return self.spec in FAMILIES


def resolve_scenario(entry: Any, *, base: Optional[os.PathLike] = None,
                     robot_radius: float = PAPER_ROBOT.radius) -> ScenarioSpec:
    """The ``ScenarioSpec`` of ``entry`` (a name, a path or a ``{name, seeds}`` mapping; see the
    module docstring). A relative path is taken relative to ``base`` when given. A file is
    loaded once to check it, for robots of radius ``robot_radius`` [m].

    Raises:
        ScenarioSpecError: a malformed mapping, an unknown name or missing file, a file that
            does not load (its first error line), or a seed range that is not two integers
            0 <= start < stop.
    """
    if isinstance(entry, dict):
        if set(entry) - set(SPEC_KEYS) or "name" not in entry:
            raise ScenarioSpecError(f"a scenario mapping needs 'name' and may have 'seeds', got {entry!r}")
        name, seed_range = entry["name"], entry.get("seeds")
    else:
        name, seed_range = entry, None
    if isinstance(name, pathlib.PurePath):
        name = os.fspath(name)
    if not isinstance(name, str) or not name:
        raise ScenarioSpecError(f"must be a scenario name or path, got {name!r}")
    seeds = None if seed_range is None else seed_range_of(seed_range)
    if name in BUILTIN_NAMES:
        return ScenarioSpec(name, name, seeds)
    path = pathlib.Path(name)
    if base is not None and not path.is_absolute():
        path = pathlib.Path(base) / path
    if not path.is_file():
        raise ScenarioSpecError(f"{name!r} is neither a built-in ({', '.join(BUILTIN_NAMES)}) nor a file"
                                + (f" (looked for {str(path)!r})" if base is not None else ""))
    try:
        load_scenario(path, robot_radius=robot_radius)
    except (ValueError, OSError) as exc:  # OSError: a file that cannot be read (permissions)
        raise ScenarioSpecError(f"{name!r} is an invalid scenario: {str(exc).splitlines()[0]}") from None
    return ScenarioSpec(str(path.resolve()), path.stem, seeds)


def seed_range_of(value: Any) -> tuple[int, ...]:
    """The seeds of ``[start, stop]`` (stop excluded): ``ScenarioSpecError`` (field "seeds")
    unless two integers with 0 <= start < stop."""
    if not (isinstance(value, (list, tuple)) and len(value) == 2):
        raise ScenarioSpecError(f"must be [start, stop], got {value!r}", "seeds")
    start, stop = value
    for bound in value:
        if isinstance(bound, bool) or not isinstance(bound, int):
            raise ScenarioSpecError(f"must be [start, stop] of integers, got {value!r}", "seeds")
    if not 0 <= start < stop:
        raise ScenarioSpecError(f"must be [start, stop] with 0 <= start < stop, got {value!r}", "seeds")
    return tuple(range(start, stop))


__all__ = ["FAMILIES", "ScenarioSpec", "ScenarioSpecError", "resolve_scenario", "seed_range_of"]
