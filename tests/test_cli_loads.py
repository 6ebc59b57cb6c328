"""The command line with axial forces: `stepbeam buckling`, refusals above buckling,
`stepbeam plot load-frequency`, and the tower example."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from stepbeam import buckling_analysis, load_beam
from stepbeam.cli import main

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
E, D, L = 2.1e11, 0.05, 2.0
SECOND_MOMENT = math.pi * D**4 / 64


def run(capsys, *args):
    status = main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def column(tmp_path: Path, force: float, left: str = "pinned", right: str = "pinned") -> str:
    path = tmp_path / "column.toml"
    path.write_text(
        f"""
        title = "uniform column"
        [loads]
        axial_force = {force}
        [material]
        youngs_modulus = {E}
        density = 7850.0
        [supports]
        left = "{left}"
        right = "{right}"
        [[segments]]
        length = {L / 2}
        section = {{ shape = "circle", diameter = {D} }}
        [[segments]]
        length = {L / 2}
        section = {{ shape = "circle", diameter = {D} }}
        """
    )
    return str(path)


def test_buckling_json_gives_euler_loads(capsys, tmp_path):
    """Pinned-pinned column under 1 N: load factors n^2 pi^2 EI / L^2 (Euler)."""
    status, out, err = run(capsys, "buckling", column(tmp_path, -1.0), "--format", "json")
    assert status == 0, err
    data = json.loads(out)
    assert data["method"] == "exact"
    euler = [n * n * math.pi**2 * E * SECOND_MOMENT / L**2 for n in (1, 2, 3)]
    assert [m["number"] for m in data["modes"]] == [1, 2, 3]
    assert [m["load_factor"] for m in data["modes"]] == pytest.approx(euler, rel=1e-10)
    assert [m["max_compression"] for m in data["modes"]] == pytest.approx(euler, rel=1e-10)
    assert data["units"]["load_factor"] == "1" and data["units"]["max_compression"] == "N"


@pytest.mark.parametrize("method", ["fem", "exact"])
def test_buckling_table_and_csv(capsys, tmp_path, method):
    beam = column(tmp_path, -10.0, "clamped", "free")
    status, out, _ = run(capsys, "buckling", beam, "--method", method, "--modes", "1")
    assert status == 0 and "load factor" in out
    first = float(out.strip().splitlines()[-1].split()[1])
    assert first == pytest.approx(math.pi**2 * E * SECOND_MOMENT / (4 * L**2) / 10.0, rel=1e-7)
    status, out, _ = run(capsys, "buckling", beam, "--method", method, "--format", "csv")
    assert out.splitlines()[0] == "number,load_factor,max_compression_n"


@pytest.mark.parametrize(
    ("force", "message"),
    [(0.0, "no axial force"), (5.0, "tensile or zero")],
)
def test_buckling_refusals_exit_2(capsys, tmp_path, force, message):
    status, out, err = run(capsys, "buckling", column(tmp_path, force))
    assert status == 2 and out == ""
    assert message in err and len(err.strip().splitlines()) == 1


def test_solve_above_buckling_names_the_critical_factor(capsys, tmp_path):
    euler = math.pi**2 * E * SECOND_MOMENT / L**2
    status, out, err = run(capsys, "solve", column(tmp_path, -1.5 * euler))
    assert status == 2 and out == ""
    assert "lambda_cr = 0.666667" in err and len(err.strip().splitlines()) == 1


def test_plot_load_frequency(capsys, tmp_path):
    pytest.importorskip("matplotlib")
    figure = tmp_path / "lf.png"
    status, out, err = run(capsys, "plot", "load-frequency", column(tmp_path, -1.0),
                           "-o", str(figure), "--levels", "5", "--modes", "2")
    assert status == 0, err
    assert figure.stat().st_size > 1000 and "wrote" in out
    status, _, err = run(capsys, "plot", "load-frequency", column(tmp_path, 3.0),
                         "-o", str(figure))
    assert status == 2 and "max_factor" in err
    status, _, err = run(capsys, "plot", "load-frequency", column(tmp_path, -1.0),
                         "-o", str(figure), "--max-factor", "1e9")
    assert status == 2 and "below the critical load factor" in err


def test_tower_plot_reaches_near_buckling(capsys, tmp_path):
    """The README's tower plot up to 46 times its weight (lambda_cr = 47.19), where the
    coarsest levels of the gravity refinement buckle and the tower does not."""
    pytest.importorskip("matplotlib")
    figure = tmp_path / "tower.png"
    status, out, err = run(capsys, "plot", "load-frequency", str(EXAMPLES / "tower.toml"),
                           "-o", str(figure), "--levels", "2", "--max-factor", "46")
    assert status == 0, err
    assert figure.stat().st_size > 1000 and "wrote" in out


def test_tower_example_buckles_under_a_multiple_of_its_weight():
    """The tower: exact and FEM agree on its frequencies and its critical gravity factor."""
    tower = load_beam(EXAMPLES / "tower.toml")
    exact = buckling_analysis(tower, "exact", 1).load_factors[0]
    fem = buckling_analysis(tower, "fem", 1, elements=32).load_factors[0]
    assert fem == pytest.approx(exact, rel=1e-8)
    assert exact > 1.0  # it stands
