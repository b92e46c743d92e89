"""The `wheelbrake` console script: actuator bench commands and vehicle runs.

Bad input (files, arguments, output paths, a malformed command line) prints one line naming what and
where on stderr and exits with status 2, writing nothing; a run that goes unphysical prints the
SimulationError and exits 1; Ctrl-C prints one line and exits 130 (output files are written
atomically, so none is left half written); a closed pipe (``wheelbrake run X --json | head``) ends
the program quietly.
"""

from __future__ import annotations

import argparse
import gc
import os
import sys

from wheelbrake.cli import actuator, compare, replay, run, sweep, test
from wheelbrake.cli.args import Parser, UsageError
from wheelbrake.cli.compiling import compile_notice
from wheelbrake.foundation.errors import ParameterError, SimulationError
from wheelbrake.foundation.version import version

#: The commands that run the compiled kernels (and may have to compile them first).
_COMPILING = frozenset({"run", "compare", "test", "sweep", "actuator"})


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(
        prog="wheelbrake",
        description="Vehicle-level differential braking simulator.",
    )
    parser.add_argument("--version", action="version", version=f"wheelbrake {version()}")
    subparsers = parser.add_subparsers(dest="command", required=True)
    for group in (actuator, run, compare, test, sweep, replay):
        group.register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        if args.command in _COMPILING:
            with compile_notice():
                code = int(args.handler(args) or 0)
        else:
            code = int(args.handler(args) or 0)
        sys.stdout.flush()
        return code
    except (ParameterError, UsageError) as exc:
        print(f"wheelbrake: error: {exc}", file=sys.stderr)
        return 2
    except SimulationError as exc:
        print(f"wheelbrake: simulation stopped: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("wheelbrake: interrupted; nothing was written", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader went away: say nothing, and keep Python from complaining at exit
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


def command(argv: list[str] | None = None) -> int:
    """The console script: :func:`main`, then every object the process holds frozen (gc.freeze)
    for its exit. The interpreter's collections at shutdown would walk them all (some 140 000 with
    numba's and MuJoCo's modules loaded: 0.2 s of a 1.2 s run) only to free memory the exit frees
    anyway; frozen, they are left alone. (:func:`main` itself, called in a process that goes on,
    leaves the collector as it is.)"""
    code = main(argv)
    gc.freeze()
    return code


if __name__ == "__main__":
    sys.exit(command())
