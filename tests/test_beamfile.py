"""Beam files: the documented layout is read; bad files give one clear line."""

from __future__ import annotations

import math

import pytest

from stepbeam import BeamError, beam_to_toml, load_beam, paper_beam
from stepbeam.beamfile import beam_from_dict

LAYOUT = """
title = "Three-stepped cantilever (Salinic & Nikolic 2013)"
[material]                     # default for every segment
youngs_modulus = 2.068e11      # Pa
density = 7850.0               # kg/m^3
[supports]
left = "clamped"
right = "free"
[[segments]]
length = 0.5
section = { shape = "circle", diameter = 0.03 }
[[segments]]
length = 0.6
section = { shape = "tube", outer_diameter = 0.03, inner_diameter = 0.01 }
youngs_modulus = 7.0e10
density = 2700.0
[[segments]]
length = 0.5
section = { shape = "rectangle", width = 0.02, height = 0.01 }
[[segments]]
length = 0.4
section = { area = 1e-5, second_moment = 1e-10 }
[[masses]]
position = 2.0
mass = 0.5
rotary_inertia = 0.0
[[springs]]
position = 1.1
translational = inf
rotational = 0.0
"""


def write(tmp_path, text, name="beam.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_documented_layout(tmp_path):
    beam = load_beam(write(tmp_path, LAYOUT))
    assert beam.n_segments == 4 and beam.length == pytest.approx(2.0)
    assert beam.segments[1].material.youngs_modulus == 7.0e10
    assert beam.segments[2].section.second_moment == pytest.approx(0.02 * 0.01**3 / 12)
    assert beam.masses[0].mass == 0.5
    assert math.isinf(beam.springs[0].translational)
    assert load_beam(write(tmp_path, beam_to_toml(beam), "again.toml")) == beam


def test_paper_beam_is_built_in():
    beam = paper_beam()
    d = [s.section.diameter for s in beam.segments]
    assert d == pytest.approx([0.03, 0.024, 0.0195, 0.0075])
    assert [s.length for s in beam.segments] == pytest.approx([0.5, 0.6, 0.5, 0.4])
    assert (beam.left.kind, beam.right.kind) == ("clamped", "free")


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("length = 0.5", "length = -0.5"), "segment 1: length must be a finite number > 0 [m], got -0.5"),
        (("length = 0.6", "length = nan"), "segment 2: length must be a finite number > 0 [m], got nan"),
        (('left = "clamped"', 'left = "hinged"'), "supports.left: must be clamped | pinned | free"),
        (('right = "free"\n', ""), "supports: missing key 'right'"),
        (("length = 0.4\n", "lenght = 0.4\n"), "segment 4: unknown key 'lenght'"),
        (('shape = "circle"', 'shape = "hexagon"'), "segment 1: section.shape: must be one of circle"),
        (("diameter = 0.03 }", "diameter = -0.03 }"), "segment 1: section: diameter must be a finite number > 0"),
        (("density = 7850.0 ", "density = 'heavy' "), "segment 1: density must be a finite number > 0 [kg/m^3], got 'heavy'"),
        (("position = 2.0", "position = 2.5"), "mass 1: position must lie on the beam"),
        (("translational = inf", "translational = -1.0"), "spring 1: translational must be a number >= 0"),
        (("[material]", "[materials]"), "beam file: unknown key 'materials'"),
    ],
)
def test_bad_files_name_field_and_value(tmp_path, edit, message):
    old, new = edit
    assert old in LAYOUT
    path = write(tmp_path, LAYOUT.replace(old, new, 1))
    with pytest.raises(BeamError) as info:
        load_beam(path)
    text = str(info.value)
    assert text.startswith(str(path) + ": ")
    assert message in text
    assert "\n" not in text


def test_not_toml(tmp_path):
    with pytest.raises(BeamError, match="not valid TOML"):
        load_beam(write(tmp_path, "this is [not toml"))
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe")
    with pytest.raises(BeamError, match="not a TOML beam file"):
        load_beam(binary)
    with pytest.raises(BeamError, match="cannot read beam file"):
        load_beam(tmp_path / "missing.toml")


def test_missing_material(tmp_path):
    text = LAYOUT.replace("youngs_modulus = 2.068e11      # Pa\n", "")
    with pytest.raises(BeamError, match="segment 1: missing key 'youngs_modulus'"):
        load_beam(write(tmp_path, text))


def test_no_segments():
    with pytest.raises(BeamError, match="at least one"):
        beam_from_dict({"supports": {"left": "clamped", "right": "free"}, "segments": []})
