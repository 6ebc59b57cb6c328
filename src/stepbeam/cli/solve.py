"""``stepbeam solve``: natural frequencies of one beam by one method."""

from __future__ import annotations

import argparse
import warnings
from typing import Any

from ..analysis import DEFAULT_METHOD, METHODS, modal_analysis
from ..errors import PlausibilityWarning
from ..model import mode_warnings
from ..results import ModalResult
from ..units import UnitSystem
from ._common import (
    add_beam_argument,
    add_format_argument,
    add_method_arguments,
    add_modes_argument,
    add_theory_argument,
    add_units_argument,
    beam_and_units,
    describe_options,
    method_options,
    to_csv,
    to_json,
    to_table,
    units_object,
    write,
)

#: CSV columns of ``stepbeam solve --format csv``, with their units
CSV_COLUMNS = ("number", "omega_rad_s", "frequency_hz", "lambda", "rigid")


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "solve",
        help="natural frequencies of a beam",
        description="Natural frequencies of a beam: omega [rad/s], f [Hz] and the frequency "
        "coefficient lambda = (omega^2 rho1 A1 L^4 / (E1 I1))^(1/4). The beam file may be "
        "written in any units ([units] in the file); frequencies are always in Hz and rad/s.",
    )
    add_beam_argument(parser)
    add_theory_argument(parser)
    parser.add_argument(
        "--method", choices=tuple(METHODS), default=DEFAULT_METHOD,
        help=f"default: {DEFAULT_METHOD} (the transcendental solution)",
    )
    add_modes_argument(parser)
    add_units_argument(parser)
    add_method_arguments(parser)
    add_format_argument(parser)
    parser.set_defaults(run=run)


def format_result(result: ModalResult, form: str, units: UnitSystem | None = None) -> str:
    """The frequencies as a table, JSON (with a ``units`` object) or CSV (units in the
    column names); the beam's length is given in ``units`` (default m)."""
    units = units or UnitSystem()
    if form == "json":
        data = result.to_dict()
        data["units"] = units_object(units)
        data["length"] = units.from_si(result.beam.length, "length")
        return to_json(data)
    rows = [
        (k + 1, float(w), float(f), float(lam), bool(r))
        for k, (w, f, lam, r) in enumerate(
            zip(result.omega, result.frequency, result.lam, result.rigid, strict=True)
        )
    ]
    if form == "csv":
        return to_csv(CSV_COLUMNS, rows)
    info = result.info
    beam = result.beam
    head = [
        beam.title or "beam",
        f"L = {units.from_si(beam.length, 'length'):g} {units.length}, "
        f"{beam.n_segments} segment{'s' if beam.n_segments > 1 else ''}",
        f"method {result.method} ({describe_options(dict(info.options))}): "
        f"{info.degrees_of_freedom} degrees of freedom, {info.time:.3g} s",
        "",
    ]
    body = [
        (str(n), f"{lam:.10f}", f"{w:.10g}", f"{f:.10g}", "rigid" if r else "")
        for n, w, f, lam, r in rows
    ]
    table = to_table(("mode", "lambda", "omega [rad/s]", "f [Hz]", ""), body)
    return "\n".join(head) + "\n" + table.rstrip() + "\n"


def warn_short_modes(result: ModalResult, units: UnitSystem) -> None:
    """A `PlausibilityWarning` for modes shorter than a section is deep."""
    for text in mode_warnings(result.beam, result.omega, units):
        warnings.warn(text, PlausibilityWarning, stacklevel=2)


def run(args: argparse.Namespace) -> int:
    beam, units = beam_and_units(args.beam, args.units, args.theory)
    options = method_options(args, args.method)
    result = modal_analysis(beam, args.method, args.modes, **options)
    warn_short_modes(result, units)
    write(format_result(result, args.format, units))
    return 0
