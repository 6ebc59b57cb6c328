"""Each script in examples/ runs, and its key number agrees with an independent source.

Sources: the paper's Table 1 (Salinic & Nikolic 2013, 5 decimals; exact row from
Naguleswaran 2002); the closed-form frequency equation of a uniform cantilever; and,
for the stepped beams with a tip mass or clamped ends, the transfer-matrix frequency
equation solved with mpmath at 30 digits (tests/reference.py, pinned in
tests/data/reference_lambdas.json with the beams they belong to; checked against the
closed forms first); for finite elements, the order 4 of cubic Hermite elements (Strang & Fix,
An Analysis of the Finite Element Method, 1973, sec. 6.3).
"""

from __future__ import annotations

import math
import runpy
from pathlib import Path
from typing import Any

import pytest

from stepbeam import Beam

from reference import pinned_lambdas, roots

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
HALF_UNIT_5 = 0.5e-5 + 1e-12  # half a unit of the 5th decimal (the paper's digits)


def run_example(name: str) -> dict[str, Any]:
    """The module-level variables of examples/<name>.py (its __main__ part does not run)."""
    return runpy.run_path(str(EXAMPLES / f"{name}.py"), run_name="example")


# ---------------------------------------------------------------------------- reference
def test_the_transfer_matrix_reference_reproduces_the_closed_forms() -> None:
    """Uniform beams (cut into pieces): the closed forms to 12 digits."""
    from stepbeam import STEEL, Circle, PointMass, Segment

    pieces = [Segment(0.7, Circle(0.02), STEEL), Segment(0.8, Circle(0.02), STEEL)]
    for left, right in (("clamped", "free"), ("clamped", "clamped"), ("pinned", "sliding")):
        beam = Beam(pieces).with_supports(left, right)
        assert pinned_lambdas(f"uniform pieces {left}-{right}", beam, 3) == pytest.approx(
            roots(left, right, 3), rel=1e-12)
    # Uniform cantilever with a tip mass equal to the beam's: lambda_1 = 1.24792 (Blevins,
    # Formulas for Natural Frequency and Mode Shape, Table 8-8, 5 digits).
    beam = Beam(pieces, masses=[PointMass(1.5, sum(s.mass for s in pieces))])
    assert pinned_lambdas("uniform pieces with a tip mass", beam, 1)[0] == pytest.approx(
        1.24792, abs=0.5e-5)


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
    reference = pinned_lambdas("example tip_mass", ns["beam"], 3)
    assert list(ns["exact"].lam) == pytest.approx(reference, rel=1e-9)
    bare = pinned_lambdas("example tip_mass without the mass", ns["bare"], 3)
    assert list(ns["without_mass"].lam) == pytest.approx(bare, rel=1e-9)
    assert all(ns["exact"].lam < ns["without_mass"].lam)  # a mass lowers every frequency
    assert list(ns["rmb"].lam) == pytest.approx(reference, rel=1e-3)


def test_clamped_clamped_matches_the_transfer_matrix() -> None:
    ns = run_example("clamped_clamped")
    reference = pinned_lambdas("example clamped_clamped", ns["beam"], 4)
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
