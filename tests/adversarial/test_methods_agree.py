"""Random stepped beams: the three methods agree to their stated accuracy, or warn.

The exact method (dynamic stiffness + Wittrick-Williams, relative accuracy 1e-12) is the
reference. FEM (consistent mass, error of omega ~ h^4) and RMB (formulation "fast",
paper's disposition, error ~ p^-3) are each run at three resolutions, n, 2n and 4n,
chosen so that the coarsest resolves the local wavelength of every requested mode
(beta_i h_i <= 0.5 with beta_i = (omega^2 rho A_i / E I_i)^(1/4)); cases beyond the size
budget are discarded, not loosened. Where a mode's observed order between the three lies
within 1 of the theoretical q (the criterion of the convergence studies), the asymptotic
error of the finest result is |f(4n) - f(2n)| / (2^q - 1) (Richardson); outside that
range (pre-asymptotic: at a stiffness contrast the error may still change sign between
the coarser rows) no extrapolation is trusted and the bound is the last difference
|f(4n) - f(2n)| itself. Either must bound the actual error to a factor S = 3, plus a
floor of 1e-9 relative (the rounding level at which RMB warns; far above the exact
method's 1e-12). A method may instead say, in ``info.warnings``, that its result is worse,
or refuse with a `SolverError` that names the relative error it would reach. Consistent-mass FEM is a
Rayleigh-Ritz method: its frequencies are upper bounds of the exact ones.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from adv_strategies import random_beams
from hypothesis import HealthCheck, assume, given, note, settings
from hypothesis import strategies as st

from stepbeam import Beam, modal_analysis
from stepbeam.errors import SolverError

SAFETY = 3.0
FLOOR = 1e-9
BETA_H = 0.5
MAX_FEM = 200  # elements per segment (coarse)
MAX_RMB = 60  # divisions per piece (coarse)

# the always-on subset runs a fixed sequence of examples everywhere (the default run must
# not fail at random); the slow test explores new ones (derandomized only under CI)
QUICK = settings(
    max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow],
    derandomize=True, database=None,
)
BIG = settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _resolution(beam: Beam, omega_max: float) -> float:
    """max_i beta_i L_i over the pieces the methods use (segments split at attachments)."""
    pieces = beam.split_at_attachments().segments
    return max(
        (omega_max**2 * s.mass_per_length / s.bending_stiffness) ** 0.25 * s.length for s in pieces
    )


def _check(beam: Beam, exact, method: str, order: int, key: str, n: int, **options) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            rows = [modal_analysis(beam, method, exact.n_modes, **{key: n * 2**j}, **options)
                    for j in range(3)]
        except SolverError as refusal:
            # the method refuses, naming the relative error it would reach (RMB's force
            # method on a stiffness contrast of 1e8 between supported parts, FEM's
            # support system near a mechanism): a stronger form of the warning below
            note(f"{method}: {refusal}")
            assert "relative" in str(refusal), refusal
            return
    coarse, middle, fine = rows
    note(f"{method}: {[r.omega for r in rows]}, warnings {fine.info.warnings}")
    assert np.array_equal(fine.rigid, exact.rigid), (fine.rigid, exact.rigid)
    if fine.info.warnings:
        return  # the method says its result is worse than asked
    elastic = ~exact.rigid
    ref = exact.omega[elastic]
    last = np.abs(fine.omega - middle.omega)[elastic]
    before = np.abs(middle.omega - coarse.omega)[elastic]
    with np.errstate(divide="ignore", invalid="ignore"):
        observed = np.log2(before / last)
    asymptotic = np.abs(observed - order) <= 1.0
    estimate = np.where(asymptotic, last / (2.0**order - 1), last)
    error = np.abs(fine.omega[elastic] - ref)
    bound = SAFETY * estimate + FLOOR * ref
    assert np.all(error <= bound), (method, error / ref, bound / ref)
    if method == "fem":
        assert np.all(fine.omega[elastic] >= ref * (1 - FLOOR)), "FEM below exact"


def _agree(beam: Beam, n_modes: int) -> None:
    note(repr(beam))
    exact = modal_analysis(beam, "exact", n_modes)
    assert not exact.info.warnings, exact.info.warnings
    omega_max = float(exact.omega.max())
    assume(omega_max > 0)
    reach = _resolution(beam, omega_max)
    elements = max(4, math.ceil(reach / BETA_H))
    divisions = max(2, math.ceil(reach / BETA_H))
    assume(elements <= MAX_FEM and divisions <= MAX_RMB)
    _check(beam, exact, "fem", 4, "elements", elements)
    _check(beam, exact, "rmb", 3, "divisions", divisions, formulation="fast")


@QUICK
@given(beam=random_beams(max_segments=4), n_modes=st.integers(1, 3))
def test_methods_agree_quick(beam, n_modes):
    _agree(beam, n_modes)


@pytest.mark.slow
@BIG
@given(beam=random_beams(), n_modes=st.integers(1, 4))
def test_methods_agree(beam, n_modes):
    _agree(beam, n_modes)
