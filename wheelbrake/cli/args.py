"""The command line's parser and argument validators: argparse types and checks whose errors name the
option.

Bad input raises :class:`UsageError` (or the loader's ParameterError), which the entry point
(wheelbrake.cli.main) turns into one message on stderr and exit status 2; so does a malformed command
line (:class:`Parser`).
"""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path
from typing import Callable

import numpy as np

from wheelbrake.foundation.errors import shorten
from wheelbrake.foundation.memory import shortfall
from wheelbrake.foundation.rates import step_count


class UsageError(ValueError):
    """A command-line argument that is wrong: the message names the argument and the value."""


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors (unknown option, missing or malformed argument) raise UsageError,
    one line, in place of printing the usage and exiting; its subcommand parsers are of this class too."""

    def error(self, message: str) -> None:
        raise UsageError(f"{message} (see `{self.prog} --help`)")


def positive_float(name: str) -> Callable[[str], float]:
    """argparse type: a finite number > 0, with an error naming the option."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not value > 0 or value == float("inf"):
            raise argparse.ArgumentTypeError(f"{name} must be a finite number > 0, got {text!r}")
        return value

    return parse


def finite_float(name: str) -> Callable[[str], float]:
    """argparse type: any finite number, with an error naming the option."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if value != value or abs(value) == float("inf"):
            raise argparse.ArgumentTypeError(f"{name} must be finite, got {text!r}")
        return value

    return parse


def int_at_least(name: str, lowest: int) -> Callable[[str], int]:
    """argparse type: an integer >= ``lowest``, with an error naming the option."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an integer, got {text!r}") from None
        if value < lowest:
            raise argparse.ArgumentTypeError(f"{name} must be >= {lowest}, got {text!r}")
        return value

    return parse


def non_negative_float(name: str) -> Callable[[str], float]:
    """argparse type: a finite number >= 0, with an error naming the option."""

    parse_finite = finite_float(name)

    def parse(text: str) -> float:
        value = parse_finite(text)
        if value < 0.0:
            raise argparse.ArgumentTypeError(f"{name} must be >= 0, got {text!r}")
        return value

    return parse


def not_above(option: str, value: float, limit: float, what: str) -> float:
    """``value`` of ``option`` unless it exceeds ``limit`` (same unit); UsageError saying ``what`` the
    limit is (e.g. ``"what parameter set 'report_design' can give (limits.max_pressure = 500 bar)"``)."""
    if value > limit:
        raise UsageError(f"{option} {value:g}: above {what}")
    return value


def fits_in_memory(option: str, duration_s: float, dt_s: float) -> None:
    """UsageError naming ``option`` when a bench run of ``duration_s`` at step ``dt_s`` cannot fit in the
    memory this machine has available: its trace holds at least one float64 a step (the time axis)."""
    steps = step_count(duration_s, dt_s)
    short = shortfall(steps * np.dtype(np.float64).itemsize)
    if short is not None:
        raise UsageError(f"{option} {duration_s:g}: {steps:.3g} steps of {dt_s:g} s; the run {short}")


def output_file(path: Path, option: str, *, suffix: str | None = None) -> Path:
    """``path`` as an output file of ``option``: UsageError unless it has ``suffix`` (when given), is not
    a folder, and its folder exists or can be made under a writable one. An existing file is replaced
    (atomically, by the writer)."""
    if suffix is not None and path.suffix != suffix:
        raise UsageError(f"{option} {_shown(path)}: expected a {suffix} file")
    if os.path.isdir(path):
        raise UsageError(f"{option} {_shown(path)}: is a folder, expected a file path")
    _writable_under(path.absolute().parent, option, path)
    return path


def output_dir(path: Path, option: str) -> Path:
    """``path`` as an output folder of ``option``: UsageError unless it is a folder, or can be made one,
    that this process may write into."""
    if os.path.exists(path) and not os.path.isdir(path):
        raise UsageError(f"{option} {_shown(path)}: is not a folder")
    _writable_under(path.absolute(), option, path)
    return path


def input_file(path: Path, option: str, *, suffix: str | None = None) -> Path:
    """``path`` as an input file of ``option``: UsageError unless it is an existing file (with ``suffix``)."""
    try:
        found = path.is_file()
    except PermissionError:
        raise UsageError(f"{option} {_shown(path)}: cannot be read (permission denied)") from None
    if not found:
        raise UsageError(f"{option} {_shown(path)}: no such file")
    if suffix is not None and path.suffix != suffix:
        raise UsageError(f"{option} {_shown(path)}: expected a {suffix} file")
    return path


def _writable_under(folder: Path, option: str, path: Path) -> None:
    existing = next(p for p in (folder, *folder.parents) if os.path.exists(p))  # False behind an unsearchable folder
    if not existing.is_dir():
        raise UsageError(f"{option} {_shown(path)}: {_shown(existing)} is a file, not a folder")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise UsageError(f"{option} {_shown(path)}: cannot write under {_shown(existing)} (permission denied)")
    try:  # what the permissions allow, the file system may not (/proc, /sys; root passes every check)
        os.rmdir(tempfile.mkdtemp(prefix=".wheelbrake-probe-", dir=existing))
    except OSError as error:
        raise UsageError(f"{option} {_shown(path)}: cannot write under {_shown(existing)} ({error.strerror})") from None


def _shown(path: Path) -> str:
    return repr(shorten(str(path)))
