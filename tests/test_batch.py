"""`evaluate_designs`: one row per design, failures kept as rows."""

import numpy as np
import pytest

from stepbeam import BeamError, modal_analysis, paper_beam
from stepbeam.batch import evaluate_designs

from reference import assert_same_roots


def test_rows_equal_single_analyses() -> None:
    beam = paper_beam()
    designs = [beam.with_segment(0, length=length) for length in (0.4, 0.5, 0.6)]
    result = evaluate_designs(designs, "exact", 3)
    for row, design in zip(result.omega, designs, strict=True):
        assert_same_roots(row, modal_analysis(design, "exact", 3).omega)
    assert result.messages == ("", "", "")
    assert len(result) == 3


def test_a_failing_design_is_a_row() -> None:
    beam = paper_beam()
    designs = [beam, beam.with_theory("rayleigh"), beam]
    result = evaluate_designs(designs, "rmb", 2, formulation="paper")
    assert result.failed.tolist() == [False, True, False]
    assert "Euler-Bernoulli" in result.messages[1]
    assert np.isnan(result.omega[1]).all()
    np.testing.assert_array_equal(result.omega[0], result.omega[2])
    assert np.isfinite(result.omega[[0, 2]]).all()


def test_call_errors_raise_once() -> None:
    with pytest.raises(BeamError, match="unknown option"):
        evaluate_designs([paper_beam()], "exact", 2, divisions=3)
    with pytest.raises(BeamError, match="n_modes"):
        evaluate_designs([paper_beam()], "exact", 0)
