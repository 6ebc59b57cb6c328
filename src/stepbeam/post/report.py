"""Reports: a design note on one result, or a study of every method, in HTML or Markdown.

Nothing here runs an analysis but `write_report`, the thin front door of the
``stepbeam report`` command, which computes what its ``kind`` needs and delegates:

- `write_design_note` takes one `ModalResult` (the exact method's, as a rule) and
  writes what an engineer files with a design: a header (title, input file and its
  SHA-256, date, stepbeam version), the beam's figure and data, the frequencies in
  Hz with the method and its accuracy, the assumptions and limits (Euler–Bernoulli
  theory, each segment's slenderness, what is not modelled) and the mode shapes,
  one panel per mode;
- `write_study_report` takes a `Comparison` (or the methods' results and failures)
  and convergence studies and writes the methods side by side, the paper's
  Table-1-style convergence study (with each untrusted Richardson value flagged and
  the reason given) and the figures, with short explanations, units and citations.

The HTML page holds its figures as inline SVG and its style sheet inline (with a
print style: tables and figures are not split across pages): it needs no network
and no other file. The Markdown report writes its figures as SVG files beside the
``.md`` file.

References
----------
S. Salinic, A. Nikolic, On the free vibration of a multiple-stepped cantilever
beam, 4th Serbian Congress on Theoretical and Applied Mechanics, 2013.
S. Naguleswaran, Vibration of an Euler-Bernoulli beam on elastic end supports
and with up to three step changes in cross-section, Int. J. Mech. Sci. 44
(2002) 2541-2555.
"""

from __future__ import annotations

import datetime
import hashlib
import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from .. import __version__
from .._plain import error_percent
from ..analysis import DEFAULT_MODES, modal_analysis
from ..errors import BeamError, SolverError
from ..model import Beam
from ..results import ModalResult
from ..study.compare import METHOD_ORDER, Comparison, compare_methods
from ..study.convergence import ConvergenceStudy, convergence_study
from ._document import (
    Block,
    Figure,
    Heading,
    Items,
    Note,
    Paragraph,
    Table,
    render_html,
    render_markdown,
)
from ._mpl import format_by_suffix
from ._symbols import section_label, support_label

__all__ = [
    "REPORT_KINDS",
    "SLENDERNESS_LIMIT",
    "REPORT_FORMATS",
    "write_design_note",
    "write_report",
    "write_study_report",
]

#: The kinds of report `write_report` writes; the first is the default.
REPORT_KINDS = ("design", "study")

#: Below this length/depth a segment's shear and rotary inertia change the frequencies
#: by more than about 1 % (Timoshenko theory), which Euler–Bernoulli theory leaves out.
SLENDERNESS_LIMIT = 10.0

#: Report file extensions and the format each one gives.
REPORT_FORMATS: dict[str, Literal["html", "markdown"]] = {
    ".html": "html", ".htm": "html", ".md": "markdown", ".markdown": "markdown",
}

PAPER = (
    "S. Šalinić, A. Nikolić, On the free vibration of a multiple-stepped cantilever beam, "
    "4th Serbian Congress on Theoretical and Applied Mechanics, Vrnjačka Banja, 2013, A-15."
)
NAGULESWARAN = (
    "S. Naguleswaran, Vibration of an Euler–Bernoulli beam on elastic end supports and with "
    "up to three step changes in cross-section, International Journal of Mechanical Sciences "
    "44 (2002) 2541–2555."
)
LAMBDA = "λ = (ω² ρ₁A₁ L⁴ / (E₁I₁))^(1/4)"
DASH = "—"


def report_format(path: str | Path) -> Literal["html", "markdown"]:
    """``"html"`` or ``"markdown"`` from the extension of ``path``, else ValueError."""
    fmt: Literal["html", "markdown"] = format_by_suffix(path, REPORT_FORMATS, "report")
    return fmt


# ---------------------------------------------------------------------------- numbers
def _g(value: float, digits: int = 4) -> str:
    if math.isinf(value):
        return "∞ (rigid)"
    return f"{value:.{digits}g}"


def _lam(value: float) -> str:
    return f"{value:.6f}" if math.isfinite(value) else DASH


def _err(value: float) -> str:
    if not math.isfinite(value):
        return DASH
    return f"{value:+.2g}" if abs(value) >= 1e-12 else "0"


def _percent(approx: float, exact: float) -> float:
    return float(error_percent(approx, exact))


# ---------------------------------------------------------------------------- computing
@dataclass(frozen=True)
class _Run:
    """One method's result, or why there is none."""

    method: str
    options: dict[str, Any]
    result: ModalResult | None
    failure: str = ""

    @property
    def title(self) -> str:
        names = {"exact": "exact", "rmb": "RMB", "fem": "FEM"}
        opts = {"rmb": "p = {divisions}", "fem": "{elements} el./segment"}
        name = names.get(self.method, self.method)
        if self.method in opts and self.result is not None:
            return f"{name} ({opts[self.method].format(**self.result.info.options)})"
        return name


def _failure(err: BaseException) -> str:
    return f"{type(err).__name__}: {err}"


def _runs_of(results: Comparison | Mapping[str, ModalResult | BaseException]
             ) -> tuple[list[_Run], Comparison | None]:
    """The methods' runs, in `METHOD_ORDER`, from a Comparison or from results and failures."""
    if isinstance(results, Comparison):
        return [_Run(m, {}, results.results[m]) for m in results.methods], results
    order = [m for m in METHOD_ORDER if m in results] + [m for m in results
                                                         if m not in METHOD_ORDER]
    runs = []
    for m in order:
        value = results[m]
        if isinstance(value, ModalResult):
            runs.append(_Run(m, {}, value))
        else:
            runs.append(_Run(m, {}, None, _failure(value)))
    return runs, None


@dataclass(frozen=True)
class _Study:
    method: str
    study: ConvergenceStudy | None
    failure: str = ""


def _studies_of(studies: Sequence[ConvergenceStudy]
                | Mapping[str, ConvergenceStudy | BaseException]) -> list[_Study]:
    if isinstance(studies, Mapping):
        return [_Study(m, v, "") if isinstance(v, ConvergenceStudy)
                else _Study(m, None, _failure(v)) for m, v in studies.items()]
    return [_Study(s.method, s) for s in studies]


def _study(beam: Beam, method: str, steps: Sequence[int], n_modes: int, reference: bool
           ) -> ConvergenceStudy | BaseException:
    try:
        rows: dict[str, Any] = {"divisions" if method == "rmb" else "elements": tuple(steps)}
        return convergence_study(beam, method, n_modes, reference=reference, **rows)
    except (SolverError, BeamError) as err:
        return err


def _compute_comparison(beam: Beam, n_modes: int, divisions: int, elements: int
                        ) -> Comparison | dict[str, ModalResult | BaseException]:
    """The three methods side by side; if one fails, each on its own to say which."""
    try:
        return compare_methods(beam, n_modes, divisions=divisions, elements=elements)
    except (SolverError, BeamError):
        pass
    out: dict[str, ModalResult | BaseException] = {}
    for method, options in (("exact", {}), ("rmb", {"divisions": divisions}),
                            ("fem", {"elements": elements})):
        try:
            out[method] = modal_analysis(beam, method, n_modes, **options)
        except (SolverError, BeamError) as err:
            out[method] = err
    return out


#: each beam theory: its name in a sentence, and what it assumes of the sections
_THEORY_TEXT: dict[str, tuple[str, str]] = {
    "euler-bernoulli": (
        "Euler–Bernoulli",
        "Euler–Bernoulli beam theory: plane sections stay plane and normal to the axis; "
        "shear deformation and the rotary inertia of the sections are not modelled.",
    ),
    "rayleigh": (
        "Rayleigh",
        "Rayleigh beam theory: plane sections stay normal to the axis, with the rotary "
        "inertia ρI of the sections; shear deformation is not modelled.",
    ),
    "timoshenko": (
        "Timoshenko",
        "Timoshenko beam theory: shear deformation (stiffness κGA, κ from Cowper 1966 unless "
        "given) and the rotary inertia ρI of the sections are modelled.",
    ),
}


# ---------------------------------------------------------------------------- sections
def _loads_blocks(beam: Beam, number: int, table: int) -> list[Block]:
    """The axial forces and foundations of the beam, where it has any (table ``table``).

    ``number`` is the section's number.
    """
    if not beam.loadings:
        return []
    blocks: list[Block] = []
    rows = []
    for n, (seg, x0) in enumerate(zip(beam.segments, beam.boundaries, strict=False), 1):
        # (inside the segment: a point mass at an end adds its weight beyond it)
        ends = beam.axial_force(np.array([x0 + 1e-9 * seg.length, x0 + (1 - 1e-9) * seg.length]))
        rows.append([
            str(n), f"{seg.axial_force:.6g}", f"{ends[0]:.6g} … {ends[1]:.6g}",
            f"{seg.foundation:.6g}", f"{seg.foundation_shear:.6g}",
        ])
    blocks.append(Table(
        ["segment", "own N [N]", "N(x) along it [N]", "Winkler k [N/m²]", "Pasternak k_G [N]"],
        rows, caption=f"Table {number}.{table}  Axial force (tension > 0, a dead load along the "
        "undeformed axis) and elastic foundation of each segment", align="<",
    ))
    if beam.gravity > 0.0:
        blocks.append(Paragraph(
            f"Gravity g = {beam.gravity:.6g} m/s² acts along the axis "
            f"{beam.gravity_direction.replace('_', ' ')}; the weight is carried at the "
            f"{beam.weight_carried_at} end, so the axial force varies along the beam."
        ))
    return blocks


def _beam_section(beam: Beam, figures: bool, number: int = 1) -> list[Block]:
    first = beam.segments[0]
    blocks: list[Block] = [
        Heading(f"{number}  The beam"),
        Paragraph(
            f"A {_THEORY_TEXT[beam.theory][0]} beam of length L = {beam.length:.6g} m made of "
            f"{beam.n_segments} uniform segment{'s' if beam.n_segments > 1 else ''}, numbered "
            f"from the left end (x = 0); total mass {beam.total_mass:.5g} kg (segments and "
            "point masses). Each segment has a constant cross-section (area A, second moment of "
            "area I about the bending axis) and material (Young's modulus E, density ρ)."
        ),
    ]
    tables = itertools.count(1)  # the tables of this section, numbered as they appear
    rows = []
    for n, (seg, x0) in enumerate(zip(beam.segments, beam.boundaries, strict=False), 1):
        rows.append([
            str(n), f"{x0:.6g} – {x0 + seg.length:.6g}", f"{seg.length:.6g}",
            section_label(seg.section), f"{seg.section.area:.5g}",
            f"{seg.section.second_moment:.5g}", f"{seg.material.youngs_modulus / 1e9:.5g}",
            f"{seg.material.density:.5g}", f"{seg.bending_stiffness:.5g}",
            f"{seg.mass_per_length:.5g}", f"{seg.mass:.5g}",
        ])
    blocks.append(Table(
        ["segment", "x [m]", "length [m]", "section", "A [m²]", "I [m⁴]", "E [GPa]",
         "ρ [kg/m³]", "EI [N·m²]", "ρA [kg/m]", "mass [kg]"],
        rows, caption=f"Table {number}.{next(tables)}  Segments (from the left end)",
        align="<<><",
    ))
    supports = [
        [side, f"{x:.6g}", support_label(s.translational, s.rotational).split(" (")[0],
         _g(s.translational), _g(s.rotational)]
        for side, x, s in (("left", 0.0, beam.left), ("right", beam.length, beam.right))
    ]
    blocks.append(Table(
        ["end", "x [m]", "support", "k_t [N/m]", "k_r [N·m/rad]"], supports,
        caption=f"Table {number}.{next(tables)}  End supports: translational and rotational "
        "spring stiffness (0 = free, ∞ = rigid)", align="<><",
    ))
    if beam.masses:
        blocks.append(Table(
            ["mass", "x [m]", "m [kg]", "J [kg·m²]"],
            [[str(n), f"{m.position:.6g}", f"{m.mass:.5g}", f"{m.rotary_inertia:.5g}"]
             for n, m in enumerate(beam.masses, 1)],
            caption=f"Table {number}.{next(tables)}  Point masses (J: rotary inertia about the "
            "bending axis)",
        ))
    if beam.springs:
        blocks.append(Table(
            ["spring", "x [m]", "k_t [N/m]", "k_r [N·m/rad]"],
            [[str(n), f"{s.position:.6g}", _g(s.translational), _g(s.rotational)]
             for n, s in enumerate(beam.springs, 1)],
            caption=f"Table {number}.{next(tables)}  Intermediate springs and supports to the "
            "ground (∞ = rigid)",
        ))
    if not beam.masses and not beam.springs:
        blocks.append(Paragraph("No point masses and no intermediate springs or supports."))
    blocks += _loads_blocks(beam, number, next(tables))
    blocks.append(Paragraph(
        f"Frequencies are given as the non-dimensional frequency coefficient {LAMBDA}, with "
        f"segment 1's ρ₁A₁ = {first.mass_per_length:.6g} kg/m and E₁I₁ = "
        f"{first.bending_stiffness:.6g} N·m² (the convention of Šalinić & Nikolić 2013 and "
        f"Naguleswaran 2002), and as the angular frequency ω [rad/s] and the frequency "
        f"f = ω/2π [Hz]. For this beam ω = (λ / {beam.coefficient_scale:.6g} s^½)²."
    ))
    if figures:
        from .plots import beam_plot

        blocks.append(Figure(
            "beam", f"Figure {number}  The beam to scale along x; the section depth is "
            "magnified (factor in the corner). Supports: hatched wall = clamped, triangle = "
            "pinned, plate on rollers = sliding, zig-zag = translational spring, spiral = "
            "rotational spring; blocks are point masses.",
            lambda: beam_plot(beam),
        ))
    return blocks


def _methods_text(runs: Sequence[_Run]) -> list[Block]:
    opts = {r.method: r.result.info.options if r.result else r.options for r in runs}
    divisions = opts.get("rmb", {}).get("divisions")  # (None where the method failed)
    p = "p" if divisions is None else f"p = {divisions}"
    n = opts.get("fem", {}).get("elements", "N")
    mass = opts.get("fem", {}).get("mass", "consistent")
    return [Items([
        "exact: the transcendental solution of the Euler–Bernoulli equation on each uniform "
        "segment, assembled as an exact dynamic stiffness matrix; its roots are bracketed with "
        "the Wittrick–Williams count, so no frequency is missed. It is the reference (the exact "
        "values of the paper's Table 1 come from Naguleswaran 2002).",
        f"RMB: the rigid multibody method of Šalinić & Nikolić (2013). Each segment is cut into "
        f"{p} divisions; each division's mass is replaced by three equimomental particles "
        "(Routh: 5m/9, m/3, m/9 at ℓ/4, 3ℓ/4, ℓ) on massless rigid bodies joined by prismatic and "
        "revolute joints with springs 12EI/a³ and EI/a; the eigenvalues of the reduced "
        "equations of motion are ω².",
        f"FEM: cubic Hermite beam finite elements with the {mass} mass matrix, {n} elements "
        "per segment (cut at every attachment).",
    ])]


def _frequency_section(runs: Sequence[_Run], n_modes: int, comparison: Comparison | None
                       ) -> list[Block]:
    blocks: list[Block] = [
        Heading("2  Natural frequencies"),
        Paragraph(
            f"The lowest {n_modes} modes by three methods (rigid-body modes, if the supports "
            "allow any, come first with ω = 0). The errors of the approximate methods are the "
            "paper's eq. (16), (λ_approximate / λ_exact − 1) · 100 %."
        ),
        *_methods_text(runs),
    ]
    for run in runs:
        if run.result is None:
            blocks.append(Note(f"The {run.method} method failed on this beam: {run.failure}"))
        else:
            blocks += [Note(f"{run.title}: {text}") for text in run.result.info.warnings]
    exact = next((r.result for r in runs if r.method == "exact" and r.result), None)
    approx = [r for r in runs if r.method != "exact" and r.result is not None]
    header = ["mode", "λ exact", "ω exact [rad/s]", "f exact [Hz]"]
    for r in approx:
        header += [f"λ {r.title}", "error [%]"]
    errors: dict[str, np.ndarray] = {}
    for r in approx:
        assert r.result is not None
        if comparison is not None:
            errors[r.method] = comparison.error_percent(r.method)
        else:  # the same eq. (16), where the exact values are there
            errors[r.method] = np.array([
                _percent(float(v), float(exact.lam[k]) if exact is not None else math.nan)
                for k, v in enumerate(r.result.lam)
            ])
    rows = []
    for k in range(n_modes):
        rigid = any(r.result.rigid[k] for r in runs if r.result and k < r.result.n_modes)
        row = [f"{k + 1}{' (rigid)' if rigid else ''}"]
        if exact is not None and k < exact.n_modes:
            row += [_lam(float(exact.lam[k])), f"{exact.omega[k]:.6g}",
                    f"{exact.frequency[k]:.6g}"]
        else:
            row += [DASH, DASH, DASH]
        for r in approx:
            assert r.result is not None
            lam = float(r.result.lam[k]) if k < r.result.n_modes else math.nan
            err = float(errors[r.method][k]) if k < len(errors[r.method]) else math.nan
            row += [_lam(lam), DASH if rigid else _err(err)]
        rows.append(row)
    if exact is None and approx:
        for r in approx:
            assert r.result is not None
            blocks.append(Table(
                ["mode", f"λ {r.title}", "ω [rad/s]", "f [Hz]"],
                [[str(k + 1), _lam(float(v)), f"{w:.6g}", f"{f:.6g}"] for k, (v, w, f) in
                 enumerate(zip(r.result.lam, r.result.omega, r.result.frequency, strict=True))],
                caption=f"Table 2.1  Frequencies by {r.title} (no exact values to compare with)",
            ))
    else:
        blocks.append(Table(header, rows, caption="Table 2.1  Frequency coefficients λ [-], "
                            "the exact angular frequency ω and frequency f, and the errors"))
    facts = [
        [r.title, ", ".join(f"{k}={v}" for k, v in r.result.info.options.items()),
         str(r.result.info.degrees_of_freedom), f"{r.result.info.time:.3g}"]
        for r in runs if r.result is not None
    ]
    if facts:
        blocks.append(Table(["method", "options", "degrees of freedom", "time [s]"], facts,
                            caption="Table 2.2  Solver facts (wall-clock time of one run)",
                            align="<<"))
    return blocks


def _modes_section(runs: Sequence[_Run], figures: bool) -> list[Block]:
    done = [r.result for r in runs if r.result is not None]
    if not figures or not done:
        return []
    from .plots import mode_shapes_plot

    exact = next((r for r in done if r.method == "exact"), None)
    main = exact or done[0]
    others = [r for r in done if r is not main]
    what = "the exact solution" if exact else f"the {main.method} method's own shape functions"
    return [
        Heading("3  Mode shapes"),
        Paragraph(
            "Each mode shape w(x) is scaled so that its largest deflection is +1. The lines are "
            f"the continuous shapes of {what}; the markers are the discrete points of the "
            "approximate methods, drawn on them: the particles of the rigid multibody model "
            "(circles) and the nodes of the finite elements (squares)."
        ),
        Figure("modes", f"Figure 2  Mode shapes against x [m]; curves from {what}, markers "
               "from the approximate methods; the legend gives λ.",
               lambda: mode_shapes_plot(main, others=others, reference=main)),
    ]


def _study_table(item: _Study, number: int) -> list[Block]:
    name = {"rmb": "RMB", "fem": "FEM"}.get(item.method, item.method)
    if item.study is None:
        return [Note(f"The {name} convergence study failed on this beam: {item.failure}")]
    s = item.study
    lam = np.asarray(s.lam, dtype=float)
    n_modes = lam.shape[1]
    exact = None if s.exact is None else np.asarray(s.exact, dtype=float)
    step = "p" if item.method == "rmb" else "elements per segment"
    header = [step] + [f"λ{k + 1} (error %)" for k in range(n_modes)]
    header += ["degrees of freedom", "time [s]"]
    rows = []
    for i, steps in enumerate(np.asarray(s.divisions)):
        cells = [str(int(steps))]
        for k in range(n_modes):
            err = _percent(lam[i, k], exact[k]) if exact is not None else math.nan
            cells.append(_lam(lam[i, k]) + ("" if math.isnan(err) else f" ({_err(err)})"))
        cells += [str(int(s.degrees_of_freedom[i])), f"{float(s.times[i]):.3g}"]
        rows.append(cells)
    if exact is not None:
        rows.append(["exact"] + [_lam(v) for v in exact] + [DASH, DASH])
    flags = s.richardson_flags or ()
    notes: list[Block] = []
    if s.richardson is not None:
        cells = ["Richardson"]
        rich_err = s.richardson_error_percent
        for k, v in enumerate(s.richardson):
            flag = flags[k] if k < len(flags) else None
            text = _lam(float(v))
            if rich_err is not None:
                text += f" ({_err(float(rich_err[k]))})"
            cells.append(text + (" †" if flag else ""))
            if flag:
                notes.append(Note(f"† {name}, Richardson value of λ{k + 1} not to be trusted: "
                                  f"{flag}."))
        rows.append(cells + [DASH, DASH])
    rows.append(["observed order"] + [f"{float(v):.2f}" if math.isfinite(v) else DASH
                                      for v in s.observed_order] + [DASH, DASH])
    order = s.richardson_order
    caption = (f"Table 4.{number}  {name}: λ and its error against the exact value as the "
               "model is refined" + (f"; Richardson with order {order}" if order else ""))
    return [Table(header, rows, caption=caption), *notes]


def _convergence_section(studies: Sequence[_Study], figures: bool) -> list[Block]:
    blocks: list[Block] = [
        Heading("4  Convergence"),
        Paragraph(
            "How the approximate frequency coefficients approach the exact ones as the models "
            "are refined, laid out like Table 1 of Šalinić & Nikolić (2013): the RMB model with "
            "p divisions per segment, the finite elements with a number of elements per "
            "segment. Each entry is λ with its error (λ/λ_exact − 1) · 100 % in parentheses. "
            "The observed order is the slope of log |error| against log of the refinement; "
            "the Richardson row extrapolates the finest rows with that order."
        ),
    ]
    for number, item in enumerate(studies, 1):
        blocks += _study_table(item, number)
    done = [item.study for item in studies if item.study is not None]
    if figures and done and any(s.exact is not None or s.richardson is not None for s in done):
        from .plots import convergence_plot

        blocks.append(Figure(
            "convergence", "Figure 3  |error| of λ [%] against the degrees of freedom, log–log; "
            "the legend gives each line's observed order of convergence.",
            lambda: convergence_plot(done),
        ))
    return blocks


def _study_document(
    beam: Beam, runs: Sequence[_Run], comparison: Comparison | None,
    studies: Sequence[_Study], figures: bool,
) -> tuple[str, list[Block]]:
    title = beam.title or "Stepped beam"
    blocks: list[Block] = [Heading(f"Modal analysis: {title}", 1)]
    blocks.append(Paragraph(
        "Natural frequencies and mode shapes of a stepped Euler–Bernoulli beam, computed by "
        "three methods: the exact solution, the rigid multibody (RMB) method of Šalinić & "
        "Nikolić (2013) and cubic finite elements (FEM). Section 1 gives the beam, section 2 "
        "its frequencies by every method, section 3 its mode shapes and section 4 how the "
        "approximate methods converge. SI units throughout."
    ))
    figures = _figures_available(figures, blocks)
    done = [r.result for r in runs if r.result is not None]
    done += [item.study for item in studies if item.study is not None]  # type: ignore[misc]
    n_modes = max((d.n_modes for d in done), default=0)
    blocks += _beam_section(beam, figures)
    blocks += _frequency_section(runs, n_modes, comparison)
    blocks += _modes_section(runs, figures)
    blocks += _convergence_section(studies, figures)
    blocks += [Heading("References"), Items([PAPER, NAGULESWARAN])]
    return title, blocks


def _figures_available(figures: bool, blocks: list[Block]) -> bool:
    if not figures:
        return False
    from ._mpl import require_matplotlib

    try:
        require_matplotlib()
    except ImportError as err:
        blocks.append(Note(f"The figures are left out: {err}."))
        return False
    return True


def _write(path: str | Path, title: str, blocks: Sequence[Block]) -> list[Path]:
    """Render ``blocks`` to ``path`` (HTML or Markdown by its extension); the files written."""
    path = Path(path)
    form = report_format(path)
    footer = f"Written by stepbeam {__version__}."
    written = [path]
    if form == "html":
        from ._mpl import svg_text

        def svg(figure: Figure) -> str:
            return svg_text(figure.draw(), prefix=f"fig-{figure.name}")

        path.write_text(render_html(title, blocks, svg, footer), encoding="utf-8")
        return written

    from ._mpl import save_figure

    def image(figure: Figure) -> Path:
        target = path.with_name(f"{path.stem}-{figure.name}.svg")
        save_figure(figure.draw(), target)
        written.append(target)
        return Path(target.name)

    path.write_text(render_markdown(title, blocks, image, footer), encoding="utf-8")
    return written


def write_study_report(
    results: Comparison | Mapping[str, ModalResult | BaseException],
    studies: Sequence[ConvergenceStudy] | Mapping[str, ConvergenceStudy | BaseException],
    path: str | Path,
    *,
    beam: Beam | None = None,
    figures: bool = True,
) -> list[Path]:
    """Write the study report: every method side by side and their convergence.

    Parameters
    ----------
    results : Comparison, or mapping of method name to ModalResult or exception
        The methods' results (`stepbeam.study.compare_methods`); a method that
        failed may be given as its exception, and the report says so.
    studies : sequence of ConvergenceStudy, or mapping of method name to study or exception
        The convergence studies (`stepbeam.study.convergence_study`).
    path : str or Path
        The report: ``.html``/``.htm`` (one self-contained page) or ``.md``/
        ``.markdown`` (figures written beside it as ``<stem>-beam.svg``,
        ``<stem>-modes.svg``, ``<stem>-convergence.svg``).
    beam : Beam, optional
        The beam; by default that of the results (needed only if all failed).
    figures : bool
        Draw the figures (needs matplotlib; without it the report says they are
        left out).

    Returns
    -------
    list of Path
        The files written, the report first.

    Raises
    ------
    ValueError
        If the extension is not .html, .htm, .md or .markdown, or no beam is known.
    OSError
        If a file cannot be written.
    """
    report_format(path)
    runs, comparison = _runs_of(results)
    items = _studies_of(studies)
    if beam is None:
        known = [r.result.beam for r in runs if r.result is not None]
        known += [i.study.beam for i in items if i.study is not None]
        if not known:
            raise ValueError("write_study_report: every method failed; give beam=")
        beam = known[0]
    title, blocks = _study_document(beam, runs, comparison, items, figures)
    return _write(path, title, blocks)


# ---------------------------------------------------------------------------- design note
def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as handle:
        for chunk in iter(lambda: handle.read(1 << 16), b""):
            digest.update(chunk)
    return digest.hexdigest()


_METHOD_TEXT = {
    "exact": "exact: the transcendental solution of the beam equations on each "
    "uniform segment (exact dynamic stiffness), roots bracketed by the Wittrick–Williams "
    "count, so that no frequency is missed",
    "rmb": "rigid multibody method of Šalinić & Nikolić (2013), an approximation that "
    "converges as the divisions per segment grow",
    "fem": "cubic Hermite finite elements, an approximation that converges as the elements "
    "per segment grow",
}


def _accuracy(result: ModalResult) -> str:
    options = result.info.options
    if result.method == "exact":
        tol = options.get("tolerance", 1e-12)
        return (f"each ω to a relative accuracy of {float(tol):.0e} (root refinement "
                "tolerance); no discretization error")
    if result.method == "rmb":
        return (f"p = {options.get('divisions')} divisions per segment; the discretization "
                "error is not estimated here (see the study report)")
    if result.method == "fem":
        return (f"{options.get('elements')} elements per segment, {options.get('mass')} mass; "
                "the discretization error is not estimated here (see the study report)")
    return "not stated by the method"


def _design_document(
    result: ModalResult, source: Path | None, date: str, figures: bool, title: str | None,
) -> tuple[str, list[Block]]:
    beam = result.beam
    name = title or beam.title or "Stepped beam"
    blocks: list[Block] = [Heading(f"Design note: natural frequencies of {name}", 1)]
    header = [
        ["title", beam.title or DASH],
        ["input file", source.name if source is not None else "none (built-in or in-memory beam)"],
        ["SHA-256 of the input file", _sha256(source) if source is not None else DASH],
        ["date", date],
        ["stepbeam version", __version__],
        ["method", result.method],
    ]
    blocks.append(Table(["item", "value"], header, caption="Document", align="<<"))
    figures = _figures_available(figures, blocks)
    blocks += _beam_section(beam, figures)

    # 2  frequencies in Hz
    rows = [
        [f"{k + 1}{' (rigid)' if r else ''}", f"{f:.6g}", f"{w:.6g}", _lam(float(lam))]
        for k, (f, w, lam, r) in enumerate(
            zip(result.frequency, result.omega, result.lam, result.rigid, strict=True))
    ]
    blocks += [
        Heading("2  Natural frequencies"),
        Paragraph(f"Method: {_METHOD_TEXT.get(result.method, result.method)}. "
                  f"Accuracy: {_accuracy(result)}. The lowest {result.n_modes} modes "
                  "(rigid-body modes, if the supports allow any, come first with f = 0); "
                  f"f = ω/2π, and {LAMBDA}."),
        Table(["mode", "f [Hz]", "ω [rad/s]", "λ [-]"], rows,
              caption="Table 2.1  Natural frequencies"),
    ]
    blocks += [Note(f"{result.method}: {text}") for text in result.info.warnings]

    # 3  assumptions and limits
    slender = []
    short = []
    for n, seg in enumerate(beam.segments, 1):
        ratio = seg.length / seg.section.depth
        flag = ratio < SLENDERNESS_LIMIT
        if flag:
            short.append(n)
        slender.append([str(n), f"{seg.length:.6g}", f"{seg.section.depth * 1e3:.4g}",
                        f"{ratio:.3g}", "below 10: see note" if flag else "slender"])
    blocks += [
        Heading("3  Assumptions and limits"),
        Items([
            _THEORY_TEXT[beam.theory][1],
            "Linear elastic material, small deflections; each segment uniform (constant "
            "section and material), the steps abrupt.",
            "Point masses are rigid (mass and rotary inertia at a point); supports and springs "
            "are linear.",
            "Not modelled: damping"
            + ("" if "axial_force" in beam.loadings
               else ", axial force (prestress, gravity along the axis)")
            + ("" if "foundation" in beam.loadings else ", elastic foundations")
            + ", large deflections"
            + (", shear and rotary inertia of the sections." if beam.theory == "euler-bernoulli"
               else (", shear deformation." if beam.theory == "rayleigh" else ".")),
        ]),
        Table(["segment", "length L [m]", "depth [mm]", "L/depth [-]", "Euler–Bernoulli?"],
              slender, caption="Table 3.1  Slenderness of each segment (depth: extent of the "
              "section in the plane of bending)", align="<>>><"),
    ]
    if short and beam.theory == "timoshenko":
        blocks.append(Paragraph(
            "Segments with L/depth below 10 are modelled with their shear deformation and "
            "rotary inertia (Timoshenko theory), which Euler–Bernoulli theory would leave out."))
    elif short:
        listed = ", ".join(str(n) for n in short)
        blocks.append(Note(
            f"Segment{'s' if len(short) > 1 else ''} {listed}: L/depth below "
            f"{SLENDERNESS_LIMIT:g}. Shear deformation (and, in Euler–Bernoulli theory, rotary "
            "inertia), which change the frequencies by more than about 1 % there, are not "
            "modelled: the frequencies above are then too high; theory = 'timoshenko' models "
            "them."))
    else:
        blocks.append(Paragraph(
            f"Every segment has L/depth ≥ {SLENDERNESS_LIMIT:g}, where shear and rotary inertia "
            "change the lowest frequencies by less than about 1 %; higher modes, whose "
            "half-wavelength approaches the depth, are affected more."))

    # 4  mode shapes
    if figures:
        from .plots import mode_shapes_plot

        blocks += [
            Heading("4  Mode shapes"),
            Paragraph("Each mode shape w(x) is scaled so that its largest deflection is +1; one "
                      "panel per mode, with its frequency."),
            Figure("modes", f"Figure 2  Mode shapes by the {result.method} method against "
                   "x [m], one panel per mode.",
                   lambda: mode_shapes_plot(result, reference="self", panels=True,
                                            markers=False)),
        ]
    blocks += [Heading("References"), Items([PAPER, NAGULESWARAN])]
    return name, blocks


def write_design_note(
    result: ModalResult,
    path: str | Path,
    *,
    source: str | Path | None = None,
    date: str | None = None,
    title: str | None = None,
    figures: bool = True,
) -> list[Path]:
    """Write a design note on one result: HTML (``.html``) or Markdown (``.md``).

    Parameters
    ----------
    result : ModalResult
        The frequencies and mode shapes to report (normally the exact method's).
    path : str or Path
        The note. A Markdown note writes its figures beside it as
        ``<stem>-beam.svg`` and ``<stem>-modes.svg``.
    source : str or Path, optional
        The beam file the result came from: its name and SHA-256 go in the header.
    date : str, optional
        The date printed (default: today, ISO 8601, UTC).
    title : str, optional
        The note's title (default: the beam's).
    figures : bool
        Draw the figures (needs matplotlib).

    Returns
    -------
    list of Path
        The files written, the note first.

    Raises
    ------
    ValueError
        If the extension is not .html, .htm, .md or .markdown.
    OSError
        If a file cannot be written, or ``source`` cannot be read.
    """
    report_format(path)
    when = date if date is not None else datetime.datetime.now(datetime.UTC).date().isoformat()
    name, blocks = _design_document(result, Path(source) if source is not None else None,
                                    when, figures, title)
    return _write(path, name, blocks)


def write_report(
    beam: Beam,
    path: str | Path,
    *,
    kind: str = "design",
    n_modes: int = DEFAULT_MODES,
    divisions: int = 3,
    elements: int = 10,
    study_divisions: Sequence[int] = (1, 2, 3),
    study_elements: Sequence[int] = (1, 2, 4, 8),
    figures: bool = True,
    source: str | Path | None = None,
    date: str | None = None,
) -> list[Path]:
    """Compute what a report of ``kind`` needs and write it (the ``stepbeam report`` command).

    Parameters
    ----------
    beam : Beam
        The beam.
    path : str or Path
        The report: HTML (``.html``) or Markdown (``.md``), by the extension.
    kind : {"design", "study"}
        ``"design"`` (default): the exact method's frequencies and mode shapes in a
        design note (`write_design_note`); ``"study"``: the three methods side by
        side and their convergence studies (`write_study_report`).
    n_modes : int
        Number of modes, lowest first (rigid-body modes count).
    divisions, elements : int
        study: RMB divisions p and FEM elements per segment of the side-by-side table.
    study_divisions, study_elements : sequence of int
        study: the refinements of the RMB and FEM convergence studies (per segment).
    figures : bool
        Draw the figures (needs matplotlib; without it the report says they are
        left out).
    source : str or Path, optional
        design: the beam file, named with its SHA-256 in the header.
    date : str, optional
        design: the date printed (default today).

    Returns
    -------
    list of Path
        The files written, the report first.

    Raises
    ------
    BeamError
        For an unknown ``kind``.
    SolverError
        design: if the exact method fails (a study report records failures instead).
    ValueError
        If the extension is not .html, .htm, .md or .markdown.
    OSError
        If a file cannot be written.

    Notes
    -----
    In a study report a method that fails on the beam (SolverError or
    BeamError) is reported as such, and the rest goes on.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from stepbeam import paper_beam
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "report.html"
    >>> [p.name for p in write_report(paper_beam(), out, figures=False)]
    ['report.html']
    """
    if kind not in REPORT_KINDS:
        raise BeamError(f"kind must be one of {', '.join(REPORT_KINDS)}, got {kind!r}")
    report_format(path)
    if kind == "design":
        result = modal_analysis(beam, "exact", n_modes)
        return write_design_note(result, path, source=source, date=date, figures=figures)
    results = _compute_comparison(beam, n_modes, divisions, elements)
    exact = isinstance(results, Comparison) or isinstance(results.get("exact"), ModalResult)
    studies = {"rmb": _study(beam, "rmb", study_divisions, n_modes, exact),
               "fem": _study(beam, "fem", study_elements, n_modes, exact)}
    return write_study_report(results, studies, path, beam=beam, figures=figures)
