"""``stepbeam plot {beam,modes,convergence,load-frequency,sweep}``: a figure file."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ..analysis import DEFAULT_METHOD, METHODS, modal_analysis
from ..model import Beam
from ._common import (
    OutputError,
    add_beam_argument,
    add_method_arguments,
    add_modes_argument,
    add_refinement_arguments,
    ascii_float,
    beam_from_argument,
    check_output_file,
    fail,
    method_options,
    options_by_method,
    positive_float,
    positive_int,
    refinement_by_method,
    write,
)

_APPROXIMATE = tuple(m for m in METHODS if m != "exact")


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "plot",
        help="draw the beam, its mode shapes or a convergence study to a PNG/SVG/PDF file",
        description="Draw a figure to FILE; the format follows its extension (.png, .svg, "
        ".pdf). Needs matplotlib (pip install 'stepbeam[plot]').",
    )
    kinds = parser.add_subparsers(dest="figure", metavar="FIGURE", required=True)

    beam = kinds.add_parser("beam", help="the beam to scale: segments, supports, attachments",
                            description="The beam drawn to scale (section depth magnified).")
    _common_arguments(beam)
    beam.set_defaults(run=_run_beam)

    modes = kinds.add_parser(
        "modes", help="mode shapes: exact curves with the RMB particles and FEM nodes",
        description="Mode shapes: the exact continuous shapes, with the discrete points of "
        "the approximate methods (RMB particles, FEM nodes) drawn on them.",
    )
    _common_arguments(modes)
    add_modes_argument(modes)
    modes.add_argument("--methods", type=_modes_method_list, default=list(_APPROXIMATE),
                       help="methods whose points are drawn on the exact curves (default "
                       f"{','.join(_APPROXIMATE)}); 'exact' alone draws the curves only")
    modes.add_argument("--panels", action="store_true", help="one panel per mode")
    modes.add_argument("--lambda", dest="lam", action="store_true",
                       help="also give the frequency coefficient lambda in the legend "
                       "(frequencies in Hz are always given)")
    add_method_arguments(modes)
    modes.set_defaults(run=_run_modes)

    conv = kinds.add_parser(
        "convergence", help="log-log error of lambda against degrees of freedom",
        description="Convergence of the approximate methods: |error| of the frequency "
        "coefficients against the exact ones, against the degrees of freedom.",
    )
    _common_arguments(conv)
    add_modes_argument(conv)
    conv.add_argument("--methods", type=_method_list, default=list(_APPROXIMATE),
                      help=f"methods studied (default {','.join(_APPROXIMATE)})")
    add_refinement_arguments(conv)
    add_method_arguments(conv, exclude=("divisions", "elements"))
    conv.set_defaults(run=_run_convergence)

    loaded = kinds.add_parser(
        "load-frequency", help="natural frequencies against the load factor, up to buckling",
        description="The first natural frequencies against the load factor lambda (every "
        "axial force of the beam, gravity included, times lambda), from 0 to the first "
        "critical load factor, where the first frequency falls to zero.",
    )
    _common_arguments(loaded)
    loaded.add_argument("--method", choices=tuple(METHODS), default=DEFAULT_METHOD,
                        help=f"default: {DEFAULT_METHOD}")
    add_modes_argument(loaded)
    loaded.add_argument("--levels", type=positive_int, default=50,
                        help="number of load factors (default 50)")
    loaded.add_argument("--max-factor", type=positive_float, default=None, metavar="X",
                        help="largest load factor (default: the critical one; needed for a "
                        "beam in tension only)")
    add_method_arguments(loaded)
    loaded.set_defaults(run=_run_load_frequency)

    _register_sweep(kinds)


def _common_arguments(parser: argparse.ArgumentParser) -> None:
    add_beam_argument(parser)
    parser.add_argument("-o", "--output", required=True, metavar="FILE",
                        help="figure file: .png, .svg or .pdf")
    parser.add_argument("--size", type=_size, default=None, metavar="WxH",
                        help="figure size in inches, e.g. 8x4.5 (default: the figure's own)")
    parser.add_argument("--dpi", type=_dpi, default=150.0,
                        help=f"PNG resolution, up to {MAX_DPI:g} (default 150)")


def _method_list(text: str) -> list[str]:
    names = [part.strip() for part in text.split(",") if part.strip()]
    bad = [n for n in names if n not in _APPROXIMATE]
    if not names or bad:
        raise argparse.ArgumentTypeError(
            f"expected a comma-separated list of {', '.join(_APPROXIMATE)}, got {text!r}"
        )
    return list(dict.fromkeys(names))


def _modes_method_list(text: str) -> list[str]:
    names = [part.strip() for part in text.split(",") if part.strip()]
    bad = [n for n in names if n not in METHODS]
    if not names or bad:
        raise argparse.ArgumentTypeError(
            f"expected a comma-separated list of {', '.join(METHODS)}, got {text!r}"
        )
    return list(dict.fromkeys(names))


def _size(text: str) -> tuple[float, float]:
    try:
        width, height = (ascii_float(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected WxH in inches like 8x4.5, got {text!r}"
        ) from None
    if not (MIN_INCHES <= width <= 100 and MIN_INCHES <= height <= 100):
        raise argparse.ArgumentTypeError(
            f"expected sizes in [{MIN_INCHES:g}, 100] inches, got {text!r}"
        )
    return width, height


#: Resolution [dots per inch], figure sides [inches] and pixels along a side of a figure:
#: the ranges accepted (below them matplotlib and its fonts cannot draw a figure)
MIN_DPI, MAX_DPI = 10.0, 1200.0
MIN_INCHES = 1.0
MIN_PIXELS, MAX_PIXELS = 50, 16000


def _dpi(text: str) -> float:
    value = positive_float(text)
    if not MIN_DPI <= value <= MAX_DPI:
        raise argparse.ArgumentTypeError(
            f"expected a number from {MIN_DPI:g} to {MAX_DPI:g}, got {text!r}"
        )
    return value


def _check_pixels(size: tuple[float, float], dpi: float) -> None:
    pixels = max(size) * dpi
    least = min(size) * dpi
    if pixels > MAX_PIXELS or least < MIN_PIXELS:
        raise fail(
            f"--size {size[0]:g}x{size[1]:g} at --dpi {dpi:g} is {least:.0f} by {pixels:.0f} "
            f"pixels; each side must have {MIN_PIXELS} to {MAX_PIXELS}"
        )


def _prepare(args: argparse.Namespace) -> tuple[Beam, Path]:
    """Check the output name and matplotlib before any work; read the beam."""
    from ..post._mpl import figure_format, require_matplotlib

    try:
        figure_format(args.output)
        require_matplotlib()
    except (ValueError, ImportError) as err:
        raise fail(str(err)) from None
    check_output_file(args.output, "figure")
    if args.size is not None:
        _check_pixels(args.size, args.dpi)
    return beam_from_argument(args.beam), Path(args.output)


def _finish(fig: Any, path: Path, args: argparse.Namespace) -> int:
    from ..post._mpl import save_figure

    if args.size is not None:
        fig.set_size_inches(*args.size)
    _check_pixels(tuple(fig.get_size_inches()), args.dpi)
    try:
        save_figure(fig, path, dpi=args.dpi)
    except OSError as err:  # checked before, so a failure while writing (a full disk)
        raise OutputError(f"{path}: cannot write the figure ({err.strerror or err})") from None
    write(f"wrote {path}")
    return 0


def _run_beam(args: argparse.Namespace) -> int:
    beam, path = _prepare(args)
    from ..post.plots import beam_plot

    return _finish(beam_plot(beam), path, args)


def _run_modes(args: argparse.Namespace) -> int:
    beam, path = _prepare(args)
    from ..post.plots import mode_shapes_plot

    options = options_by_method(args, args.methods)
    results = {m: modal_analysis(beam, m, args.modes, **options[m]) for m in args.methods}
    marked = [results[m] for m in args.methods if m != "exact"]
    if marked:
        fig = mode_shapes_plot(marked[0], others=marked[1:],
                               reference=results.get("exact", "exact"),
                               panels=args.panels, lam=args.lam)
    else:  # the exact curves only
        fig = mode_shapes_plot(results["exact"], panels=args.panels, lam=args.lam,
                               markers=False)
    return _finish(fig, path, args)


def _run_convergence(args: argparse.Namespace) -> int:
    beam, path = _prepare(args)
    from ..post.plots import convergence_plot
    from ..study.convergence import convergence_study

    options = options_by_method(args, args.methods)
    rows = refinement_by_method(args, args.methods)
    studies = [
        convergence_study(beam, method, args.modes, **rows[method], **options[method])
        for method in args.methods
    ]
    return _finish(convergence_plot(studies), path, args)



def _run_load_frequency(args: argparse.Namespace) -> int:
    beam, path = _prepare(args)
    from ..post.plots import load_frequency_plot
    from ..study.load_frequency import load_frequency_curve

    curve = load_frequency_curve(
        beam, args.method, args.modes, levels=args.levels, max_factor=args.max_factor,
        **method_options(args, args.method),
    )
    return _finish(load_frequency_plot(curve), path, args)


def _register_sweep(kinds: Any) -> None:
    from ..post.sweep_plots import SWEEP_KINDS

    sweep = kinds.add_parser(
        "sweep", help="a design study's results: a frequency against a parameter, histogram",
        description="The results of `stepbeam sweep` (a .parquet or .csv folder): lines of a "
        "frequency against a parameter for a grid study, a histogram for a random one, or a "
        "scatter matrix of the parameters and the frequency (--kind matrix).",
    )
    sweep.add_argument("results", metavar="RESULTS", help="the study's output folder")
    sweep.add_argument("-o", "--output", required=True, metavar="FILE",
                       help="figure file: .png, .svg or .pdf")
    sweep.add_argument("--x", default=None, metavar="PARAM",
                       help="the parameter on the x axis of lines (default: the first)")
    sweep.add_argument("--y", default="f1", metavar="FK",
                       help="the frequency: f1, f2, ... (default f1)")
    sweep.add_argument("--kind", choices=SWEEP_KINDS, default=None,
                       help="lines (default for grids), histogram (default for random "
                       "studies) or matrix")
    sweep.add_argument("--size", type=_size, default=None, metavar="WxH",
                       help="figure size in inches, e.g. 8x4.5 (default: the figure's own)")
    sweep.add_argument("--dpi", type=_dpi, default=150.0,
                       help=f"PNG resolution, up to {MAX_DPI:g} (default 150)")
    sweep.set_defaults(run=_run_sweep)


def _run_sweep(args: argparse.Namespace) -> int:
    from ..post._mpl import figure_format, require_matplotlib
    from ..post.sweep_plots import sweep_plot
    from ..study.design import StudyResult

    try:
        figure_format(args.output)
        require_matplotlib()
    except (ValueError, ImportError) as err:
        raise fail(str(err)) from None
    check_output_file(args.output, "figure")
    if args.size is not None:
        _check_pixels(args.size, args.dpi)
    try:
        result = StudyResult.read(args.results)
    except ImportError as err:
        raise fail(str(err)) from None
    fig = sweep_plot(result, args.y, x=args.x, kind=args.kind)
    return _finish(fig, Path(args.output), args)
