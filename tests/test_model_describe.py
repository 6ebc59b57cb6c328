"""`Beam.describe()` lists every part of the beam: segments, masses, springs, supports.

Sources: A = pi d^2 / 4, I = pi d^4 / 64 of a circle; the disc's m = rho pi D^2 / 4 t.
"""

from __future__ import annotations

import math

from stepbeam import STEEL, Beam, Circle, PointMass, Segment, Spring, Support


def test_describe_lists_segments_masses_springs_and_supports():
    beam = Beam(
        [Segment(0.5, Circle(0.02), STEEL), Segment(0.5, Circle(0.01), STEEL)],
        "clamped", Support(1e5, 0.0),
        masses=[PointMass(1.0, 0.5, 1e-3)],
        springs=[Spring(0.5, math.inf, 0.0)],
        title="demo",
    )
    lines = beam.describe().splitlines()
    assert lines[0] == "title: demo"
    assert lines[1] == (
        f"segment 1: x = 0..0.5 m, A = {math.pi * 0.02**2 / 4:.6g} m^2, "
        f"I = {math.pi * 0.02**4 / 64:.6g} m^4, E = 2.068e+11 Pa, rho = 7850 kg/m^3"
    )
    assert lines[3] == "mass 1: x = 1 m, m = 0.5 kg, J = 0.001 kg*m^2"
    assert lines[4] == "spring 1: x = 0.5 m, k_t = inf N/m, k_r = 0 N*m/rad"
    assert lines[5] == "supports: left clamped, right elastic(k_t=100000 N/m, k_r=0 N*m/rad)"
    disc = PointMass.disc(0.1, 0.01, 7850.0, position=0.2)
    assert f"m = {7850.0 * math.pi * 0.1**2 / 4 * 0.01:.6g} kg" in Beam(
        [Segment(1.0, Circle(0.02), STEEL)], masses=[disc]).describe()
