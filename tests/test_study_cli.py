"""``stepbeam sweep`` and ``stepbeam plot sweep``: exit statuses, one-line errors, the
summary, resuming from the command line."""

from __future__ import annotations

import json
import math
import sys

import pytest

from stepbeam.cli import main
from stepbeam.study import StudyResult
from stepbeam.study.design import run as run_module
from study_files import write_study

GRID = """
modes = 2
[[parameters]]
path = "segments[0].section.diameter"
values = [0.01, 0.02, -0.02]
[output]
path = "out.csv"
"""
RANDOM = """
modes = 1
[[parameters]]
path = "segments[0].section.diameter"
distribution = { kind = "uniform", low = 0.01, high = 0.03 }
[[parameters]]
path = "material.density"
distribution = { kind = "normal", mean = 7850.0, std = 50.0 }
[sampling]
kind = "random"
samples = 20
[output]
path = "mc.parquet"
"""


def run(capsys, *args):
    status = main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def test_a_sweep_that_solves_no_design_exits_1(tmp_path, capsys):
    """Every design refused (an option too large for any of them): the summary, then one
    error line, and exit status 1, not 0."""
    text = GRID.replace("values = [0.01, 0.02, -0.02]", "values = [0.01, 0.02]").replace(
        "modes = 2", 'modes = 2\nmethod = "rmb"\noptions = { divisions = 1000000000 }')
    status, out, err = run(capsys, "sweep", str(write_study(tmp_path, text)))
    assert status == 1
    assert "0 solved, 2 failed" in out
    assert err.startswith("stepbeam: error: no design was solved (first failure: design 0:")
    assert len(err.strip().splitlines()) == 1


def test_more_local_workers_than_4_per_core_are_refused(tmp_path, capsys):
    """1000 workers on this machine ran out of threads after a minute (and leaked
    semaphores): refused before any is started."""
    import os

    too_many = str(4 * (os.cpu_count() or 1) + 1)
    status, _, err = run(capsys, "sweep", str(write_study(tmp_path, GRID)), "--workers",
                         too_many)
    assert status == 2
    assert err.strip() == (f"stepbeam: error: --workers: at most {int(too_many) - 1} (4 per "
                           f"core of this machine), got {too_many}")


@pytest.mark.parametrize(("key", "value", "wanted"), [
    ("chunk_size", 0, "an integer >= 1"), ("chunk_size", "x", "an integer >= 1"),
    ("parameters", None, "a list of parameter paths"), ("study", None, "a table (the study)"),
    ("n_designs", -1, "an integer >= 0"),
])
def test_a_corrupt_manifest_is_one_line_and_overwrite_replaces_it(tmp_path, capsys, key,
                                                                  value, wanted):
    """Each of these gave a traceback (ZeroDivisionError, ValueError, TypeError,
    AttributeError) or, for n_designs = -1, "0 designs" and exit 0."""
    study = str(write_study(tmp_path, GRID.replace(", -0.02]", "]")))
    assert run(capsys, "sweep", study)[0] == 0
    manifest = tmp_path / "out.csv" / "_manifest.json"
    data = json.loads(manifest.read_text())
    manifest.write_text(json.dumps({**data, key: value}))
    for command in (["sweep", study], ["plot", "sweep", str(tmp_path / "out.csv"), "-o",
                                       str(tmp_path / "p.png")]):
        status, _, err = run(capsys, *command)
        assert status == 2
        assert f"_manifest.json: {key} must be {wanted}, got {value!r}" in err
        assert len(err.strip().splitlines()) == 1
    status, out, _ = run(capsys, "sweep", study, "--overwrite")
    assert status == 0 and "2 solved, 0 failed" in out


def test_sweep_prints_a_summary_and_writes_the_output(tmp_path, capsys):
    status, out, err = run(capsys, "sweep", str(write_study(tmp_path, GRID)))
    assert status == 0, err
    assert "3 designs (grid)" in out and "2 solved, 1 failed" in out
    assert "first failure: design 2: segment 1: section: diameter must be" in out
    f1 = math.pi / 2 * (0.015 / 4) * math.sqrt(2.1e11 / 7850.0)  # mean of d = 0.01, 0.02
    row = next(line for line in out.splitlines() if line.startswith("f1 "))
    assert math.isclose(float(row.split()[1]), f1, rel_tol=1e-5)  # 6 digits printed
    assert StudyResult.read(tmp_path / "out.csv").status == ("ok", "ok", "failed")
    status, out, _ = run(capsys, "sweep", str(tmp_path / "study.toml"))
    assert status == 0 and "0 chunks computed, 1 already done" in out


def test_sweep_json_and_output_option(tmp_path, capsys):
    study = write_study(tmp_path, RANDOM)
    status, out, err = run(capsys, "sweep", str(study), "-o", str(tmp_path / "x.csv"),
                           "--json", "--chunk-size", "8")
    assert status == 0, err
    data = json.loads(out)
    assert data["designs"] == 20 and data["chunks_computed"] == 3
    assert data["output"] == str(tmp_path / "x.csv") and data["units"]["frequency"] == "Hz"
    assert set(data["frequencies"]["f1_hz"]) == {"mean", "std", "min", "q05", "q50", "q95",
                                                 "max"}
    assert not (tmp_path / "mc.parquet").exists()


@pytest.mark.parametrize("args, words", [
    (["sweep", "none.toml"], "cannot read study file"),
    (["sweep", "{study}", "-o", "out.txt"], "output.path: must end in .parquet or .csv"),
    (["sweep", "{study}", "--workers", "0"], "expected an integer >= 1"),
    (["sweep", "{study}", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], "not both"),
    (["plot", "sweep", "{folder}/none.csv", "-o", "{folder}/f.png"], "not a study output"),
    (["plot", "sweep", "{folder}/out.csv", "-o", "{folder}/f.txt"], "figure format"),
    (["plot", "sweep", "{folder}/out.csv", "-o", "{folder}/f.png", "--y", "f9"],
     "'f9' is neither a parameter"),
    (["plot", "sweep", "{folder}/out.csv", "-o", "{folder}/f.png", "--x", "material.density"],
     "not a parameter of the study"),
    (["plot", "sweep", "{folder}/out.csv", "-o", "{folder}/f.png", "--kind", "histogram",
      "--x", "segments[0].section.diameter"], "x applies to the lines"),
])
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, args, words):
    study = write_study(tmp_path, GRID)
    assert main(["sweep", str(study)]) == 0
    capsys.readouterr()
    args = [a.format(study=study, folder=tmp_path) for a in args]
    try:
        status = main(args)
    except SystemExit as stop:  # argparse refuses a flag's value before running
        status = stop.code
    err = capsys.readouterr().err
    assert status == 2
    assert words in err and len(err.strip().splitlines()) == 1, err


def test_another_study_needs_overwrite(tmp_path, capsys):
    study = write_study(tmp_path, GRID)
    assert main(["sweep", str(study)]) == 0
    other = write_study(tmp_path, GRID.replace("0.01,", "0.015,"), name="other.toml")
    status, _, err = run(capsys, "sweep", str(other))
    assert status == 2 and "another study" in err and "--overwrite" in err
    status, out, _ = run(capsys, "sweep", str(other), "--overwrite")
    assert status == 0 and "1 chunks computed" in out


def test_without_dask_workers_give_one_line(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    status, _, err = run(capsys, "sweep", str(write_study(tmp_path, GRID)), "--workers", "2")
    assert status == 2 and err.strip() == (
        "stepbeam: error: running on a Dask cluster needs dask.distributed: "
        "pip install 'stepbeam[dask]'")


def test_interrupt_says_how_to_resume(tmp_path, capsys, monkeypatch):
    def interrupted(*args):
        raise KeyboardInterrupt

    monkeypatch.setattr(run_module, "evaluate_chunk", interrupted)
    status, _, err = run(capsys, "sweep", str(write_study(tmp_path, GRID)))
    assert status == 130 and "interrupted" in err and "run the same command again" in err


def test_plot_sweep_lines_histogram_and_matrix(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    assert main(["sweep", str(write_study(tmp_path, GRID))]) == 0
    assert main(["sweep", str(write_study(tmp_path, RANDOM, name="mc.toml"))]) == 0
    capsys.readouterr()
    for results, extra, name in [
        ("out.csv", ["--x", "segments[0].section.diameter", "--y", "f2"], "lines.png"),
        ("mc.parquet", [], "histogram.svg"),
        ("mc.parquet", ["--kind", "matrix"], "matrix.png"),
    ]:
        status, out, err = run(capsys, "plot", "sweep", str(tmp_path / results),
                               "-o", str(tmp_path / name), *extra)
        assert status == 0, err
        assert (tmp_path / name).stat().st_size > 1000
    status, _, err = run(capsys, "plot", "sweep", str(tmp_path / "mc.parquet"), "-o",
                         str(tmp_path / "l.png"), "--kind", "lines")
    assert status == 2 and "lines need a grid study" in err
