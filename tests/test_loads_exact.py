"""The exact method under axial force, on Winkler / Pasternak foundations, and buckling.

Independent sources: the pinned-pinned closed forms (w = sin(n pi x / L); Euler-Bernoulli
and Rayleigh ``omega^2 (rho A + rho I a^2) = EI a^4 + (N + k_G) a^2 + k``, Timoshenko's
2 x 2 determinant of the Engesser formulation), Euler's four columns (Timoshenko & Gere,
Theory of Elastic Stability, 1961, ch. 2; the clamped-pinned root of tan x = x), the
Engesser column ``P_E / (1 + P_E / kGA)``, Greenhill's standing column (Timoshenko &
Gere 1961, sec. 2.10: q L^3 / EI = 7.837; the Bessel root (9/4) j_{-1/3,1}^2), the
two-segment cantilever's characteristic equation ``tan(k1 l1) tan(k2 l2) = k2 / k1``
(derived in `stepped_cantilever`), the infinite beam on a Winkler foundation (Hetenyi
1946: point stiffness 8 EI beta^3), end-condition determinants coded here, and a
Hermite finite-element model with geometric and foundation matrices written here
(brute-force counts).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import replace

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg
import scipy.optimize
import scipy.special

from stepbeam import (
    Beam,
    GenericSection,
    Material,
    PointMass,
    Rectangle,
    Segment,
    Spring,
    Support,
    buckling_analysis,
    modal_analysis,
)
from stepbeam.errors import AccuracyWarning, BeamError, UnstableError
from stepbeam.methods import BUCKLING, exact
from stepbeam.methods.exact import loaded, loads
from stepbeam.methods.exact.buckling import buckle

STEEL = Material(2.1e11, 7850.0, poisson_ratio=0.3)
UNIT = Material(1.0, 1.0)
SECTION = GenericSection(area=1.0, second_moment=1.0)


def unit(length: float = 1.0, **loads_: float) -> Segment:
    """EI = rho A = 1 per unit length, with the given loads."""
    return Segment(length, SECTION, UNIT, **loads_)


# --------------------------------------------------------------------------- closed forms
def pinned_pinned(seg: Segment, theory: str, n_modes: int) -> np.ndarray:
    """Lowest omega [rad/s] of a uniform pinned-pinned member (LOADS.md closed forms)."""
    ei, ra, L = seg.bending_stiffness, seg.mass_per_length, seg.length
    ri = 0.0 if theory == "euler-bernoulli" else seg.rotary_inertia_per_length
    p, k = seg.axial_force + seg.foundation_shear, seg.foundation
    out = []
    if theory == "timoshenko":
        kga = seg.shear_stiffness
        out.append(kga / ri)  # n = 0: w = 0, psi = const at the cut-off
        for n in range(1, n_modes + 1):
            a = n * math.pi / L
            a11, a22 = (kga + p) * a * a + k, ei * a * a + kga
            qa, qb = ra * ri, -(ra * a22 + ri * a11)
            # a11 a22 - (kGA a)^2, expanded (no cancellation)
            qc = (kga + p) * ei * a**4 + p * kga * a * a + k * ei * a * a + k * kga
            hi = (-qb + math.sqrt(qb * qb - 4 * qa * qc)) / (2 * qa)
            out += [qc / (qa * hi), hi]
    else:
        for n in range(1, n_modes + 1):
            a = n * math.pi / L
            out.append((ei * a**4 + p * a * a + k) / (ra + ri * a * a))
    return np.sqrt(np.sort(out)[:n_modes])


def stepped_cantilever(l1: float, ei1: float, l2: float, ei2: float) -> float:
    """Critical top load P of a two-segment cantilever (base l1, EI1; top l2, EI2).

    M = P (delta - w) gives w'' + k_i^2 w = k_i^2 delta (k_i^2 = P / EI_i); with
    w = delta (1 - cos k1 x) on the base and the tip at w = delta, continuity of w and w'
    at the step gives ``tan(k1 l1) tan(k2 l2) = k2 / k1``; the lowest root.
    """

    def f(p: float) -> float:
        k1, k2 = math.sqrt(p / ei1), math.sqrt(p / ei2)
        return math.cos(k1 * l1) * math.cos(k2 * l2) - k1 / k2 * math.sin(k1 * l1) * math.sin(
            k2 * l2
        )

    top = (math.pi / 2) ** 2 * min(ei1, ei2) / (l1 + l2) ** 2  # below the weakest column's
    grid = np.linspace(1e-9, 200 * top, 20001)
    values = [f(p) for p in grid]
    first = next(i for i in range(len(grid) - 1) if values[i] * values[i + 1] < 0)
    return float(scipy.optimize.brentq(f, grid[first], grid[first + 1], xtol=1e-15, rtol=1e-15))


# --------------------------------------------------------------------------- pinned-pinned
THEORIES = ("euler-bernoulli", "rayleigh", "timoshenko")


@pytest.mark.parametrize("theory", THEORIES)
@pytest.mark.parametrize("slenderness", [5.0, 20.0, 100.0, 1000.0])
@pytest.mark.parametrize(
    "load", ["tension", "compression", "winkler", "pasternak"]
)
def test_pinned_pinned_closed_form(theory: str, slenderness: float, load: str) -> None:
    h = 0.1
    length = slenderness * h / math.sqrt(12.0)  # L / r
    base = Segment(length, Rectangle(0.05, h), STEEL)
    ei = base.bending_stiffness
    p_e = math.pi**2 * ei / length**2
    changes = {
        "tension": {"axial_force": 0.5 * p_e},
        "compression": {"axial_force": -0.3 * p_e},
        "winkler": {"foundation": 20.0 * math.pi**4 * ei / length**4},
        "pasternak": {"axial_force": 0.1 * p_e, "foundation": 5.0 * ei / length**4,
                      "foundation_shear": 0.2 * p_e},
    }[load]
    seg = replace(base, **changes)
    beam = Beam([seg], theory=theory).with_supports("pinned", "pinned")
    n = 10
    result = exact.solve(beam, n)
    expected = pinned_pinned(seg, theory, n)
    np.testing.assert_allclose(result.omega, expected, rtol=1e-12, atol=0)
    if theory == "timoshenko" and slenderness == 5.0:  # the second spectrum is reached
        cutoff = math.sqrt(seg.shear_stiffness / seg.rotary_inertia_per_length)
        assert np.count_nonzero(result.omega > cutoff) >= 2


def test_load_frequency_relation_pinned() -> None:
    """omega_1^2 / omega_1^2(0) = 1 - lambda / lambda_cr (pinned-pinned, EB)."""
    beam = Beam([unit(axial_force=-1.0)]).with_supports("pinned", "pinned")
    free = exact.solve(beam.with_load_factor(0.0), 1).omega[0] ** 2
    lam_cr = buckle(beam, 1).load_factors[0]
    np.testing.assert_allclose(lam_cr, math.pi**2, rtol=1e-12)
    for factor in (0.1, 0.5, 0.9, 0.99, 0.999):
        w2 = exact.solve(beam.with_load_factor(factor * lam_cr), 1).omega[0] ** 2
        assert w2 / free == pytest.approx(1.0 - factor, rel=1e-10, abs=1e-12)


# --------------------------------------------------------------------------- buckling
def test_euler_columns() -> None:
    """Euler's four columns (Timoshenko & Gere 1961, secs. 2.1-2.3)."""
    x = scipy.optimize.brentq(lambda v: math.tan(v) - v, 4.4, 4.6, xtol=1e-15, rtol=1e-15)
    cases = {
        ("pinned", "pinned"): math.pi**2,
        ("clamped", "free"): math.pi**2 / 4,
        ("clamped", "clamped"): 4 * math.pi**2,
        ("clamped", "pinned"): x * x,  # printed 20.1907286 (tan x = x, x = 4.4934)
    }
    for (left, right), expected in cases.items():
        beam = Beam([unit(0.5, axial_force=-1.0)] * 2).with_supports(left, right)
        result = buckle(beam, 2)
        assert result.load_factors[0] == pytest.approx(expected, rel=1e-12)
        shape = result.shapes[0]
        xs = np.linspace(0.0, 1.0, 201)
        assert 1.0 - 1e-4 < np.max(np.abs(shape.deflection(xs))) <= 1.0 + 1e-12
    assert round(x * x, 7) == 20.1907286


def test_engesser_column() -> None:
    """Timoshenko (Engesser) pinned column: P_cr = P_E / (1 + P_E / kGA); Rayleigh: P_E."""
    seg = Segment(0.5, Rectangle(0.05, 0.1), STEEL, axial_force=-1.0)
    p_e = math.pi**2 * seg.bending_stiffness / seg.length**2
    for theory, expected in (("timoshenko", p_e / (1 + p_e / seg.shear_stiffness)),
                             ("rayleigh", p_e), ("euler-bernoulli", p_e)):
        beam = Beam([seg], theory=theory).with_supports("pinned", "pinned")
        assert buckle(beam, 1).load_factors[0] == pytest.approx(expected, rel=1e-12)


def test_greenhill() -> None:
    """The standing cantilever under its own weight: (q L^3 / EI)_cr = 7.837 (printed,
    Timoshenko & Gere 1961 sec. 2.10), = (9/4) j^2 with j the first zero of J_{-1/3}."""
    beam = replace(Beam([unit()]).with_supports("clamped", "free"), gravity=1.0)
    result = buckle(beam, 1)  # q = rho A g = 1 per unit load factor
    value = float(result.load_factors[0])
    assert round(value, 3) == 7.837
    j = scipy.optimize.brentq(lambda v: scipy.special.jv(-1.0 / 3.0, v), 1.0, 2.5,
                              xtol=1e-15, rtol=1e-15)
    assert value == pytest.approx(2.25 * j * j, rel=1e-11)
    details = result.info.details["gravity_refinement"]
    assert details["last_change"] <= 1e-12
    assert details["observed_order"] == pytest.approx(2.0, abs=0.01)  # h^2, as expected


@pytest.mark.parametrize("fraction", [0.8, 0.99])
def test_gravity_below_the_critical_load_where_coarse_levels_buckle(fraction: float) -> None:
    """Greenhill's column at 0.8 and 0.99 of its critical weight. One member at its
    midpoint force (half the weight) buckles at 0.63 of it (2.467 / 3.919, Euler's
    clamped-free load over half of Greenhill's), and finer levels up to 0.99: such levels
    are passed over, not taken for the beam's instability. The frequencies are those of
    cubic finite elements with the exact geometric stiffness of a linear N (another
    method, converged to ~1e-8 at 100 elements)."""
    column = replace(Beam([unit()]).with_supports("clamped", "free"),
                     gravity=fraction * 7.8373474389)
    exact_result = modal_analysis(column, "exact", 2)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # (its rounding note on mode 2 at 100 elements)
        fem = modal_analysis(column, "fem", 2, elements=100)
    np.testing.assert_allclose(exact_result.omega, fem.omega, rtol=1e-7)
    refinement = exact_result.info.details["gravity_refinement"]
    assert refinement["last_change"] <= 1e-12
    assert refinement["observed_order"] == pytest.approx(2.0, abs=0.01)


def test_gravity_beyond_the_critical_load_is_refused() -> None:
    column = replace(Beam([unit()]).with_supports("clamped", "free"),
                     gravity=1.01 * 7.8373474389)
    with pytest.raises(BeamError, match=r"lambda_cr = 0\.990099"):
        modal_analysis(column, "exact", 2)


def test_gravity_cap_warns(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(loads, "MAX_LEVEL", 2)
    beam = replace(Beam([unit()]).with_supports("clamped", "free"), gravity=1.0)
    with pytest.warns(AccuracyWarning, match="refinement of the varying axial force"):
        buckling_analysis(beam, "exact", 1)


def test_stepped_cantilever_columns() -> None:
    """Two-segment cantilevers with a top load against their characteristic equation."""
    for ratio in (0.01, 0.1, 0.4, 0.8):
        for top in (0.2, 0.5, 0.8):
            l1, l2 = 1.0 - top, top
            beam = Beam([unit(l1, axial_force=-1.0),
                         Segment(l2, GenericSection(area=1.0, second_moment=ratio), UNIT,
                                 axial_force=-1.0)]).with_supports("clamped", "free")
            got = buckle(beam, 1).load_factors[0]
            assert got == pytest.approx(stepped_cantilever(l1, 1.0, l2, ratio), rel=1e-11)


def test_clamped_free_with_tip_spring() -> None:
    """Cantilever with a translational tip spring k_s: the 4 x 4 end-condition determinant
    of w = A + B x + C cos kx + D sin kx (natural condition EI w''' + P w' = k_s w)."""

    def det(p: float, ks: float) -> float:
        k = math.sqrt(p)
        c, s = math.cos(k), math.sin(k)
        m = np.array([
            [1.0, 0.0, 1.0, 0.0],  # w(0)
            [0.0, 1.0, 0.0, k],  # w'(0)
            [0.0, 0.0, -k * k * c, -k * k * s],  # w''(1)
            # EI w''' + P w' - k_s w at x = 1 (EI = 1, P = k^2)
            [-ks, p - ks, k**3 * s - p * k * s - ks * c, -(k**3) * c + p * k * c - ks * s],
        ])
        return float(np.linalg.det(m))

    for ks in (0.5, 3.0, 30.0):
        beam = Beam([unit(axial_force=-1.0)]).with_supports("clamped", Support(ks, 0.0))
        got = buckle(beam, 1).load_factors[0]
        expected = scipy.optimize.brentq(det, math.pi**2 / 4 * 0.999, 20.19072856,
                                         args=(ks,), xtol=1e-14, rtol=1e-15)
        assert got == pytest.approx(expected, rel=1e-11)


def test_buckling_refusals() -> None:
    beam = Beam([unit(axial_force=-1.0)]).with_supports("pinned", "pinned")
    with pytest.raises(BeamError, match="normalization must be 'max'"):
        buckle(beam, 1, normalization="mass")
    with pytest.raises(BeamError, match="mechanism"):
        buckle(beam.with_supports("pinned", "free"), 1)
    assert BUCKLING["exact"] is buckle


# --------------------------------------------------------------------------- instability
def test_unstable_above_critical_load() -> None:
    beam = Beam([unit(axial_force=-1.01 * math.pi**2)]).with_supports("pinned", "pinned")
    with pytest.raises(UnstableError, match="count at omega = 0 is 1"):
        exact.solve(beam, 2)
    with pytest.raises(BeamError, match=r"lambda_cr = 0\.990099"):
        modal_analysis(beam, "exact", 2)
    free = Beam([unit(axial_force=-1.0)]).with_supports("free", "free")
    with pytest.raises(UnstableError):  # the rigid rotation is driven by any compression
        exact.solve(free, 3)


def test_free_free_tension_rigid_rotation_held() -> None:
    """Tension holds the rotation of a free-free beam (one rigid mode: translation)."""
    result = exact.solve(Beam([unit(axial_force=1.0)]).with_supports("free", "free"), 3)
    assert result.omega[0] == 0.0 and result.omega[1] > 0.0
    assert result.info.details["rigid_body_modes"] == 1


# --------------------------------------------------------------------------- foundations
def test_free_free_winkler_double_root() -> None:
    """No rigid-body mode on a Winkler foundation; the lowest omega^2 = k / rho A, twice
    (the rigid translation and rotation on the springs)."""
    beam = Beam([unit(foundation=50.0)] * 3).with_supports("free", "free")
    result = exact.solve(beam, 4, normalization="mass")
    assert result.info.details["rigid_body_modes"] == 0
    np.testing.assert_allclose(result.omega[:2], math.sqrt(50.0), rtol=1e-12)
    assert result.omega[2] > result.omega[1] * 1.01
    # the two shapes are mass-orthonormal rigid motions
    xs = np.linspace(0.0, 3.0, 3001)
    w = np.array([s.deflection(xs) for s in result.shapes[:2]])
    gram = scipy.integrate.simpson(w[:, None, :] * w[None, :, :], x=xs)
    np.testing.assert_allclose(gram, np.eye(2), atol=1e-9)


def test_complex_roots_mass_on_winkler() -> None:
    """A point mass on a long beam on a Winkler foundation vibrates below k / rho A,
    where every member's roots S are a complex pair; the infinite beam (Hetenyi) gives
    m omega^2 = 8 EI beta^3, beta^4 = (k - rho A omega^2) / (4 EI)."""
    k, m = 100.0, 2.0
    beam = replace(Beam([unit(40.0, foundation=k)]).with_supports("free", "free"),
                   masses=(PointMass(20.0, m),))
    omega = exact.solve(beam, 1).omega[0]
    assert omega**2 < k
    par = loaded.parameters(*(np.array([v]) for v in (1.0, np.inf, 1.0, 0.0, 20.0, 0.0, k,
                                                      omega)))
    *_, b, c = loaded._coefficients(par)
    assert b[0] ** 2 < 4 * c[0]  # complex roots
    beta = ((k - omega**2) / 4.0) ** 0.25
    assert m * omega**2 == pytest.approx(8.0 * beta**3, rel=1e-12)


# --------------------------------------------------------------------------- counts
def hermite_fe(beam: Beam, per_segment: int) -> tuple[np.ndarray, np.ndarray]:
    """K (elastic + geometric + Winkler + Pasternak) and M of cubic Hermite elements of an
    Euler-Bernoulli beam with constant forces, supports applied (dofs w, w')."""
    elements = []
    for seg in beam.segments:
        for _ in range(per_segment):
            elements.append((seg.length / per_segment, seg))
    n = 2 * (len(elements) + 1)
    kk, mm = np.zeros((n, n)), np.zeros((n, n))
    for e, (le, seg) in enumerate(elements):
        L = le
        ke = np.array([[12, 6 * L, -12, 6 * L], [6 * L, 4 * L * L, -6 * L, 2 * L * L],
                       [-12, -6 * L, 12, -6 * L], [6 * L, 2 * L * L, -6 * L, 4 * L * L]]) / L**3
        kg = np.array([[36, 3 * L, -36, 3 * L], [3 * L, 4 * L * L, -3 * L, -L * L],
                       [-36, -3 * L, 36, -3 * L], [3 * L, -L * L, -3 * L, 4 * L * L]]) / (30 * L)
        me = np.array([[156, 22 * L, 54, -13 * L], [22 * L, 4 * L * L, 13 * L, -3 * L * L],
                       [54, 13 * L, 156, -22 * L], [-13 * L, -3 * L * L, -22 * L, 4 * L * L]])
        me = me * L / 420
        i = slice(2 * e, 2 * e + 4)
        kk[i, i] += (seg.bending_stiffness * ke + (seg.axial_force + seg.foundation_shear) * kg
                     + seg.foundation * me)
        mm[i, i] += seg.mass_per_length * me
    keep = np.ones(n, dtype=bool)
    for node, sup in ((0, beam.left), (n // 2 - 1, beam.right)):
        for dof, value in ((0, sup.translational), (1, sup.rotational)):
            if math.isinf(value):
                keep[2 * node + dof] = False
            else:
                kk[2 * node + dof, 2 * node + dof] += value
    return kk[np.ix_(keep, keep)], mm[np.ix_(keep, keep)]


@pytest.mark.parametrize("seed", [12, pytest.param(13, marks=pytest.mark.slow),
                                  pytest.param(14, marks=pytest.mark.slow)])
def test_count_against_finite_elements(seed: int) -> None:
    """Random stepped beams under axial force and foundations: the Wittrick-Williams
    count between consecutive exact roots equals a fine FE model's eigenvalue count
    there, and the roots agree with the FE's (no mode missed or repeated)."""
    rng = np.random.default_rng(seed)
    supports = ["clamped", "pinned", "free", "sliding"]
    for _ in range(3):
        segs = []
        for _ in range(3):
            segs.append(Segment(rng.uniform(0.3, 1.0),
                                GenericSection(area=rng.uniform(0.5, 2.0),
                                               second_moment=rng.uniform(0.3, 3.0)),
                                UNIT, axial_force=rng.uniform(-3.0, 20.0),
                                foundation=rng.choice([0.0, rng.uniform(0.0, 300.0)]),
                                foundation_shear=rng.choice([0.0, rng.uniform(0.0, 5.0)])))
        left, right = rng.choice(supports, 2)
        if left == "free" and right in ("free", "sliding") or left == "sliding" == right:
            right = "pinned"
        beam = Beam(segs).with_supports(str(left), str(right))
        kk, mm = hermite_fe(beam, 20)
        values = scipy.linalg.eigh(kk, mm, eigvals_only=True)
        fe = np.sign(values) * np.sqrt(np.abs(values))
        try:
            result = exact.solve(beam, 8)
        except UnstableError:
            assert fe[0] < 0  # the FE model buckles too
            continue
        omega = result.omega
        np.testing.assert_allclose(omega, fe[:8], rtol=1e-4)
        from stepbeam.methods.exact.sweep import build_chain, sweep

        chain = build_chain(beam)
        mids = np.concatenate([[0.5 * omega[0]], 0.5 * (omega[:-1] + omega[1:])])
        mids = mids[mids > 0]
        counts = sweep(chain, mids).count
        fe_counts = np.searchsorted(fe, mids)
        assert np.array_equal(counts, fe_counts)


def test_clamped_count_against_finite_elements() -> None:
    """J0 of single loaded members, every regime (tension, compression, foundation
    below and above omega^2 = k / rho A), against the FE count of the clamped member."""
    for n_force, k, kg in [(0.0, 0.0, 0.0), (30.0, 0.0, 0.0), (-25.0, 0.0, 0.0),
                           (0.0, 400.0, 0.0), (-30.0, 900.0, 2.0), (100.0, 5000.0, 10.0)]:
        seg = unit(axial_force=n_force, foundation=k, foundation_shear=kg)
        kk, mm = hermite_fe(Beam([seg]).with_supports("clamped", "clamped"), 60)
        fe = np.sort(scipy.linalg.eigh(kk, mm, eigvals_only=True))
        trials = np.concatenate([np.linspace(0.0, 1500.0, 301)])
        par = loaded.parameters(*(np.full(trials.shape, v) for v in (
            1.0, np.inf, 1.0, 0.0, 1.0, n_force + kg, k)), trials)
        _, j0, _ = loaded.member_grid(par)
        near = np.min(np.abs(trials[:, None] ** 2 - fe[None, :]), axis=1) < 1e-3 * trials**2
        expected = np.searchsorted(fe, trials**2)
        assert np.array_equal(j0[~near], expected[~near])


def test_unloaded_member_matches_timoshenko_module() -> None:
    """With N = k = k_G = 0 the loaded member is the Rayleigh / Timoshenko member of
    `_timoshenko` (whose closed forms and counts are tested there)."""
    from stepbeam.methods import _timoshenko as tm

    ei, kga, ra, ri, le = 2.0, 3e3, 1.5, 0.01, 1.3
    for om in (0.0, 5.0, 50.0, 300.0, 2000.0):
        ref = tm.dynamic_stiffness(ei, kga, ra, ri, le, om)[0]
        par = loaded.parameters(*(np.array([v]) for v in (ei, kga, ra, ri, le, 0.0, 0.0, om)))
        k = loaded.stiffness(par)[0] * ei / le**3 * np.outer([1, le, 1, le], [1, le, 1, le])
        np.testing.assert_allclose(k, ref, rtol=0, atol=1e-13 * np.abs(ref).max())
        assert loaded.member_grid(par)[1][0] == tm.clamped_count(ei, kga, ra, ri, le, om)[0]


# --------------------------------------------------------------------------- shapes
def test_loaded_mode_shape_quantities() -> None:
    """Pinned-pinned EB mode under tension on a foundation: w = sin(a x), M = EI w'',
    V = dM/dx (section shear), exact at any x."""
    beam = Beam([unit(3.0, axial_force=4.0, foundation=30.0, foundation_shear=1.0)]
                ).with_supports("pinned", "pinned")
    shape = exact.solve(beam, 2).shapes[1]
    a = 2 * math.pi / 3.0
    xs = np.linspace(0.0, 3.0, 37)
    amp = shape.deflection(np.array([0.75]))[0]
    np.testing.assert_allclose(shape.deflection(xs), amp * np.sin(a * xs), atol=1e-12)
    np.testing.assert_allclose(shape.slope(xs), amp * a * np.cos(a * xs), atol=1e-11)
    np.testing.assert_allclose(shape.bending_moment(xs), -amp * a * a * np.sin(a * xs),
                               atol=1e-11)
    np.testing.assert_allclose(shape.shear_force(xs), -amp * a**3 * np.cos(a * xs), atol=1e-10)


def test_timoshenko_loaded_shape_equations() -> None:
    """A stepped Timoshenko cantilever under compression on a foundation: the shape's
    w, psi, M, V satisfy M = EI psi', V = -kGA (w' - psi) (finite differences)."""
    segs = [Segment(0.4, Rectangle(0.05, 0.1), STEEL, axial_force=-2e5, foundation=1e6),
            Segment(0.3, Rectangle(0.04, 0.08), STEEL, axial_force=-2e5)]
    beam = Beam(segs, theory="timoshenko").with_supports("clamped", "free")
    shape = exact.solve(beam, 3).shapes[2]
    x = np.linspace(0.05, 0.35, 7)
    d = 1e-6
    psi = shape.rotation
    dpsi = (psi(x + d) - psi(x - d)) / (2 * d)
    seg = segs[0]
    np.testing.assert_allclose(shape.bending_moment(x), seg.bending_stiffness * dpsi,
                               rtol=1e-6, atol=1e-6 * np.abs(shape.bending_moment(x)).max())
    dw = (shape.deflection(x + d) - shape.deflection(x - d)) / (2 * d)
    np.testing.assert_allclose(shape.slope(x), dw, rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(shape.shear_force(x), -seg.shear_stiffness * (dw - psi(x)),
                               rtol=1e-5, atol=1e-5 * np.abs(shape.shear_force(x)).max())


def test_loadings_declared() -> None:
    assert exact.LOADINGS == frozenset({"axial_force", "foundation"})
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        beam = Beam([unit(axial_force=2.0)], springs=(Spring(0.5, 10.0, 0.0),)).with_supports(
            "pinned", "pinned")
        assert modal_analysis(beam, "exact", 2).omega[0] > 0


def test_a_refinement_beyond_the_time_cap_is_refused_before_it_is_built() -> None:
    """1e16 N of tension on a 50 mm steel column (a string of 1.3 million series
    members for 3 modes), and 10^9 buckling loads: refused at once, naming the count."""
    steel = Material(2.1e11, 7850.0)
    column = Beam([Segment(1.0, GenericSection(area=2e-3, second_moment=3e-7), steel,
                           axial_force=1e16)]).with_supports("pinned", "pinned")
    with pytest.raises(BeamError, match=r"cut into \d+ members for 3 modes .* cap of 60 s"):
        modal_analysis(column, "exact", 3)
    compressed = replace(column, segments=(replace(column.segments[0], axial_force=-1e3),))
    with pytest.raises(BeamError, match=r"for 1000000000 modes"):
        buckle(compressed, 10**9)
