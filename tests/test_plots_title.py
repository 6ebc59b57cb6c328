"""Figures with any title: constant time, bounded text, "$" drawn as itself.

The defect: a 10^5-character title made ``plot modes`` take 78 s and ``report``
56 s (matplotlib lays out all of it). The drawn title is now at most
TITLE_LINES lines of TITLE_WIDTH characters, whatever the beam's title.
"""

from __future__ import annotations

import dataclasses
import time

import pytest

pytest.importorskip("matplotlib")

from stepbeam import modal_analysis, paper_beam  # noqa: E402
from stepbeam.post.plots import (  # noqa: E402
    TITLE_LINES,
    TITLE_WIDTH,
    beam_plot,
    figure_title,
    mode_shapes_plot,
)

LONG = "a very long title " * 5556  # 100 008 characters


def test_figure_title_is_bounded():
    for title in (LONG, "x" * 100_000, "short"):
        text = figure_title(title)
        lines = text.split("\n")
        assert len(lines) <= TITLE_LINES and all(len(line) <= TITLE_WIDTH for line in lines)
    assert figure_title("short") == "short"
    assert figure_title(LONG).endswith("…")
    assert figure_title(LONG).startswith("a very long title a very")
    assert figure_title("") == "Beam"


def test_a_long_title_plots_in_constant_time(tmp_path):
    beam = dataclasses.replace(paper_beam(), title=LONG)
    result = modal_analysis(beam, "exact", 3)
    start = time.perf_counter()
    for fig in (beam_plot(beam), mode_shapes_plot(result)):
        title = fig.axes[0].get_title(loc="left")
        assert len(title) <= TITLE_LINES * (TITLE_WIDTH + 1) + 80  # + the "mode shapes" line
        fig.savefig(tmp_path / "f.png")
    assert time.perf_counter() - start < 20.0  # was 78 s; about 2 s here


def test_dollar_signs_in_a_title_are_not_mathtext(tmp_path):
    beam = dataclasses.replace(paper_beam(), title=r"cost $5 and $\frac{")
    fig = beam_plot(beam)
    fig.savefig(tmp_path / "d.png")  # unbalanced mathtext would raise ValueError here
    assert fig.axes[0].get_title(loc="left") == r"cost \$5 and \$\frac{"


def test_a_long_title_in_a_report(tmp_path):
    from stepbeam.post.report import write_report

    beam = dataclasses.replace(paper_beam(), title=LONG)
    start = time.perf_counter()
    (path,) = write_report(beam, tmp_path / "r.html", n_modes=2, study_divisions=(1, 2),
                           study_elements=(1, 2))
    assert time.perf_counter() - start < 30.0  # was 56 s
    html = path.read_text(encoding="utf-8")
    assert LONG.strip() in html  # the text keeps the whole title; only figures shorten it
    assert "a very long title a very long title" in html and "…" in html
