"""Atomic file output: write to a temporary name beside the target, then put it in the target's place.

A reader of the target finds the old file or the whole new one, never a part. Putting a file in
place of an existing one frees the old file's blocks before the rename returns, and on a file
system mounted with ``discard`` (as many virtual machines' are) that waits for the device: ~5 ms
for a 7 MB recording, a second run of the same scenario. Where the system can swap two names in one
step (Linux ``renameat2(RENAME_EXCHANGE)``), the new file is swapped with the old one instead and
the old one, now under the temporary name, is removed on a thread of its own (the interpreter
waits for it at exit).
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import sys
import tempfile
import threading
from contextlib import contextmanager
from pathlib import Path
from typing import Callable, Iterator

_AT_FDCWD = -100
_RENAME_EXCHANGE = 2


def _renameat2() -> Callable[..., int] | None:
    """libc's renameat2 (Linux, glibc 2.28 and later), or None."""
    if sys.platform != "linux":
        return None
    function = getattr(ctypes.CDLL(None, use_errno=True), "renameat2", None)
    if function is not None:
        function.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
        function.restype = ctypes.c_int
    return function


_RENAMEAT2 = _renameat2()


def swapped(new: Path, target: Path) -> bool:
    """Swap the names ``new`` and ``target`` (both exist) in one step; False where the system or the
    file system cannot (nothing changed then)."""
    if _RENAMEAT2 is None:
        return False
    return _RENAMEAT2(_AT_FDCWD, os.fsencode(new), _AT_FDCWD, os.fsencode(target), _RENAME_EXCHANGE) == 0


def _remove(path: Path) -> None:
    with contextlib.suppress(FileNotFoundError):
        path.unlink()


def _remove_soon(path: Path) -> None:
    """Remove ``path`` on a thread of its own; here and now where no thread can start (the
    interpreter shutting down)."""
    try:
        threading.Thread(target=_remove, args=(path,), name="old file removal").start()
    except RuntimeError:
        _remove(path)


@contextmanager
def atomic_path(target: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``target``; put it in ``target``'s place only on success (the
    module docstring)."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp_path, 0o666 & ~umask)  # mkstemp makes 0600; give the file the usual mode
        if target.is_file() and not target.is_symlink() and swapped(tmp_path, target):
            _remove_soon(tmp_path)
        else:
            os.replace(tmp_path, target)
    except BaseException:
        _remove(tmp_path)
        raise


def write_text(target: str | Path, text: str) -> None:
    """Write ``text`` to ``target`` atomically."""
    with atomic_path(target) as tmp:
        tmp.write_text(text)
