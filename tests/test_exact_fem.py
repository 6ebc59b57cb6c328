"""The exact method against the cubic Hermite finite elements of ``method="fem"``.

Source: an independent discretisation of the same Euler-Bernoulli model. With the
consistent mass, FEM frequencies are upper bounds of the exact ones (Rayleigh-Ritz) and
converge as h^4 (Strang & Fix, An Analysis of the Finite Element Method, 1973, ch. 6),
so a fine mesh must (i) lie above the exact values, (ii) lie within its discretisation
error of them, and (iii) after Richardson extrapolation (16 f(h/2) - f(h)) / 15 agree to
the next order. Below any omega away from the roots, a fine FEM mesh also has the same
number of natural frequencies as the Wittrick-Williams count.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from stepbeam import (
    STEEL,
    Beam,
    Circle,
    PointMass,
    Segment,
    Spring,
    Support,
    modal_analysis,
    paper_beam,
)
from stepbeam.methods.exact.sweep import build_chain, sweep

SUPPORTS = ("clamped", "pinned", "free", "sliding")
N_MODES = 8


@pytest.mark.parametrize("left", SUPPORTS)
@pytest.mark.parametrize("right", SUPPORTS)
def test_paper_beam_every_support_pair_against_fine_fem(left, right):
    beam = paper_beam().with_supports(left, right)
    exact = modal_analysis(beam, "exact", N_MODES)
    coarse = modal_analysis(beam, "fem", N_MODES, elements=30)
    fine = modal_analysis(beam, "fem", N_MODES, elements=60)
    assert coarse.rigid.tolist() == exact.rigid.tolist() == fine.rigid.tolist()
    elastic = ~exact.rigid
    e, c, f = exact.omega[elastic], coarse.omega[elastic], fine.omega[elastic]
    assert np.all(f >= e * (1 - 1e-12)) and np.all(c >= f * (1 - 1e-12))  # upper bounds
    assert f == pytest.approx(e, rel=5e-7)
    assert (16 * f - c) / 15 == pytest.approx(e, rel=2e-8)


def test_count_below_omega_agrees_with_fine_fem():
    beam = Beam(
        [Segment(0.6, Circle(0.03), STEEL), Segment(0.5, Circle(0.018), STEEL),
         Segment(0.4, Circle(0.025), STEEL)],
        left=Support(math.inf, 0.0),
        right=Support(5e4, 0.0),
        masses=[PointMass(0.9, 0.6, 2e-4)],
        springs=[Spring(1.1, math.inf, 0.0), Spring(0.3, 2e5, 50.0)],
    )
    n = 25
    fem = modal_analysis(beam, "fem", n + 1, elements=120).omega
    exact = modal_analysis(beam, "exact", n + 1).omega
    # 120 elements per segment: h^4 error below 2e-6 up to mode 26 (1.8e-6 measured)
    assert np.all(fem >= exact * (1 - 1e-12)) and fem == pytest.approx(exact, rel=3e-6)
    # trial frequencies between consecutive roots, and a few very close to roots
    between = np.sqrt(exact[:-1] * exact[1:])
    close = np.concatenate([exact[:-1] * (1 - 1e-7), exact[:-1] * (1 + 1e-7)])
    trials = np.concatenate([between, close])
    counts = sweep(build_chain(beam), trials).count
    fem_counts = np.searchsorted(fem, trials)  # FEM frequencies below each trial
    exact_counts = np.searchsorted(exact, trials)
    assert counts[:n].tolist() == fem_counts[:n].tolist()
    assert counts.tolist() == exact_counts.tolist()
