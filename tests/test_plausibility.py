"""Plausibility warnings: valid input that is most likely a unit mistake, or outside
Euler-Bernoulli theory, is used as given with a warning naming the field, the value and
the likely mistake.

Sources: the unit definitions (1 MPa = 1e6 Pa, 1 t/mm^3 = 1e12 kg/m^3, 1 psi =
6894.757 Pa); the first Timoshenko correction of a pinned-pinned beam,
omega_T / omega_EB = 1 - 1/2 (n pi r / L)^2 (1 + E / (kappa G)) (e.g. Han, Benaroya & Wei,
J. Sound Vib. 225 (1999) 935), which is 1.2 % at L / d = 10 for steel (nu = 0.3,
kappa = 0.9); the wavenumber of a uniform beam, k = (omega^2 rho A / (E I))^(1/4), whose
pinned-pinned modes have k_n = n pi / L (half-wavelength L / n).
"""

from __future__ import annotations

import math
import re
import warnings
from dataclasses import replace
from pathlib import Path

import pytest

from stepbeam import Beam, BeamError, Circle, Material, Segment, modal_analysis
from stepbeam.beamfile import load_beam_file
from stepbeam.errors import PlausibilityWarning
from stepbeam.model import beam_warnings, mode_warnings
from stepbeam.units import UnitSystem

PAPER = Path(__file__).resolve().parent.parent / "src" / "stepbeam" / "data" / "salinic2013.toml"
EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def caught(path: Path) -> list[str]:
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        load_beam_file(path)
    return [str(w.message) for w in seen if issubclass(w.category, PlausibilityWarning)]


def edited(tmp_path: Path, *pairs: tuple[str, str]) -> Path:
    text = PAPER.read_text()
    for old, new in pairs:
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "beam.toml"
    path.write_text(text)
    return path


def test_plausible_files_give_no_warning():
    assert caught(PAPER) == []
    assert caught(EXAMPLES / "shaft_mm.toml") == []
    assert caught(EXAMPLES / "two_span.toml") == []


def test_youngs_modulus_in_mpa_in_an_si_file(tmp_path):
    texts = caught(edited(tmp_path, ("youngs_modulus = 2.068e11", "youngs_modulus = 206800")))
    assert len(texts) == 1
    assert texts[0].endswith(
        "beam.toml: segments 1-4: youngs_modulus = 206800 Pa is outside the range of "
        "engineering materials (1e+08 .. 1.2e+12 Pa): did you mean MPa? write youngs_modulus = "
        "\"206800 MPa\", or, if the whole file is in mm, N, t, declare [units] system = 'N-mm-t'"
    )


def test_youngs_modulus_in_gpa_and_density_in_g_per_cm3(tmp_path):
    texts = caught(edited(tmp_path, ("youngs_modulus = 2.068e11", "youngs_modulus = 206.8"),
                          ("density = 7850.0", "density = 7.85")))
    assert len(texts) == 2
    assert "youngs_modulus = 206.8 Pa is outside" in texts[0] and "did you mean GPa?" in texts[0]
    assert "density = 7.85 kg/m^3 is outside" in texts[1] and "did you mean g/cm^3?" in texts[1]


def test_values_beyond_the_model_s_range_are_refused_with_the_same_hint(tmp_path):
    with pytest.raises(BeamError, match=re.escape(
            "material: density must lie in the physically meaningful range 0.001 .. 1e6 "
            "[kg/m^3], got 7.85e-09: did you mean t/mm^3? write density = \"7.85e-09 t/mm^3\", "
            "or, if the whole file is in mm, N, t, declare [units] system = 'N-mm-t'")):
        load_beam_file(edited(tmp_path, ("density = 7850.0", "density = 7.85e-9")))
    path = tmp_path / "shaft.toml"
    path.write_text((EXAMPLES / "shaft_mm.toml").read_text().replace(
        "density = 7.85e-9 ", "density = 7850.0 "))
    with pytest.raises(BeamError, match=re.escape(
            "got 7850000000000000.0 (the file's 7850.0 t/mm^3): did you mean kg/m^3? write "
            "density = \"7850 kg/m^3\", or, if the whole file is in m, N, kg, declare [units] "
            "system = 'SI'")):
        load_beam_file(path)


def test_a_modulus_in_gpa_in_an_n_mm_t_file(tmp_path):
    path = tmp_path / "shaft.toml"
    path.write_text((EXAMPLES / "shaft_mm.toml").read_text().replace(
        "youngs_modulus = 210000.0 ", "youngs_modulus = 21 "))
    assert caught(path) == [
        f"{path}: segments 1-3: youngs_modulus = 21 N/mm^2 is outside the range of "
        "engineering materials (1e+08 .. 1.2e+12 Pa): did you mean GPa? write youngs_modulus = "
        "\"21 GPa\""
    ]


def test_diameter_in_mm_with_lengths_in_m(tmp_path):
    """The issue's example: diameter = 40 with lengths in m gave f1 = 278 725 Hz silently."""
    texts = caught(edited(tmp_path, ("diameter = 0.03 }", "diameter = 40 }")))
    assert len(texts) == 1
    assert texts[0].endswith(
        "segment 1: section depth 40 m is larger than the beam's length 2 m: were the section "
        "dimensions meant in mm? write them with their unit (diameter = \"40 mm\") or declare "
        "[units] length = \"mm\" for the whole file"
    )


def test_a_stubby_segment_names_its_slenderness():
    steel = Material(2.1e11, 7850.0)
    beam = Beam([Segment(1.0, Circle(0.05), steel), Segment(0.2, Circle(0.05), steel)])
    texts = beam_warnings(beam, UnitSystem.named("N-mm-t"))
    assert texts == [
        "segment 2: length/depth = 4 (200 mm / 50 mm) is below 10: shear deformation and rotary "
        "inertia of the section may change the frequencies by about 1 % or more; "
        "theory = 'timoshenko' models them ([model] theory in a beam file, --theory on the "
        "command line)"
    ]
    # the rule's 1 %: the first Timoshenko correction at L / d = 10, steel, circle
    r_over_l = 1 / 40  # r = d / 4, L = 10 d
    correction = 0.5 * (math.pi * r_over_l) ** 2 * (1 + 2 * 1.3 / 0.9)
    assert correction == pytest.approx(0.012, abs=0.0005)


def test_modes_shorter_than_the_depth():
    """Pinned-pinned uniform beam: mode n has half-wavelength L / n exactly."""
    steel = Material(2.1e11, 7850.0)
    beam = Beam([Segment(1.0, Circle(0.095), steel)], "pinned", "pinned")
    omega = modal_analysis(beam, "exact", 12).omega
    texts = mode_warnings(beam, omega)
    # L / n < d = 0.095 from n = 11 on
    assert len(texts) == 1
    assert texts[0].startswith("mode 11 (f = ")
    assert "(also modes 12): its half-wavelength in segment 1, 0.0909 m, is shorter than the " \
           "section's depth 0.095 m" in texts[0]
    assert mode_warnings(beam, omega[:10]) == []


def test_weight_carried_at_a_free_end_of_a_supported_beam_is_flagged() -> None:
    """Gravity towards the free end of a cantilever: by default that end carries the
    weight (compression), where a hanging beam is in tension from its support."""
    from stepbeam import STEEL, Beam, Circle, PointMass, Segment

    segment = Segment(2.0, Circle(0.02), STEEL)
    hanging = Beam([segment], left="clamped", right="free", gravity=9.81,
                   gravity_direction="to_right", masses=[PointMass(2.0, 50.0)])
    (text,) = beam_warnings(hanging)
    assert text.startswith("gravity: the weight is carried at the right end")
    assert 'axial_support = "left"' in text
    assert hanging.axial_force(1.0) < 0.0  # the default: compression, as the text says
    held = replace(hanging, axial_support="left")
    assert beam_warnings(held) == [] and held.axial_force(1.0) > 0.0  # tension from the clamp
    standing = replace(hanging, gravity_direction="to_left")  # the weight on the clamp
    assert beam_warnings(standing) == []
    free_free = hanging.with_supports("free", "free")  # nothing else could carry it
    assert beam_warnings(free_free) == []


def test_many_stubby_segments_are_one_warning() -> None:
    """A slender beam cut into 10 000 pieces of 1 mm (each below length/depth 10) gave
    10 000 warnings; more than three stubby segments are named in one, in runs."""
    from stepbeam import STEEL

    pieces = Beam([Segment(0.001, Circle(0.02), STEEL)] * 10_000)
    (text,) = beam_warnings(pieces)
    assert text.startswith("segments 1-10000: length/depth from 0.05 to 0.05 is below 10")
    three = Beam([Segment(0.1, Circle(0.02), STEEL)] * 3 + [Segment(1.0, Circle(0.02), STEEL)])
    assert [t.split(":")[0] for t in beam_warnings(three)] == [
        "segment 1", "segment 2", "segment 3"]
