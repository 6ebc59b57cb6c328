"""``stepbeam convergence``: the paper's Table 1 for any beam, method and divisions."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ..study.convergence import ConvergenceStudy, convergence_study
from ._common import (
    add_beam_argument,
    add_format_argument,
    add_method_arguments,
    add_modes_argument,
    add_refinement_arguments,
    add_theory_argument,
    beam_from_argument,
    int_at_least,
    method_options,
    refinement,
    to_csv,
    to_json,
    to_table,
    write,
)


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "convergence",
        help="Table 1 of the paper: lambda against divisions, with errors",
        description="Frequency coefficients for each number of divisions per segment, with the "
        "error of eq. (16), (approximate / exact - 1) * 100 %, against the exact solution, the "
        "observed order of convergence and a Richardson-extrapolated row. With no arguments it "
        "prints Table 1 of Salinic & Nikolic (2013).",
    )
    add_beam_argument(parser)
    add_theory_argument(parser)
    parser.add_argument("--method", choices=("rmb", "fem"), default="rmb", help="default: rmb")
    add_refinement_arguments(parser)
    add_modes_argument(parser)
    parser.add_argument(
        "--digits",
        type=int_at_least(1, 15),
        default=5,
        help="decimals of lambda in the table, 1 to 15 (default 5, as in the paper)",
    )
    parser.add_argument(
        "--no-exact", action="store_true", help="skip the exact reference (orders from differences)"
    )
    add_method_arguments(parser, exclude=("divisions", "elements"))
    add_format_argument(parser)
    parser.set_defaults(run=run)


def _err(value: float) -> str:
    """An error in percent to 2 significant digits, trailing zeros kept (1.0%, -10%)."""
    return f"{value:#.2g}".rstrip(".") + "%"


def format_study(study: ConvergenceStudy, form: str, digits: int) -> str:
    if form == "json":
        data = study.to_dict()
        data["units"] = {"lambda": "1", "error_percent": "%", "time": "s"}
        return to_json(data)
    n = study.n_modes
    errors = study.error_percent
    rich = study.richardson
    rich_err = study.richardson_error_percent
    if form == "csv":
        header = ["divisions", "degrees_of_freedom", "time_s"]
        header += [f"lambda_{k + 1}" for k in range(n)] + [
            f"error_percent_{k + 1}" for k in range(n)
        ]
        rows: list[list[Any]] = []
        for i, p in enumerate(study.divisions):
            errs = list(errors[i]) if errors is not None else [""] * n
            rows.append(
                [int(p), int(study.degrees_of_freedom[i]), float(study.times[i])]
                + [float(v) for v in study.lam[i]]
                + errs
            )
        if study.exact is not None:
            rows.append(["exact", "", ""] + [float(v) for v in study.exact] + [0.0] * n)
        if rich is not None:
            flags = study.richardson_flags or (None,) * n
            errs = list(rich_err) if rich_err is not None else [""] * n
            rows.append(
                ["richardson", "", ""]
                + [float(v) if f is None else "" for v, f in zip(rich, flags, strict=True)]
                + [e if f is None else "" for e, f in zip(errs, flags, strict=True)]
            )
        return to_csv(header, rows)

    unit = "divisions" if study.method == "rmb" else "elements"
    body = []
    for i, p in enumerate(study.divisions):
        cells = [
            f"{study.lam[i, k]:.{digits}f}"
            + (f" ({_err(errors[i, k])})" if errors is not None else "")
            for k in range(n)
        ]
        body.append([str(int(p)), str(int(study.degrees_of_freedom[i])), *cells])
    if study.exact is not None:
        body.append(["exact", "", *[f"{v:.{digits}f}" for v in study.exact]])
    flags = study.richardson_flags or (None,) * n
    if rich is not None:
        cells = [
            "n/a *"
            if flags[k] is not None
            else f"{rich[k]:.{digits}f}"
            + (f" ({_err(rich_err[k])})" if rich_err is not None else "")
            for k in range(n)
        ]
        body.append(["Richardson", "", *cells])
    header = [unit, "dofs", *[f"lambda_{k + 1}" for k in range(n)]]
    lines = [
        study.beam.title or "beam",
        f"method {study.method}: frequency coefficients lambda_i = "
        "(omega_i^2 rho1 A1 L^4 / (E1 I1))^(1/4)"
        + (", error = (approximate / exact - 1) * 100 %" if errors is not None else ""),
        "",
        to_table(header, body, align="><" + "<" * n),
        "",
    ]
    orders = study.observed_order
    lines.append(
        "observed order of convergence (finest rows): "
        + ", ".join("n/a" if o != o else f"{o:.2f}" for o in orders)
    )
    if rich is not None:
        p_c, p_f = int(study.divisions[-2]), int(study.divisions[-1])
        lines.append(
            f"Richardson row: order {study.richardson_order} extrapolation of "
            f"{unit} {p_c} and {p_f}"
        )
        for k, reason in enumerate(flags):
            if reason is not None:
                lines.append(f"* mode {k + 1}: no Richardson value: {reason}")
    if study.exact is not None:
        lines.append("exact: transcendental solution (dynamic stiffness, Wittrick-Williams count)")
    return "\n".join(lines) + "\n"


def run(args: argparse.Namespace) -> int:
    beam = beam_from_argument(args.beam, args.theory)
    options = method_options(args, args.method)
    progress = None
    if sys.stderr.isatty():

        def progress(row: int, total: int, p: int) -> None:
            end = "\n" if row == total else ""
            print(
                f"\rconvergence: row {row}/{total} ({p} per segment) done",
                end=end,
                file=sys.stderr,
                flush=True,
            )

    study = convergence_study(
        beam,
        args.method,
        args.modes,
        reference=not args.no_exact,
        progress=progress,
        **refinement(args, args.method),
        **options,
    )
    write(format_study(study, args.format, args.digits))
    return 0
