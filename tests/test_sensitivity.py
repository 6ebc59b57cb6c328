"""`frequency_sensitivities`: df/dp from the mode shapes, for every method.

References
----------
- Closed forms: a uniform pinned-pinned Euler-Bernoulli beam has
  omega_n = (n pi / L)^2 sqrt(E I / (rho A)) (Blevins 1979, Table 8-1), so that
  (E/f) df/dE = 1/2, (rho/f) df/drho = -1/2, (L/f) df/dL = -2, and for a circle of
  diameter d (I / A = d^2 / 16) (d/f) df/dd = 1, exactly, for every mode. The discrete
  models keep the same homogeneity (K linear in E I and the springs, M in rho A and the
  masses; a mesh scaled with the beam), so the same numbers hold for RMB and FEM.
- Euler's theorem on homogeneous functions: omega^2 is homogeneous of degree 1 in the
  stiffnesses (E I, kappa G A, every spring) and of degree -1 in the inertias (rho A,
  rho I, every point mass and rotary inertia), so the relative sensitivities to all
  stiffnesses add up to 1/2 and those to all inertias to -1/2, on any beam.
- Central differences of `modal_analysis` frequencies, fourth order (five points), at
  h = `H` p0 and h / 2: their truncation error is ~(h/p)^4 (below 1e-11 here: measured
  2e-9 at h = 1e-2 p0, falling as h^4) and their rounding ~1.5 e_f p / h with e_f the
  frequencies' noise (the scatter about a parabola of 41 solves within 1e-8 of d2 on the
  beam of these tests: 2.6e-16 exact, 2.4e-15 RMB, 1.1e-13 FEM). The difference of the two
  estimates bounds the error of the finer one; a test allows 4 times that, plus `FLOOR`,
  3 times the finer estimate's rounding, 1.5e3 e_f in (p/f) df/dp.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from stepbeam import (
    Beam,
    BeamError,
    Circle,
    Material,
    PointMass,
    Segment,
    Spring,
    Support,
    modal_analysis,
    paper_beam,
)
from stepbeam.study.sensitivity import REPEATED, Sensitivities, frequency_sensitivities

METHODS = ("exact", "rmb", "fem")
MODES = 4
#: relative step of the reference differences (h and h / 2)
H = 2e-3
#: the reference differences' rounding allowance in (p/f) df/dp: 3 * 1.5e3 e_f
FLOOR = {"exact": 2e-12, "rmb": 1e-11, "fem": 5e-10}


def stepped(
    theory: str = "euler-bernoulli",
    *,
    d2: float = 0.024,
    youngs: float = 2.068e11,
    density: float = 7850.0,
    nu: float = 0.3,
    k_t: float = 2e5,
    k_r: float = 3e3,
    left: float = 1e6,
    mass: float = 0.8,
    inertia: float = 2e-3,
    length2: float = 0.6,
    at: float = 1.5,
) -> Beam:
    """Four circular segments on an elastic left support, a spring and a point mass."""
    mat = Material(youngs, density, poisson_ratio=nu)
    diameters = (0.03, d2, 0.0195, 0.015)
    lengths = (0.5, length2, 0.5, 0.4)
    return Beam(
        [Segment(ell, Circle(d), mat) for ell, d in zip(lengths, diameters, strict=True)],
        Support(left, 0.0),
        "free",
        masses=[PointMass(at, mass, inertia)],
        springs=[Spring(1.0, k_t, k_r)],
        theory=theory,  # type: ignore[arg-type]
    )


#: parameter -> (keyword of `stepped`, base value, route)
KINDS = {
    "diameter": ("d2", 0.024, "shape"),
    "E": ("youngs", 2.068e11, "shape"),
    "density": ("density", 7850.0, "shape"),
    "spring k_t": ("k_t", 2e5, "shape"),
    "spring k_r": ("k_r", 3e3, "shape"),
    "support k_t": ("left", 1e6, "shape"),
    "mass": ("mass", 0.8, "shape"),
    "rotary inertia": ("inertia", 2e-3, "shape"),
    "length": ("length2", 0.6, "difference"),
    "mass position": ("at", 1.5, "difference"),
}


def parameter(theory: str, keyword: str, value: float):
    return value, lambda p: stepped(theory, **{keyword: p})


def central(f, p0: float, h: float) -> np.ndarray:
    """[8 (f(p+h) - f(p-h)) - (f(p+2h) - f(p-2h))] / (12 h)."""
    return (8 * (f(p0 + h) - f(p0 - h)) - (f(p0 + 2 * h) - f(p0 - 2 * h))) / (12 * h)


def reference(build, p0: float, method: str, step: float = H) -> tuple[np.ndarray, np.ndarray]:
    """df/dp by differences of the method's frequencies (relative step ``step``), and its
    error bound."""

    def f(p: float) -> np.ndarray:
        return modal_analysis(build(p), method, MODES).frequency

    coarse, fine = central(f, p0, step * p0), central(f, p0, step * p0 / 2)
    return fine, np.abs(coarse - fine)


def assert_matches(s: Sensitivities, name: str, build, p0: float, method: str,
                   floor: np.ndarray | None = None, step: float = H) -> None:
    """Within 4 times the difference's error bound plus the rounding floor, or the
    shapes' own energy residual (``floor``, relative) where that is larger."""
    fine, error = reference(build, p0, method, step)
    row = s.derivative[s.names.index(name)]
    scale = s.frequency / p0  # df/dp in units of f / p
    relative = FLOOR[method] if floor is None else np.maximum(FLOOR[method], floor)
    assert np.all(np.abs(row - fine) <= 4 * error + relative * scale), (
        (row - fine) / scale, error / scale)


# ---------------------------------------------------------------- closed forms
def uniform(d: float = 0.03, youngs: float = 2.1e11, density: float = 7850.0,
            length: float = 1.2) -> Beam:
    return Beam([Segment(length, Circle(d), Material(youngs, density))], "pinned", "pinned")


@pytest.mark.parametrize("method", METHODS)
def test_uniform_pinned_closed_forms(method):
    """(E/f) f_E = 1/2, (rho/f) f_rho = -1/2, (d/f) f_d = 1 to rounding; (L/f) f_L = -2
    to the truncation of the frequencies' difference (~1e-11 at STEP = 1e-3)."""
    params = {
        "E": (2.1e11, lambda v: uniform(youngs=v)),
        "rho": (7850.0, lambda v: uniform(density=v)),
        "d": (0.03, lambda v: uniform(d=v)),
        "L": (1.2, lambda v: uniform(length=v)),
    }
    s = frequency_sensitivities(uniform(), params, method, MODES)
    assert s.names == ("E", "rho", "d", "L")
    assert s.method_used == ("shape", "shape", "shape", "difference")
    rel = s.relative()
    assert rel[:3] == pytest.approx(np.array([[0.5], [-0.5], [1.0]]) * np.ones(MODES), abs=1e-12)
    assert rel[3] == pytest.approx(np.full(MODES, -2.0), abs=1e-10)
    if method == "exact":  # and the frequencies themselves: omega_1 = (pi/L)^2 sqrt(EI/rhoA)
        beam = uniform()
        seg = beam.segments[0]
        f1 = (math.pi / 1.2) ** 2 * math.sqrt(seg.bending_stiffness / seg.mass_per_length)
        f1 /= 2 * math.pi
        assert s.frequency[0] == pytest.approx(f1, rel=1e-12)
        assert s.derivative[0, 0] == pytest.approx(f1 / (2 * 2.1e11), rel=1e-12)


@pytest.mark.parametrize("theory", ["euler-bernoulli", "rayleigh", "timoshenko"])
@pytest.mark.parametrize("method", METHODS)
def test_homogeneity(method, theory):
    """Sum of the stiffness sensitivities = 1/2, of the inertia ones = -1/2 (Euler)."""
    stiff = {"E": ("youngs", 2.068e11), "k_t": ("k_t", 2e5), "k_r": ("k_r", 3e3),
             "left": ("left", 1e6)}  # E carries G (nu fixed): E I and kappa G A together
    inert = {"rho": ("density", 7850.0), "m": ("mass", 0.8), "J": ("inertia", 2e-3)}
    params = {name: parameter(theory, kw, v) for name, (kw, v) in (stiff | inert).items()}
    s = frequency_sensitivities(stepped(theory), params, method, MODES)
    rel = s.relative()
    assert rel[:4].sum(axis=0) == pytest.approx(np.full(MODES, 0.5), abs=1e-12)
    assert rel[4:].sum(axis=0) == pytest.approx(np.full(MODES, -0.5), abs=1e-12)
    assert np.all(s.rayleigh_residual < 1e-12)


def test_homogeneity_fine_mesh():
    """The FEM strain energy summed in chord coordinates keeps its digits on a fine mesh
    (the assembled K lost 5e-6 of (E/f) f_E at 200 elements per segment)."""
    beam = paper_beam()
    e = beam.segments[0].material.youngs_modulus

    def modulus(value):
        b = beam
        for i in range(b.n_segments):
            b = b.with_material(i, youngs_modulus=value)
        return b

    s = frequency_sensitivities(beam, {"E": (e, modulus)}, "fem", 3, elements=200)
    assert s.relative()[0] == pytest.approx([0.5] * 3, abs=1e-12)
    assert np.all(s.rayleigh_residual < 1e-11)


# ---------------------------------------------------------------- against differences
@pytest.mark.parametrize("kind", list(KINDS))
@pytest.mark.parametrize("method", METHODS)
def test_against_differences(method, kind):
    keyword, value, route = KINDS[kind]
    p0, build = parameter("euler-bernoulli", keyword, value)
    s = frequency_sensitivities(stepped(), {kind: (p0, build)}, method, MODES)
    assert s.method_used == (route,)
    assert np.all(s.derivative != 0)
    assert_matches(s, kind, build, p0, method)


TIMOSHENKO_KINDS = {
    "diameter": ("d2", 0.024),  # A, I, kappa G A and rho I together
    "E": ("youngs", 2.068e11),  # E and G = E / (2 (1 + nu))
    "nu": ("nu", 0.3),  # G and the Cowper shear coefficient of the circle
    "density": ("density", 7850.0),
    "rotary inertia": ("inertia", 2e-3),
    "spring k_r": ("k_r", 3e3),
}


@pytest.mark.parametrize("kind", list(TIMOSHENKO_KINDS))
@pytest.mark.parametrize("method", METHODS)
def test_timoshenko_against_differences(method, kind):
    keyword, value = TIMOSHENKO_KINDS[kind]
    p0, build = parameter("timoshenko", keyword, value)
    s = frequency_sensitivities(stepped("timoshenko"), {kind: (p0, build)}, method, MODES)
    assert s.method_used == ("shape",)
    assert_matches(s, kind, build, p0, method)
    if kind == "nu":  # shear only: nothing in Euler-Bernoulli theory
        eb = frequency_sensitivities(stepped(), {kind: parameter("euler-bernoulli", "nu", 0.3)},
                                     method, MODES)
        assert np.all(eb.derivative == 0)


@pytest.mark.parametrize("method", METHODS)
def test_from_zero(method):
    """p0 = 0 (a mass added where there is none): the one-sided difference. The reference
    is the same forward formula on the frequencies at h = 1e-3 kg and 2h; its rounding is
    ~10 e_f f / h, so 1e-10 f per kg is allowed on top of 4 times their difference."""

    def build(m):
        beam = stepped()
        return replace(beam, masses=(*beam.masses, PointMass(0.7, m)))

    s = frequency_sensitivities(build(0.0), {"m2": (0.0, build)}, method, MODES)

    def f(p):
        return modal_analysis(build(p), method, MODES).frequency

    def forward(h):
        return (-25 * f(0) + 48 * f(h) - 36 * f(2 * h) + 16 * f(3 * h) - 3 * f(4 * h)) / (12 * h)

    fine, coarse = forward(1e-3), forward(2e-3)
    assert s.method_used == ("shape",) and np.all(s.derivative[0] < 0)
    assert np.all(np.abs(s.derivative[0] - fine) <= 4 * np.abs(coarse - fine) + 1e-10 * s.frequency)


# ---------------------------------------------------------------- loads (FEM)
def loaded(*, axial: float = 2000.0, k: float = 5e4, k_g: float = 300.0, gravity: float = 0.0,
           youngs: float = 2.068e11, theory: str = "euler-bernoulli") -> Beam:
    """`stepped` with a tension in segment 2, a Pasternak foundation under segment 3."""
    beam = stepped(theory, youngs=youngs)
    segments = list(beam.segments)
    segments[1] = replace(segments[1], axial_force=axial)
    segments[2] = replace(segments[2], foundation=k, foundation_shear=k_g)
    return replace(beam, segments=tuple(segments), gravity=gravity)


LOADS = {"axial force": ("axial", 2000.0), "foundation": ("k", 5e4),
         "foundation shear": ("k_g", 300.0), "gravity": ("gravity", 9.81)}


@pytest.mark.parametrize("method", ["fem", "rmb", "exact"])
@pytest.mark.parametrize("theory", ["euler-bernoulli", "timoshenko"])
@pytest.mark.parametrize("kind", list(LOADS))
def test_loads_against_differences(kind, theory, method):
    """FEM: K_g and K_f enter phi^T dK phi; RMB: the loads' links, joint terms and ground
    springs (`rmb.loads`) enter q^T dK q; exact: the energies N w'^2, k w^2, k_G w'^2
    (gravity: the weight's axial force N(x)) of the exact shapes."""
    keyword, value = LOADS[kind]
    base = {"gravity": 9.81} if kind == "gravity" else {}

    def build(p):
        return loaded(theory=theory, **{**base, keyword: p})

    s = frequency_sensitivities(build(value), {kind: (value, build)}, method, MODES)
    # the exact method's shapes under gravity are those of its finest constant-force
    # members (the frequencies are extrapolated, the shapes are not): their energies
    # balance omega^2 to the refinement's accuracy, which bounds the derivative's error
    residual = 1e-7 if (method, kind) == ("exact", "gravity") else 1e-10
    assert np.all(s.derivative != 0) and np.all(s.rayleigh_residual < residual)
    # the loaded exact solve stops at its tolerance (1e-12 on omega), not at machine
    # precision: a difference divides that noise by the step, so the step is ten times
    # larger (at 20 and 40 N on the 2000 N force the differences agree to 2.4e-12, at
    # 5 and 10 N they carry 3e-9 of the noise)
    step = 10 * H if method == "exact" else H
    assert_matches(s, kind, build, value, method, floor=s.rayleigh_residual, step=step)


def test_loads_homogeneity():
    """omega^2 is homogeneous of degree 1 in E I, the springs, N, k and k_G together."""
    e0 = 2.068e11

    def scaled(e):
        r = e / e0
        return loaded(youngs=e, axial=2000.0 * r, k=5e4 * r, k_g=300.0 * r)

    params = {"E, N, k": (e0, scaled)}
    for kw, v in (("k_t", 2e5), ("k_r", 3e3), ("left", 1e6)):
        params[kw] = (v, lambda p, kw=kw: replace(
            stepped(**{kw: p}), segments=loaded().segments))
    s = frequency_sensitivities(loaded(), params, "fem", MODES)
    assert s.relative().sum(axis=0) == pytest.approx(np.full(MODES, 0.5), abs=1e-12)


def test_load_from_zero_and_methods_without_loads():
    s = frequency_sensitivities(loaded(axial=0.0), {"N": (0.0, lambda p: loaded(axial=p))},
                                "fem", MODES)
    assert np.all(s.derivative[0] > 0)  # tension stiffens
    from stepbeam.methods import METHOD_LOADINGS

    for method, known in METHOD_LOADINGS.items():  # a method without loads: its refusal
        if not {"axial_force", "foundation"} <= known:
            with pytest.raises(BeamError, match="axial_force|foundation|load"):
                frequency_sensitivities(loaded(), {}, method, MODES)


# ---------------------------------------------------------------- special modes
@pytest.mark.parametrize("method", METHODS)
def test_repeated_roots_are_flagged(method):
    """Two identical clamped-clamped spans (a clamp in the middle): every root is double
    (the discrete models too: the right span's is the left one's, moved)."""
    seg = Segment(0.5, Circle(0.02), Material(2.1e11, 7850.0))

    def build(e):
        s = Segment(0.5, Circle(0.02), Material(e, 7850.0))
        return Beam([s, s], "clamped", "clamped", springs=[Spring(0.5, math.inf, math.inf)])

    beam = Beam([seg, seg], "clamped", "clamped", springs=[Spring(0.5, math.inf, math.inf)])
    s = frequency_sensitivities(beam, {"E": (2.1e11, build)}, method, 4)
    assert s.repeated.tolist() == [True] * 4
    assert np.all(np.isnan(s.derivative))
    gap = np.diff(s.frequency)[0::2] / s.frequency[1::2]
    assert np.all(gap <= REPEATED)


@pytest.mark.parametrize("method", METHODS)
def test_rigid_body_modes(method):
    """A free-free beam: the two rigid-body modes stay at 0 (derivative 0, relative NaN)."""
    beam = uniform().with_supports("free", "free")
    s = frequency_sensitivities(
        beam, {"E": (2.1e11, lambda v: uniform(youngs=v).with_supports("free", "free"))},
        method, 4)
    assert s.derivative[0, :2].tolist() == [0.0, 0.0]
    assert np.isnan(s.relative()[0, :2]).all()
    assert s.relative()[0, 2:] == pytest.approx([0.5, 0.5], abs=1e-12)
    assert not s.repeated.any()


def test_to_dict_and_frozen():
    s = frequency_sensitivities(uniform(), {"E": (2.1e11, lambda v: uniform(youngs=v))},
                                "exact", 2)
    data = s.to_dict()
    assert data["method"] == "exact" and data["parameters"][0]["name"] == "E"
    assert data["parameters"][0]["method_used"] == "shape"
    assert len(data["parameters"][0]["derivative"]) == 2
    with pytest.raises(ValueError):
        s.derivative[0, 0] = 1.0
    empty = frequency_sensitivities(uniform(), {}, "exact", 2)
    assert empty.derivative.shape == (0, 2) and empty.names == ()


# ---------------------------------------------------------------- bad input
def test_unknown_method_and_option():
    with pytest.raises(BeamError, match="method must be one of"):
        frequency_sensitivities(uniform(), {}, "magic")
    with pytest.raises(BeamError, match="unknown option 'divisions'"):
        frequency_sensitivities(uniform(), {}, "exact", divisions=3)


def test_bad_parameters():
    base = uniform()
    good = lambda v: uniform(d=v)  # noqa: E731

    def boom(v):
        raise RuntimeError("no such design")

    cases = [
        ({"d": (0.03, boom)}, r"parameter 'd': the beam at p = 0\.03 could not be made "
                              r"\(RuntimeError: no such design\)"),
        ({"d": (0.03, lambda v: 42)}, "parameter 'd': the function must return a Beam, got int"),
        ({"d": (0.03, lambda v: uniform(d=v) if v == 0.03 else Beam(
            [base.segments[0]] * 2, "pinned", "pinned"))},
         r"parameter 'd': the beam at p = 0\.02994 has another topology than the base beam "
         r"\(2 segments, 0 springs, 0 masses instead of 1 segment"),
        ({"d": (0.03, lambda v: uniform(d=v).with_theory("rayleigh"))},
         "parameter 'd': the beam at its base value p0 = 0.03 is not the base beam: theory "
         "'rayleigh'"),
        ({"d": (0.031, good)},
         "parameter 'd': the beam at its base value p0 = 0.031 is not the base beam: "
         "segment 1 E I"),
        ({"d": (0.03, lambda v: uniform(d=v).with_supports("pinned", Support(1e9, 0.0))
                if v != 0.03 else uniform(d=v))},
         "right support k_t rigid in one and finite in the other"),
        ({"d": (math.nan, good)}, "parameter 'd': p0 must be a finite number, got nan"),
        ({"d": 0.03}, r"parameter 'd': must be a pair \(p0, function p -> Beam\)"),
        ({"": (0.03, good)}, "parameters: a name must be a non-empty string"),
        ({"d": (-1.0, good)}, "parameter 'd': the beam at p = -1 could not be made "
                              r"\(BeamError: section: diameter"),
    ]
    for params, message in cases:
        with pytest.raises(BeamError, match=message):
            frequency_sensitivities(base, params, "exact", 2)
    with pytest.raises(BeamError, match="parameters must be a mapping"):
        frequency_sensitivities(base, [("d", (0.03, good))], "exact", 2)  # type: ignore[arg-type]
    with pytest.raises(BeamError, match="beam must be a Beam"):
        frequency_sensitivities("beam", {}, "exact", 2)  # type: ignore[arg-type]
