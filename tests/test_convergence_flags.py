"""Richardson rows flag the modes that do not converge; a study's cost is bounded.

References: the exact solution (dynamic stiffness) of each beam, the paper's Table 1
(orders 3 of the RMB, Salinic & Nikolic 2013), the theory of Hermite elements (omega^2
error ~ h^4 consistent, h^2 lumped) and of Simpson's rule (order 4).
"""

from __future__ import annotations

import itertools
import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from stepbeam import STEEL, Beam, BeamError, Circle, PointMass, Segment, load_beam, paper_beam
from stepbeam.cli import main
from stepbeam.study.convergence import (
    MAX_STUDY_DOFS,
    THEORETICAL_ORDER,
    ConvergenceStudy,
    convergence_study,
    mirror_symmetric,
)

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"

KINDS = ("clamped", "pinned", "free", "sliding")


def _synthetic(lam: list[list[float]], exact: list[float] | None) -> ConvergenceStudy:
    return ConvergenceStudy(
        beam=paper_beam(), method="rmb", divisions=np.array([1, 2, 3]), lam=np.array(lam),
        degrees_of_freedom=np.array([24, 48, 72]), times=np.zeros(3),
        exact=None if exact is None else np.array(exact),
        row_options=({"disposition": "paper"},) * 3,
    )


def test_a_diverging_mode_is_flagged_and_a_converging_one_is_not() -> None:
    # mode 1: error 1e-3 p^-3 (order 3); mode 2: the divergence (+1.2 %, +6.9 %)
    exact = [2.0, 4.0]
    lam = [[2.0 * (1 + 1e-3 / p**3), 4.0 * (1 + e)] for p, e in zip((1, 2, 3), (0.001, 0.012, 0.069), strict=True)]
    study = _synthetic(lam, exact)
    assert study.observed_order == pytest.approx([3.0, np.log(0.012 / 0.069) / np.log(1.5)])
    flags = study.richardson_flags
    assert flags is not None and flags[0] is None
    assert flags[1] is not None and "not within 1 of the theoretical order 3" in flags[1]
    assert study.to_dict()["richardson"]["flagged"] == list(flags)


def test_without_the_exact_values_the_jump_criterion_still_holds() -> None:
    study = ConvergenceStudy(
        beam=paper_beam(), method="rmb", divisions=np.array([100, 110, 121]),
        lam=np.array([[1.0 + 1e3 / p**3] for p in (100, 110, 121)]),
        degrees_of_freedom=np.array([1, 2, 3]), times=np.zeros(3), exact=None,
    )
    # order 3 from differences, but 1.1^3 - 1 = 0.33 < 1: the extrapolation leaps
    assert study.richardson_flags == ("the extrapolation moves more than the last difference",)


def test_without_the_exact_values_any_steps_give_the_order() -> None:
    """lambda = 2 + 0.1 p^-3 and 4 - 0.3 p^-4.5 at p = 1, 2, 3 (steps not in a constant
    ratio): the orders from the rows' differences are 3 and 4.5; at p = 1, 2, 4 the
    closed form log(d1 / d2) / log 2 gives the same."""
    for steps in ((1, 2, 3), (1, 2, 4)):
        lam = [[2.0 + 0.1 * p**-3.0, 4.0 - 0.3 * p**-4.5] for p in steps]
        study = ConvergenceStudy(
            beam=paper_beam(), method="rmb", divisions=np.array(steps), lam=np.array(lam),
            degrees_of_freedom=np.array([24, 48, 72]), times=np.zeros(3), exact=None,
            row_options=({"disposition": "paper"},) * 3,
        )
        np.testing.assert_allclose(study.observed_order, [3.0, 4.5], rtol=1e-9)


def test_table1_stays_unflagged(capsys: pytest.CaptureFixture[str]) -> None:
    study = convergence_study(paper_beam(), "rmb", 3, divisions=[1, 2, 3])
    assert study.richardson_flags == (None, None, None)
    assert study.richardson_order == 3


def test_mode_5_of_the_paper_beam_with_simpson_is_flagged(capsys: pytest.CaptureFixture[str]) -> None:
    # observed 7.39 against order 4: its Richardson value (-0.054 %) is worse than the row
    assert main(["convergence", "--modes", "5", "--disposition", "simpson"]) == 0
    out = capsys.readouterr().out
    assert "* mode 5: no Richardson value: observed order 7.39" in out
    assert "* mode 1" not in out
    rich = [line for line in out.splitlines() if line.startswith("Richardson ")][0]
    assert rich.count("n/a *") == 2  # modes 2 and 5
    assert main(["convergence", "--modes", "5", "--disposition", "simpson", "--format", "json"]) == 0
    data = json.loads(capsys.readouterr().out)
    flagged = data["richardson"]["flagged"]
    assert flagged[0] is None and flagged[4].startswith("observed order 7.39")
    assert data["theoretical_order"] == 4


@pytest.mark.slow
@pytest.mark.parametrize(("left", "right"), list(itertools.product(KINDS, KINDS)))
def test_theoretical_orders_hold_on_every_support_pair(left: str, right: str) -> None:
    beam = paper_beam().with_supports(left, right)
    for method, name, value in (("rmb", "disposition", "paper"), ("rmb", "disposition", "simpson"),
                                ("fem", "mass", "consistent"), ("fem", "mass", "lumped")):
        rows = {"divisions" if method == "rmb" else "elements": [8, 16, 32]}
        study = convergence_study(beam, method, 3, **rows, **{name: value})
        # the lowest elastic mode (higher ones may be pre-asymptotic, as sliding-sliding
        # mode 3 with Simpson's disposition: 0.78, which the flags then report)
        first = study.observed_order[np.isfinite(study.observed_order)][0]
        assert first == pytest.approx(THEORETICAL_ORDER[(method, value)], abs=0.4)


def test_a_mirror_symmetric_beam_converges_at_order_4_and_is_not_flagged() -> None:
    """The paper's disposition on beams that are their own mirror image: the leading
    error, odd under x -> L - x, cancels (docs/rmb.md, section 8), so the order is 4, not
    3, and the Richardson rows extrapolate with 4: unflagged and closer to the exact
    values than the finest rows. The same beams cut asymmetrically keep order 3."""
    shaft = load_beam(EXAMPLES / "shaft.toml")  # bearings, a disc at mid-span
    steps = [Segment(0.3, Circle(0.03), STEEL), Segment(0.5, Circle(0.05), STEEL),
             Segment(0.3, Circle(0.03), STEEL)]
    clamped = Beam(steps, "clamped", "clamped")
    for beam in (shaft, clamped):
        assert mirror_symmetric(beam)
        study = convergence_study(beam, "rmb", 3, divisions=[2, 4, 8, 16])
        assert study.theoretical_order == 4
        np.testing.assert_allclose(study.observed_order_finest, 4.0, atol=0.2)
        assert study.richardson_flags == (None, None, None)
        assert study.exact is not None and study.richardson is not None
        assert np.all(np.abs(study.richardson - study.exact)
                      < np.abs(study.lam[-1] - study.exact))
    lopsided = Beam([*steps[:2], Segment(0.4, Circle(0.035), STEEL)], "clamped", "clamped")
    assert not mirror_symmetric(lopsided)
    assert not mirror_symmetric(replace(clamped, gravity=9.81))
    assert not mirror_symmetric(clamped.with_supports("clamped", "pinned"))
    assert not mirror_symmetric(replace(clamped, masses=(PointMass(0.5, 1.0),)))
    assert mirror_symmetric(replace(clamped, masses=(PointMass(0.55, 1.0),)))
    study = convergence_study(lopsided, "rmb", 2, divisions=[4, 8, 16])
    assert study.theoretical_order == 3
    np.testing.assert_allclose(study.observed_order_finest, 3.0, atol=0.2)


def test_an_unbounded_study_is_refused_before_it_runs(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(BeamError, match="MAX_STUDY_DOFS"):
        convergence_study(paper_beam(), "rmb", 3, divisions=range(1, 100001))
    with pytest.raises(SystemExit) as stop:  # too many values: argparse refuses the list
        main(["convergence", "--divisions", "1-100000"])
    assert stop.value.code == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
    assert main(["convergence", "--divisions", "400000,500000,600000"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and f"{MAX_STUDY_DOFS:.3g}" in err
