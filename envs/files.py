"""File and console helpers shared by every layer (this is the lowest that needs them).

Files written atomically: to a temporary name beside the target, then renamed over it, so a
killed write never leaves a partial file under the target's name (a resume trusts only
complete files). Used by training (checkpoints, models, records), the demonstration datasets,
the report and the experiment runner. ``read_yaml``: a YAML file with one-line errors (the
experiment and hyperparameter configs). ``progress_bar``: a tqdm bar on stderr, or a stand-in
with the same methods where tqdm (an optional dependency, imported lazily) is missing."""

from __future__ import annotations

import json
import os
import pathlib
import sys
from collections.abc import Callable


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


def read_yaml(path: os.PathLike, what: str, error: type[Exception] = ValueError):
    """The YAML document in ``path``. An unreadable file or invalid YAML raises ``error`` with one
    line naming ``what`` (e.g. "config") and the path."""
    import yaml

    try:
        return yaml.safe_load(pathlib.Path(path).read_text())
    except OSError as exc:
        raise error(f"{what} {str(path)!r}: {exc.strerror}") from None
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
