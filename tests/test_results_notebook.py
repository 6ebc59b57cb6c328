"""Results for notebooks: DataFrames with units, HTML views with Hz first, repr in Hz.

Values checked: the paper's Table 1 exact row (Naguleswaran 2002, 5 decimals: tolerance
half a unit of the 5th decimal), and f = lambda^2 / (2 pi L^2) sqrt(E1 I1 / (rho1 A1))
computed here from segment 1's data (the definition of lambda, eq. (17) of the paper).
"""

from __future__ import annotations

import math
import re
import sys

import numpy as np
import pytest

from stepbeam import modal_analysis, paper_beam
from stepbeam.study import compare_methods, convergence_study
from stepbeam.study.convergence import ConvergenceStudy

TABLE1_EXACT = (2.51010, 4.44542, 5.81961)
#: f ~ lambda^2: half a unit of lambda's 5th decimal (relative 2e-6 at 2.51) is 4e-6 in f,
#: plus the 6 significant digits f is printed with.
F_RTOL = 2 * 0.5e-5 / 2.51 + 0.5e-5
MISSING = "to_dataframe needs pandas: pip install 'stepbeam[dataframe]'"


def hz_from_lambda(lam: float) -> float:
    beam = paper_beam()
    first = beam.segments[0]
    return lam**2 / (2 * math.pi * beam.length**2) * math.sqrt(
        first.bending_stiffness / first.mass_per_length)


@pytest.fixture(scope="module")
def exact():
    return modal_analysis(paper_beam(), "exact", 3)


def test_repr_shows_frequencies_in_hz(exact) -> None:
    text = repr(exact)
    hz = [float(v) for v in re.search(r"frequency_hz=\[([^\]]*)\]", text).group(1).split(",")]
    np.testing.assert_allclose(hz, [hz_from_lambda(v) for v in TABLE1_EXACT], rtol=F_RTOL)
    assert text.startswith("ModalResult(method='exact', n_modes=3, frequency_hz=[")


def test_result_dataframe_has_units_and_hz_first(exact) -> None:
    pd = pytest.importorskip("pandas")
    frame = exact.to_dataframe()
    assert isinstance(frame, pd.DataFrame)
    assert list(frame.columns) == ["frequency_hz", "omega_rad_s", "lambda", "rigid"]
    assert frame.index.name == "mode" and list(frame.index) == [1, 2, 3]
    np.testing.assert_allclose(frame["lambda"], TABLE1_EXACT, atol=0.5e-5)
    np.testing.assert_allclose(frame["frequency_hz"], [hz_from_lambda(v) for v in frame["lambda"]],
                               rtol=1e-12)
    np.testing.assert_allclose(frame["omega_rad_s"], 2 * math.pi * frame["frequency_hz"], rtol=1e-15)
    assert frame.attrs["units"]["frequency_hz"] == "Hz"
    assert frame.attrs["units"]["omega_rad_s"] == "rad/s"
    assert frame.attrs["method"] == "exact"


def test_comparison_and_study_dataframes() -> None:
    pytest.importorskip("pandas")
    beam = paper_beam()
    comparison = compare_methods(beam, 3, divisions=1, elements=4)
    frame = comparison.to_dataframe()
    assert frame.index.names == ["mode", "method"]
    assert frame.columns[0] == "frequency_hz"
    assert list(frame.loc[1].index) == ["exact", "rmb", "fem"]
    # the paper's Table 1, p = 1 row, and the exact row
    np.testing.assert_allclose(frame.xs("rmb", level="method")["lambda"], (2.50875, 4.41772, 5.75408),
                               atol=0.5e-5)
    np.testing.assert_allclose(frame.xs("exact", level="method")["lambda"], TABLE1_EXACT, atol=0.5e-5)
    assert (frame.xs("exact", level="method")["error_percent"] == 0).all()

    study = convergence_study(beam, "rmb", 3, divisions=[1, 2, 3])
    frame = study.to_dataframe()
    assert frame.index.names == ["divisions", "mode"] and frame.columns[0] == "frequency_hz"
    assert list(frame.columns) == ["frequency_hz", "omega_rad_s", "lambda", "error_percent", "order",
                                   "degrees_of_freedom", "time_s"]
    np.testing.assert_allclose(frame.loc[3]["lambda"], (2.51005, 4.44468, 5.81793), atol=0.5e-5)
    np.testing.assert_allclose(frame.loc[3]["frequency_hz"],
                               [hz_from_lambda(v) for v in frame.loc[3]["lambda"]], rtol=1e-12)
    # the paper's Table 1 errors of the p = 1 row: -0.054, -0.623, -1.126 %
    np.testing.assert_allclose(frame.loc[1]["error_percent"], (-0.054, -0.623, -1.126), atol=0.5e-3)
    assert frame.attrs["units"]["time_s"] == "s"
    assert frame.attrs["richardson_flags"] == [None, None, None]


def test_without_pandas_to_dataframe_says_what_to_install(exact, monkeypatch) -> None:
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas -> ImportError
    comparison = compare_methods(paper_beam(), 2, divisions=1, elements=2)
    study = convergence_study(paper_beam(), "rmb", 2, divisions=[1, 2])
    for obj in (exact, comparison, study):
        with pytest.raises(ImportError) as info:
            obj.to_dataframe()
        assert str(info.value) == MISSING
    # the notebook view needs no pandas
    assert "<table" in exact._repr_html_()


def cells(html_text: str) -> list[list[str]]:
    rows = re.findall(r"<tr>(.*?)</tr>", html_text)
    return [re.findall(r"<t[hd][^>]*>(.*?)</t[hd]>", row) for row in rows]


def test_result_html_lists_hz_first(exact) -> None:
    table = cells(exact._repr_html_())
    assert table[0] == ["mode", "f [Hz]", "ω [rad/s]", "λ [-]"]
    hz = [float(row[1]) for row in table[1:]]
    np.testing.assert_allclose(hz, [hz_from_lambda(v) for v in TABLE1_EXACT], rtol=F_RTOL)
    np.testing.assert_allclose([float(r[3]) for r in table[1:]], TABLE1_EXACT, atol=0.5e-5)


def test_beam_html_has_the_drawing_and_the_tables() -> None:
    pytest.importorskip("matplotlib")
    from stepbeam.post.notebook import beam_html

    first, second = beam_html(paper_beam()), beam_html(paper_beam())
    assert first.count("<svg") == 1 and "<table" in first
    ids = set(re.findall(r'id="([^"]+)"', first)) & set(re.findall(r'id="([^"]+)"', second))
    assert not ids  # two drawings in one notebook do not share element ids
    assert "clamped" in first and "free" in first
    # L/depth of segment 1: 0.5 m / 30 mm
    assert cells(first)[1][-1] == f"{0.5 / 0.030:.3g}"
    assert "<svg" not in beam_html(paper_beam(), drawing=False)


def test_beam_html_without_matplotlib_is_the_tables(monkeypatch) -> None:
    from stepbeam.post import notebook

    def missing(beam):
        raise ImportError("plotting needs matplotlib: pip install 'stepbeam[plot]'")

    monkeypatch.setattr(notebook, "_beam_svg", missing)
    text = notebook.beam_html(paper_beam())
    assert "<svg" not in text and "<table" in text


def test_comparison_and_study_html() -> None:
    comparison = compare_methods(paper_beam(), 3, divisions=1, elements=4)
    table = cells(comparison._repr_html_())
    assert table[0][:2] == ["mode", "f exact [Hz]"]
    assert float(table[1][1]) == pytest.approx(hz_from_lambda(TABLE1_EXACT[0]), rel=F_RTOL)
    assert float(table[1][3]) == pytest.approx(-0.054, abs=0.5e-3)  # Table 1, p = 1, mode 1

    study = convergence_study(paper_beam(), "rmb", 3, divisions=[1, 2, 3])
    table = cells(study._repr_html_())
    assert table[0][1] == "f1 [Hz] (λ error %)"
    assert [r[0] for r in table[1:]] == ["1", "2", "3", "exact", "Richardson"]
    assert "†" not in study._repr_html_()


def test_a_flagged_richardson_value_is_marked_with_its_reason() -> None:
    # mode 2 diverges (+1.2 %, +6.9 %): not in the asymptotic range
    exact = [2.0, 4.0]
    lam = [[2.0 * (1 + 1e-3 / p**3), 4.0 * (1 + e)]
           for p, e in zip((1, 2, 3), (0.001, 0.012, 0.069), strict=True)]
    study = ConvergenceStudy(
        beam=paper_beam(), method="rmb", divisions=np.array([1, 2, 3]), lam=np.array(lam),
        degrees_of_freedom=np.array([24, 48, 72]), times=np.zeros(3), exact=np.array(exact),
        row_options=({"disposition": "paper"},) * 3,
    )
    text = study._repr_html_()
    richardson = next(r for r in cells(text) if r[0] == "Richardson")
    assert "†" not in richardson[1] and richardson[2].endswith("†")
    assert "mode 2 not to be trusted: observed order" in text
