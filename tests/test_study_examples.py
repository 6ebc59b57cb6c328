"""The example study files read and run: the shaft sweep passes through the base beam."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from stepbeam import load_beam, modal_analysis
from stepbeam.study import Study, sweep

from reference import assert_same_roots

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_shaft_sweep_passes_through_the_base_beam():
    study = Study.from_file(EXAMPLES / "shaft_sweep.toml")
    assert study.n_designs == 31 and study.output == EXAMPLES / "shaft_sweep.parquet"
    result = sweep(study.with_output(None))
    assert result.status == ("ok",) * 31
    base = modal_analysis(load_beam(EXAMPLES / "shaft.toml"), "exact", 3).frequency
    i = int(np.argmin(np.abs(result.values[:, 0] - 0.045)))  # the base diameter
    assert result.values[i, 0] == 0.045
    assert_same_roots(result.frequency[i], base)


def test_monte_carlo_example_reads_and_its_first_designs_run():
    study = Study.from_file(EXAMPLES / "monte_carlo.toml")
    assert study.n_designs == 1000 and study.sampling.kind == "latin-hypercube"
    assert len(study.parameters) == 5
    data = study.to_dict()
    data["sampling"]["samples"] = 4
    result = sweep(Study.from_dict(data))
    assert result.status == ("ok",) * 4
    assert np.all((result.frequency[:, 0] > 40) & (result.frequency[:, 0] < 50))  # f1 ~ 44 Hz
