"""The exact method's shortcuts for small designs compute what the plain rules compute.

References: Horner's rule one series at a time (the batched evaluation must give the same
floating-point numbers), and the closed-form frequency equation of the uniform cantilever
1 + cos(lambda) cosh(lambda) = 0 (pinned roots in tests/data, by mpmath).
"""

from __future__ import annotations

import numpy as np
import pytest

from stepbeam import modal_analysis
from stepbeam.methods.exact import member
from stepbeam.methods.exact import roots as exact_roots

from conftest import uniform_beam
from reference import roots


def _one_series(coefficients: np.ndarray, u: np.ndarray) -> np.ndarray:
    out = np.full_like(u, coefficients[-1])
    for c in coefficients[-2::-1]:
        out = out * u + c
    return out


def test_all_series_at_once_give_the_same_numbers_as_one_at_a_time() -> None:
    u = np.random.default_rng(3).uniform(0.0, 5.0, size=(4, 7)) ** 4
    together = member._horner(member._PHI_SERIES, u)
    assert together.shape == (4, 4, 7)
    for k in range(4):
        assert np.array_equal(together[k], _one_series(member._PHI_SERIES[k], u))
    both = member._horner(member._KQ_SERIES, u[0])
    for j in range(6):
        assert np.array_equal(both[j], _one_series(member._K_SERIES[j], u[0]))
    assert np.array_equal(both[6], _one_series(member._Q_SERIES, u[0]))


def test_a_first_bound_below_the_modes_still_finds_them(monkeypatch: pytest.MonkeyPatch) -> None:
    """Where Weyl's estimate falls short, the bound grows and the grid follows it."""
    beam = uniform_beam("clamped", "free", pieces=3)
    monkeypatch.setattr(exact_roots, "_weyl_upper", lambda chain, n: 1.0)
    result = modal_analysis(beam, "exact", 4)
    assert result.lam == pytest.approx(roots("clamped", "free", 4), rel=1e-12)
    assert result.info.warnings == ()
