"""Beam files: TOML in, `Beam` out (and back).

The layout (every length in m, stiffness in Pa, density in kg/m^3)::

    title = "Three-stepped cantilever (Salinic & Nikolic 2013)"
    [model]                        # optional
    theory = "euler-bernoulli"     # or "rayleigh", "timoshenko"
    [material]                     # default for every segment
    youngs_modulus = 2.068e11
    density = 7850.0
    poisson_ratio = 0.3            # and/or shear_modulus (Pa); Timoshenko needs one
    [loads]                        # optional
    axial_force = -1000.0          # N, tension > 0: default of every segment's own
    gravity = 9.81                 # m/s^2 along the axis: the weight's axial force
    gravity_direction = "to_left"  # towards x = 0 ("to_left") or x = L ("to_right")
    axial_support = "left"         # the end carrying the weight (default: where g points)
    [foundation]                   # optional: defaults of every segment's own
    modulus = 1e6                  # Winkler k, N/m^2 (segment key: foundation)
    shear = 0.0                    # Pasternak k_G, N (segment key: foundation_shear)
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
second_moment}``; any of them may add ``shear_coefficient`` (kappa) or ``shear_area``
(kappa A) for Timoshenko theory (default: Cowper's kappa of the shape; a section given
by area and second_moment must give one). A segment may override ``youngs_modulus``,
``density``, ``poisson_ratio`` and ``shear_modulus``, and carry its own
``axial_force`` [N], ``foundation`` [N/m^2] and ``foundation_shear`` [N].

Units
-----
A file may declare the units of its plain numbers (default SI)::

    [units]
    system = "N-mm-t"              # or "SI", "US"; and/or any of:
    length = "mm"                  # m, mm, cm, in, ft
    force = "N"                    # N, kN, lbf
    mass = "t"                     # kg, t, lb

Every number is then read in the units its kind takes from them (E in N/mm^2,
density in t/mm^3, rotary inertia in t*mm^2, springs in N/mm and N*mm/rad, ...;
see `stepbeam.units`) and converted to SI once, here: the `Beam` is SI. A value may
also carry its own unit, ``length = "200 mm"``, ``youngs_modulus = "210 GPa"``
(this needs `pint`: ``pip install 'stepbeam[units]'``). `load_beam_file` returns the
declared units with the beam; `load_beam` the beam alone.

A disc on a shaft: ``[[masses]] position = .., disc = {outer_diameter = ..,
thickness = .., inner_diameter = 0, density = ..}`` gives the mass and the rotary
inertia about a diameter (`PointMass.disc`); the density defaults to the
``[material]`` table's.

Reading a file also checks its plausibility (`stepbeam.model.plausibility`): a
material or a section that looks like a unit mistake, a stubby segment, gives a
`PlausibilityWarning`, not an error.
"""

from __future__ import annotations

import math
import os
import re
import stat
import tomllib
import warnings
from collections.abc import Callable, Mapping
from importlib import resources
from pathlib import Path
from typing import Any

from .errors import BeamError, PlausibilityWarning
from .model import (
    THEORIES,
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
from .model._checks import to_float
from .model.plausibility import beam_warnings, unit_hint
from .units import UnitSystem, parse_quantity

__all__ = [
    "beam_and_units_from_dict",
    "beam_from_dict",
    "beam_to_dict",
    "beam_to_toml",
    "load_beam",
    "load_beam_file",
    "paper_beam",
]

_TOP_KEYS = {
    "title", "units", "model", "material", "loads", "foundation", "supports", "segments",
    "masses", "springs",
}
_SHAPES: dict[str, tuple[type, tuple[str, ...]]] = {
    "circle": (Circle, ("diameter",)),
    "tube": (Tube, ("outer_diameter", "inner_diameter")),
    "rectangle": (Rectangle, ("width", "height")),
    "generic": (GenericSection, ("area", "second_moment")),
}
#: the kind of quantity (`stepbeam.units.KINDS`) of every number a beam file holds,
#: by key; the physics to come has its entries ready (shear modulus, axial force,
#: foundation modulus)
FIELD_KINDS: dict[str, str] = {
    "length": "length",
    "position": "length",
    "diameter": "length",
    "outer_diameter": "length",
    "inner_diameter": "length",
    "width": "length",
    "height": "length",
    "thickness": "length",
    "area": "area",
    "second_moment": "second_moment",
    "youngs_modulus": "stress",
    "shear_modulus": "stress",
    "poisson_ratio": "dimensionless",
    "shear_coefficient": "dimensionless",
    "shear_area": "area",
    "density": "density",
    "mass": "mass",
    "rotary_inertia": "rotary_inertia",
    "translational": "translational_stiffness",
    "rotational": "rotational_stiffness",
    "axial_force": "force",
    "foundation": "foundation_modulus",
    "foundation_shear": "force",
    "modulus": "foundation_modulus",  # [foundation] modulus
    "shear": "force",  # [foundation] shear
    "gravity": "acceleration",
}
_LOAD_KEYS = ("axial_force", "foundation", "foundation_shear")
#: the [foundation] table's keys, and the segment keys they give defaults for
_FOUNDATION_KEYS = {"modulus": "foundation", "shear": "foundation_shear"}
_SHEAR_KEYS = ("shear_coefficient", "shear_area")
_MATERIAL_KEYS = ("youngs_modulus", "density", "poisson_ratio", "shear_modulus")
_UNIT_KEYS = {"system", "length", "force", "mass"}
#: a string that starts like a number is a value with a unit
_QUANTITY = re.compile(r"^\s*[-+]?(\d|\.\d|inf)", re.IGNORECASE)
_SUPPORT_HELP = "clamped | pinned | free | sliding | {translational = N/m, rotational = N*m/rad}"


def _relabel(error: BeamError, where: str) -> BeamError:
    """Replace the generic owner of a model message ("segment: ...") by ``where``."""
    _, sep, rest = str(error).partition(": ")
    return BeamError(f"{where}: {rest if sep else error}")


class _Reader:
    """Converts the file's numbers to SI, remembering what was written for messages."""

    def __init__(self, units: UnitSystem) -> None:
        self.units = units
        self.written: dict[str, str] = {}
        self.values: dict[str, Any] = {}

    def convert(self, value: Any, key: str, field: str) -> Any:
        """``value`` of field ``key`` in SI; a non-number is left for the model to refuse."""
        kind = FIELD_KINDS[key]
        if isinstance(value, str) and _QUANTITY.match(value):
            self.written[key] = repr(value)
            out: Any = parse_quantity(value, kind, field)
        elif (number := to_float(value)) is None or self.units.is_si:
            out = value
        else:
            self.written[key] = f"{number!r} {self.units.unit_name(kind)}"
            out = self.units.to_si(number, kind)
        self.values[key] = out if to_float(out) is None else float(out)
        return out

    def relabel(self, error: BeamError, where: str) -> BeamError:
        """The model's message, relabelled, with the value as written in the file."""
        text = str(_relabel(error, where))
        for key, written in self.written.items():
            if re.search(rf"\b{key} must\b", text):
                text = f"{text} (the file's {written})"
                break
        for key, kind in (("youngs_modulus", "stress"), ("density", "density")):
            value = self.values.get(key)
            if re.search(rf"\b{key} must lie\b", text) and isinstance(value, float):
                text += unit_hint(kind, value, self.units)
        return BeamError(text)

    def start(self) -> _Reader:
        self.written = {}
        self.values = {}
        return self


def _units(value: Any) -> UnitSystem:
    """The ``[units]`` table: a named system and/or base units."""
    table = _table(value, "units")
    _check_keys(table, "units", _UNIT_KEYS, ())
    return UnitSystem.from_names(**{key: table[key] for key in _UNIT_KEYS if key in table})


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


def _section(value: Any, where: str, read: _Reader) -> Section:
    table = dict(_table(value, where))
    shape = table.pop("shape", "generic")
    if not isinstance(shape, str) or shape not in _SHAPES:
        raise BeamError(f"{where}.shape: must be one of {', '.join(_SHAPES)}, got {shape!r}")
    cls, keys = _SHAPES[shape]
    _check_keys(table, where, set(keys) | {"shape"} | set(_SHEAR_KEYS), keys)
    read.start()
    given = keys + tuple(k for k in _SHEAR_KEYS if k in table)
    values = {k: read.convert(table[k], k, f"{where}: {k}") for k in given}
    try:
        section: Section = cls(**values)
    except BeamError as err:
        raise read.relabel(err, where) from None
    return section


def _support(value: Any, where: str, read: _Reader) -> Support:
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
        read.start()
        k_t, k_r = (
            read.convert(value.get(k, 0.0), k, f"{where}: {k}")
            for k in ("translational", "rotational")
        )
        try:
            return Support(k_t, k_r)
        except BeamError as err:
            raise read.relabel(err, where) from None
    raise BeamError(f"{where}: must be {_SUPPORT_HELP}, got {value!r}")


def _list_of_tables(data: Mapping[str, Any], key: str) -> list[Mapping[str, Any]]:
    items = data.get(key, [])
    if not isinstance(items, list):
        raise BeamError(f"{key}: must be an array of tables ([[{key}]]), got {items!r}")
    return [_table(item, f"{key}[{n}]") for n, item in enumerate(items, start=1)]


def beam_from_dict(data: Mapping[str, Any]) -> Beam:
    """Build a `Beam` from the parsed contents of a beam file (see `beam_and_units_from_dict`).

    Raises
    ------
    BeamError
        With a message naming the field and its value.
    """
    return beam_and_units_from_dict(data)[0]


def beam_and_units_from_dict(data: Mapping[str, Any]) -> tuple[Beam, UnitSystem]:
    """Build a `Beam` (SI) and the units its data was written in.

    Returns
    -------
    beam : Beam
        Every value converted to SI.
    units : UnitSystem
        The file's ``[units]`` (SI when it declares none).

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
    units = _units(data.get("units", {}))
    read = _Reader(units)

    model = _table(data.get("model", {}), "model")
    _check_keys(model, "model", {"theory"}, ())
    theory = model.get("theory", "euler-bernoulli")
    if theory not in THEORIES:
        raise BeamError(
            f"model.theory: must be one of {', '.join(map(repr, THEORIES))}, got {theory!r}"
        )

    default = dict(_table(data.get("material", {}), "material"))
    _check_keys(default, "material", set(_MATERIAL_KEYS), ())

    loads = _table(data.get("loads", {}), "loads")
    _check_keys(
        loads, "loads", {"axial_force", "gravity", "gravity_direction", "axial_support"}, ()
    )
    foundation = _table(data.get("foundation", {}), "foundation")
    _check_keys(foundation, "foundation", set(_FOUNDATION_KEYS), ())
    load_defaults: dict[str, Any] = {
        _FOUNDATION_KEYS[k]: (v, f"foundation.{k}", k) for k, v in foundation.items()
    }
    if "axial_force" in loads:
        load_defaults["axial_force"] = (loads["axial_force"], "loads.axial_force", "axial_force")

    supports = _table(data["supports"], "supports")
    _check_keys(supports, "supports", {"left", "right"}, ("left", "right"))
    left = _support(supports["left"], "supports.left", read)
    right = _support(supports["right"], "supports.right", read)

    segments = []
    seg_tables = _list_of_tables(data, "segments")
    if not seg_tables:
        raise BeamError("segments: a beam needs at least one [[segments]] table, got none")
    for number, table in enumerate(seg_tables, start=1):
        where = f"segment {number}"
        _check_keys(
            table, where, {"length", "section", *_MATERIAL_KEYS, *_LOAD_KEYS},
            ("length", "section"),
        )
        own = {k: table[k] for k in _MATERIAL_KEYS if k in table}
        if {"poisson_ratio", "shear_modulus"} & set(own):  # the segment's own elastic pair
            inherited = {k: v for k, v in default.items()
                         if k not in ("poisson_ratio", "shear_modulus")}
        else:
            inherited = default
        props = {**inherited, **own}
        for key in ("youngs_modulus", "density"):
            if key not in props:
                raise BeamError(f"{where}: missing key {key!r} (and no [material] default)")
        read.start()
        values = {k: read.convert(props[k], k, f"{where}: {k}") for k in props}
        try:
            material = Material(
                values["youngs_modulus"], values["density"],
                values.get("poisson_ratio"), values.get("shear_modulus"),
            )
        except BeamError as err:
            # a value of the [material] table is named there, not in the first segment
            blamed = [k for k in props if re.search(rf"\b{k}\b", str(err))]
            origin = "material" if blamed and all(k not in own for k in blamed) else where
            raise read.relabel(err, origin) from None
        section = _section(table["section"], f"{where}: section", read)
        read.start()
        length = read.convert(table["length"], "length", f"{where}: length")
        segment_loads = {}
        for key in _LOAD_KEYS:
            if key in table:
                value, field, unit_key = table[key], f"{where}: {key}", key
            elif key in load_defaults:
                value, field, unit_key = load_defaults[key]
            else:
                continue
            read.start()
            segment_loads[key] = read.convert(value, unit_key, field)
        try:
            segments.append(Segment(length, section, material, **segment_loads))
        except BeamError as err:
            raise read.relabel(err, where) from None

    masses = []
    for number, table in enumerate(_list_of_tables(data, "masses"), start=1):
        masses.append(_mass(table, f"mass {number}", read, default))

    springs = []
    for number, table in enumerate(_list_of_tables(data, "springs"), start=1):
        where = f"spring {number}"
        _check_keys(table, where, {"position", "translational", "rotational"}, ("position",))
        if "translational" not in table and "rotational" not in table:
            raise BeamError(f"{where}: give 'translational' and/or 'rotational' stiffness")
        read.start()
        values = {
            k: read.convert(table.get(k, 0.0), k, f"{where}: {k}")
            for k in ("position", "translational", "rotational")
        }
        try:
            springs.append(Spring(**values))
        except BeamError as err:
            raise read.relabel(err, where) from None

    gravity = {}
    if "gravity" in loads:
        read.start()
        gravity["gravity"] = read.convert(loads["gravity"], "gravity", "loads.gravity")
    for key in ("gravity_direction", "axial_support"):
        if key in loads:
            gravity[key] = loads[key]
    try:
        beam = Beam(
            tuple(segments), left, right, tuple(masses), tuple(springs), title, theory,
            **gravity,
        )
    except BeamError as err:
        if str(err).startswith("loads:"):  # gravity's: with the value as written
            raise read.relabel(err, "loads") from None
        raise
    return beam, units


_DISC_KEYS = ("outer_diameter", "thickness", "inner_diameter", "density")


def _mass(
    table: Mapping[str, Any], where: str, read: _Reader, default: Mapping[str, Any]
) -> PointMass:
    """A ``[[masses]]`` table: ``mass`` (and ``rotary_inertia``), or a ``disc``."""
    _check_keys(table, where, {"position", "mass", "rotary_inertia", "disc"}, ("position",))
    if "disc" in table:
        for key in ("mass", "rotary_inertia"):
            if key in table:
                raise BeamError(
                    f"{where}: give either 'disc' or '{key}', not both (a disc gives both the "
                    "mass and the rotary inertia)"
                )
        disc = dict(_table(table["disc"], f"{where}: disc"))
        _check_keys(disc, f"{where}: disc", set(_DISC_KEYS), ("outer_diameter", "thickness"))
        if "density" not in disc:
            if "density" not in default:
                raise BeamError(f"{where}: disc: missing key 'density' (and no [material] default)")
            disc["density"] = default["density"]
        disc.setdefault("inner_diameter", 0.0)
        read.start()
        values = {k: read.convert(disc[k], k, f"{where}: disc: {k}") for k in _DISC_KEYS}
        position = read.convert(table["position"], "position", f"{where}: position")
        try:
            return PointMass.disc(**values, position=position)
        except BeamError as err:
            raise read.relabel(err, where) from None
    if "mass" not in table:
        raise BeamError(f"{where}: missing key 'mass' (or a 'disc' table)")
    read.start()
    values = {
        k: read.convert(table.get(k, 0.0), k, f"{where}: {k}")
        for k in ("position", "mass", "rotary_inertia")
    }
    try:
        return PointMass(**values)
    except BeamError as err:
        raise read.relabel(err, where) from None


#: the largest input file read [bytes]: a beam or study file is a few kilobytes
MAX_FILE_BYTES = 16 * 1024 * 1024


def _read_toml(path: Path, kind: str = "beam") -> dict[str, Any]:
    """The TOML of a ``kind`` ("beam", "study") file, or a `BeamError` naming the file.

    Only a regular file is read (a pipe would block, a device never end), of at most
    `MAX_FILE_BYTES`; a leading byte-order mark is skipped.
    """
    try:
        info = path.stat()
    except OSError as err:
        raise BeamError(f"{path}: cannot read {kind} file ({err.strerror or err})") from None
    if stat.S_ISDIR(info.st_mode):
        raise BeamError(f"{path}: cannot read {kind} file (it is a directory)")
    if not stat.S_ISREG(info.st_mode):
        raise BeamError(f"{path}: cannot read {kind} file (not a regular file)")
    if info.st_size > MAX_FILE_BYTES:
        raise BeamError(
            f"{path}: not a TOML {kind} file ({info.st_size} bytes, more than "
            f"{MAX_FILE_BYTES // (1024 * 1024)} MiB)"
        )
    try:
        text = path.read_bytes()
    except OSError as err:
        raise BeamError(f"{path}: cannot read {kind} file ({err.strerror or err})") from None
    try:
        return tomllib.loads(text.decode("utf-8-sig"))  # a leading BOM is not TOML's
    except UnicodeDecodeError:
        raise BeamError(f"{path}: not a TOML {kind} file (not UTF-8 text)") from None
    except tomllib.TOMLDecodeError as err:
        raise BeamError(f"{path}: not valid TOML: {err}") from None
    except RecursionError:
        raise BeamError(
            f"{path}: not a TOML {kind} file (arrays or tables nested too deeply)"
        ) from None


def as_path(path: object, what: str = "path") -> Path:
    """``path`` (a str or os.PathLike) as a Path, or a `BeamError` naming ``what``."""
    if isinstance(path, str | os.PathLike) and not isinstance(path, bytes):
        return Path(path)
    raise BeamError(f"{what} must be a file path (str or Path), got {type(path).__name__}")


def load_beam_file(path: str | Path, *, check: bool = True) -> tuple[Beam, UnitSystem]:
    """Read a beam file (TOML): the beam (SI) and the units the file declares.

    The units are returned beside the beam, not kept in it, so that two equal beams
    compare equal whatever units they were written in.

    Parameters
    ----------
    path : str or Path
        The beam file.
    check : bool
        Warn (`PlausibilityWarning`) about values that look like unit mistakes or lie
        outside Euler-Bernoulli theory (`stepbeam.model.plausibility.beam_warnings`).

    Raises
    ------
    BeamError
        If the file cannot be read, is not TOML, or describes an invalid beam;
        the message starts with the file name.

    Warns
    -----
    PlausibilityWarning
        One per finding, starting with the file name.
    """
    path = as_path(path, "beam file")
    data = _read_toml(path)
    try:
        beam, units = beam_and_units_from_dict(data)
    except BeamError as err:
        raise BeamError(f"{path}: {err}") from None
    if check:
        for text in beam_warnings(beam, units):
            warnings.warn(f"{path}: {text}", PlausibilityWarning, stacklevel=2)
    return beam, units


def load_beam(path: str | Path) -> Beam:
    """Read a beam file (TOML); the beam in SI units (see `load_beam_file` for its units).

    Raises
    ------
    BeamError
        If the file cannot be read, is not TOML, or describes an invalid beam;
        the message starts with the file name.

    Warns
    -----
    PlausibilityWarning
        For values that look like unit mistakes (see `load_beam_file`).
    """
    return load_beam_file(path)[0]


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
    if beam.theory != "euler-bernoulli":
        out["model"] = {"theory": beam.theory}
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
            **_elastic(s.material),
            **{k: getattr(s, k) for k in _LOAD_KEYS if getattr(s, k) != 0.0},
        }
        for s in beam.segments
    ]
    if beam.gravity > 0.0:
        out["loads"] = {"gravity": beam.gravity, "gravity_direction": beam.gravity_direction}
        if beam.axial_support is not None:
            out["loads"]["axial_support"] = beam.axial_support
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


def _elastic(material: Material) -> dict[str, float]:
    """The material's poisson_ratio and shear_modulus as given.

    G is left out where it is the one nu derives (reading nu alone derives it again, bit
    for bit; writing it could even put a derived G outside the range a given one must lie
    in).
    """
    out: dict[str, float] = {}
    nu, g = material.poisson_ratio, material.shear_modulus
    if nu is not None:
        out["poisson_ratio"] = nu
    if g is not None and (nu is None or g != material.youngs_modulus / (2.0 * (1.0 + nu))):
        out["shear_modulus"] = g
    return out


def beam_to_toml(beam: Beam) -> str:
    """The beam as a beam file that `load_beam` reads back to an equal beam.

    Always in SI units (m, N, kg; E in Pa, density in kg/m^3), whatever units the beam
    was read in, with no ``[units]`` table: the exact values, so that the file reads back
    to an equal beam. Written by `tomli_w`, so any title (quotes, backslashes, ``"inf"``,
    non-ASCII) and infinite springs (TOML's ``inf``) read back exactly.
    """
    import tomli_w

    return "# units: SI (m, N, kg; E in Pa, density in kg/m^3)\n" + tomli_w.dumps(
        _beam_data(beam, float)
    )
