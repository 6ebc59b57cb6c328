"""``stepbeam solve``: natural frequencies of one beam by one method."""

from __future__ import annotations

import argparse
from typing import Any

from ..analysis import METHODS, modal_analysis
from ..results import ModalResult
from ._common import (
    add_beam_argument,
    add_format_argument,
    add_method_arguments,
    add_modes_argument,
    beam_from_argument,
    describe_options,
    method_options,
    to_csv,
    to_json,
    to_table,
    write,
)


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "solve",
        help="natural frequencies of a beam",
        description="Natural frequencies of a beam: omega [rad/s], f [Hz] and the frequency "
        "coefficient lambda = (omega^2 rho1 A1 L^4 / (E1 I1))^(1/4).",
    )
    add_beam_argument(parser)
    parser.add_argument("--method", choices=tuple(METHODS), default="rmb", help="default: rmb")
    add_modes_argument(parser)
    add_method_arguments(parser)
    add_format_argument(parser)
    parser.set_defaults(run=run)


def format_result(result: ModalResult, form: str) -> str:
    if form == "json":
        return to_json(result.to_dict())
    rows = [
        (k + 1, float(w), float(f), float(lam), bool(r))
        for k, (w, f, lam, r) in enumerate(
            zip(result.omega, result.frequency, result.lam, result.rigid, strict=True)
        )
    ]
    if form == "csv":
        return to_csv(("number", "omega", "frequency", "lambda", "rigid"), rows)
    info = result.info
    head = [
        result.beam.title or "beam",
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


def run(args: argparse.Namespace) -> int:
    beam = beam_from_argument(args.beam)
    options = method_options(args, args.method)
    result = modal_analysis(beam, args.method, args.modes, **options)
    write(format_result(result, args.format))
    return 0
