"""The plot functions, on small synthetic results (no solver needed).

The synthetic mode shapes are the closed-form modes of a uniform cantilever,
w = cosh bx - cos bx - s (sinh bx - sin bx), with its "discrete points" taken on
the curve (like FEM nodes), so what the figures must show is known exactly.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from stepbeam import (
    CLAMPED,
    FREE,
    PINNED,
    SLIDING,
    STEEL,
    Beam,
    Circle,
    ModalResult,
    ModeShape,
    PointMass,
    Rectangle,
    Segment,
    SolverInfo,
    Spring,
    Support,
    Tube,
    paper_beam,
)

matplotlib = pytest.importorskip("matplotlib")

from matplotlib.figure import Figure  # noqa: E402

from stepbeam.post import beam_plot, convergence_plot, mode_shapes_plot  # noqa: E402
from stepbeam.post._mpl import figure_format, save_figure, svg_text  # noqa: E402

from reference import roots as cantilever_roots  # noqa: E402

LENGTH = 2.0
UNIFORM = Beam([Segment(LENGTH, Circle(0.03), STEEL)], CLAMPED, FREE, title="uniform cantilever")


@dataclass(frozen=True, kw_only=True)
class CantileverShape(ModeShape):
    """Closed-form mode of a uniform cantilever of length LENGTH."""

    beta: float  # [1/m]
    nodes: int = 11
    flip: bool = False

    def _raw(self, x: np.ndarray) -> np.ndarray:
        b, L = self.beta, LENGTH
        s = (math.cosh(b * L) + math.cos(b * L)) / (math.sinh(b * L) + math.sin(b * L))
        w = np.cosh(b * x) - np.cos(b * x) - s * (np.sinh(b * x) - np.sin(b * x))
        return -w if self.flip else w

    def _deflection(self, x: np.ndarray) -> np.ndarray:
        return self._raw(x)

    def _sample_points(self) -> np.ndarray:
        return np.linspace(0.0, LENGTH, 201)

    def _modal_mass(self) -> float:
        x = np.linspace(0.0, LENGTH, 2001)
        w = self._raw(x)
        return float(UNIFORM.segments[0].mass_per_length * np.sum((w[1:] ** 2 + w[:-1] ** 2) / 2)
                     * (x[1] - x[0]))

    @property
    def points(self) -> tuple[np.ndarray, np.ndarray] | None:
        if not self.nodes:
            return None  # like the exact method: no discrete points
        x = np.linspace(0.0, LENGTH, self.nodes)
        return x, self.deflection(x)


def cantilever_result(method: str = "fem", n_modes: int = 3, *, flip: bool = False,
                      normalization: str = "max") -> ModalResult:
    roots = cantilever_roots("clamped", "free", 4)[:n_modes]  # 1 + cos cosh = 0
    omega = np.array([UNIFORM.omega_from_coefficient(z) for z in roots])
    shapes = tuple(
        CantileverShape(number=k + 1, omega=float(w), beta=z / LENGTH, flip=flip and k == 0,
                        nodes=0 if method == "exact" else 11)
        .normalized(normalization)  # type: ignore[arg-type]
        for k, (w, z) in enumerate(zip(omega, roots, strict=True))
    )
    info = SolverInfo(method, options={"normalization": normalization, "elements": 10})
    return ModalResult(UNIFORM, method, shapes, info)


@dataclass(frozen=True)
class FakeStudy:
    method: str
    degrees_of_freedom: np.ndarray
    lam: np.ndarray
    exact: np.ndarray | None
    richardson: np.ndarray | None
    observed_order: np.ndarray


def fake_study(method: str, order: float, *, exact: bool = True) -> FakeStudy:
    p = np.array([1.0, 2.0, 4.0, 8.0])
    ref = np.array([2.5, 4.4])
    lam = ref * (1.0 - 0.01 * p[:, None] ** -order)
    return FakeStudy(method, 6 * p, lam, ref if exact else None, None if exact else ref,
                     np.array([order, order]))


# ---------------------------------------------------------------------------- beam
def all_texts(fig: Figure) -> list[str]:
    return [t.get_text() for ax in fig.axes for t in ax.texts] + [
        ax.get_title(loc="left") for ax in fig.axes
    ]


def test_beam_plot_of_the_paper_beam_labels_every_segment_and_the_length() -> None:
    fig = beam_plot(paper_beam())
    assert isinstance(fig, Figure)
    texts = all_texts(fig)
    for label in ("0.5 m", "0.6 m", "0.4 m", "L = 2 m", "(1) ⌀30 mm", "(4) ⌀7.5 mm"):
        assert label in texts
    assert "Three-stepped cantilever (Salinic & Nikolic 2013)" in texts
    # Four segment rectangles, drawn to scale in x.
    rects = [p for p in fig.axes[0].patches if type(p).__name__ == "Rectangle"]
    assert sorted(round(r.get_width(), 12) for r in rects) == [0.4, 0.5, 0.5, 0.6]


def test_beam_plot_draws_every_kind_of_support_and_attachment() -> None:
    beam = Beam(
        [Segment(0.8, Tube(0.05, 0.03), STEEL), Segment(0.6, Rectangle(0.02, 0.04), STEEL),
         Segment(0.6, Circle(0.025), STEEL)],
        left=PINNED, right=Support(1e5, 300.0),
        masses=[PointMass(1.4, 2.0), PointMass(2.0, 0.5, 0.01)],
        springs=[Spring(0.8, math.inf), Spring(1.1, 2e4), Spring(1.2, 0.0, math.inf),
                 Spring(1.3, 0.0, 50.0)],
    )
    texts = all_texts(beam_plot(beam))
    assert "2 kg" in texts and "0.5 kg\nJ = 0.01 kg·m²" in texts
    assert "k_t = 2e+04 N/m" in texts and "k_r = 50 N·m/rad" in texts and "slope held" in texts
    assert any("elastic (k_t = 1e+05 N/m, k_r = 300 N·m/rad)" in t for t in texts)
    for left, right in ((SLIDING, CLAMPED), (FREE, SLIDING), (Support(math.inf, 10.0), PINNED)):
        beam_plot(Beam([Segment(1.0, Circle(0.02), STEEL)], left, right))


def test_beam_plot_draws_on_a_given_axes_and_checks_the_depth_scale() -> None:
    fig = Figure()
    ax = fig.add_subplot()
    assert beam_plot(paper_beam(), ax=ax) is fig
    assert any("×10" in t for t in all_texts(beam_plot(paper_beam(), depth_scale=10.0)))
    with pytest.raises(ValueError, match="depth_scale"):
        beam_plot(paper_beam(), depth_scale=-1.0)


# ---------------------------------------------------------------------------- mode shapes
def cantilever_hz(lam: float) -> float:
    """f = lambda^2 / (2 pi L^2) sqrt(EI / rho A) [Hz] of the uniform cantilever (closed form)."""
    seg = UNIFORM.segments[0]
    return lam**2 / (2 * math.pi * LENGTH**2) * math.sqrt(seg.bending_stiffness
                                                         / seg.mass_per_length)


def test_mode_shapes_plot_draws_one_curve_per_mode_with_lambda_in_the_legend() -> None:
    result = cantilever_result()
    fig = mode_shapes_plot(result, reference="self", lam=True)
    ax = fig.axes[0]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels[:3] == [
        f"mode {k}: {cantilever_hz(lam):.5g} Hz, λ = {lam:.5f}"
        for k, lam in ((1, 1.8751040687), (2, 4.6940911330), (3, 7.8547574382))
    ]
    assert labels[0].startswith("mode 1: ") and "λ = 1.87510" in labels[0]
    assert labels[3] == "fem (10 el./segment) nodes"
    curves = [line for line in ax.get_lines() if line.get_label().startswith("mode")]
    assert len(curves) == 3
    x, y = curves[0].get_data()
    assert x[0] == 0.0 and x[-1] == LENGTH and np.max(np.abs(y)) == pytest.approx(1.0)


def test_points_of_another_result_are_put_on_the_curves() -> None:
    """Flipped or differently normalized points are brought onto the curve they belong to."""
    curves = cantilever_result("exact")
    flipped = cantilever_result("fem", flip=True)
    by_mass = cantilever_result("rmb", normalization="mass")
    fig = mode_shapes_plot(curves, modes=(1, 2), others=[flipped, by_mass], lam=True)
    ax = fig.axes[0]
    lines = [ln for ln in ax.get_lines() if len(ln.get_xdata()) and ln.get_zorder() > 1]
    # Per mode: the curve, then the points of each other result, in the colour of the curve.
    assert [ln.get_linestyle() for ln in lines] == ["-", "None", "None"] * 2
    for number, (curve, *markers) in enumerate((lines[:3], lines[3:]), start=1):
        assert curve.get_label().startswith(f"mode {number}:")
        for line in markers:
            assert line.get_markeredgecolor() == curve.get_color()
            x, w = line.get_data()
            np.testing.assert_allclose(w, curves.shapes[number - 1].deflection(x), atol=1e-12)
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    hz = f"{cantilever_hz(1.8751040687):.5g}, {cantilever_hz(4.6940911330):.5g} Hz"
    assert f"rmb particles: {hz}; λ = 1.87510, 4.69409" in labels
    assert "curves: exact solution" in ax.get_title(loc="left")


def test_mode_shapes_plot_checks_the_mode_numbers_and_modal_result_plot_delegates() -> None:
    result = cantilever_result()
    with pytest.raises(ValueError, match=r"modes must lie in 1\.\.3, got 4"):
        mode_shapes_plot(result, modes=[1, 4], reference="self")
    # ModalResult.plot(modes=None, ax=None) delegates to mode_shapes_plot (an exact result
    # is its own reference: nothing is computed).
    exact = cantilever_result("exact")
    ax = Figure().add_subplot()
    assert exact.plot(modes=[2], ax=ax) is ax.figure
    assert [t.get_text() for t in ax.get_legend().get_texts()][0] == (
        f"mode 2: {cantilever_hz(4.6940911330):.5g} Hz")  # Hz by default, lambda on request


# ---------------------------------------------------------------------------- convergence
def test_convergence_plot_draws_a_log_log_line_per_method_and_mode() -> None:
    fig = convergence_plot([fake_study("rmb", 2.0), fake_study("fem", 4.0)])
    ax = fig.axes[0]
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["rmb, mode 1: order 2.00", "rmb, mode 2: order 2.00",
                      "fem, mode 1: order 4.00", "fem, mode 2: order 4.00"]
    x, y = ax.get_lines()[2].get_data()
    np.testing.assert_allclose(x, [6, 12, 24, 48])
    np.testing.assert_allclose(y, [1.0 * p**-4.0 for p in (1, 2, 4, 8)], rtol=1e-9)
    assert "exact" in ax.get_title(loc="left")


def test_convergence_plot_leaves_out_zero_errors_and_falls_back_to_richardson() -> None:
    study = fake_study("rmb", 2.0, exact=False)
    lam = study.lam.copy()
    lam[-1] = study.richardson  # converged to round-off: no point on a log axis
    fig = convergence_plot(FakeStudy("rmb", study.degrees_of_freedom, lam, None,
                                     study.richardson, study.observed_order), modes=[1])
    ax = fig.axes[0]
    assert len(ax.get_lines()[0].get_xdata()) == 3
    assert "Richardson" in ax.get_title(loc="left")
    # A rigid-body mode (lambda = 0 = exact) has no error to draw: no line, no legend entry.
    rigid = np.column_stack([np.zeros(4), study.lam[:, 1]])
    fig = convergence_plot(FakeStudy("fem", study.degrees_of_freedom, rigid,
                                     np.array([0.0, 4.4]), None, np.array([np.nan, 2.0])))
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels == ["fem, mode 2: order 2.00"]
    with pytest.raises(ValueError, match="neither exact values nor a Richardson"):
        convergence_plot(FakeStudy("fem", study.degrees_of_freedom, lam, None, None,
                                   study.observed_order))
    with pytest.raises(ValueError, match="at least one study"):
        convergence_plot([])


# ---------------------------------------------------------------------------- files
def test_figures_are_written_in_the_format_of_their_extension(tmp_path: Path) -> None:
    fig = mode_shapes_plot(cantilever_result(), reference="self")
    fig.set_size_inches(6.0, 3.0)
    png = save_figure(fig, tmp_path / "m.png", dpi=100)
    from matplotlib.image import imread

    assert imread(png).shape[:2] == (300, 600)
    svg = ET.parse(save_figure(fig, tmp_path / "m.SVG")).getroot()
    assert (svg.get("width"), svg.get("height")) == ("432pt", "216pt")
    pdf = save_figure(fig, tmp_path / "m.pdf").read_bytes()
    assert pdf.startswith(b"%PDF-") and b"/MediaBox [ 0 0 432 216 ]" in pdf
    with pytest.raises(ValueError, match=r"must end in \.png, \.svg, \.pdf"):
        figure_format("m.jpg")


def test_the_same_figure_gives_the_same_bytes(tmp_path: Path) -> None:
    for name in ("a.svg", "a.pdf", "a.png"):
        first = save_figure(beam_plot(paper_beam()), tmp_path / name).read_bytes()
        second = save_figure(beam_plot(paper_beam()), tmp_path / ("b" + name)).read_bytes()
        assert first == second, name


def test_inline_svg_has_no_prologue_and_prefixed_ids() -> None:
    text = svg_text(beam_plot(paper_beam()), prefix="fig-beam")
    assert text.startswith("<svg")
    root = ET.fromstring(text)
    ids = [el.get("id") for el in root.iter() if el.get("id")]
    assert ids and all(i.startswith("fig-beam-") for i in ids)
    refs = [v for el in root.iter() for v in el.attrib.values() if "url(#" in v]
    assert all("url(#fig-beam-" in v for v in refs)
    assert "<text" in text  # text stays text (searchable, small)


def test_a_plot_given_the_wrong_object_says_which_it_wants() -> None:
    """A beam where a result belongs (an AttributeError on ``n_modes`` before)."""
    from stepbeam import BeamError, modal_analysis
    from stepbeam.post.plots import load_frequency_plot

    beam = paper_beam()
    with pytest.raises(BeamError, match="result must be a ModalResult, got Beam"):
        mode_shapes_plot(beam)  # type: ignore[arg-type]
    result = modal_analysis(beam, "fem", 2)
    with pytest.raises(BeamError, match="others must be a ModalResult, got Beam"):
        mode_shapes_plot(result, others=[beam])  # type: ignore[list-item]
    with pytest.raises(BeamError, match="beam must be a Beam, got ModalResult"):
        beam_plot(result)  # type: ignore[arg-type]
    with pytest.raises(BeamError, match="curve must be a LoadFrequencyCurve, got Beam"):
        load_frequency_plot(beam)  # type: ignore[arg-type]
