"""Figures: the beam, its mode shapes, and the convergence of the approximate methods.

Every function draws on ``ax`` (or on a new figure when ``ax`` is None) and
returns the `matplotlib.figure.Figure`; none calls ``plt.show()``. matplotlib
is imported only inside the functions (install it with ``pip install
'stepbeam[plot]'``); without it they raise ImportError with that advice.

References
----------
S. Salinic, A. Nikolic, On the free vibration of a multiple-stepped cantilever
beam, 4th Serbian Congress on Theoretical and Applied Mechanics, 2013.
S. Naguleswaran, Vibration of an Euler-Bernoulli beam on elastic end supports
and with up to three step changes in cross-section, Int. J. Mech. Sci. 44
(2002) 2541-2555.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, Literal, Protocol

import numpy as np

from .._plain import error_percent
from ..errors import BeamError, SolverError, check_instance
from ..model import Beam
from ..results import ModalResult, ModeShape
from ._mpl import new_axes, new_figure, root_figure
from ._symbols import INK, STEEL_FILL, Drawing, support_label

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..study.load_frequency import LoadFrequencyCurve

__all__ = [
    "beam_plot",
    "convergence_plot",
    "fit_title",
    "load_frequency_plot",
    "mode_shapes_plot",
]

#: Marker of each method's discrete points on the mode shapes and convergence lines.
MARKERS = {"rmb": "o", "fem": "s", "exact": "D"}
#: How each method calls its discrete points.
POINT_NAMES = {"rmb": "particles", "fem": "nodes"}
_COLORS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2",
           "#17becf")


def _color(k: int) -> str:
    return _COLORS[k % len(_COLORS)]


#: A beam's title in a figure: at most this many lines of this many characters.
TITLE_LINES, TITLE_WIDTH = 2, 90


def figure_title(title: str, default: str = "Beam") -> str:
    """``title`` wrapped to `TITLE_LINES` lines of `TITLE_WIDTH` characters, cut with "…".

    Only the first few hundred characters are looked at, so any title takes the
    same time (matplotlib lays text out in time growing with its length). A
    ``$`` is drawn as itself, not as the start of matplotlib's mathtext.

    >>> [len(line) for line in figure_title("x" * 1000).splitlines()]
    [90, 90]
    """
    import textwrap

    text = " ".join((title or default)[: TITLE_LINES * TITLE_WIDTH + 1].split())
    lines = textwrap.wrap(text, TITLE_WIDTH, break_long_words=True) or [default]
    shown = lines[:TITLE_LINES]
    if len(lines) > TITLE_LINES or len(title) > TITLE_LINES * TITLE_WIDTH:
        shown[-1] = shown[-1][: TITLE_WIDTH - 1].rstrip() + "…"
    return "\n".join(shown).replace("$", r"\$")  # a title's "$" is not mathtext


# ---------------------------------------------------------------------------- beam
def beam_plot(beam: Beam, ax: Axes | None = None, *, depth_scale: float | None = None) -> Figure:
    """Draw the beam to scale: segments, supports, springs, masses and dimensions.

    Parameters
    ----------
    beam : Beam
        The beam.
    ax : matplotlib Axes, optional
        Where to draw; a new figure when None.
    depth_scale : float, optional
        Drawn depth per real section depth [-]; by default the deepest section
        is drawn 8 % of the length deep. The factor is printed under the title.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Symbols: a hatched wall for a clamped end, a triangle on hatched ground for
    a pinned end or a rigid intermediate support, an end plate on two rollers
    against a wall for a sliding (guided) end, a zig-zag for a translational
    spring, a spiral for a rotational spring, a block for a point mass.

    Examples
    --------
    >>> from stepbeam import paper_beam
    >>> fig = beam_plot(paper_beam())
    >>> fig.axes[0].get_title(loc="left")
    'Three-stepped cantilever (Salinic & Nikolic 2013)'
    """
    check_instance("beam", beam, Beam)
    created = ax is None
    fig, ax = new_axes(ax, (8.0, 3.2))
    length = beam.length
    deepest = max(s.section.depth for s in beam.segments)
    scale = depth_scale if depth_scale is not None else 0.08 * length / deepest
    if not (scale > 0 and math.isfinite(scale)):
        raise ValueError(f"depth_scale must be a finite number > 0, got {depth_scale!r}")
    draw = Drawing(ax, beam, scale)

    from matplotlib.patches import Rectangle as RectanglePatch

    margin = 0.03 * length
    draw.line([-margin, length + margin], [0.0, 0.0], lw=0.6, color="0.55", ls=(0, (8, 3, 1, 3)))
    bounds = beam.boundaries
    for seg, x0 in zip(beam.segments, bounds[:-1], strict=True):
        half = 0.5 * scale * seg.section.depth
        ax.add_patch(
            RectanglePatch((x0, -half), seg.length, 2 * half, facecolor=STEEL_FILL,
                           edgecolor=INK, lw=1.1, zorder=2)
        )
        draw._extent([-half, half])
        inner = getattr(seg.section, "inner_diameter", 0.0)
        if inner:
            for y in (-0.5 * scale * inner, 0.5 * scale * inner):
                draw.line([x0, x0 + seg.length], [y, y], lw=0.6, ls="--", zorder=3)

    for x, support, outward in ((0.0, beam.left, -1), (length, beam.right, +1)):
        draw.restraint(x, support.translational, support.rotational, outward)
    for spring in beam.springs:
        draw.restraint(spring.position, spring.translational, spring.rotational, 0)
    for pm in beam.masses:
        draw.mass(pm.position, pm.mass, pm.rotary_inertia)
    draw.dimensions()

    ax.set_aspect("equal")
    ax.set_axis_off()
    pad = 0.12 * length
    ax.set_xlim(-pad, length + pad)
    ymin, ymax = draw.ymin - 0.01 * length, draw.ymax + 0.03 * length
    ax.set_ylim(ymin, ymax)
    if created:  # a figure as tall as the drawing, plus room for the title
        width = fig.get_figwidth()
        fig.set_figheight(width * (ymax - ymin) / (length + 2 * pad) + 0.3)
    supports = (f"left: {support_label(beam.left.translational, beam.left.rotational)}, "
                f"right: {support_label(beam.right.translational, beam.right.rotational)}")
    note = f"{supports}\nsection depth drawn ×{scale:.3g}"
    if created:
        ax.set_title(figure_title(beam.title), fontsize=10, loc="left")
        ax.text(1.0, 1.0, note, transform=ax.transAxes, ha="right", va="bottom", fontsize=7,
                color="0.35")
    else:  # the user's grid: title and note wrapped to the axes, one above the other
        ax.set_title(fit_title(ax, figure_title(beam.title) + "\n" + note, 9.0), fontsize=9,
                     loc="left")
    return fig


# ---------------------------------------------------------------------------- mode shapes
def _normalization(result: ModalResult) -> str:
    return str(result.info.options.get("normalization", "max"))


def _reference(
    result: ModalResult, reference: ModalResult | Literal["exact", "self"]
) -> ModalResult:
    """The result whose shapes are drawn as continuous curves."""
    if isinstance(reference, ModalResult):
        return reference
    if reference == "self" or result.method == "exact":
        return result
    if reference != "exact":
        raise ValueError(f"reference must be a ModalResult, 'exact' or 'self', got {reference!r}")
    from ..analysis import modal_analysis

    try:
        return modal_analysis(
            result.beam, "exact", result.n_modes, normalization=_normalization(result)
        )
    except (SolverError, BeamError):
        return result  # the exact method cannot do this beam: the result's own curves, so labelled


def _fitted(curve: ModeShape, x: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Points ``w`` at ``x`` scaled (least squares, sign included) onto ``curve``.

    The figure compares shapes; the amplitude of a shape is a normalization
    convention, and one taken over discrete points (the largest particle
    deflection) differs from one over the continuous curve.
    """
    ref = curve.deflection(x)
    norm = float(np.dot(w, w))
    return w * (float(np.dot(ref, w)) / norm) if norm > 0 else w


def _describe(result: ModalResult) -> str:
    options = dict(result.info.options)
    if result.method == "rmb" and "divisions" in options:
        return f"rmb (p = {options['divisions']})"
    if result.method == "fem" and "elements" in options:
        return f"fem ({options['elements']} el./segment)"
    return result.method


def _hz_text(value: float) -> str:
    return f"{value:.5g} Hz" if math.isfinite(value) else "n/a"


def _mode_label(curves: ModalResult, number: int, lam: bool) -> str:
    shape = curves.shapes[number - 1]
    text = f"mode {number}: {_hz_text(float(curves.frequency[number - 1]))}"
    if lam:
        text += f", λ = {float(curves.lam[number - 1]):.5f}"
    return text + (" (rigid)" if shape.rigid else "")


def _points_label(other: ModalResult, curves: ModalResult, numbers: Sequence[int],
                  lam: bool) -> str:
    label = f"{_describe(other)} {POINT_NAMES.get(other.method, 'points')}"
    if other is curves:
        return label
    shown = [n for n in numbers if n <= other.n_modes]
    label += ": " + ", ".join(f"{float(other.frequency[n - 1]):.5g}" for n in shown) + " Hz"
    if lam:
        label += "; λ = " + ", ".join(f"{float(other.lam[n - 1]):.5f}" for n in shown)
    return label


def _panel_axes(fig: Figure, ax: Axes | Sequence[Axes] | None, count: int) -> list[Axes]:
    """``count`` stacked axes: new ones, the given ones, or ``ax``'s slot split in rows."""
    if ax is None:
        first = fig.add_subplot(count, 1, 1)
        return [first] + [fig.add_subplot(count, 1, k + 1, sharex=first)
                          for k in range(1, count)]
    if isinstance(ax, Sequence | np.ndarray):
        axes = list(np.ravel(np.asarray(ax, dtype=object)))
        if len(axes) != count:
            raise ValueError(f"panels: {count} modes need {count} axes, got {len(axes)}")
        return axes
    spec = ax.get_subplotspec()
    if spec is None:
        raise ValueError("panels: ax must be a subplot (from add_subplot or plt.subplots), "
                         "or give one axes per mode")
    grid = spec.subgridspec(count, 1, hspace=0.08)
    parent = ax.figure
    ax.remove()
    first = parent.add_subplot(grid[0])
    return [first] + [parent.add_subplot(grid[k], sharex=first) for k in range(1, count)]


def fit_title(ax: Axes, text: str, fontsize: float = 10.0) -> str:
    """``text`` wrapped to the width of ``ax`` (at about 0.55 em per character)."""
    import textwrap

    fig = root_figure(ax)
    width_in = ax.get_position().width * fig.get_figwidth()
    chars = max(20, int(width_in * 72.0 / (0.55 * fontsize)))
    return "\n".join(
        "\n".join(textwrap.wrap(line, chars, break_long_words=True) or [""])
        for line in text.split("\n")
    )


def mode_shapes_plot(
    result: ModalResult,
    modes: Sequence[int] | None = None,
    ax: Axes | Sequence[Axes] | None = None,
    *,
    others: Sequence[ModalResult] = (),
    reference: ModalResult | Literal["exact", "self"] = "exact",
    samples: int = 401,
    panels: bool = False,
    lam: bool = False,
    markers: bool = True,
) -> Figure:
    """Draw mode shapes: continuous curves, with the methods' discrete points on them.

    Parameters
    ----------
    result : ModalResult
        The result to show; its discrete points (RMB particles, FEM nodes) are
        drawn as markers.
    modes : sequence of int, optional
        Mode numbers, from 1 (rigid-body modes count); default all of ``result``.
    ax : matplotlib Axes, or a sequence of them with ``panels``, optional
        Where to draw; a new figure when None. Drawn into a given axes, the
        legend goes inside it and the title is wrapped to its width, so the
        figure composes in the user's own grid of subplots. With ``panels``, a
        single given subplot is split into one row per mode.
    others : sequence of ModalResult
        More results of the same beam whose discrete points are drawn too
        (e.g. the FEM nodes next to the RMB particles).
    reference : ModalResult, "exact" or "self"
        Where the curves come from: a given result; ``"exact"`` (default) the
        exact solution (``result`` itself if it is exact, else computed; if the
        exact method fails the curves are ``result``'s own); ``"self"``
        ``result``'s own shapes.
    samples : int
        Points per curve.
    panels : bool
        One panel per mode, stacked, sharing x (default: all modes on one axes).
    lam : bool
        Also give the frequency coefficient lambda [-] in the legend (the
        frequencies f [Hz] are always given).
    markers : bool
        Draw the discrete points of the approximate methods (default True);
        False draws the curves only.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    Points are matched to the curves by mode number and scaled onto them by
    least squares (sign included): the figure compares shapes, whatever the
    normalization of each result. The legend gives each mode's frequency
    f = omega / (2 pi) [Hz] from the curves' method (and, with ``lam``, the
    coefficient lambda = (omega^2 rho1 A1 L^4/(E1 I1))^(1/4)), and the discrete
    points' own frequencies.

    Examples
    --------
    >>> from stepbeam import modal_analysis, paper_beam
    >>> rmb = modal_analysis(paper_beam(), "rmb", n_modes=3, divisions=2)
    >>> fig = mode_shapes_plot(rmb)
    >>> fig = mode_shapes_plot(rmb, panels=True, markers=False)
    >>> len(fig.axes)
    3
    """
    check_instance("result", result, ModalResult)
    for other in others:
        check_instance("others", other, ModalResult)
    if modes is None:
        numbers = list(range(1, result.n_modes + 1))
    else:
        numbers = [int(k) for k in modes]
        bad = [k for k in numbers if not 1 <= k <= result.n_modes]
        if bad:
            raise ValueError(f"modes must lie in 1..{result.n_modes}, got {bad[0]}")
    if not numbers:
        raise ValueError("modes must name at least one mode")
    curves = _reference(result, reference)
    created = ax is None
    beam = result.beam
    x = np.linspace(0.0, beam.length, samples)
    # Discrete points of the approximate methods (the exact method's nodes say nothing).
    marked = [r for r in (result, *others) if r.method != "exact"] if markers else []
    norm = _normalization(curves)
    ylabel = "w / max|w|  [-]" if norm == "max" else "w  [m/√kg]  (unit modal mass)"
    source = (
        "exact solution" if curves.method == "exact" else f"{_describe(curves)} shape functions"
    )

    def draw(axes: Axes, k: int, number: int, label: bool) -> None:
        color = _color(k)
        shape = curves.shapes[number - 1]
        axes.plot(x, shape.deflection(x), color=color, lw=1.6, zorder=2,
                  label=_mode_label(curves, number, lam) if label else "_nolegend_")
        for other in marked:
            if number > other.n_modes:
                continue
            pts = other.shapes[number - 1].points
            if pts is None:
                continue
            xp, wp = np.asarray(pts[0], dtype=float), np.asarray(pts[1], dtype=float)
            wp = _fitted(shape, xp, wp) if other is not curves else wp
            axes.plot(xp, wp, ls="none", marker=MARKERS.get(other.method, "^"), ms=4.5,
                      mfc="white", mec=color, mew=1.1, zorder=3)

    def frame(axes: Axes) -> None:
        for xb in beam.boundaries[1:-1]:
            axes.axvline(xb, color="0.85", lw=0.8, zorder=0)
        axes.axhline(0.0, color="0.6", lw=0.8, zorder=0)
        axes.set_xlim(0.0, beam.length)
        axes.grid(True, lw=0.4, color="0.92")

    def point_handles(axes: Axes) -> None:
        for other in marked:
            if all(s.points is None for s in other.shapes):
                continue
            axes.plot([], [], ls="none", marker=MARKERS.get(other.method, "^"), ms=4.5,
                      mfc="white", mec="0.3", mew=1.1,
                      label=_points_label(other, curves, numbers, lam))

    heading = f"{figure_title(beam.title)}\nmode shapes; curves: {source}"
    if panels:
        fig = new_figure(ax, (8.0, 0.4 + 1.55 * len(numbers)))
        axes_list = _panel_axes(fig, ax, len(numbers))
        for k, (axes, number) in enumerate(zip(axes_list, numbers, strict=True)):
            frame(axes)
            draw(axes, k, number, label=False)
            axes.set_title(_mode_label(curves, number, lam), fontsize=9, loc="left",
                           color=_color(k))
            axes.set_ylabel("w [-]" if norm == "max" else "w [m/√kg]", fontsize=8)
            axes.tick_params(labelsize=8)
            if axes is not axes_list[-1]:
                axes.tick_params(labelbottom=False)
        axes_list[-1].set_xlabel("x [m]")
        for axes, number in zip(axes_list, numbers, strict=True):  # each panel its points
            shown = [o for o in marked if number <= o.n_modes
                     and o.shapes[number - 1].points is not None]
            for other in shown:
                own = "" if other is curves else (
                    f": {_hz_text(float(other.frequency[number - 1]))}")
                axes.plot([], [], ls="none", marker=MARKERS.get(other.method, "^"), ms=4.5,
                          mfc="white", mec="0.3", mew=1.1, label=f"{_describe(other)}{own}")
            if shown and created:  # above the panel, right of its title
                axes.legend(fontsize=7, loc="lower right", bbox_to_anchor=(1.0, 1.0),
                            ncols=len(shown), frameon=False, borderaxespad=0.1)
            elif shown:
                axes.legend(fontsize=6.5, loc="best", framealpha=0.85)
        if created:
            fig.suptitle(heading, fontsize=10, x=0.01, ha="left")
        return fig

    if ax is not None and not hasattr(ax, "plot"):  # a list of axes without panels
        raise ValueError("ax must be one matplotlib Axes (a sequence of them needs panels)")
    fig, ax = new_axes(ax, (8.0, 4.2))  # type: ignore[arg-type]
    frame(ax)
    for k, number in enumerate(numbers):
        draw(ax, k, number, label=True)
    point_handles(ax)
    ax.set_xlabel("x [m]")
    ax.set_ylabel(ylabel)
    if not created:  # the user's grid: a title as wide as the axes, the legend inside
        ax.set_title(fit_title(ax, heading, 9.0), fontsize=9, loc="left")
        ax.legend(fontsize=7, loc="best", framealpha=0.85)
        return fig
    ax.set_title(heading, fontsize=10, loc="left")
    # Below the axes, modes in the first column and the methods' points in the second:
    # inside, it would hide the shapes.
    handles, labels = ax.get_legend_handles_labels()
    n_rows = max(len(numbers), len(handles) - len(numbers))
    from matplotlib.lines import Line2D

    def column(h: list[Any], t: list[str]) -> tuple[list[Any], list[str]]:
        blank = n_rows - len(h)
        return h + [Line2D([], [], alpha=0.0)] * blank, t + [""] * blank

    if len(handles) > len(numbers):  # two columns: the modes, the methods' points
        (h1, t1), (h2, t2) = (column(handles[: len(numbers)], labels[: len(numbers)]),
                              column(handles[len(numbers):], labels[len(numbers):]))
        handles, labels = h1 + h2, t1 + t2
    ax.legend(handles, labels, fontsize=8, loc="upper left", bbox_to_anchor=(0.0, -0.13),
              ncols=2 if len(handles) > len(numbers) else 1, frameon=False,
              handlelength=2.2, columnspacing=2.5)
    fig.set_figheight(fig.get_figheight() + 0.18 * n_rows)  # room for the legend rows
    return fig


# ---------------------------------------------------------------------------- convergence
class ConvergenceLike(Protocol):
    """What `convergence_plot` reads from a convergence study."""

    @property
    def method(self) -> str: ...
    @property
    def degrees_of_freedom(self) -> np.ndarray: ...
    @property
    def lam(self) -> np.ndarray: ...
    @property
    def exact(self) -> np.ndarray | None: ...
    @property
    def richardson(self) -> np.ndarray | None: ...
    @property
    def observed_order(self) -> np.ndarray: ...


def _errors(study: ConvergenceLike) -> tuple[np.ndarray, str]:
    """|lambda / reference - 1| * 100 [%] and the reference's name."""
    lam = np.asarray(study.lam, dtype=float)
    if study.exact is not None:
        ref, name = np.asarray(study.exact, dtype=float), "exact"
    elif study.richardson is not None:
        ref, name = np.asarray(study.richardson, dtype=float), "Richardson extrapolation"
    else:
        raise ValueError(
            f"{study.method} study has neither exact values nor a Richardson extrapolation"
        )
    return np.abs(error_percent(lam, ref)), name


def convergence_plot(
    studies: ConvergenceLike | Sequence[ConvergenceLike],
    ax: Axes | None = None,
    *,
    modes: Sequence[int] | None = None,
) -> Figure:
    """Log-log |error| of lambda against degrees of freedom, one line per method and mode.

    Parameters
    ----------
    studies : ConvergenceStudy or sequence of them
        Results of `stepbeam.study.convergence.convergence_study` (RMB, FEM ...).
    ax : matplotlib Axes, optional
        Where to draw; a new figure when None.
    modes : sequence of int, optional
        Mode numbers (from 1) to draw; default every mode of the studies.

    Returns
    -------
    matplotlib.figure.Figure

    Notes
    -----
    The error is (lambda / lambda_exact - 1) * 100 % (the paper's eq. 16), or
    against the Richardson extrapolation when a study has no exact values.
    The legend gives each line's observed order of convergence in the
    divisions (RMB) or elements (FEM) per segment; the degrees of freedom grow
    in proportion to them, so it is also the slope of the line. Errors that
    are zero to round-off are left out (a log axis cannot show them), and so
    are modes without any error to show (rigid-body modes, lambda = 0).
    """
    items: list[ConvergenceLike] = (
        [studies] if not isinstance(studies, Sequence) else list(studies)
    )
    if not items:
        raise ValueError("convergence_plot needs at least one study")
    created = ax is None
    fig, ax = new_axes(ax, (7.0, 4.8))
    styles = ("-", "--", ":", "-.")
    references = set()
    for m, study in enumerate(items):
        errors, ref = _errors(study)
        references.add(ref)
        dof = np.asarray(study.degrees_of_freedom, dtype=float)
        numbers = modes if modes is not None else range(1, errors.shape[1] + 1)
        for k, number in enumerate(numbers):
            if not 1 <= number <= errors.shape[1]:
                raise ValueError(f"modes must lie in 1..{errors.shape[1]}, got {number}")
            err = errors[:, number - 1]
            keep = np.isfinite(err) & (err > 0)
            if not keep.any():  # a rigid-body mode, or exact to round-off: nothing to draw
                continue
            order = float(np.asarray(study.observed_order)[number - 1])
            text = f"order {order:.2f}" if math.isfinite(order) else "order n/a"
            ax.loglog(dof[keep], err[keep], ls=styles[m % len(styles)],
                      marker=MARKERS.get(study.method, "^"), ms=5, mfc="white",
                      color=_color(k), lw=1.3,
                      label=f"{study.method}, mode {number}: {text}")
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    ax.xaxis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 5.0)))
    ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("degrees of freedom")
    ax.set_ylabel("|error of λ|  [%]")
    against = " and ".join(sorted(references))
    heading = f"Convergence of λ (error against the {against} value)"
    if created:
        ax.set_title(heading, fontsize=10, loc="left")
    else:  # the user's grid: wrapped to the axes
        ax.set_title(fit_title(ax, heading, 9.0), fontsize=9, loc="left")
    ax.grid(True, which="both", lw=0.4, color="0.9")
    ax.legend(fontsize=8 if created else 7, loc="best", framealpha=0.9)
    return fig


def load_frequency_plot(curve: LoadFrequencyCurve, ax: Axes | None = None) -> Figure:
    """The natural frequencies [Hz] against the load factor, up to buckling.

    Parameters
    ----------
    curve : LoadFrequencyCurve
        From `stepbeam.study.load_frequency.load_frequency_curve`.
    ax : matplotlib Axes, optional
        Where to draw; a new figure when None.

    Returns
    -------
    matplotlib.figure.Figure
        One line per mode; the critical load factor lambda_cr (where the first
        frequency reaches zero) as a dashed vertical line.
    """
    from ..study.load_frequency import LoadFrequencyCurve

    check_instance("curve", curve, LoadFrequencyCurve)
    created = ax is None
    fig, ax = new_axes(ax, (7.0, 4.5))
    frequency = curve.frequency
    for k in range(frequency.shape[1]):
        ax.plot(curve.factors, frequency[:, k], color=_color(k), lw=1.5, marker=".", ms=3,
                label=f"mode {k + 1}")
    if curve.critical is not None:
        ax.axvline(curve.critical, color=INK, ls="--", lw=1.0,
                   label=f"buckling: λ_cr = {curve.critical:.5g}")
    ax.set_xlim(left=0.0)
    ax.set_ylim(bottom=0.0)
    ax.set_xlabel("load factor λ  (× every axial force of the beam)")
    ax.set_ylabel("natural frequency  [Hz]")
    heading = f"{figure_title(curve.beam.title)}: frequencies under load ({curve.method})"
    if created:
        ax.set_title(heading, fontsize=10, loc="left")
    else:
        ax.set_title(fit_title(ax, heading, 9.0), fontsize=9, loc="left")
    ax.grid(True, lw=0.4, color="0.9")
    ax.legend(fontsize=8, loc="best", framealpha=0.9)
    return fig
