"""FEM for Rayleigh and Timoshenko beams against closed forms and the exact member stiffness.

Independent sources: the pinned-pinned closed form of both spectra
(`_timoshenko.pinned_frequencies`), the first-order shear and rotary-inertia corrections
of a slender beam, and the Wittrick-Williams count of the beam assembled from the exact
Timoshenko member dynamic stiffness (`_timoshenko.dynamic_stiffness`, `clamped_count`),
which brackets each natural frequency without any discretization.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from stepbeam import (
    Beam,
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
from stepbeam.methods._timoshenko import clamped_count, dynamic_stiffness, pinned_frequencies
from stepbeam.methods.fem.flex import flexibility
from stepbeam.methods.fem.mesh import assemble, build_mesh

STEEL = Material(2.1e11, 7850.0, poisson_ratio=0.3)
ORDER = {"euler-bernoulli": 4, "rayleigh": 4, "timoshenko": 2}


def richardson(beam: Beam, n_modes: int, elements: tuple[int, ...], **options) -> np.ndarray:
    """omega^2 extrapolated from meshes doubling in size (orders p, p + 2, ...)."""
    values = [modal_analysis(beam, "fem", n_modes, elements=n, **options).omega ** 2
              for n in elements]
    p = ORDER[beam.theory]
    for level in range(len(elements) - 1):
        q = p + 2 * level
        values = [(2**q * b - a) / (2**q - 1) for a, b in zip(values[:-1], values[1:], strict=True)]
    return np.asarray(values[-1])


def member_data(beam: Beam):
    """(EI, kGA, rho A, rho I, L) of every piece of the beam split at its attachments."""
    split = beam.split_at_attachments()
    out = []
    for s in split.segments:
        kga = s.shear_stiffness if beam.theory == "timoshenko" else math.inf
        ri = s.rotary_inertia_per_length if beam.theory != "euler-bernoulli" else 0.0
        out.append((s.bending_stiffness, kga, s.mass_per_length, ri, s.length))
    return split, np.array(out).T


def wittrick_williams(beam: Beam, omega: float) -> int:
    """Natural frequencies below omega: sum of the members' J0 plus s{K(omega)}, from the
    exact dynamic stiffness of the members (no discretization)."""
    split, (ei, kga, ra, ri, le) = member_data(beam)
    n = split.n_segments + 1
    k = np.zeros((2 * n, 2 * n))
    members = dynamic_stiffness(ei, kga, ra, ri, le, omega)
    for j, km in enumerate(members):
        k[2 * j:2 * j + 4, 2 * j:2 * j + 4] += km
    x = split.boundaries
    fixed = np.zeros(2 * n, dtype=bool)
    for pos, kt, kr in beam.ground_springs():
        i = int(np.argmin(np.abs(x - pos)))
        for dof, value in ((2 * i, kt), (2 * i + 1, kr)):
            if math.isinf(value):
                fixed[dof] = True
            else:
                k[dof, dof] += value
    for pm in beam.masses:
        i = int(np.argmin(np.abs(x - pm.position)))
        k[2 * i, 2 * i] -= pm.mass * omega**2
        k[2 * i + 1, 2 * i + 1] -= pm.rotary_inertia * omega**2
    free = ~fixed
    sign_count = int(np.sum(np.linalg.eigvalsh(k[np.ix_(free, free)]) < 0))
    return int(np.sum(clamped_count(ei, kga, ra, ri, le, omega))) + sign_count


def closed_form(segment: Segment, theory: str, n_modes: int) -> np.ndarray:
    """The lowest omega^2 of a uniform pinned-pinned beam, both spectra (and the n = 0
    mode at the cut-off)."""
    kga = segment.shear_stiffness if theory == "timoshenko" else math.inf
    ri = segment.rotary_inertia_per_length if theory != "euler-bernoulli" else 0.0
    roots = []
    for n in range(0, 40):
        lo, hi = pinned_frequencies(segment.bending_stiffness, kga, segment.mass_per_length,
                                    ri, segment.length, n)
        roots += [v for v in (lo, hi) if math.isfinite(v)]
    return np.sort(roots)[:n_modes] ** 2


@pytest.mark.parametrize("slenderness", [5, 20, 100, 1000])
@pytest.mark.parametrize("theory", ["rayleigh", "timoshenko"])
def test_pinned_pinned_closed_form_both_spectra(theory, slenderness):
    """Refined FEM + Richardson = the closed form to 1e-8 (measured: <= 3e-12 Timoshenko,
    <= 2e-10 Rayleigh), slenderness L / r = 5 .. 1000; at L / r = 5 modes 3 and 5 of the
    five are of the second spectrum and the n = 0 mode at the cut-off."""
    d = 0.04
    beam = Beam([Segment(slenderness * d / 4, Circle(d), STEEL)], "pinned", "pinned",
                theory=theory)
    meshes = (32, 64, 128) if theory == "rayleigh" else (32, 64, 128, 256)
    got = richardson(beam, 5, meshes)
    assert got == pytest.approx(closed_form(beam.segments[0], theory, 5), rel=1e-8)


@pytest.mark.parametrize("slenderness", [100, 300, 1000])
def test_euler_bernoulli_limit(slenderness):
    """omega_T / omega_EB - 1 tends to -(n pi r / L)^2 / 2 (1 + E / (kappa G)) and the
    Rayleigh shift to -(n pi r / L)^2 / 2 (the first-order corrections), the remainder
    O((r / L)^4): the FEM shifts match them to 3 (n pi r / L)^2 relative."""
    d = 0.04
    r = d / 4
    length = slenderness * r
    eb = Beam([Segment(length, Circle(d), STEEL)], "pinned", "pinned")
    exact_eb = np.array([(n * math.pi / length) ** 4 * eb.segments[0].bending_stiffness
                         / eb.segments[0].mass_per_length for n in (1, 2, 3)])
    kappa = eb.segments[0].shear_coefficient
    e_over_kg = 2.6 / kappa
    for theory, factor in (("rayleigh", 1.0), ("timoshenko", 1.0 + e_over_kg)):
        beam = eb.with_theory(theory)
        meshes = (16, 32, 64) if theory == "rayleigh" else (32, 64, 128, 256)
        shift = np.sqrt(richardson(beam, 3, meshes) / exact_eb) - 1
        for n, value in enumerate(shift, start=1):
            a = (n * math.pi * r / length) ** 2
            assert value == pytest.approx(-0.5 * a * factor, rel=3 * a * factor)


def _stepped(theory: str) -> Beam:
    return Beam(
        [Segment(0.2, Circle(0.04), STEEL), Segment(0.15, Tube(0.03, 0.015), STEEL),
         Segment(0.1, Rectangle(0.02, 0.025), STEEL)],
        left=Support(1e8, 0.0), right="clamped",
        masses=[PointMass(0.12, 0.4, 2e-4), PointMass(0.3, 0.2, 1e-4)],
        springs=[Spring(0.25, 3e6, 1e3), Spring(0.4, math.inf, 0.0)],
        theory=theory,
    )


@pytest.mark.parametrize("theory", ["rayleigh", "timoshenko"])
def test_static_sweep_is_k_inverse(theory):
    """G = K^-1 with shear flexibility: K G f = f to rounding (springs, masses, rigid
    support); the sweep is exact for the interdependent element."""
    beam = _stepped(theory)
    model = assemble(beam, build_mesh(beam, 6), "consistent")
    flex = flexibility(beam, model)
    f = np.random.default_rng(7).normal(size=(model.size, 4))
    residual = model.stiffness @ flex.apply(f) - f
    assert np.max(np.abs(residual)) < 1e-9 * np.max(np.abs(f))


@pytest.mark.parametrize("theory", ["rayleigh", "timoshenko"])
def test_stepped_beam_with_attachments_matches_the_exact_count(theory):
    """A stepped beam with every kind of attachment: each refined FEM frequency lies
    within 1e-8 of a root bracketed by the exact Wittrick-Williams count."""
    beam = _stepped(theory)
    # the attachments cut segments into pieces whose element counts are rounded, so the
    # meshes are not exactly nested: finer ones are needed for 1e-8
    meshes = (16, 32, 64) if theory == "rayleigh" else (64, 128, 256, 512)
    omega = np.sqrt(richardson(beam, 5, meshes))
    for i, w in enumerate(omega):
        assert wittrick_williams(beam, w * (1 - 1e-8)) == i
        assert wittrick_williams(beam, w * (1 + 1e-8)) == i + 1


@pytest.mark.parametrize("theory", ["rayleigh", "timoshenko"])
def test_free_free_rigid_body_modes(theory):
    """Free-free: two rigid-body modes (omega = 0), mass-normalized with the sections'
    rotary inertia; the elastic modes match the exact count to 1e-8."""
    stepped = _stepped(theory)
    beam = Beam(stepped.segments, "free", "free", masses=stepped.masses, theory=theory)
    result = modal_analysis(beam, "fem", 4, elements=40, normalization="mass")
    assert result.omega[:2].tolist() == [0.0, 0.0]
    for shape in result.shapes[:2]:
        assert shape.modal_mass == pytest.approx(1.0, rel=1e-12)
    meshes = (16, 32, 64) if theory == "rayleigh" else (32, 64, 128, 256)
    omega = np.sqrt(richardson(beam, 4, meshes)[2:])
    for i, w in enumerate(omega, start=2):  # the count includes the two rigid-body modes
        assert wittrick_williams(beam, w * (1 - 1e-8)) == i
        assert wittrick_williams(beam, w * (1 + 1e-8)) == i + 1


def test_timoshenko_mode_shape_rotation_and_slope():
    """Pinned-pinned: w = sin kx, psi = Psi cos kx with Psi / k = 1 - rho A omega^2 /
    (kGA k^2) (closed form); the FEM's rotation and slope at x = 0 reproduce both."""
    d, length = 0.04, 0.2
    beam = Beam([Segment(length, Circle(d), STEEL)], "pinned", "pinned", theory="timoshenko")
    seg = beam.segments[0]
    result = modal_analysis(beam, "fem", 1, elements=200)
    shape = result.shapes[0]
    k = math.pi / length
    omega2 = closed_form(seg, "timoshenko", 1)[0]
    ratio = 1 - seg.mass_per_length * omega2 / (seg.shear_stiffness * k * k)
    assert shape.deflection(length / 2) == pytest.approx(1.0, rel=1e-6)
    assert shape.slope(1e-9) == pytest.approx(k, rel=1e-4)
    assert shape.rotation(0.0) == pytest.approx(ratio * k, rel=1e-4)
    assert shape.rotation(0.0) < shape.slope(1e-9)  # the shear strain w' - psi > 0 there


@pytest.mark.parametrize("theory", ["euler-bernoulli", "rayleigh", "timoshenko"])
def test_measured_order_and_error_estimate(theory):
    """Measured order of omega^2 (pinned-pinned, L / r = 20, modes 1-3, 8..64 elements):
    4 for Rayleigh, 2 for the Timoshenko element; the error estimate is within a factor
    1.5 of the true error, and ``details["order"]`` is the measured one."""
    d = 0.04
    beam = Beam([Segment(5 * d, Circle(d), STEEL)], "pinned", "pinned", theory=theory)
    reference = closed_form(beam.segments[0], theory, 3)
    sizes = np.array([8, 16, 32, 64])
    errors = []
    for n in sizes:
        result = modal_analysis(beam, "fem", 3, elements=int(n))
        error = result.omega**2 / reference - 1
        estimate = np.asarray(result.info.details["discretization_error"])
        assert np.all(error > 0)
        assert np.all((estimate / error > 1 / 1.5) & (estimate / error < 1.5))
        assert result.info.details["order"] == ORDER[theory]
        errors.append(error)
    slopes = -np.polyfit(np.log(sizes), np.log(np.array(errors)), 1)[0]
    assert slopes == pytest.approx(ORDER[theory], abs=0.1)


def test_shaft_of_the_issue():
    """Steel shaft, diameters 40/30/20 mm over 200/150/100 mm, pinned-pinned, nu = 0.3:
    the Timoshenko frequencies by FEM are confirmed by the exact count to 1e-8, and
    Timoshenko lowers modes 1-5 by 0.66, 2.19, 4.81, 8.22, 11.53 % against the exact
    Euler-Bernoulli method (measured; the issue's "about 0.6, 2.3, 4.8, 9.4, 12 %" differ
    on modes 2, 4 and 5)."""
    eb = Beam([Segment(0.2, Circle(0.04), STEEL), Segment(0.15, Circle(0.03), STEEL),
               Segment(0.1, Circle(0.02), STEEL)], "pinned", "pinned")
    timo = eb.with_theory("timoshenko")
    omega = np.sqrt(richardson(timo, 5, (32, 64, 128, 256)))
    for i, w in enumerate(omega):
        assert wittrick_williams(timo, w * (1 - 1e-8)) == i
        assert wittrick_williams(timo, w * (1 + 1e-8)) == i + 1
    lowering = 100 * (1 - omega / modal_analysis(eb, "exact", 5).omega)
    assert lowering == pytest.approx([0.665, 2.191, 4.805, 8.215, 11.526], abs=0.001)


def test_lumped_mass_carries_the_rotary_inertia():
    """Lumped mass (rho A h / 2, rho I h / 2) converges to the closed form too (order 2)."""
    beam = Beam([Segment(0.2, Circle(0.04), STEEL)], "pinned", "pinned", theory="rayleigh")
    reference = closed_form(beam.segments[0], "rayleigh", 2)
    errors = [abs(modal_analysis(beam, "fem", 2, elements=n, mass="lumped").omega ** 2
                  / reference - 1) for n in (64, 128)]
    assert np.log2(errors[0] / errors[1]) == pytest.approx(2.0, abs=0.1)
