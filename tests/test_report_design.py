"""The design note and the report kinds; the HTML seen in a real headless browser.

Values checked: the paper's Table 1 exact row (Naguleswaran 2002, 5 decimals), the
SHA-256 of the input file from hashlib, L/depth from the segment data of the paper.
The browser tests run where Debian's chromium is installed and are skipped elsewhere.
"""

from __future__ import annotations

import hashlib
import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from stepbeam import STEEL, Beam, Circle, Material, Segment, beam_to_toml, load_beam, paper_beam
from stepbeam.cli import main
from stepbeam.post import write_design_note, write_report, write_study_report
from stepbeam.study import compare_methods, convergence_study
from test_report import Page, table

pytest.importorskip("matplotlib")

TABLE1_EXACT = (2.51010, 4.44542, 5.81961)


def page_of(path: Path) -> Page:
    page = Page()
    page.feed(path.read_text(encoding="utf-8"))
    page.close()
    return page


@pytest.fixture(scope="module")
def design(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    folder = tmp_path_factory.mktemp("design")
    source = folder / "shaft.toml"
    source.write_text(beam_to_toml(paper_beam()), encoding="utf-8")
    out = folder / "note.html"
    assert write_report(load_beam(source), out, source=source, date="2025-01-31") == [out]
    return out, source


def test_the_design_note_has_its_header_frequencies_limits_and_figures(design) -> None:
    out, source = design
    page = page_of(out)
    header = dict((row[0], row[1]) for row in table(page, "Document")[1:])
    assert header["input file"] == "shaft.toml"
    assert header["SHA-256 of the input file"] == hashlib.sha256(source.read_bytes()).hexdigest()
    assert header["date"] == "2025-01-31" and header["method"] == "exact"
    import stepbeam

    assert header["stepbeam version"] == stepbeam.__version__
    freq = table(page, "Table 2.1")
    assert freq[0] == ["mode", "f [Hz]", "ω [rad/s]", "λ [-]"]
    np.testing.assert_allclose([float(r[3]) for r in freq[1:]], TABLE1_EXACT, atol=0.5e-5)
    slender = table(page, "Table 3.1")[1:]
    beam = paper_beam()
    assert [float(r[3]) for r in slender] == pytest.approx(
        [float(f"{s.length / s.section.depth:.3g}") for s in beam.segments])
    text = out.read_text(encoding="utf-8")
    assert "Euler–Bernoulli beam theory" in text and "damping, axial force" in text
    assert "relative accuracy of 1e-12" in text
    assert page.figures == ["figure-beam", "figure-modes"] and page.svgs == 2
    assert "break-inside: avoid" in text and "@page" in text


def test_a_stubby_segment_is_named_with_its_slenderness(tmp_path: Path) -> None:
    stubby = Beam([Segment(0.2, Circle(0.05), STEEL), Segment(1.0, Circle(0.03), STEEL)],
                  "clamped", "free", title="stub")
    out = tmp_path / "n.md"
    written = write_report(stubby, out)
    assert [p.name for p in written] == ["n.md", "n-beam.svg", "n-modes.svg"]
    text = out.read_text(encoding="utf-8")
    assert "| 1 | 0.2 | 50 | 4 | below 10: see note |" in text  # 0.2 m / 50 mm = 4
    assert "Segment 1: L/depth below 10" in text and "theory = 'timoshenko' models them" in text
    assert "Euler–Bernoulli beam theory: plane sections stay plane" in text


def test_a_timoshenko_design_note_names_its_theory(tmp_path: Path) -> None:
    material = Material(STEEL.youngs_modulus, STEEL.density, poisson_ratio=0.3)
    stubby = Beam([Segment(0.2, Circle(0.05), material), Segment(1.0, Circle(0.03), material)],
                  "clamped", "free", title="stub", theory="timoshenko")
    out = tmp_path / "t.md"
    write_report(stubby, out, figures=False)
    text = out.read_text(encoding="utf-8")
    assert "A Timoshenko beam of length" in text
    assert "Timoshenko beam theory: shear deformation" in text
    assert "not modelled: the frequencies above are then too high" not in text


def test_the_reports_take_results_and_compute_nothing(tmp_path: Path, monkeypatch) -> None:
    beam = paper_beam()
    comparison = compare_methods(beam, 3, divisions=3, elements=4)
    studies = [convergence_study(beam, "rmb", 3, divisions=[1, 2, 3]),
               convergence_study(beam, "fem", 3, elements=[1, 2, 4])]
    exact = comparison.results["exact"]

    def no_analysis(*args, **kwargs):
        raise AssertionError("the report ran an analysis")

    monkeypatch.setattr("stepbeam.post.report.modal_analysis", no_analysis)
    monkeypatch.setattr("stepbeam.post.report.compare_methods", no_analysis)
    monkeypatch.setattr("stepbeam.post.report.convergence_study", no_analysis)
    monkeypatch.setattr("stepbeam.post.plots._reference", lambda result, reference: result)
    study_page = tmp_path / "study.html"
    write_study_report(comparison, studies, study_page)
    rmb = table(page_of(study_page), "Table 4.1")
    assert rmb[3][1].startswith("2.51005")  # the paper's p = 3 row
    note = tmp_path / "note.html"
    write_design_note(exact, note, figures=False)
    assert "none (built-in or in-memory beam)" in note.read_text(encoding="utf-8")


def test_the_study_report_flags_an_untrusted_richardson_value(tmp_path: Path) -> None:
    from stepbeam.study.convergence import ConvergenceStudy

    exact = [2.0, 4.0]
    lam = [[2.0 * (1 + 1e-3 / p**3), 4.0 * (1 + e)]
           for p, e in zip((1, 2, 3), (0.001, 0.012, 0.069), strict=True)]
    study = ConvergenceStudy(
        beam=paper_beam(), method="rmb", divisions=np.array([1, 2, 3]), lam=np.array(lam),
        degrees_of_freedom=np.array([24, 48, 72]), times=np.zeros(3), exact=np.array(exact),
        row_options=({"disposition": "paper"},) * 3,
    )
    comparison = compare_methods(paper_beam(), 2, divisions=1, elements=2)
    out = tmp_path / "s.html"
    write_study_report(comparison, [study], out, figures=False)
    rows = table(page_of(out), "Table 4.1")
    richardson = next(r for r in rows if r[0] == "Richardson")
    assert not richardson[1].endswith("†") and richardson[2].endswith("†")
    text = out.read_text(encoding="utf-8")
    q = math.log(0.012 / 0.069) / math.log(1.5)
    assert (f"† RMB, Richardson value of λ2 not to be trusted: observed order {q:.2f} is not "
            "within 1 of the theoretical order 3") in text


def test_report_kinds_on_the_command_line(tmp_path: Path, capsys) -> None:
    out = tmp_path / "d.md"
    assert main(["report", "-o", str(out), "--modes", "2"]) == 0
    assert capsys.readouterr().out.strip() == f"wrote {out} and 2 figure file(s)"
    assert out.read_text(encoding="utf-8").startswith("# Design note")
    with pytest.raises(SystemExit) as stop:
        main(["report", "--kind", "memo", "-o", str(out)])
    assert stop.value.code == 2
    assert "invalid choice: 'memo'" in capsys.readouterr().err
    with pytest.raises(ValueError, match="kind must be one of design, study"):
        write_report(paper_beam(), tmp_path / "x.html", kind="memo")


# ---------------------------------------------------------------------------- browser
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
needs_chromium = pytest.mark.skipif(
    CHROMIUM is None, reason="Debian's chromium is not installed (apt-get install chromium)")


def chromium(*args: str, user_dir: Path) -> None:
    assert CHROMIUM is not None
    subprocess.run(
        [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--no-first-run", f"--user-data-dir={user_dir}", *args],
        check=True, capture_output=True, timeout=120,
    )


@needs_chromium
def test_the_design_note_renders_in_a_headless_browser(design, tmp_path: Path) -> None:
    from matplotlib.image import imread

    out, _ = design
    png = tmp_path / "note.png"
    chromium(f"--screenshot={png}", "--window-size=1200,2000", out.resolve().as_uri(),
             user_dir=tmp_path / "profile")
    image = imread(png)
    assert image.shape[:2] == (2000, 1200)
    gray = image[..., :3].mean(axis=2)
    ink = gray < 0.5  # text, table rules, the beam's outline
    assert ink.mean() > 0.01, "the page is blank"
    rows = np.flatnonzero(ink.any(axis=1))
    assert rows[-1] - rows[0] > 1500  # content down the whole window, not one line
    # the beam figure's light-blue fill (#b8c7dc) is drawn: the SVG rendered
    fill = (np.abs(image[..., 0] - 0xB8 / 255) < 0.03) & (np.abs(image[..., 2] - 0xDC / 255) < 0.03)
    assert fill.sum() > 2000


@pytest.mark.slow
@needs_chromium
@pytest.mark.skipif(shutil.which("pdftotext") is None, reason="pdftotext (poppler) not installed")
def test_printed_tables_are_not_split_across_pages(tmp_path: Path) -> None:
    out = tmp_path / "study.html"
    write_report(paper_beam(), out, kind="study", n_modes=5)
    pdf = tmp_path / "study.pdf"
    chromium(f"--print-to-pdf={pdf}", "--no-pdf-header-footer", out.resolve().as_uri(),
             user_dir=tmp_path / "profile")
    text = subprocess.run(["pdftotext", "-layout", str(pdf), "-"], capture_output=True,
                          text=True, check=True).stdout
    pages = text.split("\f")
    assert len(pages) >= 3
    page = page_of(out)
    for caption, rows in zip(page.captions, page.tables, strict=True):
        number = caption.split()[1]
        last = rows[-1][0].split()[0]
        where = [k for k, p in enumerate(pages) if f"Table {number}" in p]
        assert where, caption
        # the table's last row is on the page of its caption
        tail = pages[where[0]].split(f"Table {number}", 1)[1]
        assert last in tail, (caption, last)
