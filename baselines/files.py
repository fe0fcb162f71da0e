"""Files written atomically: to a temporary name beside the target, then renamed over it, so a
killed write never leaves a partial file under the target's name (a resume trusts only
complete files). Used by training (checkpoints, models, records), the demonstration datasets
and the experiment runner."""

from __future__ import annotations

import json
import os
import pathlib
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
