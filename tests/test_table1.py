"""The paper's Table 1: RMB frequency coefficients of the three-stepped cantilever.

Source: S. Salinic, A. Nikolic, On the free vibration of a multiple-stepped cantilever
beam, 4th Serbian Congress on Theoretical and Applied Mechanics, 2013, Table 1 (lambda to
5 decimals, errors of eq. (16) to the digits printed there; exact row from Naguleswaran,
IJMS 44 (2002) 2541-2555, to 5 decimals).
"""

from __future__ import annotations

import pytest

from stepbeam import modal_analysis
from stepbeam.study import convergence_study

TABLE1 = {
    1: ([2.50875, 4.41772, 5.75408], ["-0.05", "-0.6", "-1.1"]),
    2: ([2.50994, 4.44279, 5.81369], ["-0.006", "-0.06", "-0.1"]),
    3: ([2.51005, 4.44468, 5.81793], ["-0.002", "-0.02", "-0.03"]),
}
EXACT = [2.51010, 4.44542, 5.81961]


def _rounded_like(value: float, printed: str) -> str:
    decimals = len(printed.split(".")[1])
    return f"{value:.{decimals}f}"


@pytest.mark.parametrize("formulation", ["paper", "fast"])
@pytest.mark.parametrize("p", [1, 2, 3])
def test_table1_lambda(beam, p, formulation):
    result = modal_analysis(beam, "rmb", 3, divisions=p, formulation=formulation)
    printed, _ = TABLE1[p]
    assert [round(v, 5) for v in result.lam] == printed


@pytest.mark.parametrize("p", [1, 2, 3])
def test_table1_errors_against_printed_exact(beam, p):
    result = modal_analysis(beam, "rmb", 3, divisions=p)
    _, printed = TABLE1[p]
    errors = [(lam / ex - 1) * 100 for lam, ex in zip(result.lam, EXACT, strict=True)]
    assert [_rounded_like(e, s) for e, s in zip(errors, printed, strict=True)] == printed


def test_table1_study_with_exact_method(beam):
    study = convergence_study(beam, "rmb", 3, divisions=[1, 2, 3])
    assert [round(v, 5) for v in study.exact] == EXACT
    assert study.exact == pytest.approx(EXACT, abs=1e-5)
    for row, p in enumerate([1, 2, 3]):
        printed_lam, printed_err = TABLE1[p]
        assert [round(v, 5) for v in study.lam[row]] == printed_lam
        got = [_rounded_like(e, s) for e, s in zip(study.error_percent[row], printed_err, strict=True)]
        assert got == printed_err
