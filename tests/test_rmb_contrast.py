"""RMB `fast` on a stiffness contrast of 1e8 and on a huge tip mass.

References: the exact method (dynamic stiffness + Wittrick-Williams) on the same beam,
lambda_1 = 2.3435436679187043 for the contrast beam (FEM at order 4 agrees); the errors of
RMB fast before its support system was solved by a null-space method (a bordered LU),
which converge at the method's order 3: -8.4049e-08, -8.4867e-09, -9.586e-10,
-1.1377e-10, -1.3815e-11 at p = 10, 20, 40, 80, 160.
"""

from __future__ import annotations

import numpy as np
import pytest

from stepbeam import Beam, Circle, Segment, modal_analysis, paper_beam

STEEL = paper_beam().segments[0].material

#: lambda_1 of `_contrast_beam` by the exact method
LAMBDA_1 = 2.3435436679187043
#: relative error of RMB fast's lambda_1 with the bordered LU (order 3)
BORDERED_LU = {10: -8.4049e-08, 20: -8.4867e-09, 40: -9.586e-10, 80: -1.1377e-10, 160: -1.3815e-11}


def _contrast_beam() -> Beam:
    def s(d: float) -> Segment:
        return Segment(1.0, Circle(d), STEEL)

    return Beam([s(0.03)] * 4 + [s(0.0003)]).with_supports("clamped", "clamped")


def test_exact_reference():
    exact = float(modal_analysis(_contrast_beam(), "exact", 1).lam[0])
    assert exact == pytest.approx(LAMBDA_1, rel=1e-13)


@pytest.mark.parametrize("p", sorted(BORDERED_LU))
def test_contrast_beam_converges_at_order_three(p):
    """Before the fix: -8.274e-08, -1.080e-08, -5.14e-10, -2.82e-10, +3.40e-09 (the rigid
    motion of the first body inherited the rounding of the slender end's compliance),
    and no warning."""
    result = modal_analysis(_contrast_beam(), "rmb", 1, divisions=p, formulation="fast")
    error = float(result.lam[0]) / LAMBDA_1 - 1.0
    assert error == pytest.approx(BORDERED_LU[p], rel=0.1)
    assert result.info.warnings == ()


def test_a_support_system_that_loses_digits_warns(monkeypatch):
    """Forcing the slender end's clamp to be the primary pair (the rigid motion then comes
    from its 1e8 times larger compliance) loses digits: the error departs from the
    order-3 values by more than 1e-9, and the rounding bound says so."""
    import stepbeam.methods.rmb.fast as fast

    monkeypatch.setattr(fast, "_primary_pair", lambda e, h: np.argsort(h)[-2:])
    result = modal_analysis(_contrast_beam(), "rmb", 1, divisions=160, formulation="fast")
    error = float(result.lam[0]) / LAMBDA_1 - 1.0
    assert abs(error - BORDERED_LU[160]) > 1e-9
    assert any("supports and springs are solved with a rounding" in w for w in result.info.warnings)


def test_huge_tip_mass_is_deflated():
    """The paper's beam with 1e30 kg at its tip: exact omega = 2.81e-14, 82.789, 295.08
    rad/s (before: 0, 0, 0 with warnings at p <= 10). RMB's model error at p = 200 is
    below 1e-8 (order 3 from the clamped-pinned beam's 4e-6 at p = 10)."""
    import dataclasses

    from stepbeam import PointMass

    beam = paper_beam()
    heavy = dataclasses.replace(beam, masses=(PointMass(beam.length, 1e30),))
    exact = modal_analysis(heavy, "exact", 3).omega
    for p, tol in ((10, 3e-5), (200, 1e-8)):
        result = modal_analysis(heavy, "rmb", 3, divisions=p, formulation="fast")
        assert result.omega == pytest.approx(exact, rel=tol)
        assert result.info.warnings == ()
        assert "deflated" in result.info.details["eigensolver"]
