"""`compare_methods` and ``stepbeam compare``: the three methods side by side.

References: Table 1 of Salinic & Nikolic (2013) (RMB p = 3: errors -0.002 %, -0.02 %,
-0.03 %; exact lambda 2.51010, 4.44542, 5.81961 from Naguleswaran 2002) and the FEM
theory (10 elements per segment: omega^2 from above, within 1e-5).
"""

from __future__ import annotations

import csv
import io
import json

import numpy as np
import pytest

from stepbeam import BeamError, modal_analysis, paper_beam
from stepbeam.cli import main
from stepbeam.study import Comparison, compare_methods


@pytest.fixture(scope="module")
def comparison() -> Comparison:
    return compare_methods(paper_beam(), 3)


def run(capsys, *args):
    status = main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def test_table1(comparison):
    assert comparison.methods == ("exact", "rmb", "fem")
    assert comparison.results["exact"].lam == pytest.approx([2.51010, 4.44542, 5.81961], abs=5e-6)
    assert [f"{e:.1g}" for e in comparison.error_percent("rmb")] == ["-0.002", "-0.02", "-0.03"]
    fem = comparison.error_percent("fem") / 100
    assert np.all(fem > 0) and np.all((1 + fem) ** 4 - 1 < 1e-5)
    assert np.all(comparison.error_percent("exact") == 0)


def test_defaults_and_routing():
    c = compare_methods(paper_beam(), 2, divisions=1, elements=4, mass="lumped",
                        disposition="simpson", normalization="mass")
    rmb, fem = c.results["rmb"].info.options, c.results["fem"].info.options
    assert rmb["divisions"] == 1 and rmb["disposition"] == "simpson"
    assert fem["elements"] == 4 and fem["mass"] == "lumped"
    assert all(r.info.options["normalization"] == "mass" for r in c.results.values())
    assert c.results["fem"].info.degrees_of_freedom == 32


def test_to_dict_is_json(comparison):
    data = json.loads(json.dumps(comparison.to_dict(), allow_nan=False))
    assert data["reference"] == "exact" and data["n_modes"] == 3
    assert set(data["methods"]) == {"exact", "rmb", "fem"}
    assert data["methods"]["rmb"]["options"]["divisions"] == 3
    assert data["methods"]["fem"]["degrees_of_freedom"] == 80
    first = data["modes"][0]
    assert first["number"] == 1 and first["rigid"] is False
    assert first["fem"]["lambda"] == pytest.approx(float(comparison.results["fem"].lam[0]))
    assert first["rmb"]["error_percent"] == pytest.approx(comparison.error_percent("rmb")[0])


def test_rigid_modes_have_no_error():
    c = compare_methods(paper_beam().with_supports("free", "free"), 3)
    assert list(c.rigid) == [True, True, False]
    # one rule for eq. (16) everywhere: a rigid-body mode (both 0 rad/s) has error 0
    assert (c.error_percent("fem")[:2] == 0.0).all()
    data = c.to_dict()
    assert data["modes"][0]["fem"]["error_percent"] == 0.0
    assert data["modes"][2]["fem"]["error_percent"] != 0.0


@pytest.mark.parametrize(
    ("options", "match"),
    [
        ({"divisions": 0}, "divisions must be an integer >= 1, got 0"),
        ({"elements": 0}, "elements must be an integer >= 1, got 0"),
        ({"mass": "heavy"}, "mass must be one of 'consistent', 'lumped', got 'heavy'"),
        ({"element": 5}, "unknown option 'element' for compare"),
    ],
)
def test_bad_options(options, match):
    with pytest.raises(BeamError, match=match):
        compare_methods(paper_beam(), 3, **options)


# ------------------------------------------------------------------ the command
def test_cli_json(capsys, comparison):
    status, out, _ = run(capsys, "compare", "--format", "json")
    assert status == 0
    data = json.loads(out)
    assert [m["number"] for m in data["modes"]] == [1, 2, 3]
    for method in ("exact", "rmb", "fem"):
        lam = [m[method]["lambda"] for m in data["modes"]]
        assert lam == pytest.approx(list(comparison.results[method].lam), rel=1e-14)
        assert data["methods"][method]["time"] > 0
    assert [round(m["exact"]["lambda"], 5) for m in data["modes"]] == [2.51010, 4.44542, 5.81961]


def test_cli_options_reach_the_methods(capsys):
    status, out, _ = run(capsys, "compare", "--modes", "2", "--divisions", "2", "--elements", "5",
                         "--mass", "lumped", "--format", "json")
    assert status == 0
    data = json.loads(out)
    assert data["methods"]["rmb"]["options"]["divisions"] == 2
    assert data["methods"]["fem"]["options"] == {
        "normalization": "max", "elements": 5, "mass": "lumped", "eigensolver": "auto"}
    assert data["methods"]["fem"]["degrees_of_freedom"] == 40
    assert len(data["modes"]) == 2


def test_cli_csv_and_table(capsys):
    status, out, _ = run(capsys, "compare", "--format", "csv")
    assert status == 0
    rows = list(csv.DictReader(io.StringIO(out)))
    assert [(r["number"], r["method"]) for r in rows[:3]] == [("1", "exact"), ("1", "rmb"),
                                                              ("1", "fem")]
    assert len(rows) == 9
    status, out, _ = run(capsys, "compare")
    assert status == 0
    assert "error rmb [%]" in out and "lambda exact" in out and "divisions=3" in out


def test_cli_beam_file(capsys, tmp_path):
    from stepbeam import beam_to_toml

    path = tmp_path / "pp.toml"
    path.write_text(beam_to_toml(paper_beam().with_supports("pinned", "pinned")))
    status, out, _ = run(capsys, "compare", str(path), "--format", "json", "--modes", "1")
    assert status == 0
    reference = modal_analysis(paper_beam().with_supports("pinned", "pinned"), "exact", 1)
    assert json.loads(out)["modes"][0]["exact"]["lambda"] == pytest.approx(reference.lam[0])


@pytest.mark.parametrize(
    "args",
    [["--elements", "0"], ["--divisions", "-1"], ["--modes", "0"], ["--mass", "heavy"],
     ["--format", "xml"]],
)
def test_cli_bad_arguments(capsys, args):
    with pytest.raises(SystemExit) as info:
        main(["compare", *args])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "error" in err


def test_cli_missing_beam_file(capsys, tmp_path):
    status, _, err = run(capsys, "compare", str(tmp_path / "none.toml"))
    assert status == 2
    assert err.startswith("stepbeam: error:") and "none.toml" in err and err.count("\n") == 1


def test_plot_puts_every_method_on_the_exact_shapes(comparison):
    pytest.importorskip("matplotlib")
    fig = comparison.plot()
    (ax,) = fig.axes
    labels = [text.get_text() for text in ax.get_legend().get_texts()]
    assert any(label.startswith("rmb") for label in labels)
    assert any(label.startswith("fem") for label in labels)
    assert sum(label.startswith("mode") for label in labels) == comparison.n_modes
