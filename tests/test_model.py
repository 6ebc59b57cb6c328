"""The beam model: validation messages, immutability, derived beams.

Section properties against their textbook formulas (A = pi d^2/4, I = pi d^4/64;
A = b h, I = b h^3/12; Gere & Timoshenko, Mechanics of Materials, App. D).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from stepbeam import (
    Beam,
    BeamError,
    Circle,
    GenericSection,
    Material,
    PointMass,
    Rectangle,
    Segment,
    Spring,
    Support,
    Tube,
)

STEEL = Material(2.0e11, 7800.0)


def test_sections():
    assert Circle(0.03).area == pytest.approx(math.pi * 0.03**2 / 4, rel=1e-15)
    assert Circle(0.03).second_moment == pytest.approx(math.pi * 0.03**4 / 64, rel=1e-15)
    tube = Tube(0.05, 0.04)
    assert tube.second_moment == pytest.approx(math.pi * (0.05**4 - 0.04**4) / 64, rel=1e-15)
    assert Rectangle(0.02, 0.05).second_moment == pytest.approx(0.02 * 0.05**3 / 12, rel=1e-15)
    assert GenericSection(1e-4, 1e-8).depth == pytest.approx(math.sqrt(12e-8 / 1e-4))


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: Material(-1.0, 7800.0), "youngs_modulus must be a finite number > 0 [Pa], got -1.0"),
        (lambda: Material(2e11, float("nan")), "density must be a finite number > 0 [kg/m^3], got nan"),
        (lambda: Circle(0.0), "diameter must be a finite number > 0 [m], got 0.0"),
        (lambda: Tube(0.02, 0.03), "inner_diameter must be a finite number >= 0 and < outer"),
        (lambda: Rectangle("1", 2.0), "width must be a finite number > 0 [m], got '1'"),
        (lambda: Segment(-0.2, Circle(0.01), STEEL), "segment: length must be a finite number > 0 [m], got -0.2"),
        (lambda: Support(-5.0, 0.0), "translational must be a number >= 0 (or inf) [N/m], got -5.0"),
        (lambda: Support.from_name("hinged"), "support must be one of clamped, pinned, free, sliding"),
        (lambda: PointMass(0.5, -1.0), "mass: mass must be a finite number >= 0 [kg], got -1.0"),
        (lambda: Spring(0.5, float("nan")), "translational must be a number >= 0 (or inf)"),
        (lambda: Beam([]), "a beam needs at least one segment"),
        (lambda: Beam([Segment(1.0, Circle(0.01), STEEL)], masses=[PointMass(1.5, 1.0)]),
         r"mass 1: position must lie on the beam, 0 <= x <= 1 m, got 1.5"),
    ],
)
def test_validation_names_field_and_value(make, message):
    with pytest.raises(BeamError) as info:
        make()
    assert message in str(info.value)


def test_support_kinds():
    assert [Support.from_name(k).kind for k in ("clamped", "pinned", "free", "sliding")] == [
        "clamped", "pinned", "free", "sliding"]
    assert Support(math.inf, math.inf).kind == "clamped"
    assert Support(1e5, 0.0).kind == "elastic"
    assert str(Support(1e5, 2.0)) == "elastic(k_t=100000 N/m, k_r=2 N*m/rad)"


def test_model_objects_are_immutable(beam):
    with pytest.raises(dataclasses.FrozenInstanceError):
        beam.title = "x"  # type: ignore[misc]
    with pytest.raises(ValueError):
        beam.boundaries[0] = 1.0


def test_split_and_reverse_keep_the_beam(beam):
    split = beam.split_at([0.2, 1.3, 0.5])
    assert split.n_segments == beam.n_segments + 2
    assert split.length == pytest.approx(beam.length)
    assert split.segments[0].section == beam.segments[0].section
    rev = beam.reversed()
    assert rev.left.kind == "free" and rev.right.kind == "clamped"
    assert rev.segments[0] == beam.segments[-1]
    attached = dataclasses.replace(beam, masses=(PointMass(0.3, 1.0),), springs=(Spring(1.7, 10.0),))
    assert attached.reversed().masses[0].position == pytest.approx(1.7)
    assert attached.split_at_attachments().n_segments == beam.n_segments + 2


@pytest.mark.parametrize(
    ("left", "right", "count"),
    [("clamped", "free", 0), ("free", "free", 2), ("pinned", "free", 1), ("sliding", "free", 1),
     ("sliding", "sliding", 1), ("pinned", "pinned", 0), ("free", "sliding", 1)],
)
def test_rigid_body_modes(beam, left, right, count):
    assert len(beam.with_supports(left, right).rigid_body_modes()) == count


def test_frequency_coefficient_round_trip(beam):
    omega = np.array([10.0, 250.0])
    assert beam.omega_from_coefficient(beam.frequency_coefficient(omega)) == pytest.approx(omega)
    first = beam.segments[0]
    expected = (omega**2 * first.mass_per_length * beam.length**4 / first.bending_stiffness) ** 0.25
    assert beam.frequency_coefficient(omega) == pytest.approx(expected, rel=1e-14)
