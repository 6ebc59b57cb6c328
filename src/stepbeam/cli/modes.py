"""``stepbeam modes``: mode shapes sampled along the beam."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from ..analysis import METHODS, modal_analysis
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
    fixed,
    int_at_least,
    method_options,
    to_csv,
    to_json,
    to_table,
    units_object,
    write,
)
from .solve import warn_short_modes

_QUANTITIES = ("deflection", "slope", "bending_moment", "shear_force")
#: the unit of each sampled quantity of a mode scaled to a peak deflection of 1 m
#: (``normalization="max"``); with ``"mass"`` each is per sqrt(kg) of modal mass
_SHAPE_UNITS = {"deflection": "m", "slope": "rad", "bending_moment": "N*m", "shear_force": "N"}
_CSV_NAMES = {
    "deflection": "deflection", "slope": "slope", "bending_moment": "bending_moment_N_m",
    "shear_force": "shear_force_N",
}



#: the most sample points of `stepbeam modes` (4 quantities a mode and point)
MAX_POINTS = 100_001

def register(sub: Any) -> None:
    parser = sub.add_parser(
        "modes",
        help="mode shapes sampled along the beam",
        description="Mode shapes sampled at equally spaced points from x = 0 to L: deflection w, "
        "slope w', bending moment M = E I w'' and shear force V = dM/dx of each mode, scaled to "
        "unit maximum deflection (or unit modal mass with --normalization mass). Positions x "
        "are printed in the beam file's length unit or --units; the shapes are in SI: with the "
        "default normalization the mode is scaled to a peak deflection of 1 (m), so the "
        "deflection is relative to the peak, the slope in rad, M in N*m and V in N for that "
        "motion; with --normalization mass they are per sqrt(kg) of modal mass. The table "
        "(default) shows the deflections; --format csv (one row per mode and x) and --format "
        "json give all four quantities.",
    )
    add_beam_argument(parser)
    add_theory_argument(parser)
    parser.add_argument(
        "--method",
        choices=tuple(METHODS),
        default="exact",
        help="default: exact (continuous shapes)",
    )
    add_modes_argument(parser)
    add_units_argument(parser)
    parser.add_argument(
        "--points",
        type=int_at_least(2, MAX_POINTS),
        default=101,
        help=f"sample points along the beam, at most {MAX_POINTS} (default 101)",
    )
    add_method_arguments(parser)
    add_format_argument(parser)
    parser.set_defaults(run=run)


def sample(result: ModalResult, points: int) -> tuple[np.ndarray, list[dict[str, np.ndarray]]]:
    x = np.linspace(0.0, result.beam.length, points)
    shapes = [{q: getattr(shape, q)(x) for q in _QUANTITIES} for shape in result.shapes]
    return x, shapes


def format_modes(
    result: ModalResult, points: int, form: str, units: UnitSystem | None = None
) -> str:
    """The sampled mode shapes as a table (deflections), JSON or CSV (one row per mode and
    x); positions in ``units`` (default m), the shapes in SI."""
    units = units or UnitSystem()
    x, shapes = sample(result, points)
    xs = [units.from_si(float(v), "length") for v in x]
    if form == "json":
        data = result.to_dict()
        data["units"] = units_object(units, x=units.length, **_SHAPE_UNITS)
        data["x"] = xs
        for mode, values in zip(data["modes"], shapes, strict=True):
            mode.update({q: v.tolist() for q, v in values.items()})
        return to_json(data)
    if form == "csv":
        header = ["mode", "frequency_hz", f"x_{units.length}"]
        header += [_CSV_NAMES[q] for q in _QUANTITIES]
        rows = [
            [k + 1, float(result.frequency[k]), xi] + [float(s[q][i]) for q in _QUANTITIES]
            for k, s in enumerate(shapes)
            for i, xi in enumerate(xs)
        ]
        return to_csv(header, rows)
    beam = result.beam
    freq = ", ".join(f"{v:.6g}" for v in result.frequency)
    header = [f"x [{units.length}]"] + [f"w_{k + 1}" for k in range(len(shapes))]
    body = [
        [f"{xi:.6g}"] + [fixed(float(s["deflection"][i]), 6, " ") for s in shapes]
        for i, xi in enumerate(xs)
    ]
    return (
        f"{beam.title or 'beam'}\nmethod {result.method}: deflection of modes 1..{len(shapes)} "
        f"(f = {freq} Hz), normalization {result.info.options['normalization']}\n\n"
        + to_table(header, body)
    )


def run(args: argparse.Namespace) -> int:
    beam, units = beam_and_units(args.beam, args.units, args.theory)
    options = method_options(args, args.method)
    result = modal_analysis(beam, args.method, args.modes, **options)
    warn_short_modes(result, units)
    write(format_modes(result, args.points, args.format, units))
    return 0
