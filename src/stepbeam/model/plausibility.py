"""Plausibility of a beam: valid input that is unlikely to be what was meant.

The model refuses what cannot be a beam (`stepbeam.model._checks.LIMITS`); these checks
warn about what can be one but most often is a unit mistake, or lies outside
Euler-Bernoulli theory. Each returns the texts of `stepbeam.errors.PlausibilityWarning`
(the beam is used as given); each text names the field, its value (in the units the
file was written in) and the likely mistake.

The rules
---------
- Young's modulus outside `YOUNGS_MODULUS_RANGE` (1e8 .. 1.2e12 Pa: from stiff
  polymers, a few tenths of a GPa, to diamond, about 1.1e12 Pa) or a density outside
  `DENSITY_RANGE` (100 .. 25 000 kg/m^3: from foams and light woods to osmium,
  22 590 kg/m^3). Rubber-like materials and aerogels lie outside on purpose: they
  are rarely modelled as Euler-Bernoulli beams. The text proposes the unit that
  brings the number to the nearest typical value (steel's 2e11 Pa, 7850 kg/m^3).
- A section deeper than the whole beam is long, or deeper than `MAX_DEPTH` (10 m):
  section dimensions written in mm in a file read in m.
- A segment with length / depth below `SLENDERNESS` (10): there shear deformation and
  rotary inertia of the section, which Euler-Bernoulli theory leaves out, may change
  the frequencies by about 1 % or more (for a pinned-pinned steel beam of circular
  section at length / diameter 10, Timoshenko theory lowers the first frequency by
  about 1.2 %: 1/2 (pi r / L)^2 (1 + E / (kappa G)) with r = d / 4, kappa = 0.9).
- Gravity whose weight, by default, is carried at the end it points to, where that end
  is free and the other is not: most often a beam hanging from the other end, whose
  weight puts it in tension (``axial_support`` names the carrying end).
- After a solve: a mode whose half-wavelength pi / k, with the segment wavenumber
  k = (omega^2 rho A / (E I))^(1/4), is shorter than the segment's depth.

The last two suggest ``theory = "timoshenko"`` and are silent when it is in use.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from ..units import UnitSystem
from .beam import Beam

__all__ = [
    "DENSITY_RANGE",
    "MAX_DEPTH",
    "SLENDERNESS",
    "YOUNGS_MODULUS_RANGE",
    "beam_warnings",
    "mode_warnings",
    "unit_hint",
]

#: Young's modulus of engineering materials [Pa]
YOUNGS_MODULUS_RANGE = (1e8, 1.2e12)
#: density of engineering materials [kg/m^3]
DENSITY_RANGE = (100.0, 25000.0)
#: below this length / depth a segment is stubby for Euler-Bernoulli theory [-]
SLENDERNESS = 10.0
#: a section deeper than this [m] is taken for a unit mistake
MAX_DEPTH = 10.0

_TIMOSHENKO = (
    "shear deformation and rotary inertia of the section may change the frequencies by "
    "about 1 % or more; theory = 'timoshenko' models them ([model] theory in a beam file, "
    "--theory on the command line)"
)

# (unit as written, its size in SI, a named system that uses it)
_CANDIDATES: dict[str, tuple[tuple[str, float, str | None], ...]] = {
    "stress": (
        ("Pa", 1.0, "SI"), ("kPa", 1e3, None), ("MPa", 1e6, "N-mm-t"), ("GPa", 1e9, None),
        ("psi", 6894.757293168361, "US"), ("ksi", 6894757.293168361, None),
    ),
    "density": (
        ("kg/m^3", 1.0, "SI"), ("g/cm^3", 1e3, None), ("t/mm^3", 1e12, "N-mm-t"),
        ("lb/in^3", 0.45359237 / 0.0254**3, "US"),
        ("lbf*s^2/in^4", 4.4482216152605 / 0.0254**4, None),
    ),
}
_TYPICAL = {"stress": 2.0e11, "density": 7850.0}
_RANGES = {"stress": YOUNGS_MODULUS_RANGE, "density": DENSITY_RANGE}
_FIELDS = {"stress": "youngs_modulus", "density": "density"}
_SI_NAMES = {"stress": "Pa", "density": "kg/m^3"}


def _unit(units: UnitSystem, kind: str) -> str:
    return _SI_NAMES[kind] if units.is_si else units.unit_name(kind)


def _numbers(items: list[int], word: str = "segment") -> str:
    """``"segment 3"``, ``"segments 1-4, 7"``: numbers in runs (ascending)."""
    return f"{word if len(items) == 1 else word + 's'} {_runs(items)}"


def _runs(items: list[int]) -> str:
    """Ascending numbers, runs of three or more written first-last: ``"1-4, 7, 9, 10"``."""
    parts: list[str] = []
    start = previous = None
    for item in [*items, None]:
        if item is not None and previous is not None and item == previous + 1:
            previous = item
            continue
        if start is not None:
            if start == previous:
                parts.append(str(start))
            elif previous == start + 1:
                parts += [str(start), str(previous)]
            else:
                parts.append(f"{start}-{previous}")
        start = previous = item
    return ", ".join(parts)


#: more stubby segments than this are named in one warning, not one each
_STUBBY_EACH = 3


def _material_text(kind: str, value: float, units: UnitSystem) -> str | None:
    lo, hi = _RANGES[kind]
    if lo <= value <= hi:
        return None
    raw = units.from_si(value, kind)
    text = (
        f"{_FIELDS[kind]} = {raw:g} {_unit(units, kind)} is outside the range of engineering "
        f"materials ({lo:g} .. {hi:g} {_SI_NAMES[kind]})"
    )
    return text + unit_hint(kind, value, units)


def unit_hint(kind: str, value: float, units: UnitSystem) -> str:
    """``": did you mean MPa? ..."``: the unit that makes an E or a density plausible.

    Parameters
    ----------
    kind : {"stress", "density"}
        The kind of the value.
    value : float
        The value in SI units, as read with ``units``.
    units : UnitSystem
        The units it was written in.
    """
    field = _FIELDS[kind]
    lo, hi = _RANGES[kind]
    raw = units.from_si(value, kind)
    best: tuple[float, str, str | None] | None = None
    current = units.factor(kind)
    for name, size, system in _CANDIDATES[kind]:
        if math.isclose(size, current, rel_tol=1e-9):
            continue
        meant = raw * size
        if lo <= meant <= hi:
            score = abs(math.log(meant / _TYPICAL[kind]))
            if best is None or score < best[0]:
                best = (score, name, system)
    if best is None:
        return ": check its value and unit"
    _, name, system = best
    text = f": did you mean {name}? write {field} = \"{raw:g} {name}\""
    if system is not None:
        base = "m, N, kg" if system == "SI" else ", ".join(
            {"N-mm-t": ("mm", "N", "t"), "US": ("in", "lbf", "lb")}[system]
        )
        text += f", or, if the whole file is in {base}, declare [units] system = '{system}'"
    return text


def beam_warnings(beam: Beam, units: UnitSystem | None = None) -> list[str]:
    """The plausibility warnings of a beam's data (materials, sections, slenderness).

    Parameters
    ----------
    beam : Beam
        The beam (SI inside).
    units : UnitSystem, optional
        The units the beam was written in (default SI): values are quoted in them.

    Returns
    -------
    list of str
        One text per finding, empty when the beam is plausible.

    Examples
    --------
    >>> from stepbeam.model import Beam, Circle, Material, Segment
    >>> soft = Material(youngs_modulus=210e3, density=7850.0)
    >>> beam_warnings(Beam([Segment(1.0, Circle(0.02), soft)]))[0][:60]
    'segment 1: youngs_modulus = 210000 Pa is outside the range o'
    """
    units = units or UnitSystem()
    lu = units.length
    out: list[str] = []
    for kind, attribute in (("stress", "youngs_modulus"), ("density", "density")):
        found: dict[str, list[int]] = {}
        for number, segment in enumerate(beam.segments, start=1):
            text = _material_text(kind, getattr(segment.material, attribute), units)
            if text is not None:
                found.setdefault(text, []).append(number)
        out += [f"{_numbers(numbers)}: {text}" for text, numbers in found.items()]

    length = beam.length
    depths = [s.section.depth for s in beam.segments]
    deepest = int(np.argmax(depths))
    depth = depths[deepest]
    too_deep = depth > length or depth > MAX_DEPTH
    if too_deep:
        reason = (
            f"larger than the beam's length {units.from_si(length, 'length'):g} {lu}"
            if depth > length
            else f"deeper than {MAX_DEPTH:g} m"
        )
        hint = (
            "were the section dimensions meant in mm? write them with their unit "
            "(diameter = \"40 mm\") or declare [units] length = \"mm\" for the whole file"
            if lu == "m"
            else "check the units of the section dimensions"
        )
        out.append(
            f"segment {deepest + 1}: section depth {units.from_si(depth, 'length'):g} {lu} is "
            f"{reason}: {hint}"
        )
    elif beam.theory != "timoshenko":  # a unit mistake is not a stubby beam
        stubby = [(number, segment.length / d, segment.length, d) for number, (segment, d)
                  in enumerate(zip(beam.segments, depths, strict=True), 1)
                  if segment.length / d < SLENDERNESS]
        if len(stubby) > _STUBBY_EACH:  # one line for all (a beam cut in many short pieces)
            ratios = [r for _, r, _, _ in stubby]
            out.append(
                f"{_numbers([n for n, _, _, _ in stubby])}: length/depth from "
                f"{min(ratios):.3g} to {max(ratios):.3g} is below {SLENDERNESS:g}: "
                + _TIMOSHENKO
            )
        for number, ratio, length_i, d in stubby if len(stubby) <= _STUBBY_EACH else ():
            out.append(
                f"segment {number}: length/depth = {ratio:.3g} "
                f"({units.from_si(length_i, 'length'):g} {lu} / "
                f"{units.from_si(d, 'length'):g} {lu}) is below {SLENDERNESS:g}: "
                + _TIMOSHENKO
            )
    out += _hanging_warnings(beam)
    return out


def _hanging_warnings(beam: Beam) -> list[str]:
    """The weight carried, by default, at a free end while the other end is supported."""
    if not beam.gravity or beam.axial_support is not None:
        return []
    end = beam.weight_carried_at
    other = "right" if end == "left" else "left"
    carrier, held = (beam.left, beam.right) if end == "left" else (beam.right, beam.left)
    free = carrier.translational == 0.0 and carrier.rotational == 0.0
    if not free or (held.translational == 0.0 and held.rotational == 0.0):
        return []
    return [
        f"gravity: the weight is carried at the {end} end, where gravity points, and that "
        f"end is free: a beam hanging from its {other} end is in tension; give "
        f"axial_support = \"{other}\" in [loads] (axial_support=\"{other}\" in Python) if it does"
    ]


def mode_warnings(
    beam: Beam, omega: Iterable[float], units: UnitSystem | None = None
) -> list[str]:
    """Modes whose half-wavelength is shorter than a section's depth.

    In segment i a mode of angular frequency omega bends with the wavenumber
    k_i = (omega^2 rho_i A_i / (E_i I_i))^(1/4) [1/m]; its half-wavelength pi / k_i
    shorter than the depth of the section means Euler-Bernoulli theory does not hold
    for that mode.

    Parameters
    ----------
    beam : Beam
        The beam.
    omega : iterable of float
        Angular frequencies [rad/s] of the modes, lowest first (rigid modes: 0).
    units : UnitSystem, optional
        Units to quote lengths in (default SI).

    Returns
    -------
    list of str
        At most one text: the lowest such mode, with the number of the others.
    """
    units = units or UnitSystem()
    lu = units.length
    if beam.theory == "timoshenko":  # the theory models what the warning is about
        return []
    found: list[tuple[int, float, int, float, float]] = []
    for number, w in enumerate(omega, start=1):
        if not w > 0 or not math.isfinite(w):
            continue
        for index, segment in enumerate(beam.segments):
            k = (w * w * segment.mass_per_length / segment.bending_stiffness) ** 0.25
            half = math.pi / k
            if half < segment.section.depth:
                found.append((number, w, index + 1, half, segment.section.depth))
                break
    if not found:
        return []
    number, w, seg, half, depth = found[0]
    others = [f[0] for f in found[1:]]
    more = f" (also modes {_runs(others)})" if others else ""
    return [
        f"mode {number} (f = {w / (2 * math.pi):.6g} Hz){more}: its half-wavelength in segment "
        f"{seg}, {units.from_si(half, 'length'):.3g} {lu}, is shorter than the section's depth "
        f"{units.from_si(depth, 'length'):.3g} {lu}: Euler-Bernoulli theory does not hold for it; "
        "shear deformation and rotary inertia change it by far more than 1 % "
        "(theory = 'timoshenko' models them)"
    ]
