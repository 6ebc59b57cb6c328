"""The front door and the result objects: numpy integers, evaluation off the beam.

Independent values: the first natural frequency of the paper's beam from the
exact method (Naguleswaran 2002, lambda_1 = 2.51010, the paper's Table 1) and
the mode shape's own value at the ends (w(0) = 0 at a clamp, w(L) = 1 at the
tip for max normalization of the first cantilever mode).
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from stepbeam import BeamError, modal_analysis, paper_beam


@pytest.mark.parametrize("n", [np.int64(3), np.int32(3), np.uint8(3), 3])
def test_numpy_integers_as_n_modes(n):
    result = modal_analysis(paper_beam(), "exact", n)
    assert result.n_modes == 3
    assert result.lam[0] == pytest.approx(2.51010, abs=5e-6)  # Table 1, exact row


@pytest.mark.parametrize("n", [np.bool_(True), True, 3.0, np.float64(3.0), "3", 0, np.int64(-2)])
def test_n_modes_must_be_an_integer_at_least_one(n):
    with pytest.raises(BeamError, match="n_modes must be an integer >= 1"):
        modal_analysis(paper_beam(), "exact", n)


@pytest.fixture(scope="module", params=["exact", "fem", "rmb"])
def first_shape(request):
    return modal_analysis(paper_beam(), request.param, 2).shapes[0]


QUANTITIES = ("deflection", "slope", "bending_moment", "shear_force")


@pytest.mark.parametrize("quantity", QUANTITIES)
@pytest.mark.parametrize("x", [100.0, -1.0, 2.0 + 1e-9, -1e-9, float("nan"), [0.5, 3.0]])
def test_evaluation_off_the_beam_is_refused(first_shape, quantity, x):
    with pytest.raises(BeamError, match=r"x must lie on the beam, 0 <= x <= 2 m, got"):
        getattr(first_shape, quantity)(x)


@pytest.mark.parametrize("quantity", QUANTITIES)
@pytest.mark.parametrize("x", ["middle", None, [0.5, None]])
def test_evaluation_of_non_numbers_is_refused(first_shape, quantity, x):
    """(None, which numpy turns into NaN, was reported as "got nan")."""
    with pytest.raises(BeamError, match=r"x must be a number or an array of numbers \[m\], "
                       r"got " + re.escape(repr(x))):
        getattr(first_shape, quantity)(x)


def test_the_ends_within_the_node_tolerance_are_the_ends(first_shape):
    # max normalization: the tip of the first cantilever mode is +1; the clamp is 0
    w = first_shape.deflection([-1e-13, 0.0, 2.0, 2.0 + 1e-13])
    assert w[0] == w[1] and w[2] == w[3]
    assert w[2] == pytest.approx(1.0, abs=1e-12)
    assert abs(w[0]) < 1e-12
