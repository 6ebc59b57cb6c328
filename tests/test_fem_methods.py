"""FEM, RMB and the exact method on every classical support pair of the paper's beam.

The same problem through every method (as scipy's test_ivp does): the paper's
three-stepped beam with each of the 16 ordered pairs of clamped, pinned, free and
sliding ends. The FEM (consistent mass, 10 elements per segment) is an upper bound on
omega^2 whose error its own estimate (beta h)^4 / 720, averaged with the kinetic-energy
weights, gives to 2 % (asymptotically exact: the Ritz projection of Hermite elements is
the interpolant); the RMB (order 3 in the divisions, Salinic & Nikolic 2013, Table 1:
1e-3 at p = 3) is within 1e-4 at p = 8.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from stepbeam import modal_analysis, paper_beam

KINDS = ("clamped", "pinned", "free", "sliding")


@pytest.mark.parametrize(("left", "right"), list(itertools.product(KINDS, KINDS)))
def test_three_methods_agree(left, right):
    beam = paper_beam().with_supports(left, right)
    exact = modal_analysis(beam, "exact", 4)
    fem = modal_analysis(beam, "fem", 4, elements=10)
    rmb = modal_analysis(beam, "rmb", 4, divisions=8)
    n_rigid = len(beam.rigid_body_modes())
    for result in (exact, fem, rmb):
        assert list(result.rigid) == [True] * n_rigid + [False] * (4 - n_rigid)
        assert np.all(result.omega[:n_rigid] == 0)
    elastic = ~exact.rigid
    error = (fem.omega[elastic] / exact.omega[elastic]) ** 2 - 1
    estimate = np.asarray(fem.info.details["discretization_error"])
    assert np.all(error > 0)
    assert error == pytest.approx(estimate, rel=2e-2)
    assert rmb.lam[elastic] == pytest.approx(exact.lam[elastic], rel=1e-4)
