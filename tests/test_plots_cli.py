"""``stepbeam plot``: files of the right format and size, clear errors, life without matplotlib."""

from __future__ import annotations

import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from stepbeam.cli import main

pytest.importorskip("matplotlib")

# 6 x 3 inches at 100 dpi: 600 x 300 pixels, 432 x 216 points.
SIZE = ["--size", "6x3", "--dpi", "100"]
FIGURES = {
    "beam": [],
    "modes": ["--modes", "2", "--divisions", "2", "--elements", "4"],
    "convergence": ["--modes", "2", "--divisions", "1,2", "--elements", "1,2"],
}


def check_file(path: Path) -> None:
    """The file is a valid PNG / SVG / PDF of 6 x 3 inches."""
    data = path.read_bytes()
    if path.suffix == ".png":
        from matplotlib.image import imread

        assert data.startswith(b"\x89PNG\r\n\x1a\n")
        assert imread(path).shape[:2] == (300, 600)
    elif path.suffix == ".svg":
        root = ET.fromstring(data)
        assert root.tag == "{http://www.w3.org/2000/svg}svg"
        assert (root.get("width"), root.get("height")) == ("432pt", "216pt")
    else:
        assert data.startswith(b"%PDF-") and data.rstrip().endswith(b"%%EOF")
        assert b"/MediaBox [ 0 0 432 216 ]" in data


@pytest.mark.parametrize("figure", list(FIGURES))
@pytest.mark.parametrize("ext", [".png", ".svg", ".pdf"])
def test_each_plot_command_writes_its_format_at_its_size(
    figure: str, ext: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / f"{figure}{ext}"
    assert main(["plot", figure, "-o", str(out), *SIZE, *FIGURES[figure]]) == 0
    assert capsys.readouterr().out.strip() == f"wrote {out}"
    check_file(out)


def test_plot_reads_a_beam_file_and_keeps_the_figure_s_own_size(tmp_path: Path) -> None:
    from stepbeam import beam_to_toml, paper_beam

    beam_file = tmp_path / "beam.toml"
    beam_file.write_text(beam_to_toml(paper_beam()))
    out = tmp_path / "beam.png"
    assert main(["plot", "beam", str(beam_file), "-o", str(out), "--dpi", "100"]) == 0
    from matplotlib.image import imread

    height, width = imread(out).shape[:2]
    assert width == 800 and 150 < height < 400  # 8 in wide, as tall as the drawing


def test_an_unknown_extension_is_a_one_line_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["plot", "beam", "-o", str(tmp_path / "beam.jpg")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "must end in .png, .svg, .pdf" in err
    assert not (tmp_path / "beam.jpg").exists()


def test_options_that_no_chosen_method_takes_are_an_error(
    capsys: pytest.CaptureFixture[str],
) -> None:
    argv = ["plot", "modes", "-o", "m.png", "--methods", "rmb", "--elements", "3"]
    assert main(argv) == 2
    assert "--elements applies to --method fem, not 'rmb'" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["plot", "modes", "-o", "m.png", "--methods", "exakt"], "expected a comma-separated"),
        (["plot", "beam", "-o", "b.png", "--size", "big"], "expected WxH"),
        (["plot", "beam"], "required: -o/--output"),
        (["plot"], "required: FIGURE"),
    ],
)
def test_bad_arguments_exit_2_with_a_message(
    argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as stop:
        main(argv)
    assert stop.value.code == 2
    assert message in capsys.readouterr().err


# Runs the command line in a fresh interpreter in which `import matplotlib` fails.
_WITHOUT_MATPLOTLIB = """
import sys, importlib.abc

class NoMatplotlib(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name == "matplotlib" or name.startswith("matplotlib."):
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
        return None

sys.meta_path.insert(0, NoMatplotlib())
from stepbeam.cli import main
status = main(sys.argv[1:])
assert not any(m.startswith("matplotlib") for m in sys.modules), "matplotlib was imported"
sys.exit(status)
"""


def without_matplotlib(*argv: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", _WITHOUT_MATPLOTLIB, *argv], cwd=cwd,
                          capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("figure", list(FIGURES))
def test_without_matplotlib_plot_commands_say_what_to_install(figure: str, tmp_path: Path) -> None:
    run = without_matplotlib("plot", figure, "-o", "out.png", cwd=tmp_path)
    assert run.returncode == 2
    assert run.stderr == (
        "stepbeam: error: plotting needs matplotlib: pip install 'stepbeam[plot]'\n"
    )
    assert not (tmp_path / "out.png").exists()


def test_without_matplotlib_the_other_commands_work(tmp_path: Path) -> None:
    run = without_matplotlib("solve", "--method", "rmb", "--modes", "2", "--divisions", "2", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    first = next(line.split() for line in run.stdout.splitlines() if line.split()[:1] == ["1"])
    assert float(first[1]) == pytest.approx(2.50994, abs=0.5e-5)  # the paper's Table 1, p = 2
    run = without_matplotlib("report", "-o", "report.html", "--modes", "2",
                             "--study-divisions", "1,2", "--study-elements", "1,2", cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert "the report has no figures: plotting needs matplotlib" in run.stderr
    text = (tmp_path / "report.html").read_text(encoding="utf-8")
    assert "The figures are left out" in text and "<svg" not in text
