"""``stepbeam modes``: mode shapes sampled along the beam."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

from ..analysis import METHODS, modal_analysis
from ..results import ModalResult
from ._common import (
    add_beam_argument,
    add_format_argument,
    add_method_arguments,
    add_modes_argument,
    beam_from_argument,
    fail,
    method_options,
    positive_int,
    to_csv,
    to_json,
    to_table,
    write,
)

_QUANTITIES = ("deflection", "slope", "bending_moment", "shear_force")


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "modes",
        help="mode shapes sampled along the beam",
        description="Mode shapes sampled at equally spaced points from x = 0 to L: deflection w, "
        "slope w', bending moment M = E I w'' and shear force V = dM/dx of each mode, scaled to "
        "unit maximum deflection (or unit modal mass with --normalization mass).",
    )
    add_beam_argument(parser)
    parser.add_argument(
        "--method",
        choices=tuple(METHODS),
        default="exact",
        help="default: exact (continuous shapes)",
    )
    add_modes_argument(parser)
    parser.add_argument(
        "--points",
        type=positive_int,
        default=101,
        help="sample points along the beam (default 101)",
    )
    add_method_arguments(parser)
    add_format_argument(parser)
    parser.set_defaults(run=run)


def sample(result: ModalResult, points: int) -> tuple[np.ndarray, list[dict[str, np.ndarray]]]:
    x = np.linspace(0.0, result.beam.length, points)
    shapes = [{q: getattr(shape, q)(x) for q in _QUANTITIES} for shape in result.shapes]
    return x, shapes


def run(args: argparse.Namespace) -> int:
    if args.points < 2:
        raise fail(f"--points must be at least 2, got {args.points}")
    beam = beam_from_argument(args.beam)
    options = method_options(args, args.method)
    result = modal_analysis(beam, args.method, args.modes, **options)
    x, shapes = sample(result, args.points)
    if args.format == "json":
        data = result.to_dict()
        data["x"] = x.tolist()
        for mode, values in zip(data["modes"], shapes, strict=True):
            mode.update({q: v.tolist() for q, v in values.items()})
        write(to_json(data))
    elif args.format == "csv":
        header = ["x"] + [f"mode{k + 1}_{q}" for k in range(len(shapes)) for q in _QUANTITIES]
        rows = [
            [float(xi)] + [float(s[q][i]) for s in shapes for q in _QUANTITIES]
            for i, xi in enumerate(x)
        ]
        write(to_csv(header, rows))
    else:
        lam = ", ".join(f"{v:.6f}" for v in result.lam)
        header = ["x [m]"] + [f"w_{k + 1}" for k in range(len(shapes))]
        body = [
            [f"{xi:.6g}"] + [f"{s['deflection'][i]: .6f}" for s in shapes] for i, xi in enumerate(x)
        ]
        write(
            f"{beam.title or 'beam'}\nmethod {result.method}: deflection of modes 1..{len(shapes)} "
            f"(lambda = {lam}), normalization {result.info.options['normalization']}\n\n"
            + to_table(header, body)
        )
    return 0
