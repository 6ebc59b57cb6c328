"""The beam theory as part of the beam: materials, shear coefficients, beam files, CLI."""

from __future__ import annotations

import json
import math
import tomllib
import warnings

import pytest

from stepbeam import (
    Beam,
    Circle,
    GenericSection,
    Material,
    Rectangle,
    Segment,
    Tube,
    modal_analysis,
)
from stepbeam.beamfile import beam_from_dict, beam_to_toml, load_beam_file
from stepbeam.cli import main
from stepbeam.errors import BeamError, PlausibilityWarning
from stepbeam.model import beam_warnings, mode_warnings

STEEL = Material(2.1e11, 7850.0, poisson_ratio=0.3)
SHAFT = """
[model]
theory = "timoshenko"
[material]
youngs_modulus = 2.1e11
density = 7850.0
poisson_ratio = 0.3
[supports]
left = "pinned"
right = "pinned"
[[segments]]
length = 0.2
section = {shape = "circle", diameter = 0.04}
[[segments]]
length = 0.15
section = {shape = "circle", diameter = 0.03}
[[segments]]
length = 0.1
section = {shape = "circle", diameter = 0.02}
"""


def test_shear_modulus_from_poisson_ratio_and_agreement():
    # G = E / (2 (1 + nu)): 210 GPa, 0.3 -> 80.769... GPa
    assert STEEL.shear_modulus == pytest.approx(2.1e11 / 2.6, rel=1e-15)
    both = Material(2.1e11, 7850.0, 0.3, 2.1e11 / 2.6 * (1 + 5e-10))
    assert both.shear_modulus == pytest.approx(2.1e11 / 2.6, rel=1e-9)
    with pytest.raises(BeamError, match="shear_modulus .* and poisson_ratio 0.3 disagree"):
        Material(2.1e11, 7850.0, 0.3, 8.0e10)
    with pytest.raises(BeamError, match=r"poisson_ratio must be a finite number in \(-1, 0.5\]"):
        Material(2.1e11, 7850.0, poisson_ratio=0.7)
    only_g = Material(2.1e11, 7850.0, shear_modulus=2.1e11 / 2.6)
    assert only_g.poisson_ratio is None
    assert only_g.effective_poisson_ratio == pytest.approx(0.3, rel=1e-14)


def test_cowper_coefficients_of_the_shapes():
    # Cowper (1966), Table 1 at nu = 0.3: circle 6(1+nu)/(7+6nu), rectangle 10(1+nu)/(12+11nu)
    assert Segment(1.0, Circle(0.02), STEEL).shear_coefficient == pytest.approx(7.8 / 8.8, rel=1e-15)
    assert Segment(1.0, Rectangle(0.02, 0.04), STEEL).shear_coefficient == pytest.approx(
        13.0 / 15.3, rel=1e-15)
    m = 0.5
    q = (1 + m * m) ** 2
    tube = 6 * 1.3 * q / (8.8 * q + 23.6 * m * m)
    assert Segment(1.0, Tube(0.04, 0.02), STEEL).shear_coefficient == pytest.approx(tube, rel=1e-15)
    # a thin tube tends to Cowper's thin-walled value 2 (1 + nu) / (4 + 3 nu)
    assert Segment(1.0, Tube(0.04, 0.0399), STEEL).shear_coefficient == pytest.approx(
        2.6 / 4.9, rel=1e-4)
    # given: the coefficient, or the shear area
    assert Segment(1.0, Circle(0.02, shear_coefficient=0.9), STEEL).shear_coefficient == 0.9
    section = GenericSection(1e-4, 1e-9, shear_area=5e-5)
    assert Segment(1.0, section, STEEL).shear_coefficient == 0.5
    with pytest.raises(BeamError, match="shear_coefficient or shear_area, not both"):
        Circle(0.02, shear_coefficient=0.9, shear_area=1e-4)


def test_segment_shear_stiffness_and_rotary_inertia():
    seg = Segment(0.2, Circle(0.04), STEEL)
    area, inertia = math.pi * 0.04**2 / 4, math.pi * 0.04**4 / 64
    assert seg.shear_stiffness == pytest.approx(7.8 / 8.8 * 2.1e11 / 2.6 * area, rel=1e-14)
    assert seg.rotary_inertia_per_length == pytest.approx(7850.0 * inertia, rel=1e-14)


def test_timoshenko_needs_shear_data_and_names_the_segment():
    good = Segment(0.2, Circle(0.04), STEEL)
    with pytest.raises(BeamError, match="segment 2: .*shear_coefficient or shear_area"):
        Beam([good, Segment(0.2, GenericSection(1e-4, 1e-9), STEEL)], theory="timoshenko")
    with pytest.raises(BeamError, match="segment 1: .*poisson_ratio or shear_modulus"):
        Beam([Segment(0.2, Circle(0.04), Material(2.1e11, 7850.0))], theory="timoshenko")
    with pytest.raises(BeamError, match="theory: must be one of"):
        Beam([good], theory="timoshenko-ish")  # type: ignore[arg-type]
    # Rayleigh and Euler-Bernoulli need neither
    assert Beam([Segment(0.2, GenericSection(1e-4, 1e-9), Material(2e11, 7800.0))],
                theory="rayleigh").theory == "rayleigh"


def test_with_theory_and_with_material_rederive_g():
    beam = Beam([Segment(0.2, Circle(0.04), STEEL)], "pinned", "pinned")
    timo = beam.with_theory("timoshenko")
    assert (timo.theory, beam.theory) == ("timoshenko", "euler-bernoulli")
    softer = timo.with_material(0, youngs_modulus=1.3e11)
    assert softer.segments[0].material.shear_modulus == pytest.approx(1.3e11 / 2.6, rel=1e-15)


def test_beam_file_theory_poisson_and_segment_override():
    data = tomllib.loads(SHAFT)
    data["segments"][2]["shear_modulus"] = 7.0e10  # a segment's own G (and no nu)
    data["segments"][1]["section"]["shear_coefficient"] = 0.75
    beam = beam_from_dict(data)
    assert beam.theory == "timoshenko"
    assert beam.segments[0].material.poisson_ratio == 0.3
    assert beam.segments[2].material.shear_modulus == 7.0e10
    assert beam.segments[2].material.poisson_ratio is None
    assert beam.segments[1].shear_coefficient == 0.75
    assert beam_from_dict(tomllib.loads(beam_to_toml(beam))) == beam
    bad = tomllib.loads(SHAFT)
    bad["model"]["theory"] = "bernoulli"
    with pytest.raises(BeamError, match="model.theory: must be one of"):
        beam_from_dict(bad)
    bad = tomllib.loads(SHAFT)
    bad["material"]["shear_modulus"] = 9e10
    with pytest.raises(BeamError, match="disagree"):
        beam_from_dict(bad)
    generic = tomllib.loads(SHAFT)
    generic["segments"][0]["section"] = {"area": 1.2566e-3, "second_moment": 1.2566e-7}
    with pytest.raises(BeamError, match="segment 1: .*shear_coefficient or shear_area"):
        beam_from_dict(generic)


def test_methods_without_the_theory_refuse_it_in_one_line():
    beam = beam_from_dict(tomllib.loads(SHAFT))
    # every method models every theory now; the paper's literal formulation of RMB does not
    with pytest.raises(BeamError) as info:
        modal_analysis(beam, "rmb", 3, formulation="paper")
    assert str(info.value) == (
        "formulation 'paper' models Euler-Bernoulli beams only; use formulation='fast'"
    )


def test_slenderness_warning_suggests_timoshenko_and_is_silent_in_it():
    stubby = Beam([Segment(0.1, Circle(0.04), STEEL)], "pinned", "pinned")
    texts = beam_warnings(stubby)
    assert len(texts) == 1 and "theory = 'timoshenko' models them" in texts[0]
    assert beam_warnings(stubby.with_theory("rayleigh")) == texts  # shear still left out
    assert beam_warnings(stubby.with_theory("timoshenko")) == []
    assert mode_warnings(stubby.with_theory("timoshenko"), [1e6]) == []
    assert mode_warnings(stubby, [1e6])


def test_cli_theory_overrides_the_file(tmp_path, capsys):
    path = tmp_path / "shaft.toml"
    path.write_text(SHAFT.replace('theory = "timoshenko"', 'theory = "euler-bernoulli"'))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PlausibilityWarning)
        status = main(["solve", str(path), "--method", "fem", "--format", "json", "--modes", "2"])
        eb = json.loads(capsys.readouterr().out)
        status_t = main(["solve", str(path), "--method", "fem", "--format", "json", "--modes",
                         "2", "--theory", "timoshenko"])
        timo = json.loads(capsys.readouterr().out)
    assert status == status_t == 0
    f_eb = [m["omega"] for m in eb["modes"]]
    f_t = [m["omega"] for m in timo["modes"]]
    beam = load_beam_file(path, check=False)[0]
    assert beam.theory == "euler-bernoulli"
    expected = modal_analysis(beam.with_theory("timoshenko"), "fem", 2).omega
    assert f_t == pytest.approx(list(expected), rel=1e-12)
    assert all(t < e for t, e in zip(f_t, f_eb, strict=True))
    argv = ["solve", str(path), "--method", "rmb", "--formulation", "paper",
            "--theory", "timoshenko"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["stepbeam: error: formulation 'paper' models Euler-Bernoulli beams only; "
                   "use formulation='fast'"]  # and no slenderness warning: the solved beam is Timoshenko


def test_a_derived_shear_modulus_is_not_written():
    """E = 1 Pa, nu = 0.5 derive G = 1/3 Pa, below the range a given G must lie in:
    written with the file it could not be read back (found by the round-trip test)."""
    beam = Beam([Segment(1.0, Circle(0.01), Material(1.0, 1.0, poisson_ratio=0.5))])
    text = beam_to_toml(beam)
    assert "shear_modulus" not in text
    assert beam_from_dict(tomllib.loads(text)) == beam
    given = Beam([Segment(1.0, Circle(0.01), Material(2e11, 7850.0, 0.3, 2e11 / 2.6 * (1 + 1e-10)))])
    assert beam_from_dict(tomllib.loads(beam_to_toml(given))) == given


def test_a_method_without_a_theory_refuses_it_and_compare_leaves_it_out(monkeypatch):
    """The one registry (METHOD_THEORIES) drives the refusal and the comparison; every
    method models every theory today, so one is narrowed here."""
    import stepbeam.methods as methods
    import stepbeam.methods.rmb.method as rmb_method
    from stepbeam.study import compare_methods

    narrow = frozenset({"euler-bernoulli"})
    monkeypatch.setattr(rmb_method, "THEORIES", narrow)
    monkeypatch.setitem(methods.METHOD_THEORIES, "rmb", narrow)
    beam = beam_from_dict(tomllib.loads(SHAFT))
    with pytest.raises(BeamError) as info:
        modal_analysis(beam, "rmb", 3)
    assert str(info.value) == (
        "method 'rmb' does not model theory 'timoshenko' yet; use method='exact' or method='fem'"
    )
    comparison = compare_methods(beam, 2, elements=20)
    assert comparison.methods == ("exact", "fem")
    assert comparison.skipped == {"rmb": "does not model theory 'timoshenko'"}


def test_a_shear_modulus_below_a_third_of_e_asks_for_the_shear_coefficient() -> None:
    """G < E / 3 (wood, fibre composites) gives nu = E / (2 G) - 1 > 0.5, where Cowper's
    coefficient is not defined: the message says so (it was "segment 1: " and nothing)."""
    composite = Material(2.1e11, 7850.0, shear_modulus=1e10)
    with pytest.raises(BeamError) as info:
        Beam([Segment(1.0, Circle(0.02), composite)], theory="timoshenko")
    text = str(info.value)
    assert text.startswith("segment 1: the shear coefficient of a circle (Cowper 1966)")
    assert "shear_modulus = 1e+10 Pa" in text and "E / (2 G) - 1 = 9.5" in text
    given = Beam([Segment(1.0, Circle(0.02, shear_coefficient=0.9), composite)],
                 theory="timoshenko")
    assert given.segments[0].shear_stiffness == pytest.approx(0.9 * 1e10 * math.pi * 1e-4)
