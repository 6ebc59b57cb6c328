"""The rigid multibody method: structure, convergence, supports, attachments, formulations.

References: closed-form frequency equations of uniform beams (tests/reference.py:
Blevins 1979, Table 8-1); an extended-precision (long double) dense evaluation of the same
discrete model written here; the exact method (dynamic stiffness) for attachments.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from stepbeam import BeamError, PointMass, Spring, Support, modal_analysis
from stepbeam.methods.rmb import particle_chain as model
from stepbeam.methods.rmb.chain import build_chain
from stepbeam.methods.rmb.paper import extended_precision_omega2

from conftest import uniform_beam
from reference import EQUATIONS, RIGID, roots

PAIRS = sorted(EQUATIONS)


def _elastic(result):
    return result.lam[~result.rigid]


def test_chain_matches_the_paper(beam):
    """3np particles, 6np joints, the springs of eqs. (4)-(5) and masses of eq. (3)."""
    p = 2
    chain = build_chain(beam, p)
    n = beam.n_segments
    assert 2 * chain.n_joints == 6 * n * p  # a prismatic and a revolute joint per piece
    assert np.count_nonzero(chain.mass) == 3 * n * p
    seg = beam.segments[0]
    ei, length, m = seg.bending_stiffness, seg.length, seg.mass
    expected_c = [768 * p**3 * ei / length**3, 4 * p * ei / length,
                  96 * p**3 * ei / length**3, 2 * p * ei / length,
                  768 * p**3 * ei / length**3, 4 * p * ei / length]
    got = np.ravel(np.column_stack([chain.c_t[:3], chain.c_r[:3]]))
    assert got == pytest.approx(expected_c, rel=1e-12)
    assert chain.mass[1:4] == pytest.approx([5 * m / (9 * p), m / (3 * p), m / (9 * p)], rel=1e-12)
    assert chain.joints[:3] == pytest.approx(np.array([1, 4, 7]) * length / (8 * p), rel=1e-12)
    assert chain.x[-1] == beam.length


@pytest.mark.parametrize("p", [1, 3, 5])
def test_mass_rank_is_3np(beam, p):
    result = modal_analysis(beam, "rmb", 3, divisions=p, formulation="paper")
    assert result.info.details["mass_rank"] == 3 * beam.n_segments * p
    assert result.info.degrees_of_freedom == 6 * beam.n_segments * p


def test_uniform_cantilever_order_three():
    """lambda converges to the closed form at order 3 for the paper's disposition."""
    reference = np.array(roots("clamped", "free", 4))
    divisions = np.array([32, 64, 128])
    errors = np.array(
        [np.abs(modal_analysis(uniform_beam(), "rmb", 4, divisions=int(p)).lam / reference - 1)
         for p in divisions]
    )
    for k in range(4):
        slope = np.polyfit(np.log(divisions), np.log(errors[:, k]), 1)[0]
        assert -slope == pytest.approx(3.0, abs=0.05)
    assert np.all(errors[-1] < 3e-7)
    # the closed-form values themselves (Blevins): 1.875104, 4.694091, 7.854757, 10.995541
    fine = modal_analysis(uniform_beam(), "rmb", 4, divisions=2000).lam
    assert fine == pytest.approx([1.875104, 4.694091, 7.854757, 10.995541], abs=1e-6)


def test_simpson_disposition_order_four():
    reference = np.array(roots("clamped", "free", 3))
    divisions = np.array([16, 32, 64])
    errors = np.array(
        [np.abs(modal_analysis(uniform_beam(), "rmb", 3, divisions=int(p),
                               disposition="simpson").lam / reference - 1) for p in divisions]
    )
    slopes = [np.polyfit(np.log(divisions), np.log(errors[:, k]), 1)[0] for k in range(3)]
    assert np.array(slopes) == pytest.approx(-4.0, abs=0.25)


def test_simpson_disposition_against_the_paper_claim(beam):
    """The paper says its disposition is more accurate than its ref. [6] (m/6, 2m/3, m/6).

    Built as specified (springs from the massless pieces between mass points), the ref. [6]
    disposition is *more* accurate on the paper's own beam for p = 1, 2, 3, every mode: the
    claim is not reproduced. This test pins what is measured.
    """
    exact = np.array([2.51010, 4.44542, 5.81961])
    for p in (1, 2, 3):
        paper = modal_analysis(beam, "rmb", 3, divisions=p).lam
        simpson = modal_analysis(beam, "rmb", 3, divisions=p, disposition="simpson").lam
        assert np.all(np.abs(simpson / exact - 1) < np.abs(paper / exact - 1))


@pytest.mark.parametrize("pair", PAIRS, ids=["-".join(p) for p in PAIRS])
def test_every_classical_support_converges_at_its_order(pair):
    """Order 3 in general; order 4 when both ends have the same support (measured: the
    leading error term of the one-sided particle layout is odd under x -> L - x and cancels
    between the two halves of a beam whose ends are alike)."""
    left, right = pair
    expected = 4.0 if left == right else 3.0
    reference = np.array(roots(left, right, 3))
    beam = uniform_beam(left, right)
    errs = []
    for p in (16, 32):
        result = modal_analysis(beam, "rmb", RIGID.get(pair, 0) + 3, divisions=p)
        assert int(result.rigid.sum()) == RIGID.get(pair, 0)
        assert np.all(result.omega[result.rigid] == 0)
        errs.append(np.abs(_elastic(result) / reference - 1))
    order = np.log(errs[0] / errs[1]) / math.log(2)
    assert np.all(errs[1] < 2e-5)
    assert order == pytest.approx(expected, abs=0.25)


def test_free_free_two_rigid_modes_then_elastic():
    result = modal_analysis(uniform_beam("free", "free"), "rmb", 4, divisions=200)
    assert list(result.rigid) == [True, True, False, False]
    assert list(result.omega[:2]) == [0.0, 0.0]
    assert _elastic(result) == pytest.approx(roots("free", "free", 2), rel=1e-7)
    # rigid shapes: translation and rotation about the centre, mass-orthogonal to the rest
    x = np.linspace(0, 1, 5)
    assert result.shapes[0].deflection(x) == pytest.approx(np.ones(5))
    assert result.shapes[1].deflection(x) == pytest.approx(2 * x - 1)


@pytest.mark.parametrize("right", ["free", "pinned", "clamped", "sliding"])
def test_formulations_agree_on_small_models(beam, right):
    """Up to 12 divisions in all, the dense and the structured formulation agree to 1e-9."""
    b = beam.with_supports("clamped", right)
    b = b.__class__(b.segments, b.left, b.right,
                    masses=[PointMass(1.1, 0.4)], springs=[Spring(0.5, 2e3, 50.0)], title="")
    for p in (1, 2, 3):
        paper = modal_analysis(b, "rmb", 4, divisions=p, formulation="paper").lam
        fast = modal_analysis(b, "rmb", 4, divisions=p, formulation="fast").lam
        assert fast == pytest.approx(paper, rel=1e-9)


@pytest.mark.parametrize("p", [3, 10, pytest.param(30, marks=pytest.mark.slow)])
def test_fast_formulation_is_exact_for_the_discrete_model(beam, p):
    """The fast formulation equals an extended-precision evaluation to ~1e-14, at any size;
    the literal one drifts (measured, docs/rmb.md) but stays within its own error bound."""
    chain = model(beam, p)
    reference = extended_precision_omega2(chain, 3).astype(float)
    fast = modal_analysis(beam, "rmb", 3, divisions=p, formulation="fast").omega ** 2
    paper = modal_analysis(beam, "rmb", 3, divisions=p, formulation="paper").omega ** 2
    assert fast == pytest.approx(reference, rel=1e-13)
    paper_error = np.max(np.abs(paper / reference - 1))
    assert np.max(np.abs(fast / paper - 1)) <= 1.01 * paper_error + 1e-13
    if p >= 10:  # the literal formulation's rounding error is far above the fast one's
        assert paper_error > 100 * np.max(np.abs(fast / reference - 1))


ATTACHED = {
    "two spans, tip mass, spring": dict(
        left=Support.from_name("pinned"), right=Support.from_name("free"),
        masses=[PointMass(1.0, 0.2, 0.01)],
        springs=[Spring(0.6, math.inf, 0.0), Spring(0.3, 50.0, 2.0)],
    ),
    "elastic ends, inner mass, clamped slope": dict(
        left=Support(80.0, 5.0), right=Support(300.0, math.inf),
        masses=[PointMass(0.45, 0.3, 0.002)], springs=[Spring(0.8, 0.0, 1.5)],
    ),
    "free-free on springs": dict(
        left=Support.from_name("free"), right=Support.from_name("free"),
        masses=[PointMass(0.0, 0.1)], springs=[Spring(0.25, 40.0), Spring(0.75, 40.0, 0.5)],
    ),
}


@pytest.mark.parametrize("case", list(ATTACHED))
def test_attachments_against_exact(case):
    """Supports, springs and masses: RMB converges to the exact method at order 3."""
    base = uniform_beam()
    b = dataclasses.replace(base, **ATTACHED[case])
    exact = modal_analysis(b, "exact", 4).lam
    errs = [np.abs(modal_analysis(b, "rmb", 4, divisions=p).lam / exact - 1) for p in (8, 16)]
    assert np.all(errs[1] < 1e-4)
    assert np.log2(errs[0] / errs[1]) == pytest.approx(3.0, abs=0.3)


def test_large_model_is_exact(beam):
    """p = 2000 (24 000 particles): the discretisation error is below 1e-9 and nothing drifts."""
    result = modal_analysis(beam, "rmb", 3, divisions=2000)
    assert result.info.details["formulation"] == "fast"
    # Naguleswaran's values to the paper's 5 decimals
    assert result.lam == pytest.approx([2.51010, 4.44542, 5.81961], abs=1e-5)
    richer = modal_analysis(beam, "rmb", 3, divisions=4000).lam
    assert result.lam == pytest.approx(richer, rel=1e-9)


def test_mode_shapes_are_particle_displacements(beam):
    result = modal_analysis(beam, "rmb", 3, divisions=2, formulation="paper", normalization="mass")
    fast = modal_analysis(beam, "rmb", 3, divisions=2, formulation="fast", normalization="mass")
    for a, b in zip(result.shapes, fast.shapes, strict=True):
        xa, wa = a.points
        xb, wb = b.points
        assert len(xa) == 3 * beam.n_segments * 2
        assert xa == pytest.approx(xb)
        sign = np.sign(wa @ wb)
        assert sign * wb == pytest.approx(wa, rel=1e-7, abs=1e-9)
        assert a.modal_mass == pytest.approx(1.0)
    # mass orthogonality of the particle displacements
    chain = model(beam, 2)
    m = chain.mass[chain.mass > 0]
    w = np.array([s.points[1] for s in result.shapes])
    assert (w * m) @ w.T == pytest.approx(np.eye(3), abs=1e-9)


def test_bending_moment_of_the_chain_matches_statics(beam):
    """Root moment of a cantilever mode = sum of inertial forces times their lever arms."""
    result = modal_analysis(beam, "rmb", 2, divisions=4, formulation="fast")
    chain = model(beam, 4)
    for shape in result.shapes:
        w = shape.deflection(chain.x)
        force = shape.omega**2 * chain.mass * w
        assert shape.bending_moment(0.0) == pytest.approx(np.sum(force * chain.x), rel=1e-9)
        assert shape.shear_force(0.0) == pytest.approx(-np.sum(force), rel=1e-9)
        assert shape.bending_moment(beam.length) == 0.0


def test_bad_options(beam):
    with pytest.raises(BeamError, match="divisions must be an integer >= 1, got 0"):
        modal_analysis(beam, "rmb", 3, divisions=0)
    with pytest.raises(BeamError, match="formulation must be one of"):
        modal_analysis(beam, "rmb", 3, formulation="dense")
    with pytest.raises(BeamError, match="unknown option 'p' for method 'rmb'"):
        modal_analysis(beam, "rmb", 3, p=3)
    with pytest.raises(BeamError, match="left end is not clamped"):
        modal_analysis(beam.with_supports("pinned", "pinned"), "rmb", 3, formulation="paper")
    with pytest.raises(BeamError, match="this RMB model has 12 modes"):
        modal_analysis(beam, "rmb", 13, divisions=1, formulation="paper")


@pytest.mark.parametrize("p", [20_000, pytest.param(100_000, marks=pytest.mark.slow)])
def test_hundred_thousand_divisions_agree_with_exact(beam, p):
    """p = 2 10^4 and 10^5 (0.24 and 1.2 million particles): lambda_1..3 equal the exact
    solution to 1e-11 (the discretisation error, below 1e-9 at p = 2000 and of order 3, is
    below 1e-12 there: what is left is rounding, which must not grow with p)."""
    exact = modal_analysis(beam, "exact", 3, tolerance=1e-14).lam
    result = modal_analysis(beam, "rmb", 3, divisions=p)
    assert result.info.details["formulation"] == "fast"
    assert result.info.details["particles"] == 12 * p
    assert result.lam == pytest.approx(exact, rel=1e-11)
    assert result.lam[0] == pytest.approx(2.5100969394, abs=1e-10)


@pytest.mark.slow
def test_million_divisions_stay_exact(beam):
    """p = 10^6 (12 million particles, about 20 s): still at double precision."""
    exact = modal_analysis(beam, "exact", 3, tolerance=1e-14).lam
    result = modal_analysis(beam, "rmb", 3, divisions=1_000_000)
    assert result.lam == pytest.approx(exact, rel=1e-12)


@pytest.mark.parametrize("method", ["exact", "fem", "rmb"])
def test_attachment_just_off_the_clamp(method):
    """A point mass just over the model's node tolerance from the clamped end gets a
    segment of its own, 2.0000002e-12 m long; RMB merged that segment's particles and its
    end node into x = 0 and then found no node for the mass. A mass there moves by
    (x / L)^2 ~ 1e-24 of the tip's motion: every method gives its frequencies without it."""
    from dataclasses import replace

    from stepbeam import PointMass, modal_analysis, paper_beam
    from stepbeam.model.beam import NODE_TOLERANCE

    beam = paper_beam()
    at = NODE_TOLERANCE * beam.length * 1.0000001
    loaded = replace(beam, masses=(PointMass(at, 0.1),))
    assert len(loaded.split_at_attachments().segments) == len(beam.segments) + 1
    alone = modal_analysis(beam, method, 3).omega
    with_mass = modal_analysis(loaded, method, 3).omega
    assert np.allclose(with_mass, alone, rtol=1e-12, atol=0.0)
