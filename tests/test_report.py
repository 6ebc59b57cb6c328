"""The HTML and Markdown reports: complete, self-contained, and right about the paper's beam.

The numbers checked are the paper's Table 1 (Salinic & Nikolic 2013; exact row from
Naguleswaran 2002), printed to 5 decimals: tolerance half a unit of the 5th decimal.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote

import pytest

import stepbeam.methods
from stepbeam import SolverError, paper_beam
from stepbeam.cli import main
from stepbeam.post.report import write_report

pytest.importorskip("matplotlib")

OPTIONS = {"kind": "study", "study_divisions": (1, 2, 3), "study_elements": (1, 2, 4)}
TABLE1_EXACT = (2.51010, 4.44542, 5.81961)
TABLE1_RMB = {1: (2.50875, 4.41772, 5.75408), 2: (2.50994, 4.44279, 5.81369),
              3: (2.51005, 4.44468, 5.81793)}


class Page(HTMLParser):
    """Collects tables (as lists of rows of cell texts), figures and external references."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.tables: list[list[list[str]]] = []
        self.captions: list[str] = []
        self.figures: list[str] = []
        self.svgs = 0
        self.external: list[str] = []
        self.tags: list[str] = []
        self._cell: list[str] | None = None
        self._caption: list[str] | None = None
        self._stack: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.tags.append(tag)
        self._stack.append(tag)
        if tag in ("script", "link", "img", "iframe", "object"):
            self.external.append(tag)
        for name, value in attrs:
            if name in ("src", "href") and value and not value.startswith("#"):
                self.external.append(value)
        if tag == "table":
            self.tables.append([])
        elif tag == "tr":
            self.tables[-1].append([])
        elif tag in ("td", "th"):
            self._cell = []
        elif tag == "caption":
            self._caption = []
        elif tag == "figure":
            self.figures.append(dict(attrs).get("id") or "")
        elif tag == "svg":
            self.svgs += 1

    def handle_endtag(self, tag: str) -> None:
        if tag in ("td", "th") and self._cell is not None:
            self.tables[-1][-1].append("".join(self._cell).strip())
            self._cell = None
        elif tag == "caption" and self._caption is not None:
            self.captions.append("".join(self._caption).strip())
            self._caption = None

    def handle_data(self, data: str) -> None:
        if self._cell is not None:
            self._cell.append(data)
        if self._caption is not None:
            self._caption.append(data)


@pytest.fixture(scope="module")
def html_report(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Page]:
    path = tmp_path_factory.mktemp("html") / "report.html"
    assert write_report(paper_beam(), path, **OPTIONS) == [path]
    page = Page()
    page.feed(path.read_text(encoding="utf-8"))
    page.close()
    return path, page


def table(page: Page, caption_start: str) -> list[list[str]]:
    index = next(i for i, c in enumerate(page.captions) if c.startswith(caption_start))
    return page.tables[index]


def number(cell: str) -> float:
    return float(re.match(r"[-+0-9.e]+", cell).group())  # type: ignore[union-attr]


def test_the_html_report_holds_every_table_and_figure(html_report: tuple[Path, Page]) -> None:
    _, page = html_report
    for start in ("Table 1.1", "Table 1.2", "Table 2.1", "Table 2.2", "Table 4.1", "Table 4.2"):
        assert any(c.startswith(start) for c in page.captions), start
    assert page.figures == ["figure-beam", "figure-modes", "figure-convergence"]
    assert page.svgs == 3
    assert len(table(page, "Table 1.1")) == 1 + 4  # header and four segments


def test_the_html_report_needs_no_network_and_no_other_file(
    html_report: tuple[Path, Page],
) -> None:
    path, page = html_report
    assert page.external == []
    text = path.read_text(encoding="utf-8")
    # No address at all, but the names of the SVG namespaces (identifiers, never fetched).
    assert "http" not in re.sub(r'xmlns(:\w+)?="[^"]*"', "", text)
    assert "@import" not in text and "url(http" not in text
    ids = re.findall(r'\bid="([^"]+)"', text)
    assert len(ids) == len(set(ids)), "ids must be unique across the inline figures"


def test_the_html_report_cites_the_methods_and_gives_units(
    html_report: tuple[Path, Page],
) -> None:
    path, _ = html_report
    text = path.read_text(encoding="utf-8")
    assert "Šalinić" in text and "Nikolić" in text and "2013" in text
    assert "Naguleswaran" in text and "44 (2002) 2541–2555" in text
    for unit in ("[m]", "[m²]", "[m⁴]", "[GPa]", "[kg/m³]", "[rad/s]", "[Hz]", "[s]", "[%]"):
        assert unit in text


def test_the_frequency_table_matches_the_paper(html_report: tuple[Path, Page]) -> None:
    _, page = html_report
    header, *rows = table(page, "Table 2.1")
    assert header[:2] == ["mode", "λ exact"]
    col = header.index("λ RMB (p = 3)")
    for k, row in enumerate(rows):
        assert number(row[1]) == pytest.approx(TABLE1_EXACT[k], abs=0.5e-5 + 1e-12)
        assert number(row[col]) == pytest.approx(TABLE1_RMB[3][k], abs=0.5e-5 + 1e-12)
    assert any(h.startswith("λ FEM") for h in header)


def test_the_convergence_table_is_the_paper_s_table_1(html_report: tuple[Path, Page]) -> None:
    _, page = html_report
    header, *rows = table(page, "Table 4.1")
    assert header[:4] == ["p", "λ1 (error %)", "λ2 (error %)", "λ3 (error %)"]
    by_row = {r[0]: r for r in rows}
    for p, values in TABLE1_RMB.items():
        for k, value in enumerate(values):
            assert number(by_row[str(p)][1 + k]) == pytest.approx(value, abs=0.5e-5 + 1e-12)
    # The paper's errors, printed with one significant digit: -0.05, -0.6, -1.1 % at p = 1.
    errors = [float(re.search(r"\(([-+0-9.e]+)\)", c).group(1))  # type: ignore[union-attr]
              for c in by_row["1"][1:4]]
    for error, printed in zip(errors, (-0.05, -0.6, -1.1), strict=True):
        digit = 0.01 if printed == -0.05 else 0.1  # the unit of the last printed digit
        assert abs(error - printed) <= 0.5 * digit + 1e-12
    assert [number(c) for c in by_row["exact"][1:4]] == pytest.approx(TABLE1_EXACT, abs=0.5e-5)
    assert "observed order" in by_row


def test_the_markdown_report_references_svg_files_beside_it(tmp_path: Path) -> None:
    path = tmp_path / "beam report.md"
    written = write_report(paper_beam(), path, **OPTIONS)
    assert written[0] == path and len(written) == 4
    text = path.read_text(encoding="utf-8")
    links = [unquote(link) for link in re.findall(r"!\[(?:\\.|[^\]\\])*\]\(([^)\s]+)\)", text)]
    assert links == ["beam report-beam.svg", "beam report-modes.svg",
                     "beam report-convergence.svg"]
    for link in links:
        root = ET.parse(tmp_path / link).getroot()
        assert root.tag.endswith("svg")
    assert "| mode | λ exact |" in text
    assert "**Table 4.1" in text and "Naguleswaran" in text


def test_without_figures_and_with_a_failing_method_the_report_still_tells_its_story(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def failing_fem(beam, n_modes, *, elements=10, mass="consistent", normalization="max"):  # type: ignore[no-untyped-def]
        raise SolverError("the eigensolver did not converge")

    monkeypatch.setitem(stepbeam.methods.METHODS, "fem", failing_fem)
    path = tmp_path / "report.html"
    write_report(paper_beam(), path, figures=False, **OPTIONS)
    page = Page()
    text = path.read_text(encoding="utf-8")
    page.feed(text)
    assert page.svgs == 0 and page.figures == []
    assert "The fem method failed on this beam: SolverError: the eigensolver did not converge" \
        in text
    assert "The FEM convergence study failed" in text
    header = table(page, "Table 2.1")[0]
    assert not any(h.startswith("λ FEM") for h in header)
    assert "RMB: the rigid multibody method of Šalinić &amp; Nikolić (2013). Each segment is cut " \
        "into p = 3 divisions" in text


def test_a_failed_method_s_description_names_no_value(tmp_path: Path,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    """The RMB failed, so its divisions are unknown: "cut into p divisions", not
    "p = p" (and FEM's elements, likewise, "N")."""
    def failing(beam, n_modes, **options):  # type: ignore[no-untyped-def]
        raise SolverError("did not converge")

    monkeypatch.setitem(stepbeam.methods.METHODS, "rmb", failing)
    monkeypatch.setitem(stepbeam.methods.METHODS, "fem", failing)
    path = tmp_path / "report.md"
    write_report(paper_beam(), path, figures=False, **OPTIONS)
    text = path.read_text(encoding="utf-8")
    assert "Each segment is cut into p divisions;" in text and "p = p" not in text
    assert "N elements per segment" in text


def test_the_report_command(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "r.md"
    argv = ["report", "--kind", "study", "-o", str(out), "--modes", "2", "--study-divisions", "1,2",
            "--study-elements", "1,2"]
    assert main(argv) == 0
    assert capsys.readouterr().out.strip() == f"wrote {out} and 3 figure file(s)"
    assert main(["report", "-o", str(tmp_path / "r.pdf")]) == 2
    assert "must end in .html, .htm, .md, .markdown" in capsys.readouterr().err
    with pytest.raises(ValueError, match="report format"):
        write_report(paper_beam(), tmp_path / "r.txt")


def test_the_beam_section_numbers_its_tables_as_they_appear_and_ends_forces_inside() -> None:
    """The tower (a head mass, no springs, gravity): tables 1.1 .. 1.4 without a gap, and
    each segment's axial force range taken inside it: the top segment ends at minus the
    head's weight m g (the mass at the free end adds its weight beyond it), the bottom one
    starts at minus the whole weight."""
    from stepbeam import load_beam
    from stepbeam.post._document import Table
    from stepbeam.post.report import _beam_section

    tower = load_beam(Path(__file__).resolve().parent.parent / "examples" / "tower.toml")
    tables = [b for b in _beam_section(tower, figures=False) if isinstance(b, Table)]
    assert [t.caption.split()[1] for t in tables] == ["1.1", "1.2", "1.3", "1.4"]
    forces = tables[-1]
    assert forces.caption.startswith("Table 1.4  Axial force")
    g = tower.gravity
    low, high = (float(v) for v in forces.rows[-1][2].split(" … "))
    assert high == pytest.approx(-2000.0 * g, rel=1e-6)  # the head mass, 2 t
    low, _ = (float(v) for v in forces.rows[0][2].split(" … "))
    assert low == pytest.approx(-tower.total_mass * g, rel=1e-6)


def test_a_report_path_of_the_wrong_kind_is_a_beam_error(tmp_path: Path) -> None:
    """None gave pathlib's TypeError, a .docx a bare ValueError (`BeamError` is one)."""
    from stepbeam import BeamError

    with pytest.raises(BeamError, match="the report's path must be a file path"):
        write_report(paper_beam(), None)  # type: ignore[arg-type]
    with pytest.raises(BeamError, match=r"the file name must end in \.html, \.htm, \.md"):
        write_report(paper_beam(), tmp_path / "report.docx")
