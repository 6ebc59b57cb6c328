"""The exact method on beams of extreme stiffness contrast and ultra-short members.

References are closed forms: the uniform pinned-pinned beam, and a clamped wire whose
right end carries a stub pinned at its far end. The stub is 10^14 .. 10^29 times stiffer
than the wire, i.e. a rigid lever of length l rotating about the pin (rotary inertia
m l^2 / 3 about it): w(L) + l w'(L) = 0 and E I w''(L) + l E I w'''(L) = omega^2 J w'(L).
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest

from stepbeam import STEEL, Beam, Circle, Material, PointMass, Segment, Spring, modal_analysis

WIRE = Segment(1.0, Circle(30e-6), STEEL)


def _pinned_pinned() -> tuple[Beam, np.ndarray]:
    material = Material(2e11, 7800)
    segment = Segment(1.0, Circle(0.03125), material)
    beam = Beam(
        [segment],
        left="pinned",
        right="pinned",
        masses=[PointMass(position=2e-10, mass=0.0)],
        springs=[Spring(position=0.5, translational=0.0, rotational=0.0)],
    )
    ratio = math.sqrt(segment.bending_stiffness / segment.mass_per_length)
    return beam, np.array([(n * math.pi) ** 2 * ratio for n in (1, 2, 3)])


def _wire_and_stub(stub_length: float) -> Beam:
    stub = Segment(stub_length, Circle(0.03), STEEL)
    return Beam([WIRE, stub], left="clamped", right="pinned")


def _lever_roots(stub_length: float, n: int) -> list[float]:
    """First n roots [rad/s] of the clamped wire with a rigid pinned lever (30 digits)."""
    mp.mp.dps = 30
    ei = mp.mpf(WIRE.bending_stiffness)
    mu = mp.mpf(WIRE.mass_per_length)
    ell = mp.mpf(stub_length)
    stub = Segment(stub_length, Circle(0.03), STEEL)
    inertia = mp.mpf(stub.mass_per_length) * ell**3 / 3
    length = mp.mpf(WIRE.length)

    def f(omega: mp.mpf) -> mp.mpf:
        beta = mp.sqrt(mp.sqrt(omega**2 * mu / ei))
        x = beta * length
        ch, c, sh, s = mp.cosh(x), mp.cos(x), mp.sinh(x), mp.sin(x)
        # w = A (cosh - cos) + B (sinh - sin): w, w', w'', w''' at x = L per A and B
        w = (ch - c, sh - s)
        w1 = (beta * (sh + s), beta * (ch - c))
        w2 = (beta**2 * (ch + c), beta**2 * (sh + s))
        w3 = (beta**3 * (sh - s), beta**3 * (ch + c))
        rows = [
            [w[j] + ell * w1[j] for j in range(2)],
            [ei * (w2[j] + ell * w3[j]) - omega**2 * inertia * w1[j] for j in range(2)],
        ]
        return (rows[0][0] * rows[1][1] - rows[0][1] * rows[1][0]) / mp.cosh(x) ** 2

    grid = [mp.mpf(k) / 200 for k in range(1, 2000)]
    roots: list[float] = []
    for a, b in zip(grid[:-1], grid[1:], strict=True):
        if f(a) * f(b) < 0:
            roots.append(float(mp.findroot(f, (a, b), solver="anderson")))
            if len(roots) == n:
                break
    return roots


def test_zero_attachments_near_a_pinned_end_leave_the_pinned_pinned_beam():
    # a massless point mass 2e-10 m from the pin splits off a member 1e-10 of the beam;
    # with zero springs at mid-span the beam is the uniform one: omega_n = (n pi)^2 c
    beam, closed = _pinned_pinned()
    result = modal_analysis(beam, "exact", 3)
    assert result.omega == pytest.approx(closed, rel=1e-12)
    assert result.info.warnings == ()
    mirrored = modal_analysis(beam.reversed(), "exact", 3)
    assert mirrored.omega == pytest.approx(closed, rel=1e-12)


def test_a_wire_with_a_stub_1e29_times_stiffer_is_not_a_silent_wrong_answer():
    # the stub's flexibility is 1e-29 of the wire's: a rigid lever (to ~1e-29)
    closed = _lever_roots(3.16e-6, 3)
    result = modal_analysis(_wire_and_stub(3.16e-6), "exact", 3)
    assert result.omega == pytest.approx(closed, rel=1e-12)
    assert result.info.warnings == ()


def test_a_wire_with_a_short_stiff_stub_has_its_count_confirmed():
    # stub flexibility 1e-14 of the wire's, nu^4 of the stub ~1e-13 at mode 1: the rigid
    # lever is exact to ~1e-13 there
    closed = _lever_roots(0.01, 1)
    result = modal_analysis(_wire_and_stub(0.01), "exact", 3)
    assert result.omega[0] == pytest.approx(closed[0], rel=1e-11)
    assert result.info.warnings == ()
