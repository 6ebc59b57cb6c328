"""Beam files: TOML in, `Beam` out (and back).

The layout (every length in m, stiffness in Pa, density in kg/m^3)::

    title = "Three-stepped cantilever (Salinic & Nikolic 2013)"
    [material]                     # default for every segment
    youngs_modulus = 2.068e11
    density = 7850.0
    [supports]
    left = "clamped"               # clamped | pinned | free | sliding
    right = "free"                 # or {translational = N/m, rotational = N*m/rad}
    [[segments]]                   # from the left end (x = 0) to the right end
    length = 0.5
    section = { shape = "circle", diameter = 0.03 }
    [[masses]]                     # optional, any number
    position = 2.0
    mass = 0.5
    rotary_inertia = 0.0
    [[springs]]                    # optional, any number; inf = rigid
    position = 1.1
    translational = 1e5
    rotational = 0.0

Sections: ``{shape = "circle", diameter}``, ``{shape = "tube", outer_diameter,
inner_diameter}``, ``{shape = "rectangle", width, height}`` or ``{area,
second_moment}``. A segment may override ``youngs_modulus`` and ``density``.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Callable, Mapping
from importlib import resources
from pathlib import Path
from typing import Any

from .errors import BeamError
from .model import (
    Beam,
    Circle,
    GenericSection,
    Material,
    PointMass,
    Rectangle,
    Section,
    Segment,
    Spring,
    Support,
    Tube,
)

__all__ = ["beam_from_dict", "beam_to_dict", "beam_to_toml", "load_beam", "paper_beam"]

_TOP_KEYS = {"title", "material", "supports", "segments", "masses", "springs"}
_SHAPES: dict[str, tuple[type, tuple[str, ...]]] = {
    "circle": (Circle, ("diameter",)),
    "tube": (Tube, ("outer_diameter", "inner_diameter")),
    "rectangle": (Rectangle, ("width", "height")),
    "generic": (GenericSection, ("area", "second_moment")),
}
_SUPPORT_HELP = "clamped | pinned | free | sliding | {translational = N/m, rotational = N*m/rad}"


def _relabel(error: BeamError, where: str) -> BeamError:
    """Replace the generic owner of a model message ("segment: ...") by ``where``."""
    _, sep, rest = str(error).partition(": ")
    return BeamError(f"{where}: {rest if sep else error}")


def _table(value: Any, where: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise BeamError(f"{where}: must be a table, got {value!r}")
    return value


def _check_keys(
    table: Mapping[str, Any], where: str, allowed: set[str], required: tuple[str, ...]
) -> None:
    unknown = sorted(set(table) - allowed, key=repr)
    if unknown:
        raise BeamError(
            f"{where}: unknown key {unknown[0]!r} (known keys: {', '.join(sorted(allowed))})"
        )
    for key in required:
        if key not in table:
            raise BeamError(f"{where}: missing key {key!r}")


def _section(value: Any, where: str) -> Section:
    table = dict(_table(value, where))
    shape = table.pop("shape", "generic")
    if not isinstance(shape, str) or shape not in _SHAPES:
        raise BeamError(f"{where}.shape: must be one of {', '.join(_SHAPES)}, got {shape!r}")
    cls, keys = _SHAPES[shape]
    _check_keys(table, where, set(keys) | {"shape"}, keys)
    try:
        section: Section = cls(**{k: table[k] for k in keys})
    except BeamError as err:
        raise _relabel(err, where) from None
    return section


def _support(value: Any, where: str) -> Support:
    if isinstance(value, str):
        try:
            return Support.from_name(value)
        except BeamError:
            raise BeamError(f"{where}: must be {_SUPPORT_HELP}, got {value!r}") from None
    if isinstance(value, Mapping):
        _check_keys(value, where, {"translational", "rotational"}, ())
        if not value:
            raise BeamError(
                f"{where}: give 'translational' and/or 'rotational' stiffness "
                f"(or a name: {_SUPPORT_HELP}), got an empty table"
            )
        try:
            return Support(value.get("translational", 0.0), value.get("rotational", 0.0))
        except BeamError as err:
            raise _relabel(err, where) from None
    raise BeamError(f"{where}: must be {_SUPPORT_HELP}, got {value!r}")


def _list_of_tables(data: Mapping[str, Any], key: str) -> list[Mapping[str, Any]]:
    items = data.get(key, [])
    if not isinstance(items, list):
        raise BeamError(f"{key}: must be an array of tables ([[{key}]]), got {items!r}")
    return [_table(item, f"{key}[{n}]") for n, item in enumerate(items, start=1)]


def beam_from_dict(data: Mapping[str, Any]) -> Beam:
    """Build a `Beam` from the parsed contents of a beam file.

    Raises
    ------
    BeamError
        With a message naming the field and its value.
    """
    data = _table(data, "beam file")
    _check_keys(data, "beam file", _TOP_KEYS, ("supports", "segments"))
    title = data.get("title", "")
    if not isinstance(title, str):
        raise BeamError(f"title: must be a string, got {title!r}")

    default = dict(_table(data.get("material", {}), "material"))
    _check_keys(default, "material", {"youngs_modulus", "density"}, ())

    supports = _table(data["supports"], "supports")
    _check_keys(supports, "supports", {"left", "right"}, ("left", "right"))
    left = _support(supports["left"], "supports.left")
    right = _support(supports["right"], "supports.right")

    segments = []
    seg_tables = _list_of_tables(data, "segments")
    if not seg_tables:
        raise BeamError("segments: a beam needs at least one [[segments]] table, got none")
    for number, table in enumerate(seg_tables, start=1):
        where = f"segment {number}"
        _check_keys(
            table, where, {"length", "section", "youngs_modulus", "density"}, ("length", "section")
        )
        props = {**default, **{k: table[k] for k in ("youngs_modulus", "density") if k in table}}
        for key in ("youngs_modulus", "density"):
            if key not in props:
                raise BeamError(f"{where}: missing key {key!r} (and no [material] default)")
        try:
            material = Material(props["youngs_modulus"], props["density"])
        except BeamError as err:
            raise _relabel(err, where) from None
        section = _section(table["section"], f"{where}: section")
        try:
            segments.append(Segment(table["length"], section, material))
        except BeamError as err:
            raise _relabel(err, where) from None

    masses = []
    for number, table in enumerate(_list_of_tables(data, "masses"), start=1):
        where = f"mass {number}"
        _check_keys(table, where, {"position", "mass", "rotary_inertia"}, ("position", "mass"))
        try:
            masses.append(
                PointMass(table["position"], table["mass"], table.get("rotary_inertia", 0.0))
            )
        except BeamError as err:
            raise _relabel(err, where) from None

    springs = []
    for number, table in enumerate(_list_of_tables(data, "springs"), start=1):
        where = f"spring {number}"
        _check_keys(table, where, {"position", "translational", "rotational"}, ("position",))
        if "translational" not in table and "rotational" not in table:
            raise BeamError(f"{where}: give 'translational' and/or 'rotational' stiffness")
        try:
            springs.append(
                Spring(
                    table["position"], table.get("translational", 0.0), table.get("rotational", 0.0)
                )
            )
        except BeamError as err:
            raise _relabel(err, where) from None

    return Beam(tuple(segments), left, right, tuple(masses), tuple(springs), title)


def load_beam(path: str | Path) -> Beam:
    """Read a beam file (TOML).

    Raises
    ------
    BeamError
        If the file cannot be read, is not TOML, or describes an invalid beam;
        the message starts with the file name.
    """
    path = Path(path)
    try:
        text = path.read_bytes()
    except OSError as err:
        raise BeamError(f"{path}: cannot read beam file ({err.strerror or err})") from None
    try:
        data = tomllib.loads(text.decode("utf-8-sig"))  # a leading BOM is not TOML's
    except UnicodeDecodeError:
        raise BeamError(f"{path}: not a TOML beam file (not UTF-8 text)") from None
    except tomllib.TOMLDecodeError as err:
        raise BeamError(f"{path}: not valid TOML: {err}") from None
    try:
        return beam_from_dict(data)
    except BeamError as err:
        raise BeamError(f"{path}: {err}") from None


def paper_beam() -> Beam:
    """The three-stepped cantilever of Salinic & Nikolic (2013), the built-in example.

    E = 206.8 GPa, rho = 7850 kg/m^3, L = 2 m, circular sections with
    d1 = 0.03 m and d2/d1 = 0.8, d3/d1 = 0.65, d4/d1 = 0.25; L1..L4 = 0.25, 0.3,
    0.25, 0.2 L; clamped at x = 0, free at x = L.

    >>> beam = paper_beam()
    >>> beam.n_segments, beam.length
    (4, 2.0)
    """
    text = resources.files("stepbeam").joinpath("data/salinic2013.toml").read_text("utf-8")
    return beam_from_dict(tomllib.loads(text))


def _number(value: float) -> float | str:
    return value if math.isfinite(value) else "inf"


def beam_to_dict(beam: Beam) -> dict[str, Any]:
    """The beam as plain data in the beam-file layout (per-segment materials).

    Infinite springs are written ``"inf"`` (JSON has no infinity); `beam_from_dict`
    reads them back.
    """
    return _beam_data(beam, _number)


def _beam_data(beam: Beam, number: Callable[[float], Any]) -> dict[str, Any]:
    out: dict[str, Any] = {"title": beam.title}
    out["supports"] = {
        side: (lambda v: v if isinstance(v, str) else {k: number(x) for k, x in v.items()})(
            getattr(beam, side).to_value()
        )
        for side in ("left", "right")
    }
    out["segments"] = [
        {
            "length": s.length,
            "section": s.section.to_dict(),
            "youngs_modulus": s.material.youngs_modulus,
            "density": s.material.density,
        }
        for s in beam.segments
    ]
    if beam.masses:
        out["masses"] = [
            {"position": m.position, "mass": m.mass, "rotary_inertia": m.rotary_inertia}
            for m in beam.masses
        ]
    if beam.springs:
        out["springs"] = [
            {
                "position": s.position,
                "translational": number(s.translational),
                "rotational": number(s.rotational),
            }
            for s in beam.springs
        ]
    return out


def beam_to_toml(beam: Beam) -> str:
    """The beam as a beam file that `load_beam` reads back to an equal beam.

    Written by `tomli_w`, so any title (quotes, backslashes, ``"inf"``, non-ASCII) and
    infinite springs (TOML's ``inf``) read back exactly.
    """
    import tomli_w

    return tomli_w.dumps(_beam_data(beam, float))
