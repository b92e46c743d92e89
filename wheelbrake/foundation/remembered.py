"""Loaders of frozen parameters, remembered per process by the bytes of the files they read.

A process that runs many scenarios (a sweep's worker, a comparison, a test procedure, a benchmark)
loads the same vehicle, tire and actuator files run after run, and converting and validating their
tables costs milliseconds a run. :func:`remembered` wraps such a loader: a call with the same
arguments whose files all still hold the bytes they held when it was loaded returns the same
(frozen) object and notes those files read (wheelbrake.foundation.datafiles.note_read), as loading
them does; a file changed, moved or removed loads afresh (and reports its error as loading does).
Errors are never remembered.
"""

from __future__ import annotations

import collections
import functools
import os
from pathlib import Path
from typing import Callable, TypeVar

from wheelbrake.foundation.datafiles import files_read, note_read

T = TypeVar("T")

#: Loads remembered per loader, the least recently used dropped first (a sweep over generated files
#: would otherwise keep every one).
REMEMBERED_LOADS = 64


def remembered(loader: Callable[..., T]) -> Callable[..., T]:
    """``loader`` (positional, hashable arguments; returns a frozen object) remembered as above."""
    loads: collections.OrderedDict[tuple, tuple[T, list[tuple[Path, bytes]]]] = collections.OrderedDict()

    @functools.wraps(loader)
    def load(*args: object) -> T:
        key = (os.getcwd(), args)  # a relative path names another file in another folder
        entry = loads.get(key)
        if entry is not None and all(_content(path) == content for path, content in entry[1]):
            loads.move_to_end(key)
            for path, _ in entry[1]:
                note_read(path)
            return entry[0]
        with files_read() as files:
            result = loader(*args)
        contents = [(path, _content(path)) for path in files]
        if all(content is not None for _, content in contents):
            loads[key] = (result, contents)
            if len(loads) > REMEMBERED_LOADS:
                loads.popitem(last=False)
        return result

    return load


def _content(path: Path) -> bytes | None:
    """The bytes of ``path`` now, None if it cannot be read."""
    try:
        return path.read_bytes()
    except OSError:
        return None
