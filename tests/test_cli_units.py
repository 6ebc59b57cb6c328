"""The command line in the beam file's units: positions in mm (or --units), frequencies in
Hz and rad/s, units in the CSV column names and in a JSON ``units`` object, plausibility
warnings as ``warning:`` lines.

Sources: the same shaft written in SI (the reference of the mm file); 1 in = 25.4 mm;
f = omega / (2 pi); pinned-pinned uniform beam, mode n has the half-wavelength L / n.
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

import pytest

from stepbeam import beam_to_toml, load_beam
from stepbeam.cli import main

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
SHAFT = str(EXAMPLES / "shaft_mm.toml")
PAPER = Path(__file__).resolve().parent.parent / "src" / "stepbeam" / "data" / "salinic2013.toml"


def run(capsys, *args):
    status = main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def test_solve_a_file_in_mm_prints_mm_and_the_si_frequencies(capsys, tmp_path):
    status, out, err = run(capsys, "solve", SHAFT)
    assert status == 0 and err == ""
    assert "L = 1100 mm, 3 segments" in out and "method exact" in out
    si = tmp_path / "si.toml"
    si.write_text(beam_to_toml(load_beam(SHAFT)))
    status, out_si, _ = run(capsys, "solve", str(si), "--format", "json")
    status, out_mm, _ = run(capsys, "solve", SHAFT, "--format", "json")
    data_si, data_mm = json.loads(out_si), json.loads(out_mm)
    assert data_mm["units"]["length"] == "mm" and data_si["units"]["length"] == "m"
    assert data_mm["length"] == pytest.approx(1100.0, rel=1e-15) and data_si["length"] == pytest.approx(1.1, rel=1e-15)
    assert [m["frequency"] for m in data_mm["modes"]] == pytest.approx(
        [m["frequency"] for m in data_si["modes"]], rel=1e-12)
    assert data_mm["units"]["frequency"] == "Hz" and data_mm["units"]["omega"] == "rad/s"


def test_units_option_overrides_the_file(capsys):
    status, out, _ = run(capsys, "solve", "--units", "in")
    assert status == 0 and f"L = {2 / 0.0254:g} in" in out
    status, out, _ = run(capsys, "solve", SHAFT, "--units", "SI", "--format", "json")
    assert json.loads(out)["units"]["length"] == "m" and json.loads(out)["length"] == pytest.approx(1.1)
    with pytest.raises(SystemExit) as info:
        main(["solve", "--units", "furlong"])
    assert info.value.code == 2 and "invalid choice: 'furlong'" in capsys.readouterr().err


def test_modes_csv_in_mm_one_row_per_mode_and_x(capsys):
    status, out, _ = run(capsys, "modes", SHAFT, "--points", "5", "--modes", "2", "--format", "csv")
    assert status == 0
    rows = list(csv.DictReader(io.StringIO(out)))
    assert list(rows[0]) == ["mode", "frequency_hz", "x_mm", "deflection", "slope",
                             "bending_moment_N_m", "shear_force_N"]
    assert [float(r["x_mm"]) for r in rows[:5]] == pytest.approx([0, 275, 550, 825, 1100], rel=1e-15)
    # pinned ends: no deflection, no moment; the symmetric first mode peaks at mid-span
    first = rows[:5]
    assert float(first[2]["deflection"]) == pytest.approx(1.0, rel=1e-12)
    for row in (first[0], first[-1]):
        assert abs(float(row["deflection"])) < 1e-12
        assert abs(float(row["bending_moment_N_m"])) < 1e-6 * abs(float(first[2]["bending_moment_N_m"]))
    status, out, _ = run(capsys, "modes", SHAFT, "--points", "3", "--format", "json")
    data = json.loads(out)
    assert data["x"] == pytest.approx([0.0, 550.0, 1100.0]) and data["units"]["x"] == "mm"
    assert data["units"]["bending_moment"] == "N*m"


def test_modes_table_prints_no_negative_zero(capsys):
    assert f"{-3e-16: .6f}" == "-0.000000"  # what a node's rounding printed before
    status, out, _ = run(capsys, "modes", SHAFT, "--points", "11", "--modes", "4")
    assert status == 0 and "x [mm]" in out
    assert "-0.000000" not in out
    assert out.count(" 0.000000") >= 4  # the pinned ends of four modes


def test_csv_and_json_of_compare_and_convergence_carry_units(capsys):
    status, out, _ = run(capsys, "compare", "--modes", "2", "--format", "csv")
    header = out.splitlines()[0].split(",")
    assert header == ["number", "method", "lambda", "omega_rad_s", "frequency_hz",
                      "error_percent", "rigid", "degrees_of_freedom", "time_s"]
    row = next(csv.DictReader(io.StringIO(out)))
    assert float(row["frequency_hz"]) == pytest.approx(float(row["omega_rad_s"]) / (2 * math.pi), rel=1e-15)
    status, out, _ = run(capsys, "compare", "--modes", "2", "--format", "json")
    assert json.loads(out)["units"]["frequency"] == "Hz"
    status, out, _ = run(capsys, "convergence", "--divisions", "1,2", "--format", "csv")
    assert out.splitlines()[0].startswith("divisions,degrees_of_freedom,time_s,lambda_1")
    status, out, _ = run(capsys, "convergence", "--divisions", "1,2", "--format", "json")
    assert json.loads(out)["units"] == {"lambda": "1", "error_percent": "%", "time": "s"}


def test_convergence_csv_cells_are_numbers(capsys):
    """Every cell of the convergence CSV is a number (or empty, or a row's label), its
    errors those of its own lambdas against its exact row (numpy's repr leaked there)."""
    for method, rows_flag in (("rmb", "--divisions"), ("fem", "--elements")):
        status, out, _ = run(capsys, "convergence", "--method", method, rows_flag, "1,2,4",
                             "--format", "csv")
        assert status == 0
        rows = list(csv.DictReader(io.StringIO(out)))
        for row in rows:
            for key, cell in row.items():
                if key != "divisions" and cell != "":
                    float(cell)
        exact = next(r for r in rows if r["divisions"] == "exact")
        for row in rows:
            if row["divisions"].isdigit():
                for k in (1, 2, 3):
                    lam, ref = float(row[f"lambda_{k}"]), float(exact[f"lambda_{k}"])
                    assert float(row[f"error_percent_{k}"]) == pytest.approx(
                        100.0 * (lam - ref) / ref, rel=1e-12)


def test_a_unit_mistake_is_a_warning_line_not_a_refusal(capsys, tmp_path):
    """The issue's case: diameter = 40 with lengths in m gave f1 = 278 725 Hz silently."""
    path = tmp_path / "beam.toml"
    path.write_text(PAPER.read_text().replace("diameter = 0.03 }", "diameter = 40 }"))
    status, out, err = run(capsys, "solve", str(path))
    assert status == 0 and "f [Hz]" in out
    lines = err.splitlines()
    assert len(lines) == 2 and lines[0].startswith(f"stepbeam: warning: {path}: segment 1: section depth 40 m")
    # and, after the solve, its modes are shorter than the 40 m section (as they would be)
    assert lines[1].startswith("stepbeam: warning: mode ") and "shorter than the section" in lines[1]
    path.write_text(PAPER.read_text().replace("youngs_modulus = 2.068e11", "youngs_modulus = 210e3"))
    status, _, err = run(capsys, "solve", str(path))
    assert status == 0 and "youngs_modulus = 210000 Pa is outside the range" in err
    assert "did you mean MPa?" in err and "system = 'N-mm-t'" in err


def test_modes_shorter_than_the_section_warn_after_the_solve(capsys, tmp_path):
    path = tmp_path / "stubby.toml"
    path.write_text(
        '[material]\nyoungs_modulus = 2.1e11\ndensity = 7850.0\n'
        '[supports]\nleft = "pinned"\nright = "pinned"\n'
        '[[segments]]\nlength = 1.0\nsection = { shape = "circle", diameter = 0.095 }\n')
    status, _, err = run(capsys, "solve", str(path), "--modes", "10")
    assert status == 0 and err == ""  # L / n >= 0.1 > d for n <= 10
    status, _, err = run(capsys, "solve", str(path), "--modes", "12")
    assert status == 0
    assert err.startswith("stepbeam: warning: mode 11 (f = ")
    assert "(also modes 12): its half-wavelength in segment 1, 0.0909 m" in err
