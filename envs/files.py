"""File and console helpers shared by every layer (this is the lowest that needs them).

Files written atomically: to a temporary name beside the target, then renamed over it, so a
killed write never leaves a partial file under the target's name (a resume trusts only
complete files). Used by training (checkpoints, models, records), the demonstration datasets,
the report and the experiment runner. ``read_yaml``: a YAML file with one-line errors (the
experiment and hyperparameter configs), parsed by ``load_yaml`` (YAML 1.2 floats: ``1e3`` is a
number, not a string; the scenario files use it too). ``progress_bar``: a tqdm bar on stderr, or a stand-in
with the same methods where tqdm (an optional dependency, imported lazily) is missing."""

from __future__ import annotations

import json
import os
import pathlib
import re
import sys
from collections.abc import Callable

import yaml


def atomic_save(save: Callable[[pathlib.Path], object], path: os.PathLike) -> None:
    """``save(tmp)`` to ``<path>.tmp``, then rename it to ``path``. The temporary name keeps a
    suffix (``.tmp``), so savers that append one to a bare name (SB3's ``save``) write it as given."""
    path = pathlib.Path(path)
    tmp = path.with_name(path.name + ".tmp")
    save(tmp)
    os.replace(tmp, path)


def atomic_write(path: os.PathLike, data: str | bytes) -> None:
    """Write ``data`` (str as UTF-8) to ``path``, creating its folder, flushed to disk before the rename."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)

    def save(tmp: pathlib.Path) -> None:
        with open(tmp, "wb") as fh:
            fh.write(data.encode() if isinstance(data, str) else data)
            fh.flush()
            os.fsync(fh.fileno())

    atomic_save(save, path)


def write_json(path: os.PathLike, data) -> None:
    """``data`` as indented JSON (NaN is an error: JSON has none), atomically."""
    atomic_write(path, json.dumps(data, indent=2, allow_nan=False))


_YAML12_FLOAT = re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
    |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[-+]?[0-9][0-9_]*(?::[0-5]?[0-9])+\.[0-9_]*
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""", re.X)
"""PyYAML's YAML 1.1 float pattern extended with YAML 1.2's forms without a dot (``1e3``,
``-2E-4``) and with an unsigned exponent (``1.0e3``)."""


class _SafeLoader12(yaml.SafeLoader):
    """``yaml.SafeLoader`` that also resolves ``_YAML12_FLOAT`` to floats (its own copy of the
    resolver table: ``yaml.SafeLoader`` is left as it is)."""


_SafeLoader12.add_implicit_resolver("tag:yaml.org,2002:float", _YAML12_FLOAT, list("-+0123456789."))


def load_yaml(text: str):
    """``yaml.safe_load(text)``, except that ``1e3`` (YAML 1.2 scientific notation without a dot,
    which PyYAML's YAML 1.1 resolver leaves a string) is the float 1000.0. Raises
    ``yaml.YAMLError`` for invalid YAML."""
    return yaml.load(text, Loader=_SafeLoader12)  # noqa: S506 - a SafeLoader subclass


def read_yaml(path: os.PathLike, what: str, error: type[Exception] = ValueError):
    """The YAML document in ``path`` (``load_yaml``). An unreadable file or invalid YAML raises
    ``error`` with one line naming ``what`` (e.g. "config") and the path."""
    try:
        return load_yaml(pathlib.Path(path).read_text())
    except OSError as exc:
        raise error(f"{what} {str(path)!r}: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise error(f"{what} {str(path)!r} is not a text file (not UTF-8)") from None
    except yaml.YAMLError as exc:
        raise error(f"{what} {str(path)!r} is not valid YAML: {str(exc).splitlines()[0]}") from None


class _NoBar:
    """What ``progress_bar`` returns when there is no bar: ``write`` prints the line."""

    def update(self, n):
        pass

    def write(self, line: str) -> None:
        print(line, flush=True)

    def close(self):
        pass


def progress_bar(total: int, enabled: bool, desc: str, unit: str):
    """A tqdm bar on stderr (``update``, ``write`` a line above it, ``close``), or, when not
    ``enabled`` or without tqdm, an object with the same methods that only prints ``write``'s lines."""
    if not enabled:
        return _NoBar()
    try:
        from tqdm import tqdm
    except ImportError:
        return _NoBar()
    return tqdm(total=total, desc=desc, unit=unit, file=sys.stderr)
