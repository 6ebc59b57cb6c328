"""Segments, attachments and the stepped beam itself."""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, fields, replace
from functools import cached_property
from typing import TYPE_CHECKING, Any, Literal, get_args

import numpy as np

from ..errors import BeamError
from ._checks import finite, in_range, non_negative, positive, shown, to_float
from .material import Material
from .section import BUILT_IN_SECTIONS, Section, shear_factor
from .support import CLAMPED, FREE, Support, SupportName

__all__ = [
    "AXIAL_SUPPORTS",
    "GRAVITY_DIRECTIONS",
    "LOADINGS",
    "THEORIES",
    "AxialSupport",
    "Beam",
    "GravityDirection",
    "Loading",
    "PointMass",
    "Segment",
    "Spring",
    "Theory",
]

#: The beam theory: Euler-Bernoulli (bending only), Rayleigh (with the rotary inertia
#: rho I of the sections) or Timoshenko (rotary inertia and shear deformation).
Theory = Literal["euler-bernoulli", "rayleigh", "timoshenko"]
THEORIES: tuple[str, ...] = get_args(Theory)

#: What a beam may carry besides free bending: axial forces (its own or its weight's),
#: and an elastic foundation. Each method says which it models.
Loading = Literal["axial_force", "foundation"]
LOADINGS: tuple[str, ...] = get_args(Loading)

#: Where gravity points along the axis: towards x = 0 or towards x = L.
GravityDirection = Literal["to_left", "to_right"]
GRAVITY_DIRECTIONS: tuple[str, ...] = get_args(GravityDirection)

#: The end of the beam that carries its weight axially.
AxialSupport = Literal["left", "right"]
AXIAL_SUPPORTS: tuple[str, ...] = get_args(AxialSupport)


@dataclass(frozen=True)
class Segment:
    """A uniform piece of the beam.

    Parameters
    ----------
    length : float
        Length [m].
    section : Section
        Cross-section (area [m^2], second moment of area [m^4]).
    material : Material
        Young's modulus [Pa] and density [kg/m^3].
    axial_force : float
        Axial force N [N], tension > 0, constant along the segment (default 0): a dead
        load along the undeformed axis. A beam's gravity adds its own, varying, part
        (`Beam.axial_force`).
    foundation : float
        Winkler foundation modulus k [N/m^2]: ground springs of k per metre of the
        segment (default 0).
    foundation_shear : float
        Pasternak shear layer of the foundation k_G [N] (default 0): its energy is
        k_G w'^2 / 2 per metre.
    """

    length: float
    section: Section
    material: Material
    axial_force: float = 0.0
    foundation: float = 0.0
    foundation_shear: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "length", positive("segment", "length", self.length, "m", limits="m (segment)")
        )
        force = finite("segment", "axial_force", self.axial_force, "N")
        in_range("segment", "axial_force magnitude", abs(force), "N")
        object.__setattr__(self, "axial_force", force)
        object.__setattr__(
            self, "foundation",
            non_negative("segment", "foundation", self.foundation, "N/m^2"),
        )
        object.__setattr__(
            self, "foundation_shear",
            non_negative("segment", "foundation_shear", self.foundation_shear, "N"),
        )
        if type(self.section) not in BUILT_IN_SECTIONS and not isinstance(self.section, Section):
            raise BeamError(f"segment: section must be a Section, got {self.section!r}")
        if not isinstance(self.material, Material):
            raise BeamError(f"segment: material must be a Material, got {self.material!r}")
        # any Section will do, but what it derives must be a valid number in range
        for name, unit in (("area", "m^2"), ("second_moment", "m^4"), ("depth", "m")):
            try:
                value: Any = getattr(self.section, name)
            except Exception as err:  # a user's section whose property fails
                raise BeamError(
                    f"segment: section {name} cannot be evaluated ({type(err).__name__}: {err})"
                ) from None
            number = to_float(value)
            if number is None or not math.isfinite(number) or number <= 0:
                raise BeamError(
                    f"segment: section {name} must be a finite number > 0 [{unit}], "
                    f"got {shown(value)}"
                )
            if name != "depth":  # the depth only draws the beam
                in_range("segment", f"section {name}", number, unit)

    @property
    def bending_stiffness(self) -> float:
        """E I [N*m^2]."""
        return self.material.youngs_modulus * self.section.second_moment

    @property
    def mass_per_length(self) -> float:
        """rho A [kg/m]."""
        return self.material.density * self.section.area

    @property
    def mass(self) -> float:
        """rho A L [kg]."""
        return self.mass_per_length * self.length

    @property
    def rotary_inertia_per_length(self) -> float:
        """rho I [kg*m]: the rotary inertia of the sections per length (Rayleigh, Timoshenko)."""
        return self.material.density * self.section.second_moment

    @property
    def shear_coefficient(self) -> float | None:
        """kappa [-] of the section (given, or Cowper's with the material's nu), or None.

        Raises
        ------
        BeamError
            Where Cowper's coefficient would need a Poisson's ratio outside (-1, 0.5]: a
            shear modulus below E / 3, as of wood or fibre composites, gives
            nu = E / (2 G) - 1 > 0.5 (the section's ``shear_coefficient`` is then needed).
        """
        nu = self.material.effective_poisson_ratio
        try:
            return shear_factor(self.section, nu)
        except BeamError:
            g = self.material.shear_modulus
            raise BeamError(
                f"segment: the shear coefficient of a {type(self.section).__name__.lower()} "
                "(Cowper 1966) needs Poisson's ratio in (-1, 0.5], but shear_modulus = "
                f"{g:g} Pa with youngs_modulus = {self.material.youngs_modulus:g} Pa gives "
                f"E / (2 G) - 1 = {nu:.4g} (an anisotropic material?): give the section's "
                "shear_coefficient or shear_area"
            ) from None

    @property
    def shear_stiffness(self) -> float:
        """kappa G A [N] (Timoshenko theory).

        Raises
        ------
        BeamError
            When the material has no shear modulus (nor Poisson's ratio), or the section
            no shear coefficient (a section given by area and second_moment needs
            ``shear_coefficient`` or ``shear_area``).
        """
        g = self.material.shear_modulus
        if g is None:
            raise BeamError(
                "segment: Timoshenko theory needs the shear modulus: give the material "
                "poisson_ratio or shear_modulus, got neither"
            )
        kappa = self.shear_coefficient
        if kappa is None:
            raise BeamError(
                "segment: Timoshenko theory needs the section's shear coefficient: a section "
                "given by area and second_moment needs shear_coefficient or shear_area, got "
                "neither"
            )
        return kappa * g * self.section.area


@dataclass(frozen=True)
class PointMass:
    """A concentrated mass attached to the beam.

    Parameters
    ----------
    position : float
        Distance from the left end [m], 0 <= position <= L.
    mass : float
        Mass [kg], >= 0.
    rotary_inertia : float
        Rotary inertia about the axis of bending [kg*m^2], >= 0.
    """

    position: float
    mass: float
    rotary_inertia: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", finite("mass", "position", self.position, "m"))
        object.__setattr__(self, "mass", non_negative("mass", "mass", self.mass, "kg"))
        object.__setattr__(
            self,
            "rotary_inertia",
            non_negative("mass", "rotary_inertia", self.rotary_inertia, "kg*m^2"),
        )

    @classmethod
    def disc(
        cls,
        outer_diameter: float,
        thickness: float,
        density: float,
        inner_diameter: float = 0.0,
        *,
        position: float,
    ) -> PointMass:
        """A disc (or a ring) on a shaft: its mass and its rotary inertia about a diameter.

        Parameters
        ----------
        outer_diameter : float
            Outer diameter D [m], > 0.
        thickness : float
            Axial thickness t [m], > 0.
        density : float
            Density rho [kg/m^3], > 0.
        inner_diameter : float
            Bore d [m], 0 <= d < D (default 0: a solid disc).
        position : float
            Distance of the disc's mid-plane from the left end [m].

        Returns
        -------
        PointMass
            m = rho pi (D^2 - d^2) / 4 t [kg] and the rotary inertia about a diameter
            through its centre (the axis of bending),
            J = m (3 (R^2 + r^2) + t^2) / 12 = m ((D^2 + d^2) / 16 + t^2 / 12) [kg*m^2].

        Notes
        -----
        J is that of a hollow cylinder about a transverse axis through its centre: the
        solid cylinder's m (3 R^2 + t^2) / 12 for the outer radius minus the same for the
        bore. The disc is lumped at one point: its thickness should be small against the
        wavelengths of the modes of interest.

        Examples
        --------
        >>> disc = PointMass.disc(0.2, 0.02, 7850.0, position=0.5)
        >>> round(disc.mass, 4), round(disc.rotary_inertia, 7)
        (4.9323, 0.0124952)
        """
        outer = positive("mass", "disc outer_diameter", outer_diameter, "m")
        thick = positive("mass", "disc thickness", thickness, "m")
        rho = positive("mass", "disc density", density, "kg/m^3")
        inner = to_float(inner_diameter)
        if inner is None or not (math.isfinite(inner) and 0.0 <= inner < outer):
            raise BeamError(
                f"mass: disc inner_diameter must be a finite number >= 0 and < outer_diameter "
                f"({outer!r}) [m], got {shown(inner_diameter)}"
            )
        mass = rho * math.pi / 4.0 * (outer - inner) * (outer + inner) * thick
        inertia = mass * ((outer * outer + inner * inner) / 16.0 + thick * thick / 12.0)
        return cls(position, mass, inertia)


@dataclass(frozen=True)
class Spring:
    """Springs from a point of the beam to the ground.

    Parameters
    ----------
    position : float
        Distance from the left end [m], 0 <= position <= L.
    translational : float
        Stiffness against deflection [N/m]; ``inf`` is a rigid intermediate support.
    rotational : float
        Stiffness against rotation [N*m/rad]; ``inf`` holds the slope.
    """

    position: float
    translational: float = 0.0
    rotational: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", finite("spring", "position", self.position, "m"))
        for name, unit in (("translational", "N/m"), ("rotational", "N*m/rad")):
            value = non_negative("spring", name, getattr(self, name), unit, allow_inf=True)
            object.__setattr__(self, name, value)


#: Relative distance [-] within which two points of a beam are the same node.
NODE_TOLERANCE = 1e-12


def _sequence(name: str, value: Any, item: type) -> tuple[Any, ...]:
    """``value`` as a tuple, refusing a single item or a non-sequence with a BeamError."""
    if isinstance(value, item) or isinstance(value, str | bytes) or not isinstance(value, Iterable):
        raise BeamError(
            f"{name}: must be a sequence of {item.__name__} (e.g. a list), got {value!r}"
        )
    return tuple(value)


#: Control characters (C0, DEL, C1) and lone surrogates: not printable, not writable as UTF-8.
_CONTROL = re.compile("[\x00-\x1f\x7f-\x9f\ud800-\udfff]")


def _replaced(value: Any, changes: dict[str, Any], where: str) -> Any:
    """``dataclasses.replace`` with a `BeamError` naming an unknown field."""
    try:
        return replace(value, **changes)
    except TypeError:
        known = ", ".join(f.name for f in fields(value) if f.init)
        raise BeamError(
            f"{where}: {type(value).__name__} has the fields {known}, got {', '.join(changes)}"
        ) from None


def _as_support(side: str, value: Any) -> Support:
    """A `Support`, or the classical support a name stands for."""
    if isinstance(value, Support):
        return value
    if isinstance(value, str):
        try:
            return Support.from_name(value)
        except BeamError as err:
            raise BeamError(f"supports: {side}: {err}") from None
    raise BeamError(f"supports: {side} must be a Support or a support name, got {value!r}")


def _check_title(title: Any) -> None:
    """A title is a string without control characters (it is printed and written to files)."""
    if not isinstance(title, str):
        raise BeamError(f"title: must be a string, got {title!r}")
    bad = _CONTROL.search(title)
    if bad is not None:
        quoted = repr(title if len(title) <= 60 else title[:60] + "...")
        raise BeamError(
            f"title: must not contain control characters, got U+{ord(bad.group()):04X} at "
            f"character {bad.start() + 1} of {quoted}"
        )


@dataclass(frozen=True)
class Beam:
    """A stepped beam (Euler-Bernoulli, Rayleigh or Timoshenko): segments from x = 0 to L.

    Parameters
    ----------
    segments : sequence of Segment
        From the left end to the right end; segment 1 is the reference of the
        frequency coefficient lambda.
    left, right : Support or str
        End supports: a `Support` (any springs) or the name of a classical one,
        ``"clamped"``, ``"pinned"``, ``"free"`` or ``"sliding"`` (default: clamped at
        the left, free at the right).
    masses : sequence of PointMass
        Concentrated masses anywhere along the beam.
    springs : sequence of Spring
        Intermediate springs and rigid supports anywhere along the beam.
    title : str
        A name for reports.
    theory : {"euler-bernoulli", "rayleigh", "timoshenko"}
        The beam theory (`Theory`): Rayleigh adds the rotary inertia rho I of the
        sections, Timoshenko also their shear deformation (every segment then needs a
        shear modulus and a shear coefficient, `Segment.shear_stiffness`). Point masses
        keep their rotary inertia in every theory.
    gravity : float
        Acceleration of gravity along the beam's axis [m/s^2] (default 0): the weight
        of the segments and point masses gives an axial force that varies along the
        beam (`axial_force`), added to the segments' own.
    gravity_direction : {"to_left", "to_right"}
        Gravity points towards x = 0 (``"to_left"``, default) or towards x = L.
    axial_support : {"left", "right"} or None
        The end that carries the beam's weight axially; default (None): the end
        gravity points to, a column standing on its base (compression). The other
        end hangs the beam (tension).

    Notes
    -----
    The non-dimensional frequency coefficient is
    ``lambda_i = (omega_i^2 rho_1 A_1 L^4 / (E_1 I_1))^(1/4)`` with segment 1
    the left one and L the total length (Salinic & Nikolic 2013; Naguleswaran 2002).

    Examples
    --------
    >>> from stepbeam.model import Circle, STEEL
    >>> beam = Beam([Segment(1.0, Circle(0.02), STEEL)])
    >>> beam.length, beam.left.kind, beam.right.kind
    (1.0, 'clamped', 'free')
    """

    segments: Sequence[Segment]
    left: Support = CLAMPED
    right: Support = FREE
    masses: Sequence[PointMass] = ()
    springs: Sequence[Spring] = ()
    title: str = ""
    theory: Theory = "euler-bernoulli"
    gravity: float = 0.0
    gravity_direction: GravityDirection = "to_left"
    axial_support: AxialSupport | None = None
    _boundaries: np.ndarray = field(init=False, repr=False, compare=False)

    if TYPE_CHECKING:  # the generated __init__ also takes support names

        def __init__(
            self,
            segments: Sequence[Segment],
            left: Support | SupportName = CLAMPED,
            right: Support | SupportName = FREE,
            masses: Sequence[PointMass] = (),
            springs: Sequence[Spring] = (),
            title: str = "",
            theory: Theory = "euler-bernoulli",
            gravity: float = 0.0,
            gravity_direction: GravityDirection = "to_left",
            axial_support: AxialSupport | None = None,
        ) -> None: ...

    def __post_init__(self) -> None:
        segments = _sequence("segments", self.segments, Segment)
        if not segments:
            raise BeamError("segments: a beam needs at least one segment, got none")
        for number, segment in enumerate(segments, start=1):
            if not isinstance(segment, Segment):
                raise BeamError(f"segment {number}: must be a Segment, got {segment!r}")
        for side in ("left", "right"):
            object.__setattr__(self, side, _as_support(side, getattr(self, side)))
        _check_title(self.title)
        if self.theory not in THEORIES:
            raise BeamError(
                f"theory: must be one of {', '.join(map(repr, THEORIES))}, got {self.theory!r}"
            )
        if self.theory == "timoshenko":
            for number, segment in enumerate(segments, start=1):
                try:
                    in_range(f"segment {number}", "shear_stiffness kappa G A",
                             segment.shear_stiffness, "N")
                except BeamError as err:
                    text = str(err)
                    rest = text.partition(": ")[2] or text  # (a message without a label whole)
                    raise BeamError(f"segment {number}: {rest}") from None
        object.__setattr__(
            self, "gravity", non_negative("loads", "gravity", self.gravity, "m/s^2")
        )
        if self.gravity_direction not in GRAVITY_DIRECTIONS:
            raise BeamError(
                "loads: gravity_direction must be one of "
                f"{', '.join(map(repr, GRAVITY_DIRECTIONS))}, got {self.gravity_direction!r}"
            )
        if self.axial_support is not None and self.axial_support not in AXIAL_SUPPORTS:
            raise BeamError(
                "loads: axial_support must be one of "
                f"{', '.join(map(repr, AXIAL_SUPPORTS))}, got {self.axial_support!r}"
            )
        object.__setattr__(self, "segments", segments)
        bounds = np.concatenate([[0.0], np.cumsum([s.length for s in segments])])
        bounds.flags.writeable = False
        object.__setattr__(self, "_boundaries", bounds)
        length = float(bounds[-1])
        in_range("beam", "length (the sum of the segments)", length, "m")
        tol = NODE_TOLERANCE * length
        for number, segment in enumerate(segments, start=1):
            if segment.length < tol:  # shorter than a node: no digits left for it
                raise BeamError(
                    f"segment {number}: length must be at least {NODE_TOLERANCE:g} of the beam's "
                    f"length {length:g} m [m], got {segment.length!r}"
                )
        for kind, name, cls in (("mass", "masses", PointMass), ("spring", "springs", Spring)):
            items = list(_sequence(name, getattr(self, name), cls))
            for number, item in enumerate(items, start=1):
                if not isinstance(item, cls):
                    raise BeamError(f"{kind} {number}: must be a {cls.__name__}, got {item!r}")
                if not -tol <= item.position <= length + tol:
                    raise BeamError(
                        f"{kind} {number}: position must lie on the beam, 0 <= x <= {length:g} m, "
                        f"got {item.position!r}"
                    )
                # within the node tolerance of an end is at the end (also after reversed())
                snapped = min(max(item.position, 0.0), length)
                if snapped != item.position:
                    items[number - 1] = replace(item, position=snapped)
            object.__setattr__(self, name, tuple(items))

    # ------------------------------------------------------------------ geometry
    @property
    def length(self) -> float:
        """Total length L [m]."""
        return float(self._boundaries[-1])

    @property
    def boundaries(self) -> np.ndarray:
        """x of the segment ends, shape (n_segments + 1,) [m], from 0 to L."""
        return self._boundaries

    @property
    def n_segments(self) -> int:
        """Number of segments."""
        return len(self.segments)

    @property
    def total_mass(self) -> float:
        """Mass of the segments and the point masses [kg]."""
        return sum(s.mass for s in self.segments) + sum(m.mass for m in self.masses)

    def segment_index(self, x: float | np.ndarray) -> np.ndarray:
        """0-based index of the segment holding each x (a boundary belongs to the left one)."""
        idx = np.searchsorted(self._boundaries, np.asarray(x, dtype=float), side="left") - 1
        return np.clip(idx, 0, self.n_segments - 1)

    # ------------------------------------------------------------------ frequency coefficient
    @property
    def coefficient_scale(self) -> float:
        """(rho_1 A_1 L^4 / (E_1 I_1))^(1/4) [s^(1/2)]: lambda = scale * sqrt(omega)."""
        first = self.segments[0]
        return float((first.mass_per_length * self.length**4 / first.bending_stiffness) ** 0.25)

    def frequency_coefficient(self, omega: float | np.ndarray) -> np.ndarray:
        """lambda = (omega^2 rho_1 A_1 L^4 / (E_1 I_1))^(1/4) for omega [rad/s]."""
        return np.asarray(self.coefficient_scale * np.sqrt(np.asarray(omega, dtype=float)))

    def omega_from_coefficient(self, lam: float | np.ndarray) -> np.ndarray:
        """Angular frequency [rad/s] for a frequency coefficient lambda."""
        return np.asarray((np.asarray(lam, dtype=float) / self.coefficient_scale) ** 2)

    # ------------------------------------------------------------------ derived beams
    def split_at(self, positions: Iterable[float]) -> Beam:
        """The same beam with segments split at ``positions`` [m] (a no-op where a boundary is)."""
        cuts = sorted({float(x) for x in positions})
        tol = NODE_TOLERANCE * self.length
        new: list[Segment] = []
        for segment, start, end in zip(
            self.segments, self._boundaries[:-1], self._boundaries[1:], strict=True
        ):
            inner = [x for x in cuts if start + tol < x < end - tol]
            edges = [float(start), *inner, float(end)]
            if not inner:
                new.append(segment)
                continue
            for a, b in zip(edges[:-1], edges[1:], strict=True):
                new.append(replace(segment, length=b - a))
        return replace(self, segments=tuple(new))

    def split_at_attachments(self) -> Beam:
        """The beam with a segment boundary at every point mass and spring."""
        return self._split_at_attachments

    @cached_property
    def _split_at_attachments(self) -> Beam:
        """`split_at_attachments`, computed once per beam (the beam is immutable)."""
        return self.split_at([m.position for m in self.masses] + [s.position for s in self.springs])

    def reversed(self) -> Beam:
        """The mirror image: x -> L - x, segments reversed, supports swapped."""
        length = self.length
        return replace(
            self,
            segments=tuple(reversed(self.segments)),
            left=self.right,
            right=self.left,
            masses=tuple(replace(m, position=length - m.position) for m in self.masses),
            springs=tuple(replace(s, position=length - s.position) for s in self.springs),
        )

    def with_theory(self, theory: Theory) -> Beam:
        """A copy in another beam theory.

        ``theory`` is ``"euler-bernoulli"``, ``"rayleigh"`` or ``"timoshenko"``.

        Examples
        --------
        >>> from stepbeam import paper_beam
        >>> paper_beam().with_theory("rayleigh").theory
        'rayleigh'
        """
        return replace(self, theory=theory)

    def with_supports(self, left: Support | SupportName, right: Support | SupportName) -> Beam:
        """A copy with other end supports (names or `Support` values)."""
        return replace(self, left=_as_support("left", left), right=_as_support("right", right))

    def with_segment(self, index: int, **changes: Any) -> Beam:
        """A copy with segment ``index`` (0-based, from the left) changed.

        Parameters
        ----------
        index : int
            Which segment, 0 for the leftmost (negative indices count from the right).
        **changes
            Fields of `Segment` to replace: ``length`` [m], ``section``, ``material``.

        Examples
        --------
        >>> from stepbeam import paper_beam
        >>> paper_beam().with_segment(0, length=0.4).length
        1.9
        """
        segment = self.segments[self._segment_position(index)]
        return self._with_segment_at(index, _replaced(segment, changes, f"segment {index}"))

    def with_section(self, index: int, **changes: Any) -> Beam:
        """A copy with fields of segment ``index``'s section changed (e.g. ``diameter``).

        Examples
        --------
        >>> from stepbeam import paper_beam
        >>> paper_beam().with_section(1, diameter=0.026).segments[1].section.diameter
        0.026
        """
        segment = self.segments[self._segment_position(index)]
        section = _replaced(segment.section, changes, f"segment {index}: section")
        return self._with_segment_at(index, replace(segment, section=section))

    def with_material(self, index: int, **changes: Any) -> Beam:
        """A copy with fields of segment ``index``'s material changed.

        The fields are ``youngs_modulus`` [Pa], ``density`` [kg/m^3], ``poisson_ratio``
        [-] and ``shear_modulus`` [Pa]; a shear modulus derived from nu is derived again
        when E or nu change.
        """
        segment = self.segments[self._segment_position(index)]
        if (
            segment.material.poisson_ratio is not None
            and "shear_modulus" not in changes
            and {"youngs_modulus", "poisson_ratio"} & set(changes)
        ):  # G was derived from E and nu: derive it again
            changes = {**changes, "shear_modulus": None}
        material = _replaced(segment.material, changes, f"segment {index}: material")
        return self._with_segment_at(index, replace(segment, material=material))

    def _segment_position(self, index: int) -> int:
        if isinstance(index, bool) or not isinstance(index, int | np.integer):
            raise BeamError(f"segment index must be an integer, got {index!r}")
        if not -self.n_segments <= index < self.n_segments:
            raise BeamError(
                f"segment index must be in 0 .. {self.n_segments - 1} "
                f"(the beam has {self.n_segments} segments), got {index!r}"
            )
        return int(index) % self.n_segments

    def _with_segment_at(self, index: int, segment: Segment) -> Beam:
        segments = list(self.segments)
        segments[self._segment_position(index)] = segment
        return replace(self, segments=tuple(segments))

    # ------------------------------------------------------------------ loads
    @cached_property
    def loadings(self) -> frozenset[Loading]:
        """The loadings beyond free bending the beam carries (`LOADINGS`), e.g. none.

        Computed once per beam (the beam is immutable).
        """
        present = set()
        if self.has_axial_force:
            present.add("axial_force")
        if self.has_foundation:
            present.add("foundation")
        return frozenset(present)  # type: ignore[arg-type]

    @property
    def has_axial_force(self) -> bool:
        """Whether any axial force acts: a segment's own, or the weight under gravity."""
        if any(s.axial_force != 0.0 for s in self.segments):
            return True
        return self.gravity > 0.0 and self.total_mass > 0.0

    @property
    def has_varying_axial_force(self) -> bool:
        """Whether the axial force varies within segments (the weight under gravity)."""
        return self.gravity > 0.0 and any(s.mass > 0.0 for s in self.segments)

    @property
    def has_foundation(self) -> bool:
        """Whether any segment rests on an elastic (Winkler or Pasternak) foundation."""
        return any(s.foundation > 0.0 or s.foundation_shear > 0.0 for s in self.segments)

    @property
    def weight_carried_at(self) -> AxialSupport:
        """The end that carries the weight: `axial_support`, or where gravity points."""
        if self.axial_support is not None:
            return self.axial_support
        return "left" if self.gravity_direction == "to_left" else "right"

    def axial_force(self, x: float | np.ndarray) -> np.ndarray:
        """The axial force N(x) [N], tension > 0: the segments' own plus the weight's.

        Parameters
        ----------
        x : float or array_like
            Positions [m], 0 <= x <= L. At a segment boundary the left segment's own
            force counts; a point mass at x counts as lying on the side of the end
            that carries the weight (its weight enters just past it).

        Returns
        -------
        numpy.ndarray
            N(x) [N], the shape of ``x``.

        Notes
        -----
        Under gravity g the part of the beam beyond x, seen from the end that carries
        the weight, weighs W(x) = g (its segments' mass + its point masses); it is
        held by N(x) = -W(x) when gravity points to the carrying end (compression) and
        N(x) = +W(x) when it points away (the beam hangs). N is linear within a
        segment and jumps by a point mass's weight where it sits.

        Examples
        --------
        >>> from stepbeam import paper_beam
        >>> beam = paper_beam()
        >>> from dataclasses import replace
        >>> standing = replace(beam, gravity=9.81)  # a column on its base at x = 0
        >>> float(standing.axial_force(0.0)) == -9.81 * beam.total_mass
        True
        """
        xs = np.asarray(x, dtype=float)
        own = np.array([s.axial_force for s in self.segments])[self.segment_index(xs)]
        if not self.gravity > 0.0:
            return np.asarray(own + 0.0 * xs)
        bounds = self._boundaries
        mu = np.array([s.mass_per_length for s in self.segments])
        # mass of the beam from 0 to x (segments, then the point masses before x)
        cumulative = np.concatenate([[0.0], np.cumsum(mu * np.diff(bounds))])
        idx = self.segment_index(xs)
        below = cumulative[idx] + mu[idx] * (np.clip(xs, 0.0, self.length) - bounds[idx])
        carried_left = self.weight_carried_at == "left"
        positions = np.array([m.position for m in self.masses])
        weights = np.array([m.mass for m in self.masses])
        if positions.size:
            if carried_left:  # a mass at x is on the carrying side: not beyond x
                before = (positions[None, :] <= xs.reshape(-1, 1)) @ weights
            else:
                before = (positions[None, :] < xs.reshape(-1, 1)) @ weights
            below = below + before.reshape(xs.shape)
        total = self.total_mass
        beyond = np.maximum(total - below if carried_left else below, 0.0)  # no -0 weight
        towards_carrier = (self.gravity_direction == "to_left") == carried_left
        sign = -1.0 if towards_carrier else 1.0
        return np.asarray(own + sign * self.gravity * beyond)

    @property
    def min_axial_force(self) -> float:
        """The lowest axial force along the beam [N]: < 0 where any part is compressed.

        N is linear between segment ends and point masses, so its least value is at the
        end of one of those pieces (each end's one-sided limit is taken).
        """
        edges = np.unique(
            np.concatenate([self._boundaries, [m.position for m in self.masses]])
        )
        a, b = edges[:-1], edges[1:]
        keep = b - a > 0
        a, b = a[keep], b[keep]
        q1 = self.axial_force(a + 0.25 * (b - a))
        q3 = self.axial_force(a + 0.75 * (b - a))
        ends = np.concatenate([1.5 * q1 - 0.5 * q3, 1.5 * q3 - 0.5 * q1])  # linear pieces
        # the extrapolation's rounding is not a force: where the weight ends, N is 0
        ends[np.abs(ends) <= 1e-12 * np.max(np.abs(ends), initial=0.0)] = 0.0
        return float(np.min(ends))

    def with_load_factor(self, factor: float) -> Beam:
        """A copy with every axial force, and gravity, multiplied by ``factor`` [-].

        ``factor`` >= 0: the load factor of a buckling analysis.

        Examples
        --------
        >>> from stepbeam import paper_beam
        >>> beam = paper_beam().with_segment(0, axial_force=-100.0)
        >>> beam.with_load_factor(2.5).segments[0].axial_force
        -250.0
        """
        value = non_negative("load factor", "factor", factor, "-")
        segments = tuple(replace(s, axial_force=value * s.axial_force) for s in self.segments)
        return replace(self, segments=segments, gravity=value * self.gravity)

    def ground_springs(self) -> list[tuple[float, float, float]]:
        """Every spring to ground as (x [m], k_t [N/m], k_r [N*m/rad]), supports included."""
        springs = [(0.0, self.left.translational, self.left.rotational)]
        springs += [(s.position, s.translational, s.rotational) for s in self.springs]
        springs.append((self.length, self.right.translational, self.right.rotational))
        return springs

    def rigid_body_modes(self) -> np.ndarray:
        """Rigid motions w(x) = a + b x that no support or spring resists.

        Returns
        -------
        ndarray, shape (n_rigid, 2)
            Rows (a [m], b [rad]) spanning the motions; n_rigid is 0, 1 or 2.
        """
        return self._rigid_body_modes.copy()

    @cached_property
    def _rigid_body_modes(self) -> np.ndarray:
        """`rigid_body_modes`, computed once per beam (the beam is immutable)."""
        length = self.length
        rows = []
        for x, k_t, k_r in self.ground_springs():
            if k_t > 0:
                rows.append([1.0, x / length])
            if k_r > 0:
                rows.append([0.0, 1.0])
        for segment, x0 in zip(self.segments, self._boundaries, strict=False):
            if segment.foundation > 0:  # ground springs all along: two points hold both
                rows += [[1.0, x0 / length], [1.0, (x0 + segment.length) / length]]
            if segment.foundation_shear > 0:
                rows.append([0.0, 1.0])
        if self.has_axial_force:  # the axial force's work resists (or drives) a rotation
            rows.append([0.0, 1.0])
        if not rows:
            return np.asarray(np.eye(2) * np.array([1.0, 1.0 / length]))
        # the Gram matrix of the held motions, in Python floats (a few rows)
        g00 = math.fsum(a * a for a, _ in rows)
        g01 = math.fsum(a * b for a, b in rows)
        g11 = math.fsum(b * b for _, b in rows)
        trace, det = g00 + g11, g00 * g11 - g01 * g01
        if det > 1e-6 * trace * trace:  # plainly both motions held (no SVD needed)
            return np.zeros((0, 2))
        _, sing, vt = np.linalg.svd(np.array(rows))
        rank = int(np.sum(sing > 1e-9 * sing[0]))
        return np.asarray(vt[rank:] * np.array([1.0, 1.0 / length]))

    def _repr_html_(self) -> str:
        """A notebook's view: the beam's drawing and data tables.

        It delegates to `post`, imported only when a notebook asks, as `.plot()` does.
        """
        from ..post.notebook import beam_html

        return beam_html(self)

    def describe(self) -> str:
        """The beam in words: its segments, supports, masses and springs (SI units).

        Examples
        --------
        >>> from stepbeam import paper_beam
        >>> print(paper_beam().describe().splitlines()[-1])
        supports: left clamped, right free
        """
        lines = [f"title: {self.title}"] if self.title else []
        for number, (seg, x0) in enumerate(zip(self.segments, self._boundaries, strict=False), 1):
            lines.append(
                f"segment {number}: x = {x0:g}..{x0 + seg.length:g} m, "
                f"A = {seg.section.area:.6g} m^2, I = {seg.section.second_moment:.6g} m^4, "
                f"E = {seg.material.youngs_modulus:.6g} Pa, rho = {seg.material.density:.6g} kg/m^3"
            )
        for number, m in enumerate(self.masses, 1):
            lines.append(
                f"mass {number}: x = {m.position:g} m, m = {m.mass:.6g} kg, "
                f"J = {m.rotary_inertia:.6g} kg*m^2"
            )
        for number, s in enumerate(self.springs, 1):
            lines.append(
                f"spring {number}: x = {s.position:g} m, k_t = {s.translational:.6g} N/m, "
                f"k_r = {s.rotational:.6g} N*m/rad"
            )
        for number, seg in enumerate(self.segments, 1):
            loads = [
                f"{label} = {value:.6g} {unit}"
                for label, value, unit in (
                    ("N", seg.axial_force, "N"),
                    ("k", seg.foundation, "N/m^2"),
                    ("k_G", seg.foundation_shear, "N"),
                )
                if value != 0.0
            ]
            if loads:
                lines.append(f"segment {number} loads: {', '.join(loads)}")
        if self.gravity > 0:
            lines.append(
                f"gravity: {self.gravity:g} m/s^2 {self.gravity_direction.replace('_', ' ')}, "
                f"weight carried at the {self.weight_carried_at} end"
            )
        lines.append(f"supports: left {self.left}, right {self.right}")
        if self.theory != "euler-bernoulli":
            lines.append(f"theory: {self.theory}")
        return "\n".join(lines)
