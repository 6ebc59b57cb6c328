"""Helpers for the command-line interface: arguments, output formats, errors.

No physics here: commands call the library and print what it returns.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import os
import re
import sys
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from .._plain import plain
from ..beamfile import load_beam, paper_beam
from ..errors import BeamError
from ..model import Beam

FORMATS = ("table", "json", "csv")


def add_beam_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "beam",
        nargs="?",
        metavar="BEAM.toml",
        help="beam file (TOML); default: the paper's three-stepped cantilever",
    )


def add_format_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--format", choices=FORMATS, default="table", help="output format (default: table)"
    )


def beam_from_argument(path: str | None) -> Beam:
    """The beam named on the command line, or the built-in paper beam."""
    return paper_beam() if path is None else load_beam(path)


# Only ASCII digits: int() and float() also take other scripts' digits ("٣" is 3),
# underscores ("1_000") and words ("infinity"), none of which a command line means.
_ASCII_INT = re.compile(r"\+?[0-9]+")
_ASCII_FLOAT = re.compile(r"[+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?")

#: Most values an integer list (``--divisions 1-100``) may hold.
MAX_LIST = 1000


def _ascii_int(text: str) -> int:
    """``text`` as an int if it is ASCII digits (an optional +), else ValueError."""
    text = text.strip()
    if not _ASCII_INT.fullmatch(text):
        raise ValueError(text)
    return int(text)


def ascii_float(text: str) -> float:
    """``text`` as a float if it is an ASCII decimal number (1, 0.5, 2e-3), else ValueError."""
    text = text.strip()
    if not _ASCII_FLOAT.fullmatch(text):
        raise ValueError(text)
    return float(text)


def int_list(text: str) -> list[int]:
    """Parse ``"1,2,3"`` (also ``"1-5"`` ranges) into a list of positive integers."""
    values: list[int] = []
    for part in text.split(","):
        part = part.strip()
        try:
            if "-" in part[1:]:
                lo, hi = (_ascii_int(v) for v in part.split("-", 1))
                if hi - lo + 1 > MAX_LIST - len(values):
                    raise argparse.ArgumentTypeError(
                        f"expected at most {MAX_LIST} values, got {text!r}"
                    )
                values.extend(range(lo, hi + 1))
            else:
                values.append(_ascii_int(part))
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected comma-separated integers like 1,2,3, got {text!r}"
            ) from None
    if not values or min(values) < 1:
        raise argparse.ArgumentTypeError(f"expected integers >= 1, got {text!r}")
    if len(values) > MAX_LIST:
        raise argparse.ArgumentTypeError(f"expected at most {MAX_LIST} values, got {text!r}")
    return values


def positive_int(text: str) -> int:
    """An integer >= 1 written in ASCII digits."""
    try:
        value = _ascii_int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}")
    return value


def to_json(data: Any) -> str:
    """Strict JSON of ``data`` (`stepbeam._plain.plain`: NaN as null, inf as "inf")."""
    return json.dumps(plain(data), indent=2, allow_nan=False)


def to_csv(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    for row in rows:
        writer.writerow([repr(v) if isinstance(v, float) else v for v in row])
    return buffer.getvalue()


def to_table(header: Sequence[str], rows: Sequence[Sequence[str]], *, align: str = "") -> str:
    """A plain-text table; ``align`` gives '<' or '>' per column (default right)."""
    widths = [len(h) for h in header]
    for row in rows:
        widths = [max(w, len(c)) for w, c in zip(widths, row, strict=True)]
    aligns = list(align) + [">"] * (len(header) - len(align))
    lines = ["  ".join(f"{h:{a}{w}}" for h, a, w in zip(header, aligns, widths, strict=True))]
    lines.append("  ".join("-" * w for w in widths if w))
    for row in rows:
        lines.append("  ".join(f"{c:{a}{w}}" for c, a, w in zip(row, aligns, widths, strict=True)))
    return "\n".join(line.rstrip() for line in lines)


def fail(message: str) -> BeamError:
    """An input error for the command line (exit status 2)."""
    return BeamError(message)


class OutputError(Exception):
    """Output that could not be written (a full disk, a closed pipe): exit status 1."""


def write(text: str) -> None:
    """Print ``text`` (with a final newline) on standard output, flushed.

    Raises
    ------
    OutputError
        If standard output cannot be written (no space, an I/O error).
    """
    stream = sys.stdout
    if stream is None:
        raise OutputError("cannot write the output: standard output is closed")
    try:
        stream.write(text if text.endswith("\n") else text + "\n")
        stream.flush()
    except BrokenPipeError:
        raise
    except OSError as err:
        raise OutputError(f"cannot write the output ({err.strerror or err})") from None


def check_output_file(path: str | Path, what: str) -> Path:
    """Refuse, before any work, an output file that cannot be created or overwritten.

    Raises
    ------
    BeamError
        If the directory does not exist or is not writable, or ``path`` is a
        directory or a file that cannot be overwritten.
    """
    path = Path(path)
    folder = path.parent
    if path.is_dir():
        raise BeamError(f"{path}: cannot write the {what}: it is a directory")
    if not folder.is_dir():
        raise BeamError(f"{path}: cannot write the {what}: no directory {str(folder)!r}")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise BeamError(
            f"{path}: cannot write the {what}: directory {str(folder)!r} is not writable"
        )
    if path.exists() and not os.access(path, os.W_OK):
        raise BeamError(f"{path}: cannot write the {what}: the file is not writable")
    return path


# Method options on the command line: flag name -> (option name, methods it applies to).
_METHOD_FLAGS: dict[str, tuple[str, tuple[str, ...]]] = {
    "divisions": ("divisions", ("rmb",)),
    "disposition": ("disposition", ("rmb",)),
    "formulation": ("formulation", ("rmb",)),
    "elements": ("elements", ("fem",)),
    "mass": ("mass", ("fem",)),
    "tolerance": ("tolerance", ("exact",)),
}


def add_method_arguments(parser: argparse.ArgumentParser, *, divisions: bool = True) -> None:
    """The options of every method; each is passed on only when given."""
    group = parser.add_argument_group("method options")
    if divisions:
        group.add_argument(
            "--divisions",
            type=positive_int,
            default=None,
            help="rmb: divisions p of each segment (default 3, the paper's finest)",
        )
    group.add_argument(
        "--disposition",
        choices=("paper", "simpson"),
        default=None,
        help="rmb: particles of a division: paper = 5m/9, m/3, m/9 at l/4, 3l/4, l (default); "
        "simpson = m/6, 2m/3, m/6 at 0, l/2, l (the paper's ref. [6])",
    )
    group.add_argument(
        "--formulation",
        choices=("paper", "fast", "auto"),
        default=None,
        help="rmb: paper = the dense eqs. (9)-(15); fast = compliance sweeps and Lanczos; "
        "auto (default) = fast above a measured size",
    )
    if divisions:
        group.add_argument(
            "--elements",
            type=positive_int,
            default=None,
            help="fem: elements per segment (default 10)",
        )
    group.add_argument(
        "--mass",
        choices=("consistent", "lumped"),
        default=None,
        help="fem: mass matrix (default consistent)",
    )
    group.add_argument(
        "--tolerance",
        type=positive_float,
        default=None,
        help="exact: relative tolerance of each frequency (default 1e-12)",
    )


def positive_float(text: str) -> float:
    """A finite number > 0 written in ASCII (1, 0.5, 1e-6)."""
    try:
        value = ascii_float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number > 0, got {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"expected a number > 0, got {text!r}")
    return value


def method_options(args: argparse.Namespace, method: str) -> dict[str, Any]:
    """The method options given on the command line, checked against ``method``."""
    options: dict[str, Any] = {}
    for flag, (option, methods) in _METHOD_FLAGS.items():
        value = getattr(args, flag, None)
        if value is None:
            continue
        if method not in methods:
            raise fail(f"--{flag} applies to --method {' or '.join(methods)}, not {method!r}")
        options[option] = value
    return options


def describe_options(options: dict[str, Any]) -> str:
    return ", ".join(f"{k}={v}" for k, v in options.items())


def fmt(value: float, digits: int) -> str:
    """A number with ``digits`` significant digits, inf/nan spelled out."""
    if not math.isfinite(value):
        return str(value)
    return f"{value:.{digits}g}"
