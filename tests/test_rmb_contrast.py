"""RMB `fast` on a stiffness contrast of 1e8 and on a huge tip mass.

References: the exact method (dynamic stiffness + Wittrick-Williams) on the same beam,
lambda_1 = 2.3435436679187043 for the contrast beam (FEM at order 4 agrees); the errors of
RMB fast before its support system was solved by a null-space method (a bordered LU),
which converge at the method's order 3: -8.4049e-08, -8.4867e-09, -9.586e-10,
-1.1377e-10, -1.3815e-11 at p = 10, 20, 40, 80, 160.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from stepbeam import Beam, Circle, Material, Segment, Spring, modal_analysis, paper_beam
from stepbeam.errors import SolverError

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


# --------------------------------------------------------------------------- rooting
# A slender wire between x = 0 and a stiff part held by more than two rigid constraints.
# Before the chain could be rooted at its right end, RMB fast refused both beams at every
# p ("singular (unstable) model": the stiff part's redundants saw the wire's 1e12 times
# larger compliance through the cantilever swept from x = 0); earlier still, it returned a
# spurious mode 1 of 0.00116 rad/s on the second one. References: the exact method
# (dynamic stiffness + Wittrick-Williams); FEM with 100 elements per segment agrees to 1e-7.
STEEL21 = Material(2.1e11, 7850.0)

#: omega [rad/s] of the three lowest modes by the exact method
WIRE_CLAMPED_EXACT = (0.8678923213281816, 2.3923786037216432, 4.690018618072017)
WIRE_PINNED_EXACT = (0.5980946509470974, 1.9382097544345567, 4.04391994568704)


def _wire_clamped() -> Beam:
    """Wire (1 m, 30 um) clamped at x = 0, then 2 m of 30 mm, pinned at 1.5 m, clamped."""
    return Beam(
        [Segment(1.0, Circle(3e-5), STEEL21)] + [Segment(1.0, Circle(0.03), STEEL21)] * 2,
        left="clamped",
        right="clamped",
        springs=(Spring(1.5, translational=math.inf),),
    )


def _wire_pinned() -> Beam:
    """Wire (1 m, 30 um) pinned at x = 0, then 1 m of 30 mm on a support at x = 1, clamped."""
    return Beam(
        [Segment(1.0, Circle(3e-5), STEEL21), Segment(1.0, Circle(0.03), STEEL21)],
        left="pinned",
        right="clamped",
        springs=(Spring(1.0, translational=math.inf),),
    )


@pytest.mark.parametrize(
    ("make", "reference"), [(_wire_clamped, WIRE_CLAMPED_EXACT), (_wire_pinned, WIRE_PINNED_EXACT)]
)
def test_exact_reference_of_the_wire_beams(make, reference):
    result = modal_analysis(make(), "exact", 3)
    assert result.omega == pytest.approx(reference, rel=1e-12)
    assert result.info.warnings == ()


@pytest.mark.parametrize(
    ("make", "reference"), [(_wire_clamped, WIRE_CLAMPED_EXACT), (_wire_pinned, WIRE_PINNED_EXACT)]
)
def test_wire_beside_a_held_stiff_part_converges(make, reference):
    """No refusal, no spurious mode: the error falls by at least 2^3 per doubling of p
    (the method's order 3) and is below 1e-5 at p = 40, without warnings."""
    errors = []
    for p in (20, 40):
        result = modal_analysis(make(), "rmb", 3, divisions=p, formulation="fast")
        assert result.info.warnings == ()
        errors.append(np.abs(result.omega / np.array(reference) - 1.0))
    assert np.all(errors[1] < 1e-5)
    assert np.all(errors[0] > 7.5 * errors[1])


def test_wire_beside_a_held_stiff_part_mode_shape():
    """Mode 1 of the clamped wire beam: RMB's deflection at 13 points is the exact one's to
    the discretization error (1e-5 of its maximum at p = 80)."""
    beam = _wire_clamped()
    xs = np.linspace(0.0, beam.length, 13)
    exact = modal_analysis(beam, "exact", 2).shapes
    rmb = modal_analysis(beam, "rmb", 2, divisions=80, formulation="fast").shapes
    for e, r in zip(exact, rmb, strict=True):
        a, b = e.deflection(xs), r.deflection(xs)
        b = b * np.sign(a @ b)
        assert np.max(np.abs(a - b)) < 1e-4 * np.max(np.abs(a))


def _wire_between_held_parts(d: float) -> Beam:
    """Clamped 2 m of 30 mm on a support at 1 m, a 1 m wire of diameter d, then 2 m of
    30 mm on a support at 4 m, clamped: each stiff part is held three times."""
    stiff = Segment(1.0, Circle(0.03), STEEL21)
    return Beam(
        [stiff, stiff, Segment(1.0, Circle(d), STEEL21), stiff, stiff],
        left="clamped",
        right="clamped",
        springs=(Spring(1.0, translational=math.inf), Spring(4.0, translational=math.inf)),
    )


@pytest.mark.parametrize(
    ("d", "exact"),
    [
        (3e-5, (0.8678923212675396, 2.3923786033198624, 4.69001861663866)),
        (1e-4, (2.8929743746976806, 7.974595151437109, 15.633394695012363)),
    ],
)
def test_wire_between_held_parts_is_refused_not_wrong(d, exact):
    """Neither end is a good root: the far part's redundants see the wire's compliance
    as a rank-2 term 1e10-1e12 times their own. Before: refused as "singular (unstable)"
    (d = 30 um) or -93 % on mode 1 with only a warning (d = 0.1 mm). Now both are refused
    with the reason; the exact method (values above, FEM with 50 elements per segment
    within 2e-6) solves them."""
    beam = _wire_between_held_parts(d)
    assert modal_analysis(beam, "exact", 3).omega == pytest.approx(exact, rel=1e-12)
    with pytest.raises(SolverError, match="stiffness contrast"):
        modal_analysis(beam, "rmb", 3, divisions=20, formulation="fast")


#: omega [rad/s] of `_pre_asymptotic` by the exact method
PRE_ASYMPTOTIC_EXACT = (70.86429051141621, 383.96149776287194)


def _pre_asymptotic() -> Beam:
    """A random beam of the adversarial suite: 0.1 m of 30 mm, 1 m of 8.67 mm, 0.143 mm
    of 1.335 mm, 1 mm of 30 mm; clamped, sliding, a support at x = 0.2753 m."""
    return Beam(
        [
            Segment(0.1, Circle(0.03), STEEL21),
            Segment(1.0, Circle(8.67e-3), STEEL21),
            Segment(1.43e-4, Circle(1.335e-3), STEEL21),
            Segment(1e-3, Circle(0.03), STEEL21),
        ],
        left="clamped",
        right="sliding",
        springs=(Spring(0.27528582531425594, translational=math.inf),),
    )


def test_pre_asymptotic_beam_converges_at_order_three():
    """Mode 2's error changes sign between p = 10 and 20 (-2.0e-7, +4.8e-7): two error
    terms of opposite sign, pre-asymptotic, not rounding. From p = 20 on it falls by a
    factor tending to 2^3 (5.3, 6.9, 7.5) to 1.8e-9 at p = 160 (reference: the exact
    method), without warnings."""
    beam = _pre_asymptotic()
    exact = np.array(PRE_ASYMPTOTIC_EXACT)
    assert modal_analysis(beam, "exact", 2).omega == pytest.approx(exact, rel=1e-12)
    errors = {}
    for p in (10, 20, 40, 80, 160):
        result = modal_analysis(beam, "rmb", 2, divisions=p, formulation="fast")
        assert result.info.warnings == ()
        errors[p] = result.omega / exact - 1.0
    assert errors[10][1] < 0 < errors[20][1]
    for p in (40, 80, 160):
        assert np.all(errors[p // 2] / errors[p] > 5.0)
    assert np.all(np.abs(errors[160]) < 3e-9)


def test_coarse_wire_beam_is_pre_asymptotic_not_rounded():
    """Another random beam of the adversarial suite (30 mm | 30 mm | 30 um wire | 3 mm |
    30 mm; 1, 1, 1, 0.1, 0.01 m; clamped-pinned): at p = 3 -> 6 mode 1's error falls by
    only 2.4 (-1.32e-6, -5.58e-7), so Richardson from those two underestimates it; from
    p = 12 on the factor is 6.3, 7.4, 7.7, 7.5, 7.6, down to -2.7e-11 at p = 192 (reference:
    the exact method, omega_1 = 0.04142564813962361 rad/s): discretization, no rounding."""
    s = [
        Segment(d_l[0], Circle(d_l[1]), STEEL21)
        for d_l in ((1.0, 0.03), (1.0, 0.03), (1.0, 3e-5), (0.1, 3e-3), (0.01, 0.03))
    ]
    beam = Beam(s, left="clamped", right="pinned")
    exact = float(modal_analysis(beam, "exact", 1).omega[0])
    assert exact == pytest.approx(0.04142564813962361, rel=1e-12)
    errors = {}
    for p in (3, 6, 12, 24, 48, 96, 192):
        result = modal_analysis(beam, "rmb", 1, divisions=p, formulation="fast")
        assert result.info.warnings == ()
        errors[p] = float(result.omega[0]) / exact - 1.0
    assert 2.0 < errors[3] / errors[6] < 3.0
    for p in (24, 48, 96, 192):
        assert errors[p // 2] / errors[p] > 6.0
    assert abs(errors[192]) < 1e-10
