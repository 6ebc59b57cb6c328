"""Validation of ``method="exact"`` (dynamic stiffness + Wittrick-Williams).

Sources of the reference values:

- The paper's three-stepped cantilever: lambda = 2.51010, 4.44542, 5.81961, the exact
  row of Table 1 of Salinic & Nikolic (2013), quoted from Naguleswaran, Int. J. Mech.
  Sci. 44 (2002) 2541-2555 (5 decimals).
- Uniform beams: the classical frequency equations (Blevins, Formulas for Natural
  Frequency and Mode Shape, 1979, table 8-1), each derived in `reference.EQUATIONS`
  from w = A cos + B sin + C cosh + D sinh and solved with mpmath to 30 digits
  (tests/reference.py, pinned in tests/data/reference_lambdas.json);
  and Blevins's printed cantilever values 1.875104, 4.694091, 7.854757, 10.995541.
- Cantilever with a tip mass M and rotary inertia J: the 2 x 2 determinant of its tip
  conditions E I w'' = omega^2 J w', E I w''' = -omega^2 M w (derived below; for J = 0
  it is 1 + cos cosh + mu lambda (cos sinh - sin cosh) = 0 with mu = M / (rho A L),
  Laura, Pombo & Susemihl, J. Sound Vib. 37 (1974) 161-168), solved with mpmath (pinned).
- Stepped beams with springs and masses, and the high modes of a strongly stepped beam:
  an independent transfer-matrix determinant of (w, w', E I w'', E I w''') in mpmath at
  up to hundreds of digits (`reference.transfer_determinant`).
- Two spans on a middle support: each span is a pinned-pinned (sin = 0) or
  pinned-clamped (tan = tanh) beam of half the length (symmetry).
"""

from __future__ import annotations

import dataclasses
import math

import mpmath as mp
import numpy as np
import pytest

from stepbeam import (
    CLAMPED,
    FREE,
    PINNED,
    STEEL,
    AccuracyWarning,
    Beam,
    BeamError,
    Circle,
    GenericSection,
    Material,
    PointMass,
    Segment,
    Spring,
    Support,
    modal_analysis,
    paper_beam,
)

from conftest import uniform_beam
from reference import (
    assert_roots_of_transfer_determinant,
    mass_matrix,
    rigid_count,
    roots,
    tip_mass_roots,
)

SUPPORTS = ("clamped", "pinned", "free", "sliding")

# The frequency equations of the support pairs are `reference.EQUATIONS`: clamped
# w = w' = 0, pinned w = w'' = 0, free w'' = w''' = 0, sliding w' = w''' = 0; e.g.
# sliding-free: w = A cos + C cosh (w' = w''' = 0 at 0), then w''(L) = w'''(L) = 0 give
# cos sinh + sin cosh = 0. Their roots are pinned in tests/data/reference_lambdas.json.


# --------------------------------------------------------------------------- the paper
def test_paper_beam_table_1():
    result = modal_analysis(paper_beam(), "exact", 3)
    assert result.lam == pytest.approx([2.51010, 4.44542, 5.81961], abs=5e-6)
    assert result.info.method == "exact"
    assert result.info.degrees_of_freedom == 8  # 4 free nodes x (w, theta)


# --------------------------------------------------------------------------- uniform beams
@pytest.mark.parametrize("left", SUPPORTS)
@pytest.mark.parametrize("right", SUPPORTS)
def test_uniform_beam_every_support_pair(left, right):
    n_rigid = rigid_count(left, right)
    expected = roots(left, right, 5)
    result = modal_analysis(uniform_beam(left, right), "exact", n_rigid + 5)
    assert np.all(result.omega[:n_rigid] == 0.0) and result.rigid[:n_rigid].all()
    assert not result.rigid[n_rigid:].any()
    assert result.lam[n_rigid:] == pytest.approx(expected, rel=1e-9)


def test_uniform_cantilever_blevins():
    result = modal_analysis(uniform_beam("clamped", "free"), "exact", 4)
    assert result.lam == pytest.approx([1.875104, 4.694091, 7.854757, 10.995541], abs=5e-7)


def test_physical_units_of_a_steel_cantilever():
    # lambda^2 sqrt(E I / (rho A L^4)) for a 1 m steel rod of 20 mm
    beam = Beam([Segment(1.0, Circle(0.02), STEEL)])
    result = modal_analysis(beam, "exact", 2)
    section = Circle(0.02)
    scale = math.sqrt(STEEL.youngs_modulus * section.second_moment / (STEEL.density * section.area))
    assert result.omega == pytest.approx(np.array([1.8751040687119611, 4.6940911329741745]) ** 2 * scale,
                                         rel=1e-12)
    assert result.frequency == pytest.approx(result.omega / (2 * math.pi))


# --------------------------------------------------------------------------- attachments
@pytest.mark.parametrize("mu, inertia", [(0.7, 0.0), (0.7, 0.05), (3.0, 0.4)])
def test_cantilever_with_tip_mass_and_rotary_inertia(mu, inertia):
    # E I = rho A = L = 1: w = a (cosh - cos) + b (sinh - sin) is clamped at 0; at x = 1
    # E I w'' - omega^2 J w' = 0 and E I w''' + omega^2 M w = 0 with omega^2 = lambda^4
    # (reference.tip_mass_equation; its roots scanned by mpmath at 30 digits, pinned)
    expected = tip_mass_roots(mu, inertia)
    mp.mp.dps = 30
    if inertia == 0.0:  # the classical equation has the same roots
        g = lambda x: 1 + mp.cos(x) * mp.cosh(x) + mu * x * (  # noqa: E731
            mp.cos(x) * mp.sinh(x) - mp.sin(x) * mp.cosh(x))
        assert expected == pytest.approx([float(mp.findroot(g, r)) for r in expected], rel=1e-14)
    beam = uniform_beam().__class__(
        uniform_beam().segments, masses=[PointMass(1.0, mu, inertia)]
    )
    result = modal_analysis(beam, "exact", 5)
    assert result.lam == pytest.approx(expected, rel=1e-10)


def test_stepped_beam_on_elastic_supports_with_masses_and_springs():
    beam = Beam(
        [Segment(0.4, Circle(0.03), STEEL), Segment(0.5, Circle(0.02), STEEL),
         Segment(0.3, Circle(0.012), STEEL)],
        left=Support(2e6, 5e3),
        right=Support(3e4, 0.0),
        masses=[PointMass(0.55, 0.8, 1e-3), PointMass(1.2, 0.1)],
        springs=[Spring(0.7, 1e5, 20.0)],
    )
    result = modal_analysis(beam, "exact", 8)
    assert result.info.details["members"] == 5  # split at 0.55 and 0.7
    assert_roots_of_transfer_determinant(beam, result.lam, 1e-11)


def test_free_free_stepped_beam_with_masses_has_two_rigid_modes():
    beam = Beam([Segment(0.5, Circle(0.02), STEEL), Segment(0.5, Circle(0.01), STEEL)],
                left=FREE, right=FREE, masses=[PointMass(0.3, 0.2, 1e-4)])
    result = modal_analysis(beam, "exact", 6, normalization="mass")
    assert result.rigid.tolist() == [True, True, False, False, False, False]
    assert np.all(result.omega[:2] == 0)
    assert_roots_of_transfer_determinant(beam, result.lam[2:], 1e-11)


# --------------------------------------------------------------------------- repeated roots
def test_two_spans_on_a_middle_support_give_interlaced_pairs():
    one = Segment(1.0, GenericSection(1.0, 1.0), Material(1.0, 1.0))
    beam = Beam([one], left=PINNED, right=PINNED, springs=[Spring(0.5, math.inf, 0.0)])
    result = modal_analysis(beam, "exact", 6)
    antisymmetric = [math.pi * n for n in (1, 2, 3)]  # each span pinned-pinned
    symmetric = roots("clamped", "pinned", 3)
    expected = sorted(antisymmetric + symmetric)
    assert result.lam / 2 == pytest.approx(expected, rel=1e-10)
    assert result.info.degrees_of_freedom == 3  # theta at 0, 0.5, 1


def test_two_spans_with_a_clamped_middle_give_exact_doubles():
    one = Segment(1.0, GenericSection(1.0, 1.0), Material(1.0, 1.0))
    beam = Beam([one], left=PINNED, right=PINNED, springs=[Spring(0.5, math.inf, math.inf)])
    result = modal_analysis(beam, "exact", 6, normalization="mass")
    single = roots("clamped", "pinned", 3)
    assert result.lam / 2 == pytest.approx(np.repeat(single, 2), rel=1e-10)
    assert result.info.details["repeated_roots"] == 6
    # the shapes of each pair are mass-orthonormal
    gram = mass_matrix(result, range(6))
    assert gram == pytest.approx(np.eye(6), abs=1e-9)


def test_three_clamped_supports_have_no_unknowns():
    one = Segment(1.0, GenericSection(1.0, 1.0), Material(1.0, 1.0))
    beam = Beam([one], left=CLAMPED, right=CLAMPED, springs=[Spring(0.5, math.inf, math.inf)])
    result = modal_analysis(beam, "exact", 4, normalization="mass")
    assert result.info.degrees_of_freedom == 0
    single = roots("clamped", "clamped", 2)
    assert result.lam / 2 == pytest.approx(np.repeat(single, 2), rel=1e-10)
    assert mass_matrix(result, range(4)) == pytest.approx(np.eye(4), abs=1e-9)


# --------------------------------------------------------------------------- extremes
def test_mode_1000_of_ten_identical_segments():
    result = modal_analysis(uniform_beam("clamped", "free", pieces=10), "exact", 1000)
    mp.mp.dps = 30
    lam = float(mp.findroot(lambda x: mp.cos(x) + 1 / mp.cosh(x), mp.pi * 999.5))
    assert result.lam[-1] == pytest.approx(lam, rel=1e-11)
    assert result.lam[:5] == pytest.approx([1.8751040687119611, 4.6940911329741745,
                                            7.854757438237613, 10.995540734875467,
                                            14.13716839104647], rel=1e-11)
    assert not result.info.warnings
    shape = result.shapes[-1]
    x = np.linspace(0, 1, 20001)
    w = shape.deflection(x)
    assert np.all(np.isfinite(w)) and np.max(np.abs(w)) == pytest.approx(1.0, abs=1e-6)


def test_mode_100_of_a_strongly_stepped_beam():
    diameters = [0.03, 0.003, 0.0003, 0.01]  # d_min / d_max = 1e-2
    beam = Beam([Segment(0.5, Circle(d), STEEL) for d in diameters])
    result = modal_analysis(beam, "exact", 100)
    assert np.all(np.isfinite(result.omega)) and np.all(np.diff(result.omega) > 0)
    # the same beam cut at other places has the same frequencies, with the same numbers
    cut = modal_analysis(beam.split_at([0.21, 0.6, 1.13, 1.5, 1.93]), "exact", 100)
    assert cut.omega == pytest.approx(result.omega, rel=1e-10)
    # and the 100th is a root of the transfer-matrix determinant (hundreds of digits)
    nu = sum(s.length * (s.mass_per_length * result.omega[-1] ** 2 / s.bending_stiffness) ** 0.25
             for s in beam.segments)
    assert_roots_of_transfer_determinant(beam, result.lam[-1:], 1e-11, dps=40 + int(nu / 2))


def test_first_mode_of_100_short_segments_to_full_accuracy():
    result = modal_analysis(uniform_beam("clamped", "free", pieces=100), "exact", 2)
    assert result.lam == pytest.approx([1.8751040687119611, 4.6940911329741745], rel=1e-12)
    result = modal_analysis(uniform_beam("pinned", "sliding", pieces=100), "exact", 1)
    assert result.lam[0] == pytest.approx(math.pi / 2, rel=1e-12)


# --------------------------------------------------------------------------- mode shapes
def test_shapes_satisfy_the_supports_and_the_beam_equation():
    beam = paper_beam()
    result = modal_analysis(beam, "exact", 4)
    for shape in result.shapes:
        scale = float(np.max(np.abs(shape.bending_moment(np.linspace(0, 2, 401)))))
        assert abs(shape.deflection(0.0)) < 1e-12 and abs(shape.slope(0.0)) < 1e-12
        assert abs(shape.bending_moment(2.0)) < 1e-10 * scale
        assert abs(shape.shear_force(2.0)) < 1e-9 * scale
        # M = E I w'' and V = dM/dx by central differences inside each segment
        for seg, x0 in zip(beam.segments, beam.boundaries[:-1], strict=True):
            x = x0 + seg.length * np.array([0.3, 0.7])
            h = 1e-4
            curvature = (shape.slope(x + h) - shape.slope(x - h)) / (2 * h)
            assert shape.bending_moment(x) == pytest.approx(seg.bending_stiffness * curvature,
                                                            rel=1e-6, abs=1e-6 * scale)
            dm = (shape.bending_moment(x + h) - shape.bending_moment(x - h)) / (2 * h)
            assert shape.shear_force(x) == pytest.approx(dm, rel=1e-6, abs=1e-5 * scale)
        # w, w' and M are continuous across the steps; V too (no attachment there)
        for xb in beam.boundaries[1:-1]:
            for f in (shape.deflection, shape.slope, shape.bending_moment, shape.shear_force):
                assert f(xb - 1e-9) == pytest.approx(f(xb + 1e-9), rel=1e-6, abs=1e-6 * scale)


def _krylov_duncan_states(ei, mass, omega, start, xi):
    """(w, w', M, V) at ``xi`` from a member's left end of the exact solution of
    E I w'''' = omega^2 rho A w with state ``start`` there: the Krylov-Duncan functions
    (mpmath, 30 digits)."""
    with mp.workdps(30):
        ei, beta = mp.mpf(ei), (mp.mpf(omega) ** 2 * mass / ei) ** mp.mpf(0.25)
        w0, t0, m0, q0 = (mp.mpf(float(v)) for v in start)
        out = []
        for z in (beta * mp.mpf(float(v)) for v in xi):
            s_, t_ = (mp.cosh(z) + mp.cos(z)) / 2, (mp.sinh(z) + mp.sin(z)) / 2
            u_, v_ = (mp.cosh(z) - mp.cos(z)) / 2, (mp.sinh(z) - mp.sin(z)) / 2
            out.append([
                s_ * w0 + t_ * t0 / beta + u_ * m0 / (ei * beta**2) + v_ * q0 / (ei * beta**3),
                beta * v_ * w0 + s_ * t0 + t_ * m0 / (ei * beta) + u_ * q0 / (ei * beta**2),
                ei * beta**2 * (u_ * w0 + v_ * t0 / beta) + s_ * m0 + t_ * q0 / beta,
                ei * beta**3 * (t_ * w0 + u_ * t0 / beta) + beta * v_ * m0 + s_ * q0,
            ])
    return np.array(out, dtype=float).T


def test_shape_states_equal_the_krylov_duncan_solution():
    """In every segment w, w', M and V of a shape (members of both bases) are the exact
    solution from the shape's own state at the segment's left end, to 1e-12 of their
    largest values there."""
    beam = paper_beam()
    for shape in modal_analysis(beam, "exact", 6).shapes:
        for seg, a in zip(beam.segments, beam.boundaries[:-1], strict=True):
            x = a + seg.length * np.linspace(0.0, 1.0, 17)
            ours = np.array([f(x) for f in (shape.deflection, shape.slope,
                                            shape.bending_moment, shape.shear_force)])
            exact = _krylov_duncan_states(seg.bending_stiffness, seg.mass_per_length,
                                          shape.omega, ours[:, 0], x - a)
            for mine, theirs in zip(ours, exact, strict=True):
                np.testing.assert_allclose(mine, theirs, rtol=0,
                                           atol=1e-12 * np.abs(theirs).max())


def test_normalisations():
    beam = paper_beam().with_supports("free", "free")
    by_max = modal_analysis(beam, "exact", 6)
    by_mass = modal_analysis(beam, "exact", 6, normalization="mass")
    x = np.linspace(0, beam.length, 200001)
    for shape in by_max.shapes:
        w = shape.deflection(x)
        assert np.max(np.abs(w)) == pytest.approx(1.0, abs=1e-9)
        assert np.max(w) == pytest.approx(1.0, abs=1e-9)  # the largest excursion positive
    gram = mass_matrix(by_mass, range(6))
    assert gram == pytest.approx(np.eye(6), abs=1e-10)
    assert [s.modal_mass for s in by_mass.shapes] == pytest.approx([1.0] * 6, rel=1e-12)
    x_nodes, w_nodes = by_max.shapes[3].points
    assert x_nodes == pytest.approx(beam.boundaries)
    assert w_nodes == pytest.approx(by_max.shapes[3].deflection(beam.boundaries))


def test_jump_of_shear_at_a_point_mass():
    beam = Beam([Segment(1.0, Circle(0.02), STEEL)], masses=[PointMass(0.6, 0.5)])
    result = modal_analysis(beam, "exact", 2)
    for shape in result.shapes:
        jump = shape.shear_force(0.6 + 1e-10) - shape.shear_force(0.6 - 1e-10)
        # -V(left) + V(right) - omega^2 m w = 0 at the node
        assert jump == pytest.approx(shape.omega**2 * 0.5 * shape.deflection(0.6), rel=1e-6)


# --------------------------------------------------------------------------- options
def test_options_and_solver_facts():
    result = modal_analysis(paper_beam(), "exact", 5, tolerance=1e-8)
    assert result.lam == pytest.approx(modal_analysis(paper_beam(), "exact", 5).lam, rel=1e-8)
    assert dict(result.info.options) == {"normalization": "max", "tolerance": 1e-8}
    assert result.info.iterations > 0 and result.info.details["members"] == 4
    for bad in (0.0, 1e-17, 0.5, "1e-9", True):
        with pytest.raises(BeamError, match="tolerance"):
            modal_analysis(paper_beam(), "exact", 2, tolerance=bad)
    with pytest.raises(BeamError, match="normalization"):
        modal_analysis(paper_beam(), "exact", 2, normalization="unit")
    with pytest.raises(BeamError, match="unknown option"):
        modal_analysis(paper_beam(), "exact", 2, elements=3)


def test_only_rigid_modes_asked_for():
    result = modal_analysis(uniform_beam("free", "free"), "exact", 1)
    assert result.rigid.tolist() == [True] and result.omega.tolist() == [0.0]


def test_no_accuracy_warning_on_ordinary_beams(recwarn):
    modal_analysis(paper_beam().with_supports("pinned", "free"), "exact", 20)
    assert not [w for w in recwarn if issubclass(w.category, AccuracyWarning)]


def test_a_spring_too_soft_to_count_gives_a_near_rigid_mode():
    # free-free, E I = rho A = L = 1, a spring of 1e-20 N/m at the middle: rotation about
    # the middle stays rigid; translation becomes a mode with omega^2 = k / m = 1e-20
    one = Segment(1.0, GenericSection(1.0, 1.0), Material(1.0, 1.0))
    beam = Beam([one], left=FREE, right=FREE, springs=[Spring(0.5, 1e-20, 0.0)])
    result = modal_analysis(beam, "exact", 5, normalization="mass")
    assert result.rigid.tolist() == [True, False, False, False, False]
    assert result.omega[0] == 0.0 and result.omega[1] == pytest.approx(1e-10, rel=1e-9)
    free_free = roots("free", "free", 3)
    assert result.lam[2:] == pytest.approx(free_free, rel=1e-10)
    assert result.info.details["soft_restraint_modes"] == 1
    assert mass_matrix(result, range(5)) == pytest.approx(np.eye(5), abs=1e-9)


def test_member_stiffness_is_static_stiffness_minus_omega2_consistent_mass():
    # Przemieniecki, Theory of Matrix Structural Analysis (1968): K(omega) = K0 - omega^2 M
    # + O(omega^4), M the consistent mass matrix of the cubic Hermite element
    from stepbeam.methods.exact.member import stiffness_coefficients

    length, ei, mu = 0.7, 3.0, 2.0
    k0 = ei / length**3 * np.array([[12, 6 * length, -12, 6 * length],
                                    [6 * length, 4 * length**2, -6 * length, 2 * length**2],
                                    [-12, -6 * length, 12, -6 * length],
                                    [6 * length, 2 * length**2, -6 * length, 4 * length**2]])
    m = mu * length / 420 * np.array([[156, 22 * length, 54, -13 * length],
                                      [22 * length, 4 * length**2, 13 * length, -3 * length**2],
                                      [54, 13 * length, 156, -22 * length],
                                      [-13 * length, -3 * length**2, -22 * length, 4 * length**2]])
    remainders = []
    for omega in (0.1, 0.2, 0.4, 2.0):  # nu from 0.2 (series) to 1.6 (closed form)
        nu = length * (omega**2 * mu / ei) ** 0.25
        k1, k2, k3, k4, k5, k6, _ = (v[0] for v in stiffness_coefficients(np.array([nu])))
        ln = length
        k = ei / ln**3 * np.array([[k1, k2 * ln, -k4, k5 * ln], [k2 * ln, k3 * ln**2, -k5 * ln, k6 * ln**2],
                                   [-k4, -k5 * ln, k1, -k2 * ln], [k5 * ln, k6 * ln**2, -k2 * ln, k3 * ln**2]])
        remainders.append(np.abs(k - (k0 - omega**2 * m)).max() / omega**4)
    # the remainder is O(omega^4): its coefficient settles to a constant as omega -> 0
    # (a wrong K0 or M would leave O(1) or O(omega^2) and blow this ratio up)
    assert remainders[0] == pytest.approx(remainders[1], rel=1e-3)
    assert remainders[2] == pytest.approx(remainders[1], rel=1e-2)
    assert remainders[3] == pytest.approx(remainders[1], rel=0.3)


@pytest.mark.parametrize(
    "beam",
    [
        Beam([Segment(1.0, Circle(0.01), STEEL)], masses=[PointMass(0.5, 1e6, 0.0)]),
        Beam([Segment(1.0, Circle(0.02), STEEL)], left=FREE, right=FREE,
             springs=[Spring(0.5, 1e15, 0.0)]),
        Beam([Segment(1.0, Circle(0.01), STEEL)], left=PINNED, right=PINNED,
             masses=[PointMass(0.5, 0.0, 1e4)]),
        Beam([Segment(1.0, Circle(0.02), STEEL)], left=Support(1e-3, 0.0),
             right=Support(0.0, 1e-4)),
    ],
    ids=["mass 1e6 kg on 0.6 kg", "spring 1e12 EI/L^3", "rotary inertia 1e4", "near-free ends"],
)
def test_extreme_attachments(beam):
    result = modal_analysis(beam, "exact", 8)
    elastic = result.lam[~result.rigid]
    assert_roots_of_transfer_determinant(beam, elastic, 1e-12, dps=60)
    cut = modal_analysis(beam.split_at([0.137, 0.61]), "exact", 8)
    assert cut.lam[~cut.rigid] == pytest.approx(elastic, rel=1e-12)


@pytest.mark.parametrize("method", ["exact", "rmb", "fem"])
def test_max_normalization_finds_the_peak_next_to_a_step(method):
    """A peak just past a step (two-step cantilever with a tip mass, mode 2 peaks at
    x = 0.6437 m, 0.0437 m into the second segment) must be the unit maximum."""
    from stepbeam import STEEL, Beam, Circle, PointMass, Segment

    beam = Beam(
        [Segment(0.6, Circle(0.040), STEEL), Segment(0.4, Circle(0.025), STEEL)],
        masses=[PointMass(1.0, 2.0, 1e-3)],
    )
    result = modal_analysis(beam, method, 3)
    x = np.linspace(0.0, 1.0, 20001)
    if method == "rmb":  # piecewise linear with jumps at the joints: extremes at body ends
        joints = result.shapes[0].chain.joints
        x = np.sort(np.concatenate([x, joints - 1e-12, joints + 1e-12]))
    for shape in result.shapes:
        peak = np.abs(shape.deflection(x)).max()
        assert 1 - 1e-6 < peak < 1 + 1e-9


_PEAK_AT_A_NODE = {
    # stepped beams whose largest sample of a mode sits on a node, the peak just inside
    # the member on one side (found among random beams, the digits as drawn: the
    # rounding of the node's two samples decides which member the search looks into;
    # mode 1 of the first and mode 4 of the second were normalized to 0.989 and 0.984 of
    # their peak before the search started from both members next to a node)
    "pinned-clamped": Beam(
        [Segment(length, Circle(d), STEEL) for length, d in (
            (0.42956660275862013, 0.00687108534635002),
            (0.8088813474079842, 0.01607091383743352),
            (0.07787209169903632, 0.025991570878564244),
            (0.7319633902294483, 0.024621430554750145))],
        left="pinned", right="clamped"),
    "pinned-free, spring": Beam(
        [Segment(length, Circle(d), STEEL) for length, d in (
            (0.29359998233913776, 0.007131468764810045),
            (0.7554929577402996, 0.019427749288083346),
            (0.43723266799079624, 0.01998646628567366),
            (0.11252955023057758, 0.04301787155914529),
            (0.1777716345483094, 0.017848566846409526),
            (0.7347812049759238, 0.020676481495276545),
            (0.5314673413720411, 0.019858559988061852),
            (0.5821627151036034, 0.01927922987879042))],
        left="pinned", right="free", springs=[Spring(0.05510040159322456, 34234.7595127796)]),
}


@pytest.mark.parametrize("name", list(_PEAK_AT_A_NODE))
def test_max_normalization_finds_a_peak_next_to_a_sampled_node(name):
    """The unit maximum is the largest |w| of the shape: no grid value exceeds it (a grid
    only samples the shape, so its maximum is at most the peak)."""
    beam = _PEAK_AT_A_NODE[name]
    x = np.linspace(0.0, beam.length, 40001)
    for shape in modal_analysis(beam, "exact", 8).shapes:
        peak = np.abs(shape.deflection(x)).max()
        assert 1 - 1e-6 < peak <= 1 + 1e-12, (shape.number, peak)


@pytest.mark.parametrize("theory", ["euler-bernoulli", "timoshenko"])
def test_peaks_found_together_equal_one_by_one(theory):
    """The "max" normalization finds the peaks of all of a solve's shapes in one search
    (`find_peaks`); each shape's points and deflections equal its own search, bit for
    bit, so the scale of every shape is the one-shape scale."""
    from stepbeam import Circle, Material, Segment
    from stepbeam.methods.exact.shape import find_peaks

    steel = Material(2.1e11, 7850.0, poisson_ratio=0.3)
    beam = Beam([Segment(0.3, Circle(0.04), steel), Segment(0.2, Circle(0.025), steel)],
                theory=theory)
    shapes = list(modal_analysis(beam, "exact", 6).shapes)
    together = find_peaks(shapes)
    for shape, (x, w) in zip(shapes, together, strict=True):
        alone_x, alone_w = find_peaks([shape])[0]
        np.testing.assert_array_equal(x, alone_x)
        np.testing.assert_array_equal(w, alone_w)
        assert abs(shape.scale) * np.abs(w).max() == pytest.approx(1.0, abs=1e-12)
        fresh = dataclasses.replace(shape)  # nothing cached: its own search
        assert shape.scale == 1.0 / fresh._peak()


@pytest.mark.parametrize("pieces", [1, 2, 3, 4])
def test_max_normalization_makes_the_rightmost_of_tied_peaks_positive(pieces):
    """Pinned-pinned uniform beam (cut into equal segments): w_n = sin(n pi x / L), whose
    n peaks are equally large; "max" makes the one farthest right +1, so the normalized
    shape is (-1)^(n + 1) sin(n pi x / L) (closed form). Modes of up to 4 peaks: the
    search follows the 4 largest sampled ones."""
    beam = uniform_beam(left=PINNED, right=PINNED, pieces=pieces)
    x = np.linspace(0.0, beam.length, 201)
    for n, shape in enumerate(modal_analysis(beam, "exact", 4).shapes, start=1):
        expected = (-1) ** (n + 1) * np.sin(n * np.pi * x / beam.length)
        np.testing.assert_allclose(shape.deflection(x), expected, atol=1e-9)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [5, 6, 7])
def test_max_normalization_is_the_peak_of_random_stepped_beams(seed):
    """200 random stepped beams per seed (1 to 8 segments, every support pair, a spring
    or a point mass in three of ten, a third Timoshenko), 8 modes each: no value of a
    "max"-normalized shape on a 40001-point grid exceeds 1 (a grid only samples the
    shape), and the grid comes within 1e-6 of it."""
    steel = Material(2.1e11, 7850.0, poisson_ratio=0.3)
    rng = np.random.default_rng(seed)
    ends = ["clamped", "pinned", "free", "sliding"]
    for _ in range(200):
        segments = [Segment(rng.uniform(0.05, 1), Circle(rng.uniform(0.005, 0.05)), steel)
                    for _ in range(int(rng.integers(1, 9)))]
        length = sum(s.length for s in segments)
        masses = [PointMass(rng.uniform(0, length), rng.uniform(0, 5))] if rng.random() < 0.3 else []
        springs = ([Spring(rng.uniform(0, length), 10 ** rng.uniform(2, 7))]
                   if rng.random() < 0.3 else [])
        theory = rng.choice(["euler-bernoulli", "euler-bernoulli", "timoshenko"])
        beam = Beam(segments, left=rng.choice(ends), right=rng.choice(ends), masses=masses,
                    springs=springs, theory=theory)
        x = np.linspace(0.0, length, 40001)
        for shape in modal_analysis(beam, "exact", 8).shapes:
            if shape.rigid:
                continue
            peak = np.abs(shape.deflection(x)).max()
            assert 1 - 1e-6 < peak <= 1 + 1e-12, (beam, shape.number, peak)
