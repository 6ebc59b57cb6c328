"""Beams on which the exact method failed, found by random search (hypothesis strategies
of tests/test_exact_properties.py and tests/adversarial/adv_strategies.py, with loads).

Sources: Hermite finite elements (`method="fem"`, 800 elements, whose agreement with
the exact frequencies of these beams is below 1e-9 for the modes checked; the finer
meshes 200 / 400 / 800 agree with each other to that), and the Euler-Bernoulli path of
the exact method (members of `.member`, its own transfer form) for the loaded path on a
foundation of 1e-30 N/m^2 (a relative change of omega^2 below 1e-30).
Inputs in full precision (the failures depend on the last digits of nothing here, but
they are the ones found).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import replace

import numpy as np
import pytest

from stepbeam import (
    Beam,
    Circle,
    Material,
    PointMass,
    Segment,
    Spring,
    Support,
    buckling_analysis,
    modal_analysis,
)
from stepbeam.errors import BeamError
from stepbeam.methods.exact.sweep import build_chain, count_trials, sweep

STEEL = Material(2.1e11, 7850.0)


def steel_beam(segments, **parts) -> Beam:  # type: ignore[no-untyped-def]
    """Segments (length [m], diameter [m], axial force [N], Winkler modulus [N/m^2])."""
    return Beam(
        [Segment(length, Circle(d), STEEL, axial_force=n, foundation=k)
         for length, d, n, k in segments],
        **parts,
    )


def omega(beam: Beam, method: str = "exact", **options: int) -> np.ndarray:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return modal_analysis(beam, method, 6, **options).omega


# Loaded members 1e-5 m long next to 1 m ones: the count's stiffness form cancelled all
# digits of the condensed stiffness (was: "bisection on the Wittrick-Williams count did
# not converge"); loaded members short at the trial now take the transfer form. (As
# found it also had loads of 1e-316 .. 1e-101, now refused by the range check, see
# test_loads_far_below_the_stiffness_are_refused; the failure did not depend on them.)
SHORT_LOADED = steel_beam(
    [
        (1.7433578210418893e-05, 0.003, 0.0, 0.0),
        (6.223861680551462e-05, 0.03, 3.3648061451135275e-06, 0.0),
        (0.9381954624987275, 0.013924766500838338, 0.0, 0.0023606852316423095),
        (0.1, 0.03, 0.0, 0.0016878642792796663),
        (0.06120081895441022, 0.000681810976244648, -7.393786481107376e-08, 0.0),
        (0.006161052447571494, 0.00016168846280822978, 2.940840789547977e-07, 0.0),
        (7.603490907545858e-06, 0.03, 0.0, 0.0),
    ],
    left=Support(0.0, math.inf),
    right=Support(5.21265117467157e-06, 0.0766497114042422),
    masses=[PointMass(0.3622745928577867, 0.1303886798329481, 0.0),
            PointMass(0.7590480104073468, 0.006921792078663819, 0.0)],
    springs=[Spring(0.12548496223074207, math.inf, 0.0)],
)

# Unloaded, at most 12 members: the one-path count (`.sweep.count_trials`) was taken at a
# rating of 7e-4 / eps and was wrong by one; mode 1 came out 41% off (ONE_PATH_WRONG,
# no warning) and modes 1, 3, 4, 5 wrong (ONE_PATH_WRONG_2).
ONE_PATH_WRONG = steel_beam(
    [
        (0.00015657928926664287, 0.001819503106072417, 0.0, 0.0),
        (0.15695005301134832, 0.029999995882657286, 0.0, 0.0),
        (0.9999998627552429, 8.808710997157242e-05, 0.0, 0.0),
        (0.31622776601683794, 0.029999999930922446, 0.0, 0.0),
        (0.0015976876834876198, 0.029999309232424887, 0.0, 0.0),
        (2.1889352578125116e-05, 0.006048904225614649, 0.0, 0.0),
        (0.14960831547109404, 0.03, 0.0, 0.0),
    ],
    left=Support(math.inf, 0.0),
    right=Support(3.997135262031525e-10, 0.0),
    masses=[PointMass(0.022184531693350662, 3.464660012084828, 0.0),
            PointMass(1.6245621535798556, 3.464660012084828, 0.0)],
)
ONE_PATH_WRONG_2 = steel_beam(
    [
        (0.1, 0.03, 0.0, 0.0),
        (0.15019260268163, 0.0010920793797697585, 0.0, 0.0),
        (0.1, 0.009486832980505138, 0.0, 0.0),
        (1.0, 3.1346524200773345e-05, 0.0, 0.0),
        (8.073575628114839e-05, 0.028929481423631165, 0.0, 0.0),
        (0.0018329353149046904, 3.822291572982144e-05, 0.0, 0.0),
    ],
    left=Support(math.inf, 0.0),
    right=Support(3.5803600503558476e-06, 1.6039256742530318e-08),
    masses=[PointMass(0.7388011845494074, 9.697949084671194, 0.0017151036163778005),
            PointMass(1.2220140356148834, 0.5188934095758673, 0.00018786236060601823)],
    springs=[Spring(1.352106273744269e-05, 1.3846668327152438e-09, 0.0)],
)


def unloaded(beam: Beam) -> Beam:
    return replace(beam, segments=tuple(
        replace(s, axial_force=0.0, foundation=0.0) for s in beam.segments))


def test_short_loaded_members_solve() -> None:
    found = omega(SHORT_LOADED)  # raised SolverError
    assert np.all(np.isfinite(found)) and np.all(np.diff(found) > 0)
    # forces of 1e-6 N and foundations of 2e-3 N/m^2 shift omega by < 1e-6 relative
    np.testing.assert_allclose(found, omega(unloaded(SHORT_LOADED)), rtol=1e-6)


def test_short_loaded_members_count_as_euler_bernoulli_members() -> None:
    plain = unloaded(SHORT_LOADED)
    loaded = replace(plain, segments=tuple(replace(s, foundation=1e-30) for s in plain.segments))
    trials = np.geomspace(1e-3, 5e3, 40)
    np.testing.assert_array_equal(
        sweep(build_chain(loaded), trials).count, count_trials(build_chain(plain), trials).count
    )
    np.testing.assert_allclose(omega(loaded), omega(plain), rtol=1e-12)
    np.testing.assert_allclose(omega(plain), omega(plain, "fem", elements=800), rtol=2e-9)


def test_one_path_count_too_poor_is_not_taken() -> None:
    exact = omega(ONE_PATH_WRONG)
    fem = omega(ONE_PATH_WRONG, "fem", elements=800)
    np.testing.assert_allclose(exact[:3], fem[:3], rtol=2e-9)
    # below omega_1 = 8.6139e-6 rad/s (FEM) nothing is counted (the one path said 1)
    assert count_trials(build_chain(ONE_PATH_WRONG), np.array([5.12e-6])).count[0] == 0


def test_one_path_count_too_poor_is_not_taken_2() -> None:
    fem = omega(ONE_PATH_WRONG_2, "fem", elements=800)
    np.testing.assert_allclose(omega(ONE_PATH_WRONG_2), fem, rtol=1e-9)


def test_a_compression_too_weak_for_the_range_is_refused() -> None:
    """-6.5e-307 N: lambda_cr ~ 1e313 overflowed (OverflowError from Weyl's estimate)."""
    column = steel_beam([(1.0, 0.05, -6.5193416615164115e-307, 0.0)],
                        left="pinned", right="pinned")
    with pytest.raises(BeamError, match="compression is too weak"):
        buckling_analysis(column, "exact", 1)


@pytest.mark.parametrize("load", ["axial_force", "foundation", "foundation_shear"])
def test_loads_far_below_the_stiffness_are_refused(load: str) -> None:
    """Loads 1e-240 of the bending stiffness: this free-free beam was said to buckle
    (a tension, a foundation!), and a found one with a rigid support 1e-268 m from its
    end, restrained by them alone, had a mode at omega ~ 1e-112 rad/s without a finite
    shape (SolverError "non-finite null vector"); now refused as out of range."""
    value = {"axial_force": 1.3491648075561188e-244, "foundation": 4.307000904341742e-223,
             "foundation_shear": 1e-240}[load]
    beam = steel_beam([(0.5, 0.03, 0.0, 0.0), (0.5, 0.02, 0.0, 0.0)], left="free",
                      right="free")
    beam = beam.with_segment(1, **{load: value})
    with pytest.raises(BeamError, match=f"{load} l\\^. / E I = .* is outside the range"):
        modal_analysis(beam, "exact", 3)


def test_roots_to_the_last_digits():
    """Brent's last bracket is finished by its secant: the frequencies are the roots of
    the transfer determinant (mpmath, 60 digits, `tests/reference.py`) to a few ulps.
    Brent's best iterate alone was 1.1e-15 off on the paper's beam and 5.6e-14 on this
    20-segment cantilever, within the tolerance asked (1e-12) but short of what the
    determinant resolves."""
    from stepbeam import STEEL as steel
    from stepbeam import paper_beam

    from reference import refine_transfer_roots

    alternating = Beam([Segment(0.05, Circle(0.02 if i % 2 == 0 else 0.025), steel)
                        for i in range(20)])
    for beam in (paper_beam(), alternating):
        lam = modal_analysis(beam, "exact", 3).lam
        exact = refine_transfer_roots(beam, lam, dps=60)
        assert np.all(np.abs(lam / exact - 1.0) <= 8 * np.finfo(float).eps), lam / exact - 1.0
