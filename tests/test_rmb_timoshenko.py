"""The rigid multibody method for Rayleigh and Timoshenko beams (formulation "fast").

Independent sources: the pinned-pinned closed forms (`_timoshenko.pinned_frequencies`),
the exact method (dynamic stiffness + Wittrick-Williams, itself checked against the
closed forms and the FEM in tests/test_exact_timoshenko.py), the static deflection of a
Timoshenko cantilever under a tip load, F L^3 / (3 E I) + F L / (kappa G A), and the
shaft of the issue (0.6647, 2.1907, 4.8051 % lowering of modes 1-3).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from stepbeam import (
    Beam,
    BeamError,
    Circle,
    Material,
    PointMass,
    Rectangle,
    Segment,
    Spring,
    Support,
    Tube,
    modal_analysis,
)
from stepbeam.methods._timoshenko import pinned_frequencies
from stepbeam.methods.rmb.chain import build_chain

STEEL = Material(2.1e11, 7850.0, poisson_ratio=0.3)
#: L / r = 20: shear and rotary inertia lower mode 1 by about 2 %
STUBBY = Segment(0.5, Circle(0.1), STEEL)


def closed_form(seg: Segment, theory: str, n_modes: int) -> np.ndarray:
    """The lowest n_modes pinned-pinned frequencies [rad/s], both spectra."""
    kga = seg.shear_stiffness if theory == "timoshenko" else math.inf
    roots: list[float] = []
    for n in range(0, n_modes + 1):
        lo, hi = pinned_frequencies(seg.bending_stiffness, kga, seg.mass_per_length,
                                    seg.rotary_inertia_per_length, seg.length, n)
        roots += [v for v in (lo, hi) if math.isfinite(v)]
    return np.sort(roots)[:n_modes]


def stepped(theory: str) -> Beam:
    """Three sections, an elastic left support, point masses with rotary inertia, an
    elastic and a rigid intermediate support (the beam of tests/test_exact_timoshenko.py)."""
    return Beam(
        [Segment(0.2, Circle(0.04), STEEL), Segment(0.15, Tube(0.03, 0.015), STEEL),
         Segment(0.1, Rectangle(0.02, 0.025), STEEL)],
        left=Support(1e8, 0.0), right="clamped",
        masses=[PointMass(0.12, 0.4, 2e-4), PointMass(0.3, 0.2, 1e-4)],
        springs=[Spring(0.25, 3e6, 1e3), Spring(0.4, math.inf, 0.0)],
        theory=theory,
    )


# --------------------------------------------------------------------------- the model
@pytest.mark.parametrize("disposition", ["paper", "simpson"])
def test_chain_carries_the_rotary_inertia_and_the_shear_flexibility(disposition):
    """The particles' rotary inertia adds up to sum rho I L_i (plus the point masses'),
    and the clamped chain under a unit tip force deflects F L^3/(3 E I) + F L/(kappa G A)
    (each prismatic spring is exact for end loads), to 1e-12."""
    beam = Beam([STUBBY], "clamped", "free", masses=[PointMass(0.2, 1.0, 3e-3)],
                theory="timoshenko")
    chain = build_chain(beam, 7, disposition)
    seg = STUBBY
    assert chain.inertia.sum() == pytest.approx(seg.rotary_inertia_per_length * seg.length
                                                + 3e-3, rel=1e-13)
    force = np.zeros(len(chain.x))
    force[-1] = 1.0
    w, theta, _, _ = chain.cantilever(force, None)
    length, ei, kga = seg.length, seg.bending_stiffness, seg.shear_stiffness
    assert w[-1] == pytest.approx(length**3 / (3 * ei) + length / kga, rel=1e-12)
    assert theta[-1] == pytest.approx(length**2 / (2 * ei), rel=1e-12)
    rayleigh = build_chain(beam.with_theory("rayleigh"), 7, disposition)
    euler = build_chain(beam.with_theory("euler-bernoulli"), 7, disposition)
    assert np.array_equal(rayleigh.c_t, euler.c_t)  # Rayleigh: no shear
    assert np.array_equal(rayleigh.inertia, chain.inertia)
    assert euler.inertia.sum() == 3e-3  # Euler-Bernoulli: the point mass's only


# --------------------------------------------------------------------------- convergence
@pytest.mark.parametrize(
    ("theory", "divisions", "low", "high"),
    [
        ("timoshenko", (8, 16, 32, 64), 1.95, 2.1),  # measured 2.01, 2.01, 2.02
        # Rayleigh: the order-4 bending error leads at small p, the order-2 error of
        # the rotary inertia (constant rotation on each body) from p ~ 30 on
        ("rayleigh", (8, 16, 32, 64), 1.95, 2.6),  # measured 2.44, 2.10, 2.00
        ("rayleigh", (64, 128, 256, 512), 1.95, 2.05),  # measured 2.01, 2.00, 2.00
    ],
)
def test_pinned_pinned_order_of_convergence(theory, divisions, low, high):
    """Uniform pinned-pinned beam, L / r = 20: RMB converges from below to the closed
    form, at order 2 in p (slope of log error against log p, modes 1-3)."""
    beam = Beam([STUBBY], "pinned", "pinned", theory=theory)
    expected = closed_form(STUBBY, theory, 3)
    errors = np.array([
        modal_analysis(beam, "rmb", 3, divisions=p).omega / expected - 1 for p in divisions
    ])
    assert np.all(errors < 0)
    orders = [-np.polyfit(np.log(divisions), np.log(-errors[:, m]), 1)[0] for m in range(3)]
    assert all(low < q < high for q in orders), orders
    assert np.all(np.diff(-errors, axis=0) < 0)  # every refinement improves every mode


@pytest.mark.parametrize("theory", ["rayleigh", "timoshenko"])
def test_stepped_beam_with_attachments_richardson(theory):
    """The stepped beam with supports, springs and point masses: RMB at p = 32 .. 256
    extrapolated for an error c2 p^-2 + c3 p^-3 + c4 p^-4 (the paper's one-sided layout
    has an odd term) equals the exact method to 1e-10 (measured 3e-13 / 1.4e-13)."""
    beam = stepped(theory)
    exact = modal_analysis(beam, "exact", 5).omega
    values = [modal_analysis(beam, "rmb", 5, divisions=p).omega ** 2 for p in (32, 64, 128, 256)]
    for q in (2, 3, 4):
        values = [(2**q * b - a) / (2**q - 1) for a, b in zip(values[:-1], values[1:],
                                                                strict=True)]
    assert np.sqrt(values[0]) == pytest.approx(exact, rel=1e-10)
    raw = modal_analysis(beam, "rmb", 5, divisions=256).omega
    assert raw == pytest.approx(exact, rel=1e-6)  # measured <= 1.4e-7


def test_shaft_of_the_issue():
    """Steel shaft Ø40/Ø30/Ø20 mm over 200/150/100 mm, pinned-pinned, nu = 0.3: at
    p = 1000 RMB gives the Timoshenko frequencies to 1e-8 (measured <= 7.2e-9) and the
    lowering against Euler-Bernoulli of the issue, 0.6647, 2.1907, 4.8051 % (RMB:
    0.664733, 2.190744, 4.805131; exact 0.664733, 2.190744, 4.805130)."""
    eb = Beam([Segment(0.2, Circle(0.04), STEEL), Segment(0.15, Circle(0.03), STEEL),
               Segment(0.1, Circle(0.02), STEEL)], "pinned", "pinned")
    timo = eb.with_theory("timoshenko")
    exact = modal_analysis(timo, "exact", 3).omega
    rmb_t = modal_analysis(timo, "rmb", 3, divisions=1000)
    rmb_eb = modal_analysis(eb, "rmb", 3, divisions=1000).omega
    assert rmb_t.omega == pytest.approx(exact, rel=1e-8)
    assert rmb_t.info.warnings == ()
    lowering = 100 * (1 - rmb_t.omega / rmb_eb)
    assert lowering == pytest.approx([0.6647, 2.1907, 4.8051], abs=5e-5)
    exact_lowering = 100 * (1 - exact / modal_analysis(eb, "exact", 3).omega)
    assert lowering == pytest.approx(exact_lowering, abs=1e-5)


# --------------------------------------------------------------------------- formulations
@pytest.mark.parametrize("theory", ["rayleigh", "timoshenko"])
def test_paper_formulation_refuses_and_auto_is_fast(theory):
    beam = Beam([STUBBY], "clamped", "free", theory=theory)
    with pytest.raises(BeamError) as info:
        modal_analysis(beam, "rmb", 3, formulation="paper")
    assert str(info.value) == (
        "formulation 'paper' models Euler-Bernoulli beams only; use formulation='fast'"
    )
    auto = modal_analysis(beam, "rmb", 3)
    assert auto.info.options["formulation"] == "fast"
    fast = modal_analysis(beam, "rmb", 3, formulation="fast")
    assert np.array_equal(auto.omega, fast.omega)
