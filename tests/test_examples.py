"""Each script in examples/ runs, and its key number agrees with an independent source.

Sources: the paper's Table 1 (Salinic & Nikolic 2013, 5 decimals; exact row from
Naguleswaran 2002); the closed-form frequency equation of a uniform cantilever; and,
for the stepped beams with a tip mass or clamped ends, the transfer-matrix frequency
equation solved here with mpmath at 30 digits (checked against the closed forms
first); for finite elements, the order 4 of cubic Hermite elements (Strang & Fix,
An Analysis of the Finite Element Method, 1973, sec. 6.3).
"""

from __future__ import annotations

import math
import runpy
from pathlib import Path
from typing import Any

import mpmath as mp
import pytest

from stepbeam import Beam

from closed_form import roots

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
HALF_UNIT_5 = 0.5e-5 + 1e-12  # half a unit of the 5th decimal (the paper's digits)


def run_example(name: str) -> dict[str, Any]:
    """The module-level variables of examples/<name>.py (its __main__ part does not run)."""
    return runpy.run_path(str(EXAMPLES / f"{name}.py"), run_name="example")


# ---------------------------------------------------------------------------- reference
_LEFT = {"clamped": (2, 3), "pinned": (1, 3), "free": (0, 1), "sliding": (0, 2)}
_RIGHT = {"clamped": (0, 1), "pinned": (0, 2), "free": (2, 3), "sliding": (1, 3)}


def transfer_lambdas(beam: Beam, n: int) -> list[float]:
    """First ``n`` frequency coefficients of a stepped beam with point masses, by mpmath.

    State (w, w', E I w'', E I w''') carried across each uniform segment by the exact
    field matrix B(l) B(0)^-1 of the basis cosh, sinh, cos, sin(beta x); a point mass m
    with rotary inertia J adds omega^2 m w to E I w''' and -omega^2 J w' to E I w''. The
    end conditions leave a 2 x 2 determinant whose sign changes are the roots.
    """
    mp.mp.dps = 30
    beam = beam.split_at_attachments()
    kinds = (beam.left.kind, beam.right.kind)
    assert not beam.springs and all(k in _LEFT for k in kinds)
    first = beam.segments[0]
    scale4 = mp.mpf(first.bending_stiffness) / (mp.mpf(first.mass_per_length) * beam.length**4)
    masses = [(mp.mpf(m.position), mp.mpf(m.mass), mp.mpf(m.rotary_inertia)) for m in beam.masses]

    def point(x: Any, omega2: Any) -> Any:
        p = mp.eye(4)
        for xm, m, j in masses:
            if abs(xm - x) < 1e-9:
                p[3, 0] += omega2 * m
                p[2, 1] -= omega2 * j
        return p

    def det(lam: Any) -> Any:
        omega2 = lam**4 * scale4
        state = point(mp.mpf(0), omega2)
        x = mp.mpf(0)
        for seg in beam.segments:
            ei, mu, length = (mp.mpf(v) for v in (seg.bending_stiffness, seg.mass_per_length,
                                                   seg.length))
            b = (omega2 * mu / ei) ** mp.mpf(0.25)

            def basis(s: Any, ei: Any = ei, b: Any = b) -> Any:
                ch, sh, c, sn = mp.cosh(b * s), mp.sinh(b * s), mp.cos(b * s), mp.sin(b * s)
                return mp.matrix([
                    [ch, sh, c, sn],
                    [b * sh, b * ch, -b * sn, b * c],
                    [ei * b**2 * ch, ei * b**2 * sh, -ei * b**2 * c, -ei * b**2 * sn],
                    [ei * b**3 * sh, ei * b**3 * ch, ei * b**3 * sn, -ei * b**3 * c],
                ])

            x += length
            state = point(x, omega2) * basis(length) * mp.inverse(basis(mp.mpf(0))) * state
        cols, rows = _LEFT[kinds[0]], _RIGHT[kinds[1]]
        return mp.det(mp.matrix([[state[r, c] for c in cols] for r in rows]))

    found: list[float] = []
    lo, f_lo = mp.mpf("0.05"), det(mp.mpf("0.05"))
    while len(found) < n:
        hi = lo + mp.mpf("0.02")
        f_hi = det(hi)
        if f_lo * f_hi < 0:
            found.append(float(mp.findroot(det, (lo, hi), solver="anderson")))
        lo, f_lo = hi, f_hi
    return found


def test_the_transfer_matrix_reference_reproduces_the_closed_forms() -> None:
    """Uniform beams (cut into pieces): the closed forms to 12 digits."""
    from stepbeam import STEEL, Circle, PointMass, Segment

    pieces = [Segment(0.7, Circle(0.02), STEEL), Segment(0.8, Circle(0.02), STEEL)]
    for left, right in (("clamped", "free"), ("clamped", "clamped"), ("pinned", "sliding")):
        beam = Beam(pieces).with_supports(left, right)
        assert transfer_lambdas(beam, 3) == pytest.approx(roots(left, right, 3), rel=1e-12)
    # Uniform cantilever with a tip mass equal to the beam's: lambda_1 = 1.24792 (Blevins,
    # Formulas for Natural Frequency and Mode Shape, Table 8-8, 5 digits).
    beam = Beam(pieces, masses=[PointMass(1.5, sum(s.mass for s in pieces))])
    assert transfer_lambdas(beam, 1)[0] == pytest.approx(1.24792, abs=0.5e-5)


# ---------------------------------------------------------------------------- examples
def test_table1_reproduces_the_paper_s_table_1() -> None:
    ns = run_example("table1")
    assert list(ns["study"].divisions) == [1, 2, 3]
    for i, p in enumerate((1, 2, 3)):
        assert list(ns["lam"][i]) == pytest.approx(ns["PAPER"][p], abs=HALF_UNIT_5)
    assert list(ns["exact"]) == pytest.approx([2.51010, 4.44542, 5.81961], abs=HALF_UNIT_5)
    # The printed errors have one significant digit: -0.05/-0.6/-1.1, -0.006/-0.06/-0.1,
    # -0.002/-0.02/-0.03 %.
    printed = [(-0.05, -0.6, -1.1), (-0.006, -0.06, -0.1), (-0.002, -0.02, -0.03)]
    for row, values in zip(ns["error_percent"], printed, strict=True):
        for value, shown in zip(row, values, strict=True):
            digit = 10.0 ** math.floor(math.log10(abs(shown)))
            assert abs(value - shown) <= 0.5 * digit + 1e-12
    assert "2.50875" in ns["table"]()


def test_uniform_cantilever_matches_its_closed_form() -> None:
    ns = run_example("uniform_cantilever")
    reference = roots("clamped", "free", 4)
    assert list(ns["closed_form"]) == pytest.approx(reference, rel=1e-12)
    assert list(ns["exact"].lam) == pytest.approx(reference, rel=1e-9)
    # RMB (p = 10) and FEM (10 elements) approach it from below and above within 0.1 %.
    assert list(ns["rmb"].lam) == pytest.approx(reference, rel=1e-3)
    assert list(ns["fem"].lam) == pytest.approx(reference, rel=1e-3)
    assert ns["f1_closed_form"] == pytest.approx(float(ns["exact"].frequency[0]), rel=1e-9)


def test_tip_mass_matches_the_transfer_matrix() -> None:
    ns = run_example("tip_mass")
    reference = transfer_lambdas(ns["beam"], 3)
    assert list(ns["exact"].lam) == pytest.approx(reference, rel=1e-9)
    assert list(ns["without_mass"].lam) == pytest.approx(transfer_lambdas(ns["bare"], 3),
                                                         rel=1e-9)
    assert all(ns["exact"].lam < ns["without_mass"].lam)  # a mass lowers every frequency
    assert list(ns["rmb"].lam) == pytest.approx(reference, rel=1e-3)


def test_clamped_clamped_matches_the_transfer_matrix() -> None:
    ns = run_example("clamped_clamped")
    reference = transfer_lambdas(ns["beam"], 4)
    assert list(ns["lam"]) == pytest.approx(reference, rel=1e-9)
    assert list(ns["rmb"].lam) == pytest.approx(reference, rel=1e-3)
    assert list(ns["fem"].lam) == pytest.approx(reference, rel=1e-3)


def test_convergence_shows_fourth_order_finite_elements() -> None:
    ns = run_example("convergence")
    assert list(ns["fem_order"]) == pytest.approx([4.0, 4.0, 4.0], abs=0.1)
    # The RMB rows p = 1, 2 are the paper's Table 1.
    rmb = ns["rmb"]
    assert list(rmb.lam[0]) == pytest.approx([2.50875, 4.41772, 5.75408], abs=HALF_UNIT_5)
    assert list(rmb.lam[1]) == pytest.approx([2.50994, 4.44279, 5.81369], abs=HALF_UNIT_5)
