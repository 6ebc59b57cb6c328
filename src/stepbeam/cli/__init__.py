"""The ``stepbeam`` command: argument parsing and error reporting only.

Exit status: 0 success, 1 numerical failure, 2 bad input (a one-line message
on stderr, never a traceback).
"""

from __future__ import annotations

import argparse
import importlib
import sys
import warnings
from collections.abc import Sequence

from .. import __version__
from ..errors import AccuracyWarning, BeamError, SolverError

__all__ = ["main"]

# One module per command, each with ``register(subparsers)`` setting ``run``.
_COMMANDS = ("solve", "convergence", "modes", "compare", "plot", "report")


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error message and exit status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="stepbeam",
        description=(
            "Natural frequencies and mode shapes of stepped Euler-Bernoulli beams: "
            "the rigid multibody method of Salinic & Nikolic (2013), the exact "
            "solution and finite elements. With no beam file, every command uses "
            "the paper's three-stepped cantilever."
        ),
    )
    parser.add_argument("--version", action="version", version=f"stepbeam {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name in _COMMANDS:
        importlib.import_module(f".{name}", __name__).register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "run", None) is None:
        parser.print_help(sys.stderr)
        return 2
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", AccuracyWarning)
        try:
            status = int(args.run(args) or 0)
        except BeamError as err:
            print(f"stepbeam: error: {err}", file=sys.stderr)
            return 2
        except SolverError as err:
            print(f"stepbeam: numerical failure: {err}", file=sys.stderr)
            return 1
        except KeyboardInterrupt:
            print("stepbeam: interrupted", file=sys.stderr)
            return 130
        except BrokenPipeError:
            return 0
        finally:
            seen: set[str] = set()
            for w in caught:
                text = str(w.message)
                if issubclass(w.category, AccuracyWarning) and text not in seen:
                    seen.add(text)
                    print(f"stepbeam: warning: {text}", file=sys.stderr)
    return status


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
