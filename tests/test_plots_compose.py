"""Figures in the user's own grid of subplots, panels per mode, curves without markers.

The overlap check uses matplotlib's own renderer: the window extent of every text
(titles, legends, axis labels, annotations) of one axes must not intersect another
axes, nor another axes' texts.
"""

from __future__ import annotations

import math

import pytest

from stepbeam import modal_analysis, paper_beam
from stepbeam.cli import main
from stepbeam.study import compare_methods, convergence_study

matplotlib = pytest.importorskip("matplotlib")
from matplotlib.figure import Figure  # noqa: E402

from stepbeam.post import beam_plot, convergence_plot, mode_shapes_plot  # noqa: E402


def texts_of(ax):
    out = [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label, *ax.texts]
    legend = ax.get_legend()
    if legend is not None:
        out.append(legend)
    return [t for t in out if t.get_visible() and (not hasattr(t, "get_text") or t.get_text())]


def overlap(a, b) -> bool:
    return a.x0 < b.x1 - 0.5 and b.x0 < a.x1 - 0.5 and a.y0 < b.y1 - 0.5 and b.y0 < a.y1 - 0.5


def test_every_figure_composes_in_a_2x2_grid_without_overlaps() -> None:
    beam = paper_beam()
    comparison = compare_methods(beam, 3, divisions=2, elements=4)
    study = convergence_study(beam, "rmb", 3, divisions=[1, 2, 3])
    fig = Figure(figsize=(12, 8), layout="constrained")
    axs = fig.subplots(2, 2)
    assert beam_plot(beam, ax=axs[0, 0]) is fig
    assert comparison.plot(ax=axs[0, 1]) is fig
    assert comparison.plot(ax=axs[1, 0], panels=True) is fig  # the slot split in 3 rows
    assert convergence_plot([study], ax=axs[1, 1]) is fig
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    renderer = canvas.get_renderer()
    axes = fig.axes
    assert len(axes) == 3 + 3
    frames = {ax: ax.get_window_extent(renderer) for ax in axes}
    boxes = {ax: [(t, t.get_window_extent(renderer)) for t in texts_of(ax)] for ax in axes}
    assert sum(len(v) for v in boxes.values()) >= 15
    for ax in axes:
        for text, box in boxes[ax]:
            inside = fig.bbox
            assert inside.x0 - 1 <= box.x0 and box.x1 <= inside.x1 + 1, text  # on the figure
            for other in axes:
                if other is ax:
                    continue
                assert not overlap(box, frames[other]), (text, other.get_title(loc="left"))
                for _, other_box in boxes[other]:
                    assert not overlap(box, other_box), text
        heads = (ax.title, ax._left_title, ax._right_title)
        titles = [b for t, b in boxes[ax] if t in heads]
        for t, b in boxes[ax]:  # a title does not run into its own axes' other texts
            if t not in heads:
                assert not any(overlap(b, tb) for tb in titles), t


def test_panels_give_one_axes_per_mode_with_its_frequency_in_hz() -> None:
    result = modal_analysis(paper_beam(), "exact", 4)
    fig = mode_shapes_plot(result, panels=True)
    assert len(fig.axes) == 4
    for k, ax in enumerate(fig.axes):
        assert ax.get_title(loc="left") == f"mode {k + 1}: {float(result.frequency[k]):.5g} Hz"
        assert len([ln for ln in ax.get_lines() if len(ln.get_xdata()) > 100]) == 1
    # closed form of the paper's exact row: lambda = 2.51010 -> f = lambda^2 / (2 pi L^2) sqrt(EI/rhoA)
    first = paper_beam().segments[0]
    f1 = 2.51010**2 / (2 * math.pi * 4.0) * math.sqrt(first.bending_stiffness / first.mass_per_length)
    assert float(fig.axes[0].get_title(loc="left").split()[2]) == pytest.approx(f1, rel=1e-5)
    with pytest.raises(ValueError, match="4 modes need 4 axes, got 2"):
        mode_shapes_plot(result, panels=True, ax=list(Figure().subplots(2)))


def test_markers_can_be_turned_off() -> None:
    comparison = compare_methods(paper_beam(), 2, divisions=2, elements=4)
    with_points = comparison.plot()
    without = comparison.plot(markers=False)

    def marked(fig):
        return [ln for ln in fig.axes[0].get_lines() if ln.get_linestyle() == "None"
                and len(ln.get_xdata())]

    assert len(marked(with_points)) == 4 and marked(without) == []
    labels = [t.get_text() for t in without.axes[0].get_legend().get_texts()]
    assert labels == [f"mode {k + 1}: {float(comparison.results['exact'].frequency[k]):.5g} Hz"
                      for k in range(2)]


def test_plot_modes_methods_exact_and_panels(tmp_path, capsys) -> None:
    out = tmp_path / "m.svg"
    assert main(["plot", "modes", "--methods", "exact", "--panels", "--modes", "3",
                 "-o", str(out)]) == 0
    assert capsys.readouterr().out.strip() == f"wrote {out}"
    out2 = tmp_path / "m2.png"
    assert main(["plot", "modes", "--methods", "exact,rmb", "--lambda", "--modes", "2",
                 "--divisions", "1", "-o", str(out2)]) == 0
