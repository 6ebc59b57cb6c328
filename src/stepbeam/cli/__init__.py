"""The ``stepbeam`` command: argument parsing and error reporting only.

Exit status: 0 success, 1 numerical failure, 2 bad input (a one-line message
on stderr, never a traceback).
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import warnings
from collections.abc import Sequence

from .. import __version__
from ..errors import AccuracyWarning, BeamError, PlausibilityWarning, SolverError
from ._common import OutputError

__all__ = ["main"]

# One module per command, each with ``register(subparsers)`` setting ``run``.
_COMMANDS = (
    "solve", "buckling", "convergence", "modes", "compare", "plot", "report", "sweep",
)


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error message and exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="stepbeam",
        description=(
            "Natural frequencies, mode shapes and buckling loads of stepped beams "
            "(Euler-Bernoulli, Rayleigh, Timoshenko): the rigid multibody method of "
            "Salinic & Nikolic (2013), the exact "
            "solution and finite elements. With no beam file, every command uses "
            "the paper's three-stepped cantilever."
        ),
    )
    parser.add_argument("--version", action="version", version=f"stepbeam {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in _COMMANDS:
        importlib.import_module(f".{name}", __name__).register(sub)
    return parser


def _say(text: str) -> None:
    """One line on standard error, if there is one to write to."""
    if sys.stderr is None:
        return
    try:
        print(text, file=sys.stderr, flush=True)
    except (OSError, ValueError):
        pass


def _silence_stdout() -> None:
    """Point standard output at /dev/null, so that the flush at exit cannot fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        if sys.stdout is not None:
            os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    if sys.stdout is None:  # started with standard output closed (stepbeam ... >&-)
        _say("stepbeam: error: standard output is closed; nothing could be printed")
        return 2
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit:  # --help, --version or a usage error: printed, then flushed here
        try:
            sys.stdout.flush()
        except OSError as err:
            _silence_stdout()
            _say(f"stepbeam: error: cannot write the output ({err.strerror or err})")
            return 1
        raise
    if getattr(args, "run", None) is None:
        parser.print_help(sys.stderr)
        return 2
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", AccuracyWarning)
        warnings.simplefilter("always", PlausibilityWarning)
        try:
            status = int(args.run(args) or 0)
        except BeamError as err:
            _say(f"stepbeam: error: {err}")
            return 2
        except SolverError as err:
            _say(f"stepbeam: numerical failure: {err}")
            return 1
        except OutputError as err:
            _silence_stdout()
            _say(f"stepbeam: error: {err}")
            return 1
        except KeyboardInterrupt:
            _say("stepbeam: interrupted")
            return 130
        except BrokenPipeError:
            _silence_stdout()
            return 0
        finally:
            seen: set[str] = set()
            for w in caught:
                text = str(w.message)
                wanted = issubclass(w.category, AccuracyWarning | PlausibilityWarning)
                if wanted and text not in seen:
                    seen.add(text)
                    _say(f"stepbeam: warning: {text}")
    return status


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
