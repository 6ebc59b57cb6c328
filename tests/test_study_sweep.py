"""Running studies: frequencies against closed forms and modal_analysis, failed rows,
outputs (Parquet, CSV), resuming, and refusing another study's output.

Closed form: a uniform pinned-pinned Euler-Bernoulli beam has
omega_n = (n pi / L)^2 sqrt(E I / (rho A)), and for a circle I / A = d^2 / 16
(e.g. Blevins, Formulas for Natural Frequency and Mode Shape, table 8-1).
"""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

from stepbeam import BeamError, modal_analysis, paper_beam
from stepbeam.beamfile import beam_to_dict
from stepbeam.study import Study, StudyResult, sweep
from stepbeam.study.design import run as run_module
from study_files import write_study

from reference import assert_same_roots

DIAMETERS = """
modes = 2
[[parameters]]
path = "segments[0].section.diameter"
range = { start = 0.01, stop = 0.05, num = 9 }
"""


def test_grid_against_the_closed_form(tmp_path):
    result = sweep(Study.from_file(write_study(tmp_path, DIAMETERS)))
    d = np.linspace(0.01, 0.05, 9)
    f1 = math.pi / 2 * (d / 4) * math.sqrt(2.1e11 / 7850.0)  # L = 1 m
    assert result.status == ("ok",) * 9
    np.testing.assert_allclose(result.frequency[:, 0], f1, rtol=1e-10)
    np.testing.assert_allclose(result.frequency[:, 1], 4 * f1, rtol=1e-10)
    assert result.values[:, 0].tolist() == d.tolist()


def paper_study(samples=12, **extra):
    return Study.from_dict({
        "beam": beam_to_dict(paper_beam()), "modes": 2,
        "parameters": [
            {"path": "segments[1].section.diameter",
             "distribution": {"kind": "normal", "mean": 0.024, "std": 0.001}},
            {"path": "segments[3].length", "range": {"start": 0.3, "stop": 0.5}},
        ],
        "sampling": {"kind": "random", "samples": samples, "seed": 4}, **extra,
    })


def test_rows_equal_a_loop_of_modal_analysis():
    study = paper_study()
    result = sweep(study, chunk_size=5)
    for row, (d, length) in zip(result.frequency, study.designs(), strict=True):
        beam = paper_beam().with_section(1, diameter=d).with_segment(3, length=length)
        assert_same_roots(row, modal_analysis(beam, "exact", 2).frequency)


def test_a_design_the_values_make_invalid_is_a_failed_row(tmp_path):
    path = write_study(tmp_path, """
modes = 1
[[parameters]]
path = "segments[0].section.diameter"
values = [0.02, -0.01, 0.03]
""")
    result = sweep(Study.from_file(path))
    assert result.status == ("ok", "failed", "ok")
    assert "diameter must be" in result.messages[1] and "-0.01" in result.messages[1]
    assert np.isnan(result.frequency[1]).all() and np.isfinite(result.frequency[[0, 2]]).all()
    assert result.messages[0] == result.messages[2] == ""
    summary = result.summary()
    assert (summary["ok"], summary["failed"]) == (2, 1)


def test_summary_statistics_of_known_values():
    """Mean, sample std and linear quantiles of 1..100 (closed forms)."""
    f = np.arange(1.0, 101.0)[:, None]
    failed = np.zeros(100, bool)
    result = StudyResult(("p",), f, f, failed, ("",) * 100, "random")
    stats = result.summary()["frequencies"]["f1_hz"]
    assert stats["mean"] == 50.5 and stats["min"] == 1.0 and stats["max"] == 100.0
    assert math.isclose(stats["std"], math.sqrt(100 * 101 / 12), rel_tol=1e-14)
    # linear interpolation at q (n - 1) + 1: 5.95, 50.5, 95.05
    assert [round(stats[k], 10) for k in ("q05", "q50", "q95")] == [5.95, 50.5, 95.05]


@pytest.mark.parametrize("suffix", [".parquet", ".csv"])
def test_output_reads_back_bit_for_bit(tmp_path, suffix):
    study = paper_study(samples=11).with_output(tmp_path / f"out{suffix}")
    written = sweep(study, chunk_size=4)
    memory = sweep(study.with_output(None), chunk_size=4)
    back = StudyResult.read(tmp_path / f"out{suffix}")
    for r in (written, back):
        assert np.array_equal(r.frequency, memory.frequency)
        assert np.array_equal(r.values, memory.values) and r.messages == memory.messages
        assert r.index.tolist() == list(range(11)) and r.sampling == "random"
    names = sorted(p.name for p in (tmp_path / f"out{suffix}").iterdir())
    assert names == ["_manifest.json", *(f"part-{c:05d}{suffix}" for c in range(3))]
    frame = back.to_dataframe()
    assert list(frame.columns) == ["index", "segments[1].section.diameter",
                                   "segments[3].length", "f1_hz", "f2_hz", "status", "message"]


def test_parquet_output_is_a_dataset_pandas_reads(tmp_path):
    import pandas as pd

    sweep(paper_study(samples=6).with_output(tmp_path / "o.parquet"), chunk_size=4)
    frame = pd.read_parquet(tmp_path / "o.parquet").sort_values("index")
    assert frame["index"].tolist() == list(range(6)) and set(frame["status"]) == {"ok"}


def test_csv_parts_have_a_header_and_exact_numbers(tmp_path):
    sweep(paper_study(samples=3).with_output(tmp_path / "o.csv"))
    lines = (tmp_path / "o.csv" / "part-00000.csv").read_text().splitlines()
    assert lines[0] == ("index,segments[1].section.diameter,segments[3].length,f1_hz,f2_hz,"
                        "status,message")
    assert len(lines) == 4


class Counter:
    """Wraps evaluate_chunk: counts calls, and interrupts the call numbered ``stop``."""

    def __init__(self, monkeypatch, stop=None):
        self.calls, self.stop, self.inner = 0, stop, run_module.evaluate_chunk
        monkeypatch.setattr(run_module, "evaluate_chunk", self)

    def __call__(self, *args):
        self.calls += 1
        if self.calls == self.stop:
            raise KeyboardInterrupt
        return self.inner(*args)


@pytest.mark.parametrize("suffix", [".parquet", ".csv"])
def test_rerun_computes_only_the_missing_chunk(tmp_path, monkeypatch, suffix):
    out = tmp_path / f"out{suffix}"
    study = paper_study(samples=12).with_output(out)
    first = sweep(study, chunk_size=4)
    assert first.computed_chunks == (0, 1, 2) and first.skipped_chunks == ()
    times = {c: os.stat(out / f"part-{c:05d}{suffix}").st_mtime_ns for c in (0, 2)}
    (out / f"part-00001{suffix}").unlink()
    counter = Counter(monkeypatch)
    again = sweep(study)  # the output's chunk size
    assert counter.calls == 1 and again.computed_chunks == (1,)
    assert again.skipped_chunks == (0, 2)
    assert {c: os.stat(out / f"part-{c:05d}{suffix}").st_mtime_ns for c in (0, 2)} == times
    assert np.array_equal(again.frequency, first.frequency)
    counter.calls = 0
    assert sweep(study).computed_chunks == () and counter.calls == 0


def test_an_interrupted_study_keeps_its_finished_chunks(tmp_path, monkeypatch):
    out = tmp_path / "out.parquet"
    study = paper_study(samples=12).with_output(out)
    Counter(monkeypatch, stop=3)
    with pytest.raises(KeyboardInterrupt):
        sweep(study, chunk_size=4)
    assert sorted(p.name for p in out.iterdir()) == [
        "_manifest.json", "part-00000.parquet", "part-00001.parquet"]  # no temporary file
    with pytest.raises(BeamError, match="1 of 3 chunks are missing"):
        StudyResult.read(out)
    assert StudyResult.read(out, partial=True).n_designs == 8
    monkeypatch.undo()
    resumed = sweep(study)
    assert resumed.computed_chunks == (2,)
    assert np.array_equal(resumed.frequency, sweep(study.with_output(None)).frequency)


def test_another_study_is_refused_unless_overwritten(tmp_path):
    out = tmp_path / "out.csv"
    sweep(paper_study(samples=4).with_output(out))
    other = paper_study(samples=5).with_output(out)
    with pytest.raises(BeamError, match="holds the results of another study.*overwrite"):
        sweep(other)
    replaced = sweep(other, overwrite=True)
    assert replaced.n_designs == 5 and StudyResult.read(out).n_designs == 5
    with pytest.raises(BeamError, match="chunks of 10 designs, got chunk_size 2"):
        sweep(other, chunk_size=2)
    assert sweep(other, chunk_size=2, overwrite=True).computed_chunks == (0, 1, 2)


def test_outputs_that_are_not_study_folders_are_left_alone(tmp_path):
    (tmp_path / "f.csv").write_text("mine")
    with pytest.raises(BeamError, match="not a study output folder"):
        sweep(paper_study(samples=2).with_output(tmp_path / "f.csv"), overwrite=True)
    (tmp_path / "d.csv").mkdir()
    (tmp_path / "d.csv" / "notes.txt").write_text("mine")
    with pytest.raises(BeamError, match="not a study output"):
        sweep(paper_study(samples=2).with_output(tmp_path / "d.csv"), overwrite=True)
    assert (tmp_path / "d.csv" / "notes.txt").read_text() == "mine"
    with pytest.raises(BeamError, match="no folder"):
        sweep(paper_study(samples=2).with_output(tmp_path / "no" / "x.csv"))
    with pytest.raises(BeamError, match="not a study output"):
        StudyResult.read(tmp_path / "d.csv")


@pytest.mark.parametrize("kwargs, words", [
    ({"workers": 0}, "workers: must be an integer >= 1, got 0"),
    ({"workers": 2, "scheduler": "tcp://127.0.0.1:1"}, "not both"),
    ({"chunk_size": 0}, "chunk_size: must be an integer >= 1, got 0"),
])
def test_sweep_arguments_are_checked(kwargs, words):
    with pytest.raises(BeamError, match=words):
        sweep(paper_study(samples=2), **kwargs)


def test_without_dask_workers_and_scheduler_say_what_to_install(monkeypatch):
    monkeypatch.setitem(__import__("sys").modules, "dask.distributed", None)
    for kwargs in ({"workers": 2}, {"scheduler": "tcp://127.0.0.1:8786"}):
        with pytest.raises(ImportError, match=r"pip install 'stepbeam\[dask\]'"):
            sweep(paper_study(samples=2), **kwargs)


def test_progress_lines_without_tqdm(monkeypatch, capsys):
    monkeypatch.setitem(__import__("sys").modules, "tqdm", None)
    sweep(paper_study(samples=4), chunk_size=2, progress=True)
    lines = capsys.readouterr().err.strip().splitlines()
    assert lines[0].startswith("sweep: 0/4 designs") and lines[-1].startswith("sweep: 4/4 designs")
    assert "designs/s" in lines[-1] and "left" in lines[-1]
