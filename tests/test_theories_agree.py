"""Random stepped Rayleigh and Timoshenko beams: exact = FEM = RMB, refined.

Reference: the exact method (dynamic stiffness, Wittrick-Williams count). FEM and RMB
(``formulation="fast"``) are run at three resolutions n, 2n, 4n and extrapolated
(Richardson, eliminating the orders 2 and 4 of FEM's Timoshenko/Rayleigh elements and
the orders 2 and 3 of RMB with rotary inertia and shear, as measured in
tests/test_fem_timoshenko.py and tests/test_rmb_timoshenko.py). The extrapolated value
must agree with the exact one to ten times the change of the last extrapolation step
(the extrapolation's own error estimate) plus 1e-10 relative.
"""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from stepbeam import Beam, Circle, Material, Segment, modal_analysis

STEEL = Material(2.1e11, 7850.0, poisson_ratio=0.3)
SUPPORTS = ("clamped", "pinned", "free", "sliding")


@st.composite
def beams(draw: st.DrawFn) -> Beam:
    n = draw(st.integers(2, 3))
    segments = [
        Segment(draw(st.floats(0.1, 0.4)), Circle(draw(st.floats(0.02, 0.06))), STEEL)
        for _ in range(n)
    ]
    left = draw(st.sampled_from(SUPPORTS[:2]))  # held at the left: no rigid modes to sort
    right = draw(st.sampled_from(SUPPORTS))
    theory = draw(st.sampled_from(("rayleigh", "timoshenko")))
    return Beam(segments, left, right, theory=theory)


def _extrapolated(values: np.ndarray, orders: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Two Richardson steps on rows at n, 2n, 4n; the value and its last change."""
    q1, q2 = orders
    first = (2**q1 * values[1:] - values[:-1]) / (2**q1 - 1)
    second = (2**q2 * first[1] - first[0]) / (2**q2 - 1)
    return second, np.abs(second - first[1])


def _check(beam: Beam, method: str, key: str, n: int, orders: tuple[int, int], **opts) -> None:
    exact = modal_analysis(beam, "exact", 3).omega
    rows = np.array(
        [modal_analysis(beam, method, 3, **{key: n * 2**j}, **opts).omega for j in range(3)]
    )
    value, change = _extrapolated(rows, orders)
    assert np.all(np.abs(value - exact) <= 10 * change + 1e-10 * exact), (
        method, value / exact - 1, change / exact)


@settings(max_examples=6, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(beams())
def test_fem_agrees_with_exact(beam):
    _check(beam, "fem", "elements", 32, (2, 4))


@settings(max_examples=6, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(beams())
def test_rmb_agrees_with_exact(beam):
    _check(beam, "rmb", "divisions", 32, (2, 3), formulation="fast")
