"""Independent reference values for the tests: closed forms, transfer matrices, quadrature.

Everything here is computed without the package's solvers:

- the closed-form frequency equations of uniform Euler-Bernoulli beams (Blevins, Formulas
  for Natural Frequency and Mode Shape, 1979, Table 8-1; Meirovitch, Fundamentals of
  Vibrations, 2001, sec. 8), lambda = beta L with beta^4 = omega^2 rho A / (E I), each
  written without poles or overflow (divided by cosh) so that its sign changes are its
  roots;
- the cantilever with a tip mass M and rotary inertia J (2 x 2 determinant of its tip
  conditions; for J = 0 the equation of Laura, Pombo & Susemihl, J. Sound Vib. 37 (1974)
  161-168);
- the transfer-matrix determinant of a stepped beam with supports, springs and masses,
  state (w, w', E I w'', E I w''') carried by the exact field matrix of each uniform
  segment, evaluated in mpmath at any number of digits (`transfer_determinant`);
- the root scanner that refines the sign changes of any of these to 30 digits
  (`sign_change_roots`), and a kinetic-energy Gram matrix by Gauss quadrature
  (`mass_matrix`).

The scanned tables of lambda (30 digits, then rounded to double) are pinned in
``tests/data/reference_lambdas.json`` with the inputs that produced them, so that the
default test run does not repeat the scans: `roots` and `pinned_lambdas` read them. The
slow test ``tests/test_reference.py`` recomputes every table with mpmath and requires the
same numbers; ``python tests/reference.py`` rewrites the file.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterable
from functools import cache
from pathlib import Path
from typing import Any

import mpmath as mp
import numpy as np

from stepbeam import Beam, GenericSection, Material, PointMass, Segment, Spring, Support

DATA = Path(__file__).resolve().parent / "data" / "reference_lambdas.json"
DPS = 30  # digits of every scanned root

# ----------------------------------------------------------------------------- closed forms
#: frequency equation f(lambda) = 0 per (left, right) support pair
EQUATIONS: dict[tuple[str, str], Callable[[Any], Any]] = {
    ("clamped", "free"): lambda x: mp.cos(x) + 1 / mp.cosh(x),  # 1 + cos cosh = 0
    ("clamped", "clamped"): lambda x: mp.cos(x) - 1 / mp.cosh(x),  # 1 - cos cosh = 0
    ("free", "free"): lambda x: mp.cos(x) - 1 / mp.cosh(x),
    ("clamped", "pinned"): lambda x: mp.sin(x) - mp.cos(x) * mp.tanh(x),  # tan = tanh
    ("pinned", "free"): lambda x: mp.sin(x) - mp.cos(x) * mp.tanh(x),
    ("pinned", "pinned"): lambda x: mp.sin(x),
    ("clamped", "sliding"): lambda x: mp.sin(x) + mp.cos(x) * mp.tanh(x),  # tan + tanh = 0
    ("sliding", "free"): lambda x: mp.sin(x) + mp.cos(x) * mp.tanh(x),
    ("sliding", "sliding"): lambda x: mp.sin(x),
    ("pinned", "sliding"): lambda x: mp.cos(x),
}
#: rigid-body modes of each pair (not roots of the equation)
RIGID = {("free", "free"): 2, ("pinned", "free"): 1, ("sliding", "free"): 1, ("sliding", "sliding"): 1}
#: scan of the closed forms, and how many roots of each pair are pinned
CLOSED_FORM_SCAN = {"start": 0.01, "step": 0.05, "n": 6}


def sign_change_roots(f: Callable[[Any], Any], n: int, start: float = 0.01,
                      step: float = 0.05) -> list[float]:
    """First ``n`` sign changes of ``f`` on a grid from ``start``, refined to 30 digits.

    The one root scanner of the tests: ``f`` must have no poles on the grid, and the grid
    must be finer than the distance between roots.
    """
    with mp.workdps(DPS):
        out: list[float] = []
        x = mp.mpf(start)
        fx = f(x)
        while len(out) < n:
            y = x + step
            fy = f(y)
            if fx * fy < 0:
                out.append(float(mp.findroot(f, (x, y), solver="anderson")))
            x, fx = y, fy
        return out


def equation(left: str, right: str) -> Callable[[Any], Any]:
    """The frequency equation of a support pair, in either order."""
    return EQUATIONS[(left, right)] if (left, right) in EQUATIONS else EQUATIONS[(right, left)]


def rigid_count(left: str, right: str) -> int:
    """Rigid-body modes of a support pair, in either order."""
    return RIGID.get((left, right), RIGID.get((right, left), 0))


def closed_form_roots(left: str, right: str, n: int) -> list[float]:
    """First ``n`` positive roots lambda of the pair's frequency equation, by mpmath."""
    return sign_change_roots(equation(left, right), n, **_scan(CLOSED_FORM_SCAN))


def roots(left: str, right: str, n: int) -> list[float]:
    """First ``n`` positive roots lambda of the pair's frequency equation (pinned table)."""
    key = _pair_key(left, right)
    table = _data()["closed_form"][key]["lambdas"]
    if n > len(table):
        raise LookupError(f"{len(table)} roots of {key} are pinned, {n} asked: raise "
                          "CLOSED_FORM_SCAN['n'] and run python tests/reference.py")
    return list(table[:n])


def _pair_key(left: str, right: str) -> str:
    pair = (left, right) if (left, right) in EQUATIONS else (right, left)
    return "-".join(pair)


# ----------------------------------------------------------------------------- tip mass
TIP_MASS_SCAN = {"start": 0.05, "step": 0.01, "n": 5}
#: (mass ratio M / (rho A L), rotary inertia J / (rho A L^3)) of the pinned tip-mass tables
TIP_MASSES = ((0.7, 0.0), (0.7, 0.05), (3.0, 0.4))


def tip_mass_equation(mu: float, inertia: float) -> Callable[[Any], Any]:
    """Frequency determinant of a uniform cantilever (E I = rho A = L = 1) with a tip mass.

    w = a (cosh - cos) + b (sinh - sin) is clamped at 0; at x = 1, E I w'' - omega^2 J w' = 0
    and E I w''' + omega^2 M w = 0 with omega^2 = lambda^4; divided by cosh^2.
    """

    def f(x: Any) -> Any:
        c, s, ch, sh = mp.cos(x), mp.sin(x), mp.cosh(x), mp.sinh(x)
        om2 = x**4
        m = mp.matrix([[(ch + c) * x**2 - om2 * inertia * (sh + s) * x,
                        (sh + s) * x**2 - om2 * inertia * (ch - c) * x],
                       [(sh - s) * x**3 + om2 * mu * (ch - c),
                        (ch + c) * x**3 + om2 * mu * (sh - s)]])
        return mp.det(m) / mp.cosh(x) ** 2

    return f


def tip_mass_key(mu: float, inertia: float) -> str:
    """Name of the pinned table of a tip mass."""
    return f"mu={mu!r},J={inertia!r}"


def tip_mass_roots(mu: float, inertia: float) -> list[float]:
    """The pinned roots of `tip_mass_equation` (``TIP_MASS_SCAN['n']`` of them)."""
    return list(_data()["tip_mass"][tip_mass_key(mu, inertia)]["lambdas"])


# ----------------------------------------------------------------------------- transfer matrices
def transfer_determinant(beam: Beam, lam: Any, dps: int = DPS) -> Any:
    """Frequency determinant of a stepped beam by transfer matrices in mpmath at ``dps`` digits.

    Supports and springs may be elastic, zero or infinite; springs and point masses jump
    V and M at their positions (rigid intermediate supports are not handled). Its value
    has no poles in lambda, so its sign changes are the frequency coefficients.
    """
    with mp.workdps(dps):
        omega = (mp.mpf(lam) / mp.mpf(beam.coefficient_scale)) ** 2
        om2 = omega**2

        def end_columns(support: Support, mass: float, inertia: float) -> Any:
            # admissible states (w, theta, M, V) at the left end, two parameters
            kt, kr = support.translational, support.rotational
            nt = None if math.isinf(kt) else kt - om2 * mass
            nr = None if math.isinf(kr) else kr - om2 * inertia
            col1 = [0, 0, 0, 1] if nt is None else [1, 0, 0, -nt]  # V + n_t w = 0
            col2 = [0, 0, 1, 0] if nr is None else [0, 1, nr, 0]  # -M + n_r theta = 0
            return mp.matrix([[col1[i], col2[i]] for i in range(4)])

        tol = 1e-12 * beam.length  # as Beam.split_at: closer attachments share a node

        def attached(x: float) -> tuple[float, float, float, float]:
            kt = sum(s.translational for s in beam.springs if abs(s.position - x) <= tol)
            kr = sum(s.rotational for s in beam.springs if abs(s.position - x) <= tol)
            m = sum(p.mass for p in beam.masses if abs(p.position - x) <= tol)
            j = sum(p.rotary_inertia for p in beam.masses if abs(p.position - x) <= tol)
            return kt, kr, m, j

        split = beam.split_at_attachments()
        kt0, kr0, m0, j0 = attached(0.0)
        state = end_columns(Support(beam.left.translational + kt0,
                                    beam.left.rotational + kr0), m0, j0)
        for seg, x1 in zip(split.segments, split.boundaries[1:], strict=True):
            ei = mp.mpf(seg.bending_stiffness)
            beta = (om2 * mp.mpf(seg.mass_per_length) / ei) ** mp.mpf(0.25)
            u = beta * mp.mpf(seg.length)
            s1, s2 = (mp.cosh(u) + mp.cos(u)) / 2, (mp.sinh(u) + mp.sin(u)) / 2
            s3, s4 = (mp.cosh(u) - mp.cos(u)) / 2, (mp.sinh(u) - mp.sin(u)) / 2
            t = mp.matrix([
                [s1, s2 / beta, s3 / (ei * beta**2), s4 / (ei * beta**3)],
                [beta * s4, s1, s2 / (ei * beta), s3 / (ei * beta**2)],
                [ei * beta**2 * s3, ei * beta * s4, s1, s2 / beta],
                [ei * beta**3 * s2, ei * beta**2 * s3, beta * s4, s1],
            ])
            state = t * state
            if x1 < split.length * (1 - 1e-12):
                kt, kr, m, j = attached(float(x1))
                for c in range(2):  # V+ = V- - n_t w, M+ = M- + n_r theta
                    state[3, c] -= (kt - om2 * m) * state[0, c]
                    state[2, c] += (kr - om2 * j) * state[1, c]
        kt, kr, m, j = attached(split.length)
        right = Support(beam.right.translational + kt, beam.right.rotational + kr)
        rows = []
        if math.isinf(right.translational):
            rows.append([state[0, c] for c in range(2)])
        else:
            nt = right.translational - om2 * m
            rows.append([-state[3, c] + nt * state[0, c] for c in range(2)])
        if math.isinf(right.rotational):
            rows.append([state[1, c] for c in range(2)])
        else:
            nr = right.rotational - om2 * j
            rows.append([state[2, c] + nr * state[1, c] for c in range(2)])
        return +(rows[0][0] * rows[1][1] - rows[0][1] * rows[1][0])


TRANSFER_SCAN = {"start": 0.05, "step": 0.02}


def transfer_roots(beam: Beam, n: int) -> list[float]:
    """First ``n`` roots lambda of `transfer_determinant`, scanned and refined to 30 digits."""
    return sign_change_roots(lambda lam: transfer_determinant(beam, lam), n,
                             **_scan(TRANSFER_SCAN))


def refine_transfer_roots(beam: Beam, guesses: Iterable[float], dps: int = 40) -> np.ndarray:
    """The roots lambda of `transfer_determinant` next to good ``guesses`` (secant, ``dps``)."""
    with mp.workdps(dps):
        return np.array([float(mp.findroot(lambda lam: transfer_determinant(beam, lam, dps),
                                           mp.mpf(float(g)))) for g in guesses])


def assert_roots_of_transfer_determinant(beam: Beam, lam: Iterable[float], rel: float,
                                         dps: int = 40) -> None:
    """Each ``lam`` brackets a sign change of the transfer determinant within ``rel``."""
    for value in lam:
        below = transfer_determinant(beam, value * (1 - rel), dps)
        above = transfer_determinant(beam, value * (1 + rel), dps)
        assert below * above < 0, f"no root of the transfer determinant within {rel} of {value}"


# ----------------------------------------------------------------------------- pinned beams
def beam_inputs(beam: Beam) -> dict[str, Any]:
    """The numbers that define a beam for `transfer_determinant`, as JSON-ready lists.

    Segments as (length, E, rho, A, I), supports by name (classical ones only), masses as
    (position, mass, rotary inertia), springs as (position, k_t, k_r) (finite).
    """
    for support in (beam.left, beam.right):
        assert support.kind != "elastic", "pinned beams have classical supports"
    for spring in beam.springs:
        assert math.isfinite(spring.translational) and math.isfinite(spring.rotational)
    return {
        "segments": [[s.length, s.material.youngs_modulus, s.material.density, s.section.area,
                      s.section.second_moment] for s in beam.segments],
        "left": beam.left.kind,
        "right": beam.right.kind,
        "masses": [[m.position, m.mass, m.rotary_inertia] for m in beam.masses],
        "springs": [[s.position, s.translational, s.rotational] for s in beam.springs],
    }


def beam_from_inputs(inputs: dict[str, Any]) -> Beam:
    """The beam of `beam_inputs` (same E I, rho A and lengths to the last bit)."""
    return Beam(
        [Segment(length, GenericSection(area=a, second_moment=i), Material(e, rho))
         for length, e, rho, a, i in inputs["segments"]],
        left=Support.from_name(inputs["left"]),
        right=Support.from_name(inputs["right"]),
        masses=[PointMass(*m) for m in inputs["masses"]],
        springs=[Spring(*s) for s in inputs["springs"]],
    )


def pinned_lambdas(name: str, beam: Beam, n: int) -> list[float]:
    """The first ``n`` pinned roots of the transfer determinant of ``beam``, table ``name``.

    Fails if the pinned table was computed for another beam (so an example that changes
    its beam cannot keep a stale reference).
    """
    entry = _data()["transfer"][name]
    assert beam_inputs(beam) == entry["inputs"]["beam"], f"table {name!r} is for another beam"
    assert n <= len(entry["lambdas"]), f"table {name!r} holds {len(entry['lambdas'])} roots"
    return list(entry["lambdas"][:n])


def _stepped_pieces() -> list[Segment]:
    from stepbeam import STEEL, Circle

    return [Segment(0.7, Circle(0.02), STEEL), Segment(0.8, Circle(0.02), STEEL)]


def transfer_cases() -> dict[str, tuple[Beam, int]]:
    """Every pinned transfer-matrix table: name -> (beam, number of roots)."""
    import runpy

    pieces = _stepped_pieces()
    cases: dict[str, tuple[Beam, int]] = {}
    for left, right in (("clamped", "free"), ("clamped", "clamped"), ("pinned", "sliding")):
        cases[f"uniform pieces {left}-{right}"] = (Beam(pieces).with_supports(left, right), 3)
    cases["uniform pieces with a tip mass"] = (
        Beam(pieces, masses=[PointMass(1.5, sum(s.mass for s in pieces))]), 1)
    examples = Path(__file__).resolve().parent.parent / "examples"
    tip = runpy.run_path(str(examples / "tip_mass.py"), run_name="reference")
    cases["example tip_mass"] = (tip["beam"], 3)
    cases["example tip_mass without the mass"] = (tip["bare"], 3)
    clamped = runpy.run_path(str(examples / "clamped_clamped.py"), run_name="reference")
    cases["example clamped_clamped"] = (clamped["beam"], 4)
    return cases


# ----------------------------------------------------------------------------- the data file
def _scan(spec: dict[str, float]) -> dict[str, float]:
    return {"start": spec["start"], "step": spec["step"]}


def _inputs(spec: dict[str, float], **inputs: Any) -> dict[str, Any]:
    """What produced a table: its own inputs, then the scan's start, step and digits."""
    return {**inputs, "start": spec["start"], "step": spec["step"], "dps": DPS}


def compute_tables() -> dict[str, Any]:
    """Every pinned table, recomputed with mpmath (a few seconds)."""
    closed: dict[str, Any] = {}
    for left, right in EQUATIONS:
        n = int(CLOSED_FORM_SCAN["n"])
        closed[f"{left}-{right}"] = {
            "inputs": _inputs(CLOSED_FORM_SCAN, left=left, right=right, n=n),
            "lambdas": closed_form_roots(left, right, n),
        }
    tip: dict[str, Any] = {}
    for mu, inertia in TIP_MASSES:
        n = int(TIP_MASS_SCAN["n"])
        tip[tip_mass_key(mu, inertia)] = {
            "inputs": _inputs(TIP_MASS_SCAN, mu=mu, inertia=inertia, n=n),
            "lambdas": sign_change_roots(tip_mass_equation(mu, inertia), n, **_scan(TIP_MASS_SCAN)),
        }
    transfer: dict[str, Any] = {}
    for name, (beam, n) in transfer_cases().items():
        transfer[name] = {
            "inputs": _inputs(TRANSFER_SCAN, beam=beam_inputs(beam), n=n),
            "lambdas": transfer_roots(beam_from_inputs(beam_inputs(beam)), n),
        }
    return {
        "about": "Frequency coefficients lambda = (omega^2 rho_1 A_1 L^4 / (E_1 I_1))^(1/4), "
                 "roots refined to 30 digits by mpmath (tests/reference.py), rounded to double. "
                 "Regenerate with: python tests/reference.py; checked by: pytest -m slow "
                 "tests/test_reference.py",
        "closed_form": closed,
        "tip_mass": tip,
        "transfer": transfer,
    }


@cache
def _data() -> dict[str, Any]:
    with DATA.open(encoding="utf-8") as file:
        data: dict[str, Any] = json.load(file)
        return data


def write_tables(path: Path = DATA) -> None:
    """Recompute every table and write them to ``path``."""
    path.parent.mkdir(exist_ok=True)
    text = json.dumps(compute_tables(), indent=1, allow_nan=False)
    path.write_text(text + "\n", encoding="utf-8")


# ----------------------------------------------------------------------------- mode shapes
def mass_matrix(result: Any, modes: Iterable[int]) -> np.ndarray:
    """int rho A w_i w_j dx + sum m w_i w_j + J w_i' w_j' by 40-point Gauss per 1/50 segment."""
    modes = list(modes)
    beam = result.beam
    g, gw = np.polynomial.legendre.leggauss(40)
    xs, ws = [], []
    for seg, x0 in zip(beam.segments, beam.boundaries[:-1], strict=True):
        edges = x0 + seg.length * np.arange(51) / 50
        for a, b in zip(edges[:-1], edges[1:], strict=True):
            xs.append((a + b) / 2 + (b - a) / 2 * g)
            ws.append(seg.mass_per_length * (b - a) / 2 * gw)
    x, weight = np.concatenate(xs), np.concatenate(ws)
    w = np.array([result.shapes[i].deflection(x) for i in modes])
    gram = (w * weight) @ w.T
    for p in beam.masses:
        wp = np.array([result.shapes[i].deflection(p.position) for i in modes])
        tp = np.array([result.shapes[i].slope(p.position) for i in modes])
        gram += p.mass * np.outer(wp, wp) + p.rotary_inertia * np.outer(tp, tp)
    return gram


if __name__ == "__main__":
    write_tables()
    print(f"wrote {DATA}")


#: the exact method's frequencies from two refinements of one bracket (`refine`'s rounds
#: for one design's few modes, `brent` for the batch of many designs) agree to this
#: (relative): both end on the secant of a bracket at most 2 tol1 wide, and each is
#: within 8 eps of the 60-digit root (`test_exact_regressions.py::
#: test_roots_to_the_last_digits`)
SAME_ROOT = 16 * float(np.finfo(float).eps)


def assert_same_roots(actual: Any, desired: Any) -> None:
    """``actual`` and ``desired`` frequencies agree to `SAME_ROOT` (zeros exactly)."""
    np.testing.assert_allclose(np.asarray(actual), np.asarray(desired), rtol=SAME_ROOT, atol=0.0)
