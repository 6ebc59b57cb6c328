"""``stepbeam report``: a design note (exact method) or a study of all methods, HTML or MD."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from ._common import (
    OutputError,
    add_beam_argument,
    add_modes_argument,
    add_theory_argument,
    beam_from_argument,
    check_output_file,
    fail,
    int_list,
    positive_int,
    write,
)


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "report",
        help="write a report (HTML or Markdown) on a beam: a design note, or a study of "
        "every method",
        description="Write a report on a beam. --kind design (default): a design note with "
        "a header (input file and its SHA-256, date, version), the beam, the exact "
        "frequencies in Hz with their accuracy, the assumptions and limits (slenderness of "
        "each segment) and the mode shapes, one panel per mode. --kind study: the "
        "frequencies by the exact, RMB and FEM methods side by side, a convergence study "
        "like Table 1 of Salinic & Nikolic (2013), and figures. FILE.html gives one "
        "self-contained page (figures inline, a print style); FILE.md gives Markdown with "
        "the figures as SVG files beside it.",
    )
    add_beam_argument(parser)
    add_theory_argument(parser)
    parser.add_argument("-o", "--output", required=True, metavar="FILE",
                        help="report file: .html or .md")
    add_modes_argument(parser)
    parser.add_argument("--kind", choices=("design", "study"), default="design",
                        help="design: a design note on the exact solution (default); "
                        "study: every method side by side and their convergence")
    parser.add_argument("--divisions", type=positive_int, default=3,
                        help="study: rmb divisions per segment for the frequencies and modes "
                        "(default 3)")
    parser.add_argument("--elements", type=positive_int, default=10,
                        help="study: fem elements per segment for the frequencies and modes "
                        "(default 10)")
    parser.add_argument("--study-divisions", type=int_list, default=[1, 2, 3], metavar="LIST",
                        help="study: rmb divisions of the convergence study (default 1,2,3)")
    parser.add_argument("--study-elements", type=int_list, default=[1, 2, 4, 8], metavar="LIST",
                        help="study: fem elements per segment of the convergence study "
                        "(default 1,2,4,8)")
    parser.add_argument("--no-figures", action="store_true", help="leave the figures out")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from ..post._mpl import require_matplotlib
    from ..post.report import report_format, write_report

    try:
        form = report_format(args.output)
    except ValueError as err:
        raise fail(str(err)) from None
    # before the work (a report takes a while): the file, and the figures a Markdown report
    # writes beside it, can be written
    check_output_file(args.output, "report")
    if form == "markdown" and not args.no_figures:
        from pathlib import Path

        path = Path(args.output)
        names = ("beam", "modes") if args.kind == "design" else ("beam", "modes", "convergence")
        for name in names:
            check_output_file(path.with_name(f"{path.stem}-{name}.svg"), "figure")
    figures = not args.no_figures
    if figures:
        try:
            require_matplotlib()
        except ImportError as err:
            print(f"stepbeam: warning: the report has no figures: {err}", file=sys.stderr)
    beam = beam_from_argument(args.beam, args.theory)
    try:
        written = write_report(
            beam, args.output, kind=args.kind, source=args.beam,
            n_modes=args.modes, divisions=args.divisions,
            elements=args.elements, study_divisions=args.study_divisions,
            study_elements=args.study_elements, figures=figures,
        )
    except OSError as err:  # checked before, so a failure while writing (a full disk)
        raise OutputError(f"{err.filename or args.output}: cannot write the report "
                          f"({err.strerror or err})") from None
    extra = f" and {len(written) - 1} figure file(s)" if len(written) > 1 else ""
    write(f"wrote {written[0]}{extra}")
    return 0
