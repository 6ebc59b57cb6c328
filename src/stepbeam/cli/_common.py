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
import warnings
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

from .._plain import csv_cell, plain
from ..analysis import DEFAULT_MODES, option_specs
from ..beamfile import load_beam_file, paper_beam
from ..errors import BeamError, PlausibilityWarning
from ..model import THEORIES, Beam
from ..model.plausibility import beam_warnings
from ..study.convergence import DEFAULT_STEPS
from ..units import LENGTH_UNITS, SYSTEMS, UnitSystem

FORMATS = ("table", "json", "csv")


def add_beam_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "beam",
        nargs="?",
        metavar="BEAM.toml",
        help="beam file (TOML); default: the paper's three-stepped cantilever",
    )


def add_modes_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--modes", type=positive_int, default=DEFAULT_MODES,
        help=f"number of modes, rigid-body modes first (default {DEFAULT_MODES})",
    )


def add_format_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--format", choices=FORMATS, default="table", help="output format (default: table)"
    )


def add_theory_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--theory", choices=THEORIES, default=None,
        help="beam theory: " + ", ".join(THEORIES) + " (default: the beam file's "
        "[model] theory, else euler-bernoulli)",
    )


def _loaded(path: str | None, theory: str | None) -> tuple[Beam, UnitSystem]:
    """The beam (in ``theory`` if given) and its declared units, checked for plausibility.

    ``--theory`` is a transformation of the beam (`Beam.with_theory`), so the
    plausibility warnings are those of the beam that is solved (silent on stubby
    segments in Timoshenko theory).
    """
    if path is None:
        beam, declared = paper_beam(), UnitSystem()
    else:
        beam, declared = load_beam_file(path, check=False)
    if theory is not None:
        try:
            beam = beam.with_theory(theory)  # type: ignore[arg-type]
        except BeamError as err:
            raise BeamError(f"{path or 'paper beam'}: --theory {theory}: {err}") from None
    if path is not None:
        for text in beam_warnings(beam, declared):
            warnings.warn(f"{path}: {text}", PlausibilityWarning, stacklevel=2)
    return beam, declared


def beam_from_argument(path: str | None, theory: str | None = None) -> Beam:
    """The beam named on the command line, or the built-in paper beam (in ``theory``)."""
    return _loaded(path, theory)[0]


#: what ``--units`` takes: a length unit, or a named system (its length unit)
UNIT_CHOICES = (*LENGTH_UNITS, *SYSTEMS)


def add_units_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--units", choices=UNIT_CHOICES, default=None, metavar="UNIT",
        help="length unit of printed positions: " + ", ".join(LENGTH_UNITS)
        + " (or a system: " + ", ".join(SYSTEMS) + "); default: the beam file's [units], "
        "else m. Frequencies are always in Hz and rad/s",
    )


def beam_and_units(
    path: str | None, units: str | None = None, theory: str | None = None
) -> tuple[Beam, UnitSystem]:
    """The beam named on the command line (or the paper beam) and the units to print in.

    ``units`` (``--units``) overrides the beam file's declared units; either way only the
    length unit is used for output (positions, abscissae). ``theory`` (``--theory``)
    overrides the file's ``[model] theory``.
    """
    beam, declared = _loaded(path, theory)
    if units is None:
        return beam, declared
    if units in SYSTEMS:
        return beam, UnitSystem.named(units)
    return beam, UnitSystem(units, declared.force, declared.mass)


def units_object(units: UnitSystem, **extra: str) -> dict[str, str]:
    """The ``units`` object of JSON output: the unit of each quantity printed."""
    return {
        "omega": "rad/s", "frequency": "Hz", "lambda": "1", "time": "s",
        "length": units.length, **extra,
    }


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


def int_at_least(minimum: int, maximum: int | None = None) -> Callable[[str], int]:
    """An argparse type: an integer >= ``minimum`` (and <= ``maximum``) in ASCII digits."""

    def parse(text: str) -> int:
        try:
            value = _ascii_int(text)
        except ValueError:
            value = minimum - 1
        if value < minimum or (maximum is not None and value > maximum):
            wanted = f">= {minimum}" if maximum is None else f"from {minimum} to {maximum}"
            raise argparse.ArgumentTypeError(f"expected an integer {wanted}, got {text!r}")
        return value

    parse.__name__ = f"int_at_least_{minimum}"  # (argparse names the type in messages)
    return parse


#: an integer >= 1 (`int_at_least`)
positive_int = int_at_least(1)


def to_json(data: Any) -> str:
    """Strict JSON of ``data`` (`stepbeam._plain.plain`: NaN as null, inf as "inf")."""
    return json.dumps(plain(data), indent=2, allow_nan=False)


def to_csv(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    """CSV text, every cell by `stepbeam._plain.csv_cell`."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    for row in rows:
        writer.writerow([csv_cell(v) for v in row])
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


def add_method_arguments(
    parser: argparse.ArgumentParser, *, exclude: Iterable[str] = ()
) -> None:
    """A flag for every keyword option of every method (`stepbeam.analysis.option_specs`).

    Each flag takes the option's type or closed vocabulary, says which methods take it
    and its default, and is passed on only when given (the method's default applies).
    """
    group = parser.add_argument_group("method options")
    for spec in option_specs().values():
        if spec.name in exclude:
            continue
        kwargs: dict[str, Any] = {"default": None, "dest": spec.name}
        if spec.choices is not None:
            kwargs["choices"] = spec.choices
        else:
            kwargs["type"] = {int: positive_int, float: positive_float}[spec.kind]
            kwargs["metavar"] = {int: "N", float: "X"}[spec.kind]
        takers = "every method" if len(spec.methods) > 1 else spec.methods[0]
        text = spec.help[:1].lower() + spec.help[1:]
        help_text = f"{takers}: {text} (default {spec.default})"
        group.add_argument(f"--{spec.name.replace('_', '-')}", help=help_text.replace("%", "%%"),
                           **kwargs)


def positive_float(text: str) -> float:
    """A finite number > 0 written in ASCII (1, 0.5, 1e-6)."""
    try:
        value = ascii_float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number > 0, got {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"expected a number > 0, got {text!r}")
    return value


def add_refinement_arguments(parser: argparse.ArgumentParser) -> None:
    """The rows of a convergence study: ``--divisions`` (rmb) and ``--elements`` (fem) lists."""
    for name in ("divisions", "elements"):
        spec = option_specs()[name]
        parser.add_argument(
            f"--{name}", type=int_list, default=None, metavar="N1,N2,...", dest=f"{name}_list",
            help=f"{' and '.join(spec.methods)}: the {name} per segment of the rows, e.g. "
            f"1,2,4,8 or 1-5 (default {','.join(map(str, DEFAULT_STEPS[spec.methods[0]]))})",
        )


def refinement(args: argparse.Namespace, method: str) -> dict[str, Any]:
    """The rows given for ``method``'s convergence study, as its keyword (``divisions`` for
    rmb, ``elements`` for fem); a list given for the other method is refused."""
    return refinement_by_method(args, (method,))[method]


def refinement_by_method(
    args: argparse.Namespace, methods: Sequence[str]
) -> dict[str, dict[str, Any]]:
    """The rows of each method's convergence study; a list no chosen method takes is refused."""
    out: dict[str, dict[str, Any]] = {m: {} for m in methods}
    for name in ("divisions", "elements"):
        value = getattr(args, f"{name}_list", None)
        if value is not None:
            for m in _takers(name, methods):
                out[m][name] = value
    return out


def _takers(name: str, methods: Sequence[str]) -> list[str]:
    """The methods among ``methods`` that take option ``name``, or a `BeamError`."""
    spec = option_specs()[name]
    takers = [m for m in methods if m in spec.methods]
    if not takers:
        raise fail(
            f"--{name.replace('_', '-')} applies to --method {' or '.join(spec.methods)}, "
            f"not {' or '.join(map(repr, methods))}"
        )
    return takers


def method_options(args: argparse.Namespace, method: str) -> dict[str, Any]:
    """The method options given on the command line, checked against ``method``."""
    return options_by_method(args, (method,))[method]


def options_by_method(
    args: argparse.Namespace, methods: Sequence[str]
) -> dict[str, dict[str, Any]]:
    """The method options given on the command line, split by the methods that take them."""
    options: dict[str, dict[str, Any]] = {m: {} for m in methods}
    for spec in option_specs().values():
        value = getattr(args, spec.name, None)
        if value is None:
            continue
        for m in _takers(spec.name, methods):
            options[m][spec.name] = value
    return options


def describe_options(options: dict[str, Any]) -> str:
    return ", ".join(f"{k}={v}" for k, v in options.items())


def fixed(value: float, decimals: int, sign: str = "") -> str:
    """``value`` with ``decimals`` decimals, never ``-0.000``: a value that rounds to zero
    is printed as zero."""
    text = f"{value:{sign}.{decimals}f}"
    if math.isfinite(value) and float(text) == 0.0:
        text = f"{0.0:{sign}.{decimals}f}"
    return text


def fmt(value: float, digits: int) -> str:
    """A number with ``digits`` significant digits, inf/nan spelled out."""
    if not math.isfinite(value):
        return str(value)
    return f"{value:.{digits}g}"
