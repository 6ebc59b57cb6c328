"""Two defects the adversarial suite (tests/adversarial/test_methods_agree.py) found.

1. The exact method warned that the Wittrick-Williams count does not confirm the mode
   number of a correct root: a beam whose flexural stiffness ratio is 1e-12, where the
   count's own rounding moves its step ~3e-6 (relative) off the root.
2. FEM stalled at ~1e-7 relative error on a clamped-clamped beam with a 1e-8 stiffness
   contrast: the sweep solved the clamped start's w(0), theta(0) with an absolute error
   of eps times a particular solution 3e5 times the true deflection.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from stepbeam import STEEL, Beam, Circle, Segment, Support, modal_analysis


def _wire_beam() -> Beam:
    # pinned left, clamped right: a 1 m steel bar (d = 30 mm) carried by a 1 m wire (30 um)
    return Beam(
        [Segment(1.0, Circle(0.03), STEEL), Segment(1.0, Circle(3e-05), STEEL)],
        left=Support(translational=math.inf, rotational=0.0),
        right=Support(math.inf, math.inf),
    )


def test_exact_confirms_the_mode_number_at_a_stiffness_ratio_of_1e_12():
    beam = _wire_beam()
    result = modal_analysis(beam, "exact", 1)
    assert result.info.warnings == ()
    # independent: RMB (fast, order 3) at p = 40, 80, 160 and its Richardson limit
    rmb = [
        float(modal_analysis(beam, "rmb", 1, divisions=p, formulation="fast").omega[0])
        for p in (40, 80, 160)
    ]
    assert abs(rmb[2] - rmb[1]) < abs(rmb[1] - rmb[0])  # converging
    limit = rmb[2] + (rmb[2] - rmb[1]) / 7.0
    assert result.omega[0] == pytest.approx(limit, rel=1e-13)
    # and FEM (Rayleigh-Ritz, order 4) at 80 elements per segment
    fem = float(modal_analysis(beam, "fem", 1, elements=80).omega[0])
    assert result.omega[0] == pytest.approx(fem, rel=1e-13)


def _contrast_beam() -> Beam:
    def s(d: float) -> Segment:
        return Segment(1.0, Circle(d), STEEL)

    return Beam([s(0.03)] * 4 + [s(0.0003)]).with_supports("clamped", "clamped")


#: lambda_1 of `_contrast_beam` from the exact method; RMB fast converges to it at order 3
#: (errors -8.4e-8, -8.5e-9, -9.6e-10, -1.1e-10 at p = 10, 20, 40, 80)
LAMBDA_1 = 2.3435436679187043
#: relative error of lambda_1 of the FEM model itself (the same elements and mesh, K and M
#: assembled and solved by inverse iteration at 40 digits with mpmath)
FEM_40_DIGITS = {10: 2.566e-7, 20: 1.610e-8, 40: 1.007e-9}


def test_the_exact_reference_of_the_contrast_beam():
    beam = _contrast_beam()
    exact = float(modal_analysis(beam, "exact", 1).lam[0])
    assert exact == pytest.approx(LAMBDA_1, rel=1e-13)
    rmb = float(modal_analysis(beam, "rmb", 1, divisions=80, formulation="fast").lam[0])
    assert rmb == pytest.approx(exact, rel=2e-10)


@pytest.mark.parametrize("elements", sorted(FEM_40_DIGITS))
def test_fem_keeps_its_digits_at_a_stiffness_contrast_of_1e_8(elements):
    result = modal_analysis(_contrast_beam(), "fem", 1, elements=elements)
    error = float(result.lam[0]) / LAMBDA_1 - 1.0
    # the model's own error to 1 % (before: 3.2e-7, 9.7e-8, 8.7e-8)
    assert error == pytest.approx(FEM_40_DIGITS[elements], rel=1e-2)
    assert result.info.warnings == ()


def test_fem_converges_at_order_4_on_the_contrast_beam():
    errors = np.array(
        [
            float(modal_analysis(_contrast_beam(), "fem", 1, elements=e).lam[0]) / LAMBDA_1 - 1
            for e in (10, 20, 40, 80)
        ]
    )
    orders = np.log2(errors[:-1] / errors[1:])
    assert np.all(errors > 0)  # Rayleigh-Ritz: an upper bound
    assert np.all(orders > 3.5), orders


def test_fem_lanczos_keeps_its_digits_on_the_contrast_beam():
    # 800 elements: Lanczos. The model's error, extrapolated at order 4 from its
    # 40-digit value at 40 elements per segment, is 1.007e-9 / 4^4 = 3.9e-12; the
    # reference's own tolerance (1e-12 on omega) and FEM's rounding (~3e-12 on omega^2)
    # allow a few 1e-12 more (before: 2.5e-11, ARPACK's eigenvalue)
    result = modal_analysis(_contrast_beam(), "fem", 1, elements=160, eigensolver="sparse")
    error = float(result.lam[0]) / LAMBDA_1 - 1.0
    assert 0.0 < error < 1e-11
    assert result.info.warnings == ()
