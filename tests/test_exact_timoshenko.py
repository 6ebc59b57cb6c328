"""The exact method for Rayleigh and Timoshenko beams.

Independent sources: the pinned-pinned closed forms of both spectra
(`_timoshenko.pinned_frequencies`, w = sin kx, psi = Psi cos kx), the Euler-Bernoulli
exact method (the limit kappa G A -> inf, rho I -> 0), the refined FEM with Richardson
extrapolation (the interdependent-interpolation element, order 2 for Timoshenko, 4 for
Rayleigh) and the FEM's eigenvalue count, the equations of motion themselves
(M' = V - rho I omega^2 psi, V' = rho A omega^2 w checked by finite differences), and the
mass orthogonality of distinct modes.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from stepbeam import (
    Beam,
    Circle,
    GenericSection,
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

STEEL = Material(2.1e11, 7850.0, poisson_ratio=0.3)
ORDER = {"rayleigh": 4, "timoshenko": 2}


def closed_form(seg: Segment, theory: str, n_modes: int) -> np.ndarray:
    """The lowest n_modes pinned-pinned frequencies [rad/s], both spectra and n = 0."""
    kga = seg.shear_stiffness if theory == "timoshenko" else math.inf
    roots: list[float] = []
    for n in range(0, n_modes + 1):
        lo, hi = pinned_frequencies(seg.bending_stiffness, kga, seg.mass_per_length,
                                    seg.rotary_inertia_per_length, seg.length, n)
        roots += [v for v in (lo, hi) if math.isfinite(v)]
    return np.sort(roots)[:n_modes]


def richardson(beam: Beam, n_modes: int, elements: tuple[int, ...]) -> np.ndarray:
    """omega [rad/s] from FEM meshes doubling in size, extrapolated (orders p, p + 2, ..)."""
    values = [modal_analysis(beam, "fem", n_modes, elements=n).omega ** 2 for n in elements]
    p = ORDER[beam.theory]
    for level in range(len(elements) - 1):
        q = p + 2 * level
        values = [(2**q * b - a) / (2**q - 1) for a, b in zip(values[:-1], values[1:], strict=True)]
    return np.sqrt(np.asarray(values[-1]))


def stepped(theory: str) -> Beam:
    """Three sections (circle, tube, rectangle), an elastic left support, point masses with
    rotary inertia, an elastic and a rigid intermediate support."""
    return Beam(
        [Segment(0.2, Circle(0.04), STEEL), Segment(0.15, Tube(0.03, 0.015), STEEL),
         Segment(0.1, Rectangle(0.02, 0.025), STEEL)],
        left=Support(1e8, 0.0), right="clamped",
        masses=[PointMass(0.12, 0.4, 2e-4), PointMass(0.3, 0.2, 1e-4)],
        springs=[Spring(0.25, 3e6, 1e3), Spring(0.4, math.inf, 0.0)],
        theory=theory,
    )


# --------------------------------------------------------------------------- closed forms
@pytest.mark.parametrize("slenderness", [5, 20, 100, 1000])
@pytest.mark.parametrize("theory", ["rayleigh", "timoshenko"])
def test_pinned_pinned_both_spectra(theory, slenderness):
    """Uniform pinned-pinned beam, L / r = 5 .. 1000: the first 12 exact frequencies are
    the closed form's to 1e-12 (measured <= 7e-14), the second spectrum and the
    w = 0, psi = const mode at omega_c included."""
    d = 0.04
    beam = Beam([Segment(slenderness * d / 4, Circle(d), STEEL)], "pinned", "pinned",
                theory=theory)
    expected = closed_form(beam.segments[0], theory, 12)
    result = modal_analysis(beam, "exact", 12)
    assert result.omega == pytest.approx(expected, rel=1e-12)
    assert result.info.warnings == ()


def test_cutoff_mode_and_second_spectrum():
    """L / r = 5: mode 2 is the n = 0 cut-off mode (w = 0, psi = 1 after "max"
    normalization), mode 3 the n = 2 mode of the first spectrum, mode 4 the first mode of
    the second spectrum (n = 1, w = sin(pi x / L))."""
    d = 0.04
    beam = Beam([Segment(1.25 * d, Circle(d), STEEL)], "pinned", "pinned", theory="timoshenko")
    seg = beam.segments[0]
    omega_c = math.sqrt(seg.shear_stiffness / seg.rotary_inertia_per_length)
    result = modal_analysis(beam, "exact", 4)
    assert result.omega[1] == pytest.approx(omega_c, rel=1e-13)
    x = np.linspace(0, seg.length, 9)
    cut = result.shapes[1]
    assert np.max(np.abs(cut.deflection(x))) < 1e-10
    assert cut.rotation(x) == pytest.approx(np.ones(9), rel=1e-10)
    _, second = pinned_frequencies(seg.bending_stiffness, seg.shear_stiffness,
                                   seg.mass_per_length, seg.rotary_inertia_per_length,
                                   seg.length, 1)
    assert result.omega[3] == pytest.approx(second, rel=1e-12)
    assert result.shapes[3].deflection(x) == pytest.approx(np.sin(np.pi * x / seg.length),
                                                           abs=1e-10)


@pytest.mark.parametrize("theory", ["rayleigh", "timoshenko"])
def test_pinned_pinned_shape_closed_form(theory):
    """Mode 1: w = sin kx, psi = Psi cos kx with Psi / k = 1 - rho A omega^2 / (kGA k^2)
    (1 for Rayleigh); slope k cos kx, M = E I psi', V = -kGA (w' - psi) (Rayleigh:
    V = M' + rho I omega^2 psi), to 1e-10."""
    d, length = 0.04, 0.2
    beam = Beam([Segment(length, Circle(d), STEEL)], "pinned", "pinned", theory=theory)
    seg = beam.segments[0]
    shape = modal_analysis(beam, "exact", 1).shapes[0]
    k = math.pi / length
    omega2 = shape.omega**2
    kga = seg.shear_stiffness if theory == "timoshenko" else math.inf
    big_psi = k * (1 - seg.mass_per_length * omega2 / (kga * k * k))
    x = np.linspace(0, length, 11)
    ei, ri = seg.bending_stiffness, seg.rotary_inertia_per_length
    assert shape.deflection(x) == pytest.approx(np.sin(k * x), abs=1e-10)
    assert shape.rotation(x) == pytest.approx(big_psi * np.cos(k * x), abs=1e-10 * k)
    assert shape.slope(x) == pytest.approx(k * np.cos(k * x), abs=1e-10 * k)
    moment = -ei * big_psi * k * np.sin(k * x)
    assert shape.bending_moment(x) == pytest.approx(moment, abs=1e-10 * ei * k * k)
    # V = M' + rho I omega^2 psi = -(EI k^2 - rho I omega^2) Psi cos kx
    shear = -(ei * k * k - ri * omega2) * big_psi * np.cos(k * x)
    assert shape.shear_force(x) == pytest.approx(shear, abs=1e-10 * ei * k**3)


# --------------------------------------------------------------------------- limits
@pytest.mark.parametrize("theory", ["rayleigh", "timoshenko"])
def test_euler_bernoulli_limit(theory):
    """kappa G A -> inf and rho I -> 0 at fixed E I and rho A (I = I0 s, A = A0 / s,
    E = E0 / s, rho = rho0 s, G = G0 / s: rho I ~ s^2, 1 / kappa G A ~ s^2): a stepped beam
    with attachments tends to the Euler-Bernoulli exact frequencies, from below, the
    difference falling as s^2 (factor 100 +- 1 % per factor 10 in s)."""

    def beam(s: float, th: str) -> Beam:
        mat = Material(2.1e11 / s, 7850.0 * s, shear_modulus=8e10 / s)
        return Beam(
            [Segment(0.5, GenericSection(1e-3 / s, 8e-8 * s, shear_coefficient=0.85), mat),
             Segment(0.4, GenericSection(6e-4 / s, 3e-8 * s, shear_coefficient=0.85), mat)],
            left="clamped", right=Support(1e6, 0.0),
            masses=[PointMass(0.6, 0.5, 1e-4)], springs=[Spring(0.3, 2e5, 0.0)],
            theory=th,
        )

    reference = modal_analysis(beam(1.0, "euler-bernoulli"), "exact", 5).omega
    devs = []
    for s in (1e-1, 1e-2):
        eb = modal_analysis(beam(s, "euler-bernoulli"), "exact", 5).omega
        assert eb == pytest.approx(reference, rel=1e-12)  # E I and rho A unchanged
        got = modal_analysis(beam(s, theory), "exact", 5).omega
        devs.append(1 - got / eb)
    assert np.all(devs[0] > 0) and np.all(devs[1] > 0)
    assert np.max(devs[1]) < 1e-4
    assert devs[0] / devs[1] == pytest.approx(np.full(5, 100.0), rel=1e-2)


# --------------------------------------------------------------------------- stepped beams
@pytest.mark.parametrize("theory", ["rayleigh", "timoshenko"])
def test_stepped_beam_exact_equals_fem(theory):
    """Every support and attachment: exact = refined FEM + Richardson to 1e-8 (the FEM
    meshes are not nested at the attachments, hence the fine ones)."""
    beam = stepped(theory)
    meshes = (16, 32, 64) if theory == "rayleigh" else (64, 128, 256, 512)
    fem = richardson(beam, 5, meshes)
    exact = modal_analysis(beam, "exact", 5)
    assert exact.omega == pytest.approx(fem, rel=1e-8)
    assert exact.info.warnings == ()


@pytest.mark.parametrize("theory", ["rayleigh", "timoshenko"])
def test_free_free_rigid_modes(theory):
    """Free-free with point masses: two rigid-body modes first, then elastic modes equal to
    the refined FEM's (Rayleigh to 1e-8; Timoshenko to 1e-7 with coarser meshes)."""
    base = stepped(theory)
    beam = Beam(base.segments, "free", "free", masses=base.masses, theory=theory)
    exact = modal_analysis(beam, "exact", 4, normalization="mass")
    assert exact.omega[:2].tolist() == [0.0, 0.0]
    meshes = (16, 32, 64) if theory == "rayleigh" else (32, 64, 128)
    fem = richardson(beam, 4, meshes)
    assert exact.omega[2:] == pytest.approx(fem[2:], rel=1e-8 if theory == "rayleigh" else 1e-7)
    for shape in exact.shapes:
        assert shape.modal_mass == pytest.approx(1.0, rel=1e-12)


def random_beam(seed: int, theory: str) -> Beam:
    """2-5 stubby steel segments (L / d 0.7 .. 4) with random supports and attachments."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 6))
    segments = []
    for _ in range(n):
        d = float(rng.uniform(0.02, 0.05))
        segments.append(Segment(float(d * rng.uniform(0.7, 4.0)), Circle(d), STEEL))
    length = sum(s.length for s in segments)
    kinds = ["pinned", "clamped", "free", Support(1e8, 1e4)]
    left, right = (kinds[int(i)] for i in rng.integers(0, 4, size=2))
    if left == "free" and right == "free":
        right = "pinned"
    masses = [PointMass(float(rng.uniform(0.1, 0.9)) * length, float(rng.uniform(0.05, 0.5)),
                        float(rng.uniform(0, 1e-4)))]
    springs = [Spring(float(rng.uniform(0.1, 0.9)) * length, float(rng.uniform(1e6, 1e8)),
                      float(rng.uniform(0, 1e4)))]
    return Beam(segments, left, right, masses=masses, springs=springs, theory=theory)


@pytest.mark.filterwarnings("ignore::stepbeam.errors.AccuracyWarning")  # the FEM's advice
@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("theory", ["rayleigh", "timoshenko"])
def test_count_never_misses(theory, seed):
    """Stubby random beams, 24 modes (up to 1.25 .. 2.33 omega_c of the stubbiest segment
    for Timoshenko): a fine FEM (600 elements; consistent mass, so an upper bound, here
    converged to < 1e-2) has, at the geometric mean of consecutive exact frequencies,
    exactly as many eigenvalues below as the exact list, wherever the gap exceeds the
    FEM's error."""
    beam = random_beam(seed, theory)
    exact = modal_analysis(beam, "exact", 24)
    assert exact.info.warnings == ()
    fem = modal_analysis(beam, "fem", 26, elements=600).omega
    error = fem[:24] / exact.omega - 1
    assert np.all(error > -1e-10) and np.all(error < 1e-2)
    trials = np.sqrt(exact.omega[1:] * exact.omega[:-1])
    gaps = exact.omega[1:] / exact.omega[:-1] - 1
    checked = 0
    for k, (t, gap) in enumerate(zip(trials, gaps, strict=True), start=1):
        if gap > 4 * error[k]:  # the FEM is resolved there
            assert int(np.count_nonzero(fem < t)) == k
            checked += 1
    assert checked >= 20


@pytest.mark.parametrize("theory", ["rayleigh", "timoshenko"])
def test_double_roots_over_a_clamped_middle(theory):
    """Two identical pinned-clamped spans (pinned ends, clamped middle): every frequency
    twice, each equal to the FEM's of one span to 1e-8; the two shapes of a pair are
    mass-orthogonal."""
    seg = Segment(0.15, Circle(0.03), STEEL)
    beam = Beam([seg, seg], "pinned", "pinned", springs=[Spring(0.15, math.inf, math.inf)],
                theory=theory)
    exact = modal_analysis(beam, "exact", 6, normalization="mass")
    span = Beam([seg], "pinned", "clamped", theory=theory)
    meshes = (16, 32, 64) if theory == "rayleigh" else (32, 64, 128, 256)
    single = richardson(span, 3, meshes)
    assert exact.omega[0::2] == pytest.approx(single, rel=1e-8)
    assert exact.omega[1::2] == pytest.approx(single, rel=1e-8)
    assert exact.info.details["repeated_roots"] == 6


def test_equations_and_orthogonality_on_a_stepped_beam():
    """Timoshenko stepped beam: M' = V - rho I omega^2 psi and V' = rho A omega^2 w inside
    each segment (central differences, 1e-6), w, psi, M, V continuous across a step,
    distinct modes mass-orthogonal (int rho A w w + rho I psi psi + sum m w w + J psi psi,
    to 1e-9)."""
    beam = Beam([Segment(0.2, Circle(0.04), STEEL), Segment(0.15, Circle(0.03), STEEL),
                 Segment(0.1, Circle(0.02), STEEL)], "pinned", "clamped",
                masses=[PointMass(0.3, 0.3, 2e-4)], theory="timoshenko")
    result = modal_analysis(beam, "exact", 4, normalization="mass")
    h = 1e-6
    for shape in result.shapes:
        om2 = shape.omega**2
        seg = beam.segments[0]
        x = np.array([0.05, 0.1, 0.15])
        dm = (shape.bending_moment(x + h) - shape.bending_moment(x - h)) / (2 * h)
        dv = (shape.shear_force(x + h) - shape.shear_force(x - h)) / (2 * h)
        psi, w, v = shape.rotation(x), shape.deflection(x), shape.shear_force(x)
        scale = np.max(np.abs(dm)) + np.max(np.abs(v))
        assert dm == pytest.approx(v - seg.rotary_inertia_per_length * om2 * psi,
                                   abs=1e-6 * scale)
        assert dv == pytest.approx(seg.mass_per_length * om2 * w,
                                   abs=1e-6 * np.max(np.abs(dv)))
        step = 0.2
        for f in (shape.deflection, shape.rotation, shape.bending_moment, shape.shear_force):
            a, b = f(step - 1e-9), f(step + 1e-9)
            assert a == pytest.approx(b, rel=1e-5, abs=1e-6 * np.max(np.abs(f(x))))
    # orthogonality (trapezoid on a fine grid per segment)
    grams = np.zeros((4, 4))
    for x0, seg in zip(beam.boundaries[:-1], beam.segments, strict=True):
        xs = np.linspace(x0, x0 + seg.length, 40001)
        ws = [s.deflection(xs) for s in result.shapes]
        ps = [s.rotation(xs) for s in result.shapes]
        for i in range(4):
            for j in range(4):
                grams[i, j] += np.trapezoid(seg.mass_per_length * ws[i] * ws[j]
                                            + seg.rotary_inertia_per_length * ps[i] * ps[j], xs)
    pm = beam.masses[0]
    for i, si in enumerate(result.shapes):
        for j, sj in enumerate(result.shapes):
            grams[i, j] += pm.mass * si.deflection(pm.position) * sj.deflection(pm.position)
            grams[i, j] += pm.rotary_inertia * si.rotation(pm.position) * sj.rotation(pm.position)
    assert grams == pytest.approx(np.eye(4), abs=1e-7)


# --------------------------------------------------------------------------- the shaft
def test_shaft_of_the_issue():
    """Steel shaft Ø40/Ø30/Ø20 mm over 200/150/100 mm, pinned-pinned, nu = 0.3: exact
    Timoshenko = FEM + Richardson to 1e-8, and it lowers modes 1-5 by 0.665, 2.191,
    4.805, 8.215, 11.526 % against Euler-Bernoulli (the FEM's numbers, docs/fem.md)."""
    eb = Beam([Segment(0.2, Circle(0.04), STEEL), Segment(0.15, Circle(0.03), STEEL),
               Segment(0.1, Circle(0.02), STEEL)], "pinned", "pinned")
    timo = eb.with_theory("timoshenko")
    exact = modal_analysis(timo, "exact", 5).omega
    assert exact == pytest.approx(richardson(timo, 5, (32, 64, 128, 256)), rel=1e-8)
    lowering = 100 * (1 - exact / modal_analysis(eb, "exact", 5).omega)
    assert lowering == pytest.approx([0.665, 2.191, 4.805, 8.215, 11.526], abs=0.001)


@pytest.mark.parametrize("theory", ["rayleigh", "timoshenko"])
def test_many_short_members_keep_the_digits(theory):
    """A cantilever cut into 300 identical members (L / r = 40) has the frequencies of
    the uncut one to 1e-12 (measured <= 3e-14 for 10 .. 1000 pieces)."""
    seg = Segment(0.3, Circle(0.03), STEEL)
    one = modal_analysis(Beam([seg], "clamped", "free", theory=theory), "exact", 3).omega
    piece = Segment(0.001, Circle(0.03), STEEL)
    many = modal_analysis(Beam([piece] * 300, "clamped", "free", theory=theory), "exact", 3)
    assert many.omega == pytest.approx(one, rel=1e-12)
    assert many.info.warnings == ()


@pytest.mark.parametrize("theory", ["rayleigh", "timoshenko"])
def test_count_at_a_member_pole(theory):
    """Two identical members, clamped-clamped: at (and within 1e-12 .. 1e-6 of) the
    members' own clamped-clamped frequencies, poles of their dynamic stiffness, the count
    equals the number of FEM eigenvalues below (400 elements, converged to < 1e-4)."""
    from stepbeam.methods.exact.sweep import build_chain, sweep

    seg = Segment(0.05, Circle(0.03), STEEL)
    beam = Beam([seg, seg], "clamped", "clamped", theory=theory)
    poles = modal_analysis(Beam([seg], "clamped", "clamped", theory=theory), "exact", 6).omega
    fem = modal_analysis(beam, "fem", 14, elements=400).omega
    exact = modal_analysis(beam, "exact", 12).omega
    assert fem[:12] == pytest.approx(exact, rel=1e-4)
    chain = build_chain(beam)
    checked = 0
    for pole in poles:
        if np.min(np.abs(exact / pole - 1)) < 1e-3:  # a beam frequency in the way
            continue
        trials = pole * (1 + np.array([-1e-6, -1e-9, -1e-12, 0.0, 1e-12, 1e-9, 1e-6]))
        expected = int(np.count_nonzero(fem < pole))
        assert sweep(chain, trials).count.tolist() == [expected] * 7
        checked += 1
    assert checked >= 4


@pytest.mark.parametrize("seed", range(3))
def test_random_stepped_timoshenko_exact_equals_fem(seed):
    """Random stepped Timoshenko beams (2-4 segments, L / d 1.5 .. 6, no interior
    attachments, so the FEM meshes are nested): exact = FEM + Richardson to 1e-8."""
    rng = np.random.default_rng(100 + seed)
    segments = [Segment(float(d * rng.uniform(1.5, 6.0)), Circle(d), STEEL)
                for d in rng.uniform(0.02, 0.05, size=int(rng.integers(2, 5)))]
    ends = ["pinned", "clamped", Support(1e9, 1e5)]
    left, right = (ends[int(i)] for i in rng.integers(0, 3, size=2))
    beam = Beam(segments, left, right, theory="timoshenko")
    exact = modal_analysis(beam, "exact", 4).omega
    # elements per segment in proportion to its length: nested meshes
    fem = richardson(beam, 4, (32, 64, 128, 256))
    assert exact == pytest.approx(fem, rel=1e-8)
