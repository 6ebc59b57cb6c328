"""Units in beam files: the same shaft in SI, in mm, in N-mm-t, in US units and with unit
strings is the same beam, and gives the same frequencies.

Sources: the definitions of the units (1 in = 25.4 mm, 1 ft = 0.3048 m, 1 lb =
0.45359237 kg exactly, 1 lbf = 1 lb * 9.80665 m/s^2, NIST SP 811 appendix B); the SI
file is the reference of the others; the disc's mass and rotary inertia against the
solid cylinder's closed form m (3 R^2 + h^2) / 12 about a diameter.
"""

from __future__ import annotations

import math
import re
import warnings
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from stepbeam import BeamError, PointMass, modal_analysis
from stepbeam.beamfile import beam_and_units_from_dict, load_beam, load_beam_file
from stepbeam.units import FORCE_UNITS, LENGTH_UNITS, MASS_UNITS, UnitSystem, parse_quantity

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"

SI = """
title = "shaft"
[material]
youngs_modulus = 2.1e11
density = 7850.0
[supports]
left = "pinned"
right = { translational = 2e8, rotational = 500.0 }
[[segments]]
length = 0.3
section = { shape = "circle", diameter = 0.025 }
[[segments]]
length = 0.5
section = { shape = "tube", outer_diameter = 0.04, inner_diameter = 0.01 }
[[segments]]
length = 0.3
section = { shape = "rectangle", width = 0.03, height = 0.02 }
[[masses]]
position = 0.55
mass = 4.0
rotary_inertia = 0.0125
[[springs]]
position = 0.8
translational = 1e6
rotational = 2000.0
"""

MM = """
title = "shaft"
[units]
length = "mm"
[material]
youngs_modulus = 2.1e11
density = 7850.0
[supports]
left = "pinned"
right = { translational = 2e5, rotational = 500000.0 }
[[segments]]
length = 300
section = { shape = "circle", diameter = 25 }
[[segments]]
length = 500
section = { shape = "tube", outer_diameter = 40, inner_diameter = 10 }
[[segments]]
length = 300
section = { shape = "rectangle", width = 30, height = 20 }
[[masses]]
position = 550
mass = 4.0
rotary_inertia = 12500.0
[[springs]]
position = 800
translational = 1000.0
rotational = 2e6
"""
# with length in mm: E in N/mm^2, density in kg/mm^3, springs in N/mm and N*mm/rad,
# rotary inertia in kg*mm^2
MM = MM.replace("youngs_modulus = 2.1e11", "youngs_modulus = 2.1e5").replace(
    "density = 7850.0", "density = 7.85e-6")

NMMT = (
    MM.replace('length = "mm"', 'system = "N-mm-t"')
    .replace("density = 7.85e-6", "density = 7.85e-9")
    .replace("mass = 4.0", "mass = 0.004")
    .replace("rotary_inertia = 12500.0", "rotary_inertia = 12.5")
)

STRINGS = """
title = "shaft"
[material]
youngs_modulus = "210 GPa"
density = "7.85 g/cm^3"
[supports]
left = "pinned"
right = { translational = "200 kN/mm", rotational = "500 N*m/rad" }
[[segments]]
length = "300 mm"
section = { shape = "circle", diameter = "25 mm" }
[[segments]]
length = "50 cm"
section = { shape = "tube", outer_diameter = "40 mm", inner_diameter = "10 mm" }
[[segments]]
length = "0.3 m"
section = { shape = "rectangle", width = "3 cm", height = "20 mm" }
[[masses]]
position = "550 mm"
mass = "4 kg"
rotary_inertia = "125 kg*cm^2"
[[springs]]
position = "800 mm"
translational = "1 kN/mm"
rotational = "2 kN*m"
"""


def write(tmp_path: Path, text: str, name: str = "beam.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _us_text() -> str:
    """The SI shaft in inches, lbf, lb (values converted by the unit definitions)."""
    inch, lbf, lb = 0.0254, 0.45359237 * 9.80665, 0.45359237
    return f"""
title = "shaft"
[units]
system = "US"
[material]
youngs_modulus = {2.1e11 * inch**2 / lbf!r}
density = {7850.0 * inch**3 / lb!r}
[supports]
left = "pinned"
right = {{ translational = {2e8 * inch / lbf!r}, rotational = {500.0 / (lbf * inch)!r} }}
[[segments]]
length = {0.3 / inch!r}
section = {{ shape = "circle", diameter = {0.025 / inch!r} }}
[[segments]]
length = {0.5 / inch!r}
section = {{ shape = "tube", outer_diameter = {0.04 / inch!r}, inner_diameter = {0.01 / inch!r} }}
[[segments]]
length = {0.3 / inch!r}
section = {{ shape = "rectangle", width = {0.03 / inch!r}, height = {0.02 / inch!r} }}
[[masses]]
position = {0.55 / inch!r}
mass = {4.0 / lb!r}
rotary_inertia = {0.0125 / (lb * inch**2)!r}
[[springs]]
position = {0.8 / inch!r}
translational = {1e6 * inch / lbf!r}
rotational = {2000.0 / (lbf * inch)!r}
"""


def test_unit_definitions():
    assert LENGTH_UNITS["in"] == Fraction(254, 10000) and LENGTH_UNITS["ft"] == 12 * LENGTH_UNITS["in"]
    assert MASS_UNITS["lb"] == Fraction("0.45359237")
    assert FORCE_UNITS["lbf"] == MASS_UNITS["lb"] * Fraction("9.80665")
    nmmt = UnitSystem.named("N-mm-t")
    assert nmmt.to_si(210000.0, "stress") == 2.1e11  # MPa
    assert nmmt.to_si(7.85e-9, "density") == pytest.approx(7850.0, rel=1e-15)  # t/mm^3
    assert nmmt.factor("rotary_inertia") == 1e-3  # t*mm^2 = 1e3 kg * 1e-6 m^2
    assert nmmt.factor("rotational_stiffness") == 1e-3  # N*mm/rad
    assert UnitSystem.named("US").factor("stress") == pytest.approx(6894.757293168361, rel=1e-15)


@pytest.mark.parametrize("name", ["mm", "N-mm-t", "strings", "US"])
def test_the_same_shaft_in_any_units_is_the_same_beam(tmp_path, name):
    reference = load_beam(write(tmp_path, SI, "si.toml"))
    text = {"mm": MM, "N-mm-t": NMMT, "strings": STRINGS, "US": _us_text()}[name]
    beam = load_beam(write(tmp_path, text))
    for a, b in zip(beam.segments, reference.segments, strict=True):
        assert a.length == pytest.approx(b.length, rel=1e-15)
        assert a.section.area == pytest.approx(b.section.area, rel=1e-14)
        assert a.section.second_moment == pytest.approx(b.section.second_moment, rel=1e-14)
        assert a.material.youngs_modulus == pytest.approx(b.material.youngs_modulus, rel=1e-15)
        assert a.material.density == pytest.approx(b.material.density, rel=1e-15)
    for attr in ("position", "mass", "rotary_inertia"):
        assert getattr(beam.masses[0], attr) == pytest.approx(getattr(reference.masses[0], attr), rel=1e-15)
    for attr in ("position", "translational", "rotational"):
        assert getattr(beam.springs[0], attr) == pytest.approx(getattr(reference.springs[0], attr), rel=1e-15)
    assert beam.right.translational == pytest.approx(2e8, rel=1e-15)
    assert beam.right.rotational == pytest.approx(500.0, rel=1e-15)
    for method in ("exact", "fem"):
        ref = modal_analysis(reference, method, 5).omega
        assert modal_analysis(beam, method, 5).omega == pytest.approx(ref, rel=1e-12)


def test_declared_units_are_returned_beside_the_beam(tmp_path):
    beam, units = load_beam_file(write(tmp_path, NMMT))
    assert (units.length, units.force, units.mass) == ("mm", "N", "t")
    si_beam, si_units = load_beam_file(write(tmp_path, SI, "si.toml"))
    assert si_units.is_si
    # the units are not part of the beam: the two beams compare as their values do
    assert beam.title == si_beam.title and isinstance(beam, type(si_beam))
    assert beam_and_units_from_dict({"units": {"system": "US", "length": "ft"}, "supports": {
        "left": "clamped", "right": "free"}, "segments": [{"length": 1.0, "section": {
            "diameter": 0.1, "shape": "circle"}, "youngs_modulus": 1e9, "density": 1.0}]})[
        0].segments[0].length == 0.3048


def test_the_mm_example_matches_the_same_shaft_in_si_and_fem():
    from stepbeam import Beam, Circle, Material, Segment

    beam = load_beam(EXAMPLES / "shaft_mm.toml")
    steel = Material(2.1e11, 7850.0)
    si = Beam(
        [Segment(0.3, Circle(0.025), steel), Segment(0.5, Circle(0.04), steel),
         Segment(0.3, Circle(0.025), steel)],
        "pinned", "pinned",
        masses=[PointMass.disc(0.2, 0.02, 7850.0, position=0.55)],
        title=beam.title,
    )
    exact = modal_analysis(beam, "exact", 4).omega
    assert exact == pytest.approx(modal_analysis(si, "exact", 4).omega, rel=1e-12)
    # finite elements, an independent method (error O(h^4)): 7 significant digits
    assert modal_analysis(beam, "fem", 4, elements=80).omega == pytest.approx(exact, rel=1e-7)


@pytest.mark.parametrize(
    ("units", "edit", "message"),
    [
        ({"length": "furlong"}, None, "units: length must be one of 'm', 'mm'"),
        ({"system": "CGS"}, None, "units: system must be one of 'SI', 'N-mm-t', 'US', got 'CGS'"),
        ({"lenght": "mm"}, None, "units: unknown key 'lenght'"),
        ({}, ("length = 0.3\n", 'length = "300 MPa"\n'), "segment 1: length: '300 MPa' is not a length"),
        ({}, ("length = 0.3\n", 'length = "300 parsecs of"\n'), "segment 1: length: cannot read '300 parsecs of'"),
        ({}, ("length = 0.3\n", 'length = "300"\n'), "segment 1: length: write a number without quotes"),
        # a decimal comma: pint reads "1,2 m" as 12 m and "0,5 m" as 0 m
        ({}, ("length = 0.3\n", 'length = "0,3 m"\n'),
         "segment 1: length: a comma is not read in a number (write a decimal point"),
        ({}, ("length = 0.3\n", 'length = "1,2 m"\n'), "got '1,2 m'"),
        ("mm", ("length = 300\n", "length = -300\n"),
         "segment 1: length must be a finite number > 0 [m], got -0.3 (the file's -300.0 mm)"),
        ("mm", ("density = 7.85e-6", "density = 7850.0"),
         "material: density must lie in the physically meaningful range 0.001 .. 1e6 [kg/m^3], "
         "got 7850000000000.0 (the file's 7850.0 kg/mm^3)"),
    ],
)
def test_unit_errors_name_the_field_and_value(tmp_path, units, edit, message):
    text = SI
    if units == "mm":
        text, units = MM, {}
    if units:
        text = "[units]\n" + "".join(f'{k} = "{v}"\n' for k, v in units.items()) + text.replace(
            'title = "shaft"', "")
        text = 'title = "shaft"\n' + text
    if edit:
        text = text.replace(*edit)
    with pytest.raises(BeamError) as info:
        load_beam(write(tmp_path, text))
    assert message in str(info.value)
    assert "\n" not in str(info.value)


def test_a_word_is_still_refused_by_the_model(tmp_path):
    with pytest.raises(BeamError, match=r"density must be a finite number > 0 \[kg/m\^3\], got 'heavy'"):
        load_beam(write(tmp_path, SI.replace("density = 7850.0", "density = 'heavy'")))


def test_unit_strings_without_pint_give_one_line(monkeypatch):
    import builtins

    real = builtins.__import__

    def no_pint(name, *args, **kwargs):
        if name == "pint":
            raise ImportError(name)
        return real(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_pint)
    with pytest.raises(BeamError, match=r"^segment 1: length: values with units \('200 mm'\) need pint: "
                       r"pip install 'stepbeam\[units\]'$"):
        parse_quantity("200 mm", "length", "segment 1: length")
    assert math.isinf(parse_quantity("inf", "translational_stiffness", "spring 1"))


def test_disc_mass_and_rotary_inertia_against_the_cylinder_closed_form():
    D, d, t, rho = 0.2, 0.05, 0.03, 7850.0
    ring = PointMass.disc(D, t, rho, inner_diameter=d, position=0.1)

    def cylinder(diameter):  # solid cylinder about a diameter through its centre
        m = rho * math.pi * diameter**2 / 4 * t
        return m, m * (3 * (diameter / 2) ** 2 + t**2) / 12

    (m_out, j_out), (m_in, j_in) = cylinder(D), cylinder(d)
    assert ring.mass == pytest.approx(m_out - m_in, rel=1e-14)
    assert ring.rotary_inertia == pytest.approx(j_out - j_in, rel=1e-14)
    thin = PointMass.disc(D, 1e-9, rho, position=0.0)  # thin disc: m R^2 / 4
    assert thin.rotary_inertia == pytest.approx(thin.mass * (D / 2) ** 2 / 4, rel=1e-12)
    with pytest.raises(BeamError, match=r"mass: disc inner_diameter must be .* got 0.3"):
        PointMass.disc(D, t, rho, inner_diameter=0.3, position=0.0)


def test_disc_in_a_beam_file(tmp_path):
    text = SI.replace("mass = 4.0\nrotary_inertia = 0.0125",
                      "disc = { outer_diameter = 0.2, thickness = 0.02, inner_diameter = 0.04 }")
    beam = load_beam(write(tmp_path, text))
    expected = PointMass.disc(0.2, 0.02, 7850.0, inner_diameter=0.04, position=0.55)
    assert beam.masses[0] == expected
    # in mm, with its own density (aluminium, t/mm^3)
    nmmt = NMMT.replace(
        "mass = 0.004\nrotary_inertia = 12.5",
        "disc = { outer_diameter = 200, thickness = 20, density = 2.7e-9 }")
    disc = load_beam(write(tmp_path, nmmt, "mm.toml")).masses[0]
    alu = PointMass.disc(0.2, 0.02, 2700.0, position=0.55)
    assert disc.mass == pytest.approx(alu.mass, rel=1e-14)
    assert disc.rotary_inertia == pytest.approx(alu.rotary_inertia, rel=1e-14)
    for bad, message in (
        ("disc = { outer_diameter = 0.2, thickness = 0.02 }\nmass = 1.0",
         "mass 1: give either 'disc' or 'mass', not both"),
        ("disc = { outer_diameter = 0.2 }", "mass 1: disc: missing key 'thickness'"),
        ("disc = { outer_diameter = 0.2, thickness = -1.0 }",
         "mass 1: disc thickness must be a finite number > 0 [m], got -1.0"),
    ):
        with pytest.raises(BeamError, match=re.escape(message)):
            load_beam(write(tmp_path, SI.replace("mass = 4.0\nrotary_inertia = 0.0125", bad), "bad.toml"))


def test_beam_to_toml_writes_si(tmp_path):
    from stepbeam import beam_to_toml

    beam = load_beam(write(tmp_path, NMMT))
    text = beam_to_toml(beam)
    assert text.startswith("# units: SI") and "[units]" not in text
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert load_beam(write(tmp_path, text, "again.toml")) == beam
    assert np.isclose(beam.length, 1.1, rtol=1e-15)
