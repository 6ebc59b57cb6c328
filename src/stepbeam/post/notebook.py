"""HTML for notebooks: the ``_repr_html_`` of beams, results, comparisons and studies.

Each function returns one self-contained HTML fragment: a table with the
frequencies in Hz first (then omega [rad/s] and the frequency coefficient lambda
[-]), and, for a beam, its drawing as inline SVG when matplotlib is installed
(without it, the tables only). Nothing is computed here but formatting: no
method is run.
"""

from __future__ import annotations

import html
import itertools
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ._symbols import section_label, support_label

if TYPE_CHECKING:  # pragma: no cover
    from ..model import Beam
    from ..results import ModalResult
    from ..study.compare import Comparison
    from ..study.convergence import ConvergenceStudy

__all__ = ["beam_html", "comparison_html", "result_html", "study_html"]

_STYLE = (
    "border-collapse:collapse;font-variant-numeric:tabular-nums;margin:0.3em 0 0.8em"
)
_CELL = "padding:0.15em 0.6em;border-bottom:1px solid #ddd;text-align:right"
_HEAD = "padding:0.15em 0.6em;border-bottom:1px solid #999;text-align:right;font-weight:600"
_figures = itertools.count(1)  # distinct SVG ids for every drawing in one notebook


def _table(header: Sequence[str], rows: Sequence[Sequence[str]], caption: str = "") -> str:
    esc = html.escape
    out = [f'<table style="{_STYLE}">']
    if caption:
        out.append(f'<caption style="text-align:left;font-weight:600">{esc(caption)}</caption>')
    out.append("<thead><tr>" + "".join(f'<th style="{_HEAD}">{esc(h)}</th>' for h in header)
               + "</tr></thead><tbody>")
    for row in rows:
        out.append("<tr>" + "".join(f'<td style="{_CELL}">{esc(v)}</td>' for v in row)
                   + "</tr>")
    out.append("</tbody></table>")
    return "".join(out)


def _title(text: str) -> str:
    return f"<p style=\"margin:0.2em 0\"><b>{html.escape(text)}</b></p>"


def _notes(lines: Sequence[str]) -> str:
    return "".join(
        f'<p style="margin:0.2em 0;color:#8a5a00">⚠ {html.escape(t)}</p>' for t in lines
    )


def _hz(value: float) -> str:
    return f"{value:.6g}" if math.isfinite(value) else "—"


def _percent(value: float) -> str:
    if not math.isfinite(value):
        return "—"
    return f"{value:+.3g}" if abs(value) >= 1e-12 else "0"


def result_html(result: ModalResult) -> str:
    """A result: method, beam, and a table mode | f [Hz] | omega [rad/s] | lambda."""
    info = result.info
    options = ", ".join(f"{k}={v}" for k, v in info.options.items())
    head = _title(f"ModalResult: {result.method} — {result.beam.title or 'beam'}")
    facts = (f'<p style="margin:0.2em 0;color:#555">{html.escape(options)}; '
             f"{info.degrees_of_freedom} degrees of freedom; {info.time:.3g} s</p>")
    rows = [
        [f"{k + 1}" + (" (rigid)" if r else ""), _hz(float(f)), f"{w:.6g}", f"{lam:.6f}"]
        for k, (f, w, lam, r) in enumerate(
            zip(result.frequency, result.omega, result.lam, result.rigid, strict=True))
    ]
    table = _table(["mode", "f [Hz]", "ω [rad/s]", "λ [-]"], rows)
    return f"<div>{head}{facts}{table}{_notes(info.warnings)}</div>"


def _beam_svg(beam: Beam) -> str:
    from ._mpl import svg_text
    from .plots import beam_plot

    return svg_text(beam_plot(beam), prefix=f"stepbeam-beam-{next(_figures)}")


def beam_html(beam: Beam, *, drawing: bool = True) -> str:
    """A beam: its drawing (inline SVG, if matplotlib is installed) and its data tables.

    Parameters
    ----------
    beam : Beam
        The beam.
    drawing : bool
        Include the drawing (default True; left out without matplotlib).
    """
    parts = [_title(f"Beam: {beam.title or 'stepped beam'} — L = {beam.length:.6g} m, "
                    f"{beam.n_segments} segment{'s' if beam.n_segments > 1 else ''}, "
                    f"mass {beam.total_mass:.5g} kg")]
    if drawing:
        try:
            svg = _beam_svg(beam)
        except ImportError:
            svg = ""
        if svg:
            parts.append(f'<div style="max-width:720px">{svg}</div>')
    rows = []
    for n, (seg, x0) in enumerate(zip(beam.segments, beam.boundaries, strict=False), 1):
        rows.append([str(n), f"{x0:.6g} – {x0 + seg.length:.6g}", section_label(seg.section),
                     f"{seg.material.youngs_modulus / 1e9:.5g}", f"{seg.material.density:.5g}",
                     f"{seg.bending_stiffness:.5g}", f"{seg.mass_per_length:.5g}",
                     f"{seg.length / seg.section.depth:.3g}"])
    parts.append(_table(["segment", "x [m]", "section", "E [GPa]", "ρ [kg/m³]", "EI [N·m²]",
                         "ρA [kg/m]", "L/depth [-]"], rows))
    ends = [[side, support_label(s.translational, s.rotational)]
            for side, s in (("left", beam.left), ("right", beam.right))]
    parts.append(_table(["end", "support"], ends))
    if beam.masses:
        parts.append(_table(["mass", "x [m]", "m [kg]", "J [kg·m²]"],
                            [[str(n), f"{m.position:.6g}", f"{m.mass:.5g}",
                              f"{m.rotary_inertia:.5g}"] for n, m in enumerate(beam.masses, 1)]))
    if beam.springs:
        parts.append(_table(["spring", "x [m]", "k_t [N/m]", "k_r [N·m/rad]"],
                            [[str(n), f"{s.position:.6g}", f"{s.translational:.5g}",
                              f"{s.rotational:.5g}"] for n, s in enumerate(beam.springs, 1)]))
    return "<div>" + "".join(parts) + "</div>"


def comparison_html(comparison: Comparison) -> str:
    """The methods side by side: f [Hz] of each, with the lambda error of eq. (16) [%]."""
    methods = comparison.methods
    header = ["mode"]
    for m in methods:
        header.append(f"f {m} [Hz]")
        if m != "exact":
            header.append(f"{m}: λ error [%]")
    errors = {m: np.asarray(comparison.error_percent(m), dtype=float) for m in methods}
    rows = []
    for k in range(comparison.n_modes):
        row = [f"{k + 1}" + (" (rigid)" if comparison.rigid[k] else "")]
        for m in methods:
            row.append(_hz(float(comparison.results[m].frequency[k])))
            if m != "exact":
                row.append(_percent(float(errors[m][k])))
        rows.append(row)
    head = _title(f"Comparison: {comparison.beam.title or 'beam'} — reference exact; "
                  "λ error = (λ/λ_exact − 1)·100 %")
    warnings = [f"{m}: {w}" for m in methods for w in comparison.results[m].info.warnings]
    return f"<div>{head}{_table(header, rows)}{_notes(warnings)}</div>"


def study_html(study: ConvergenceStudy) -> str:
    """A convergence study: per refinement, each mode's f [Hz] and its lambda error [%].

    The exact and Richardson rows follow; a Richardson value that is not to be
    trusted (`ConvergenceStudy.richardson_flags`) is marked † and its reason given.
    """
    from ..study.convergence import _DISCRETIZATION

    beam = study.beam
    key = _DISCRETIZATION.get(study.method, "divisions")
    lam = np.asarray(study.lam, dtype=float)
    freq = np.asarray(beam.omega_from_coefficient(lam), dtype=float) / (2.0 * math.pi)
    errors = study.error_percent
    header = [key] + [f"f{k + 1} [Hz] (λ error %)" for k in range(study.n_modes)]
    header += ["degrees of freedom", "time [s]"]
    rows = []
    for i, p in enumerate(np.asarray(study.divisions)):
        cells = [str(int(p))]
        for k in range(study.n_modes):
            err = "" if errors is None else f" ({_percent(float(errors[i, k]))})"
            cells.append(_hz(float(freq[i, k])) + err)
        cells += [str(int(study.degrees_of_freedom[i])), f"{float(study.times[i]):.3g}"]
        rows.append(cells)

    def hz(values: np.ndarray) -> list[float]:
        w = np.asarray(beam.omega_from_coefficient(np.asarray(values, dtype=float)))
        return [float(v) / (2.0 * math.pi) for v in w]

    if study.exact is not None:
        rows.append(["exact"] + [_hz(v) for v in hz(study.exact)] + ["—", "—"])
    notes = []
    rich = study.richardson
    flags = study.richardson_flags or ()
    if rich is not None:
        cells = ["Richardson"]
        for k, v in enumerate(hz(rich)):
            flag = flags[k] if k < len(flags) else None
            cells.append(_hz(v) + (" †" if flag else ""))
            if flag:
                notes.append(f"Richardson value of mode {k + 1} not to be trusted: {flag}")
        rows.append(cells + ["—", "—"])
    head = _title(f"ConvergenceStudy: {study.method} — {beam.title or 'beam'}")
    return f"<div>{head}{_table(header, rows)}{_notes(notes)}</div>"
