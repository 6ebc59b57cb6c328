"""Sensitivities of the natural frequencies to design parameters, from the mode shapes.

A mode of unit modal mass has omega^2 = U, its strain energy (twice), and the derivative
of a simple eigenvalue is the derivative of its Rayleigh quotient with the shape held
(the shape's own change is of second order):

    d(omega^2)/dp = phi^T (dK/dp - omega^2 dM/dp) phi,        df/dp = d(omega^2)/dp / (8 pi^2 f).

The caller says what a parameter changes by a function p -> Beam. The derivative is
assembled from what the beams at nearby values of p differ in:

- ``method="exact"``: the exact shapes' energy integrals, Gauss-Legendre on each member,
  times the derivatives of the model's properties (E I, rho A, rho I, kappa G A of each
  segment; k_t, k_r of each support and spring; m, J of each point mass);
- ``"fem"`` and ``"rmb"``: the derivatives of the discrete model's matrices
  (`stepbeam.methods.fem.discrete_model`, `stepbeam.methods.rmb.discrete_chain`), the
  semi-analytic sensitivity of finite-element practice, with the method's own vectors
  (the FEM strain energy summed element by element in chord coordinates, which keeps
  the digits that phi^T K phi with the assembled K loses on a fine mesh).

The property and matrix derivatives are five-point central differences in p with step
h = `STEP` |p0|, exact for polynomials of degree <= 4 (every section property is one in
a diameter or a side) and otherwise in error by ~h^4; their rounding is ~1.5 eps / STEP
relative. A parameter that changes the geometry (a segment length, the position of a
mass or spring) moves the model's nodes: its derivative is the same difference of the
frequencies themselves, from four more solves (``method_used`` says which). See
docs/sensitivity.md.

>>> from stepbeam import paper_beam
>>> from stepbeam.study.sensitivity import frequency_sensitivities
>>> beam = paper_beam()
>>> e = beam.segments[0].material.youngs_modulus
>>> def with_modulus(value):
...     b = beam
...     for i in range(b.n_segments):
...         b = b.with_material(i, youngs_modulus=value)
...     return b
>>> s = frequency_sensitivities(beam, {"E": (e, with_modulus)}, "exact", 2)
>>> s.relative().round(12).tolist()  # omega^2 is proportional to E
[[0.5, 0.5]]
"""

from __future__ import annotations

import math
import numbers
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from .._plain import frozen_array, plain
from ..analysis import DEFAULT_METHOD, DEFAULT_MODES, checked_call, modal_analysis
from ..errors import AccuracyWarning, BeamError, check_instance
from ..methods.fem import FEMModeShape, discrete_model
from ..methods.fem.loaded import foundation_matrices, geometric_matrices
from ..methods.rmb import discrete_chain
from ..methods.rmb.chain import ParticleChain, RmbModeShape
from ..methods.rmb.loads import AddedStiffness
from ..methods.rmb.method import loaded_chain
from ..model import Beam
from ..model.beam import NODE_TOLERANCE
from ..results import ModalResult, ModeShape

__all__ = [
    "REPEATED",
    "STEP",
    "Route",
    "Sensitivities",
    "frequency_sensitivities",
]

#: Relative step of the differences in p: h = STEP |p0| (h = STEP when p0 = 0, in the
#: units of p). Five-point central differences of the properties are exact for the
#: polynomials of degree <= 4 that section properties are; for the frequencies (geometric
#: parameters) the truncation is ~STEP^4 and the rounding ~1.5 e_f / STEP, e_f the
#: relative accuracy of the method's frequencies (measured in docs/sensitivity.md).
STEP = 1e-3
#: Two modes whose frequencies are this close (relative) are a repeated root: each one's
#: derivative is not defined (the branches cross), and is NaN, flagged in ``repeated``.
REPEATED = 1e-8
#: Relative mismatch of the shapes' Rayleigh quotient and omega^2 above which an
#: `AccuracyWarning` says the shapes (and so the derivatives) are less accurate.
RAYLEIGH_LIMIT = 1e-8

#: How a parameter's derivative was computed.
Route = Literal["shape", "difference"]

#: The differences: the offsets (in steps h) of the beams, and the terms
#: weight * (f[i] - f[j]) whose sum over h is f'(p0). Central: [8 (f(p+h) - f(p-h)) -
#: (f(p+2h) - f(p-2h))] / (12 h); forward (p0 = 0, where p - h may be invalid): the
#: five-point one-sided formula. Both are exact for polynomials of degree <= 4, and
#: difference equal values to exactly 0 (a property the parameter does not change).
_CENTRAL = ((-2, -1, 1, 2), ((2, 1, 8.0 / 12.0), (3, 0, -1.0 / 12.0)))
_FORWARD = ((0, 1, 2, 3, 4), ((1, 0, 4.0), (2, 0, -3.0), (3, 0, 4.0 / 3.0), (4, 0, -0.25)))
#: Gauss-Legendre points per panel, and panels per radian of the members' largest wave
#: number: 12 points on at most 1 rad integrate the squared shapes to rounding.
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(12)
#: Relative agreement asked of the beam at p0 and the base beam.
_SAME = 1e-9


@dataclass(frozen=True)
class Sensitivities:
    """Derivatives of the natural frequencies with respect to design parameters.

    Attributes
    ----------
    frequency : ndarray, shape (n_modes,)
        Natural frequencies f of the base design [Hz].
    derivative : ndarray, shape (n_params, n_modes)
        df/dp [Hz per unit of p]; 0 for a rigid-body mode, NaN for a repeated one.
    names : tuple of str
        The parameters' names, in the order of the rows.
    values : ndarray, shape (n_params,)
        The parameters' base values p0 [units of p].
    method_used : tuple of {"shape", "difference"}
        Per parameter: from the mode shapes (Rayleigh-quotient derivative), or, for a
        parameter that changes the geometry, a difference of the frequencies.
    repeated : ndarray of bool, shape (n_modes,)
        Modes of a repeated root (within `REPEATED`), whose derivatives are NaN.
    rayleigh_residual : ndarray, shape (n_modes,)
        |U / T - omega^2| / omega^2 of the shapes used: the check that the energies the
        derivatives are made of add up to the frequency (0 for rigid-body modes).
    method : str
        The method of the frequencies and shapes.
    """

    frequency: np.ndarray
    derivative: np.ndarray
    names: tuple[str, ...]
    values: np.ndarray
    method_used: tuple[Route, ...]
    repeated: np.ndarray
    rayleigh_residual: np.ndarray
    method: str = DEFAULT_METHOD

    def __post_init__(self) -> None:
        object.__setattr__(self, "frequency", frozen_array(self.frequency))
        derivative = np.array(self.derivative, dtype=float).reshape(-1, len(self.frequency))
        derivative.flags.writeable = False
        object.__setattr__(self, "derivative", derivative)
        object.__setattr__(self, "names", tuple(self.names))
        object.__setattr__(self, "values", frozen_array(self.values))
        object.__setattr__(self, "method_used", tuple(self.method_used))
        object.__setattr__(self, "repeated", frozen_array(self.repeated, bool))
        object.__setattr__(self, "rayleigh_residual", frozen_array(self.rayleigh_residual))

    def relative(self) -> np.ndarray:
        """(p0 / f) df/dp [-], shape (n_params, n_modes): the % change of f per % of p.

        NaN where f = 0 (a rigid-body mode) or the derivative is NaN.
        """
        with np.errstate(divide="ignore", invalid="ignore"):
            out = self.values[:, None] / self.frequency[None, :] * self.derivative
        return np.asarray(np.where(self.frequency[None, :] > 0, out, np.nan))

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON: per parameter its value, route and df/dp per mode."""
        return {
            "method": self.method,
            "frequency": plain(self.frequency),
            "repeated": plain(self.repeated),
            "rayleigh_residual": plain(self.rayleigh_residual),
            "parameters": [
                {"name": n, "value": float(v), "method_used": r, "derivative": plain(d)}
                for n, v, r, d in zip(
                    self.names, self.values, self.method_used, self.derivative, strict=True
                )
            ],
        }


def frequency_sensitivities(
    beam: Beam,
    parameters: Mapping[str, tuple[float, Callable[[float], Beam]]],
    method: str = DEFAULT_METHOD,
    n_modes: int = DEFAULT_MODES,
    **options: Any,
) -> Sensitivities:
    """df/dp of the natural frequencies for each design parameter p.

    Parameters
    ----------
    beam : Beam
        The base design.
    parameters : Mapping
        name -> (p0, build): the parameter's base value and a function returning the
        beam with the parameter at a value p (a diameter changes A, I and the shear
        coefficient; a modulus E, and G where it derives from nu; a stiffness, a mass, a
        length ...). ``build(p0)`` must give ``beam`` back; every ``build(p)`` must keep
        its topology (the numbers of segments, masses and springs, the theory, which
        springs are rigid, the direction of gravity and the end carrying the weight).
    method : {"exact", "rmb", "fem"}
        The method of the frequencies and shapes (default "exact").
    n_modes : int
        Number of modes, lowest first; rigid-body modes count.
    **options
        The method's options (``divisions``, ``elements`` ...), as for `modal_analysis`.

    Returns
    -------
    Sensitivities
        f [Hz] and df/dp [Hz per unit of p] for every parameter and mode.

    Raises
    ------
    BeamError
        An unknown method or option; a parameter whose function raises, returns no
        `Beam`, does not give the base beam at p0, or changes the topology (the message
        names the parameter and the value of p).

    Warns
    -----
    AccuracyWarning
        When the shapes' energies miss omega^2 by more than `RAYLEIGH_LIMIT` relative.

    Notes
    -----
    d(omega^2)/dp = sum over properties q of (d omega^2/dq)(dq/dp); with unit modal mass,
    for the exact shapes, d omega^2/d(E I) = int (M / E I)^2 dx over the segment,
    d/d(kappa G A) = int (V / kappa G A)^2, d/d(rho A) = -omega^2 int w^2,
    d/d(rho I) = -omega^2 int psi^2, d/dk_t = w(x)^2, d/dk_r = psi(x)^2,
    d/dm = -omega^2 w(x)^2, d/dJ = -omega^2 psi(x)^2 (psi = w' without shear). For the
    discrete methods phi^T (dK - omega^2 dM) phi on the model's own unknowns.
    See docs/sensitivity.md.
    """
    checked_call(method, n_modes, options)
    check_instance("beam", beam, Beam)
    if not isinstance(parameters, Mapping):
        raise BeamError(
            "parameters must be a mapping name -> (p0, function p -> Beam), got "
            f"{type(parameters).__name__}"
        )
    layout = _Layout.of(beam)
    stencils = [_stencil(name, spec, beam, layout) for name, spec in parameters.items()]
    result = modal_analysis(beam, method, n_modes, **options)
    omega = np.asarray(result.omega)
    frequency = omega / (2.0 * math.pi)
    repeated = _repeated(omega)
    shapes = [s.normalized("mass") for s in result.shapes]
    energies = _ModeEnergies(result, beam)
    residual = np.array([energies.residual(s) for s in shapes])
    for k in np.flatnonzero(residual > RAYLEIGH_LIMIT):
        warnings.warn(
            f"sensitivity: mode {k + 1}: the shape's energies miss omega^2 by "
            f"{residual[k]:.1e} relative; its derivatives are as inaccurate",
            AccuracyWarning,
            stacklevel=2,
        )
    rows = []
    routes: list[Route] = []
    for stencil in stencils:
        if stencil.geometric:
            solved = [modal_analysis(b, method, n_modes, **options).omega for b in stencil.beams]
            d_freq = np.asarray(stencil.combine(solved)) / (2.0 * math.pi)
            routes.append("difference")
        else:
            d_omega2 = np.array([energies.derivative(s, stencil) for s in shapes])
            with np.errstate(divide="ignore", invalid="ignore"):
                d_freq = np.where(omega > 0, d_omega2 / (8.0 * math.pi**2 * frequency), 0.0)
            routes.append("shape")
        d_freq = np.where(np.asarray(result.rigid), 0.0, d_freq)
        rows.append(np.where(repeated, np.nan, d_freq))
    return Sensitivities(
        frequency=frequency,
        derivative=np.array(rows).reshape(len(stencils), len(omega)),
        names=tuple(s.name for s in stencils),
        values=np.array([s.value for s in stencils]),
        method_used=tuple(routes),
        repeated=repeated,
        rayleigh_residual=residual,
        method=method,
    )


def _repeated(omega: np.ndarray) -> np.ndarray:
    """Elastic modes within `REPEATED` (relative) of a neighbour."""
    out = np.zeros(len(omega), dtype=bool)
    close = (omega[1:] > 0) & (omega[1:] - omega[:-1] <= REPEATED * omega[1:])
    out[1:] |= close
    out[:-1] |= close
    return out


# ---------------------------------------------------------------- the model's properties
@dataclass(frozen=True, eq=False)
class _Layout:
    """A beam's properties as one vector: what a parameter may change, and its topology.

    ``labels`` name the entries in the user's words (``segment 2 E I``); ``geometric``
    marks lengths and positions (they move the model's nodes). The loads (axial forces,
    foundations, gravity) are entries too: the discrete route differences them in the
    model, the continuous one integrates their energies over the shape (N w'^2, k w^2,
    k_G w'^2, and the weight's N(x) w'^2 for gravity).
    """

    labels: tuple[str, ...]
    values: np.ndarray
    geometric: np.ndarray
    theory: str
    weight: tuple[str, str]
    rigid_modes: int
    length: float

    @classmethod
    def of(cls, beam: Beam) -> _Layout:
        entries: list[tuple[str, float, bool]] = []
        for i, s in enumerate(beam.segments, start=1):
            entries += [(f"segment {i} length", s.length, True),
                        (f"segment {i} E I", s.bending_stiffness, False),
                        (f"segment {i} rho A", s.mass_per_length, False)]
            if beam.theory != "euler-bernoulli":
                entries.append((f"segment {i} rho I", s.rotary_inertia_per_length, False))
            if beam.theory == "timoshenko":
                entries.append((f"segment {i} kappa G A", s.shear_stiffness, False))
            entries += [(f"segment {i} axial_force", s.axial_force, False),
                        (f"segment {i} foundation", s.foundation, False),
                        (f"segment {i} foundation_shear", s.foundation_shear, False)]
        entries.append(("gravity", beam.gravity, False))
        for side, support in (("left", beam.left), ("right", beam.right)):
            entries += [(f"{side} support k_t", support.translational, False),
                        (f"{side} support k_r", support.rotational, False)]
        for i, spring in enumerate(beam.springs, start=1):
            entries += [(f"spring {i} position", spring.position, True),
                        (f"spring {i} k_t", spring.translational, False),
                        (f"spring {i} k_r", spring.rotational, False)]
        for i, mass in enumerate(beam.masses, start=1):
            entries += [(f"mass {i} position", mass.position, True),
                        (f"mass {i} m", mass.mass, False),
                        (f"mass {i} J", mass.rotary_inertia, False)]
        return cls(
            labels=tuple(e[0] for e in entries),
            values=np.array([e[1] for e in entries], dtype=float),
            geometric=np.array([e[2] for e in entries], dtype=bool),
            theory=beam.theory,
            weight=(beam.gravity_direction, beam.weight_carried_at),
            rigid_modes=len(beam.rigid_body_modes()),
            length=beam.length,
        )

    def difference(self, other: _Layout) -> str | None:
        """What makes ``other`` a different topology, or None."""
        if other.theory != self.theory:
            return f"theory {other.theory!r} instead of {self.theory!r}"
        if other.weight != self.weight:
            return (f"gravity to the {other.weight[0][3:]}, weight carried at the "
                    f"{other.weight[1]} end, instead of to the {self.weight[0][3:]} and the "
                    f"{self.weight[1]} end")
        if other.labels != self.labels:
            return (f"{_count(other.labels)} instead of {_count(self.labels)}")
        rigid = np.isinf(self.values) != np.isinf(other.values)
        if rigid.any():
            label = self.labels[int(np.flatnonzero(rigid)[0])]
            return f"{label} rigid in one and finite in the other"
        if other.rigid_modes != self.rigid_modes:
            return f"{other.rigid_modes} rigid-body modes instead of {self.rigid_modes}"
        return None

    def moved(self, other: _Layout) -> bool:
        """True if a length or position differs by more than the node tolerance."""
        change = np.abs(other.values[self.geometric] - self.values[self.geometric])
        return bool(np.any(change > NODE_TOLERANCE * self.length))


def _count(labels: tuple[str, ...]) -> str:
    """'4 segments, 1 spring, 0 masses' from a layout's labels."""
    parts = []
    for kind in ("segment", "spring", "mass"):
        n = sum(1 for label in labels if label.startswith(f"{kind} ") and
                label.endswith(("length", "position")))
        plural = "masses" if kind == "mass" else f"{kind}s"
        parts.append(f"{n} {kind if n == 1 else plural}")
    return ", ".join(parts)


@dataclass(frozen=True, eq=False)
class _Stencil:
    """A parameter's beams at p0 + offset h and the weights of the difference."""

    name: str
    value: float
    step: float
    beams: tuple[Beam, ...]
    terms: tuple[tuple[int, int, float], ...]
    geometric: bool
    layouts: tuple[_Layout, ...]

    def combine(self, values: Sequence[Any]) -> Any:
        """The derivative of what ``values`` holds at each beam (arrays, sparse matrices).

        sum(weight * (values[i] - values[j])) / h: equal values give exactly 0.
        """
        total: Any = 0.0
        for i, j, weight in self.terms:
            total = total + (values[i] - values[j]) * (weight / self.step)
        return total

    def properties(self) -> np.ndarray:
        """d(property)/dp of every entry of the layout (0 for a rigid spring)."""
        values = np.array([layout.values for layout in self.layouts])
        finite = np.all(np.isfinite(values), axis=0)
        values[:, ~finite] = 0.0
        return np.asarray(self.combine(list(values)))


def _stencil(name: Any, spec: Any, beam: Beam, base: _Layout) -> _Stencil:
    """The checked beams of one parameter at the points of its difference."""
    if not isinstance(name, str) or not name:
        raise BeamError(f"parameters: a name must be a non-empty string, got {name!r}")
    if not (isinstance(spec, tuple | list) and len(spec) == 2 and callable(spec[1])):
        raise BeamError(
            f"parameter {name!r}: must be a pair (p0, function p -> Beam), got {spec!r}"
        )
    value, build = spec
    if (isinstance(value, bool) or not isinstance(value, numbers.Real)
            or not math.isfinite(float(value))):
        raise BeamError(f"parameter {name!r}: p0 must be a finite number, got {value!r}")
    p0 = float(value)
    step, (offsets, terms) = (STEP * abs(p0), _CENTRAL) if p0 != 0.0 else (STEP, _FORWARD)
    at_p0 = _build(name, build, p0)
    first = _Layout.of(at_p0)
    trouble = base.difference(first)
    if trouble is None:
        finite = np.isfinite(base.values)  # the same springs are rigid in both
        off = np.zeros(len(finite), dtype=bool)
        off[finite] = (np.abs(first.values[finite] - base.values[finite])
                       > _SAME * np.abs(base.values[finite]))
        if off.any():
            i = int(np.flatnonzero(off)[0])
            trouble = (f"{base.labels[i]} is {first.values[i]:.12g} instead of the base "
                       f"beam's {base.values[i]:.12g}")
    if trouble is not None:
        raise BeamError(
            f"parameter {name!r}: the beam at its base value p0 = {p0:.12g} is not the base "
            f"beam: {trouble}"
        )
    beams, layouts = [], []
    for offset in offsets:
        p = p0 + offset * step
        b = at_p0 if offset == 0 else _build(name, build, p)
        layout = _Layout.of(b)
        trouble = base.difference(layout)
        if trouble is not None:
            raise BeamError(
                f"parameter {name!r}: the beam at p = {p:.12g} has another topology than the "
                f"base beam ({trouble}); a parameter may change values, not the numbers of "
                "segments, springs and masses, the theory or which springs are rigid"
            )
        beams.append(b)
        layouts.append(layout)
    return _Stencil(
        name=name,
        value=p0,
        step=step,
        beams=tuple(beams),
        terms=terms,
        geometric=any(base.moved(layout) for layout in layouts),
        layouts=tuple(layouts),
    )


def _build(name: str, build: Callable[[float], Beam], p: float) -> Beam:
    try:
        beam = build(p)
    except Exception as err:  # the caller's function: any failure is its parameter's
        raise BeamError(
            f"parameter {name!r}: the beam at p = {p:.12g} could not be made "
            f"({type(err).__name__}: {err})"
        ) from None
    if not isinstance(beam, Beam):
        raise BeamError(
            f"parameter {name!r}: the function must return a Beam, got "
            f"{type(beam).__name__} at p = {p:.12g}"
        )
    return beam


# ---------------------------------------------------------------- shapes and energies
def _rotation(shape: ModeShape, x: np.ndarray) -> np.ndarray:
    """Section rotation psi at x (the slope w' where the shape has no shear)."""
    rotation = getattr(shape, "rotation", None)
    return np.asarray(rotation(x) if rotation is not None else shape.slope(x))


def _continuous_gradient(beam: Beam, shape: ModeShape) -> tuple[np.ndarray, float, float]:
    """d omega^2 / d(property) of a unit-modal-mass shape of the continuous beam.

    Returns
    -------
    gradient : ndarray
        One entry per `_Layout` label (0 for lengths and positions).
    strain, kinetic : float
        U = sum E I int (M/EI)^2 + kappa G A int (V/kGA)^2 + sum k (w^2 or psi^2) and
        T = sum rho A int w^2 + rho I int psi^2 + sum m w^2 + J psi^2 of the shape
        (T = 1 for unit modal mass, U then in rad^2/s^2): omega^2 = U / T for an exact
        mode.
    """
    layout = _Layout.of(beam)
    omega2 = shape.omega**2
    grad = dict.fromkeys(layout.labels, 0.0)
    strain = kinetic = 0.0
    split = beam.split_at_attachments()
    bounds = split.boundaries
    owner = beam.segment_index((bounds[:-1] + bounds[1:]) / 2.0)
    timoshenko = beam.theory == "timoshenko"
    rotary = beam.theory != "euler-bernoulli"
    xs, ws, seg_of = [], [], []
    for m, (x0, x1) in enumerate(zip(bounds[:-1], bounds[1:], strict=True)):
        seg = beam.segments[int(owner[m])]
        ei, mu = seg.bending_stiffness, seg.mass_per_length
        waves = (mu * omega2 / ei) ** 0.25
        if rotary:
            waves += shape.omega * math.sqrt(seg.rotary_inertia_per_length / ei)
        if timoshenko:
            waves += shape.omega * math.sqrt(mu / seg.shear_stiffness)
        panels = max(1, math.ceil(waves * (x1 - x0)))
        edges = np.linspace(x0, x1, panels + 1)
        half = 0.5 * np.diff(edges)
        xs.append(((edges[:-1] + half)[:, None] + half[:, None] * _GAUSS_X[None, :]).ravel())
        ws.append((half[:, None] * _GAUSS_W[None, :]).ravel())
        seg_of.append(np.full(panels * len(_GAUSS_X), owner[m]))
    x, weight, seg_index = np.concatenate(xs), np.concatenate(ws), np.concatenate(seg_of)
    w = shape.deflection(x)
    slope = shape.slope(x)  # w': the axial force and the shear layer work on it
    weight_force = beam.axial_force(x) - np.array(
        [s.axial_force for s in beam.segments])[seg_index]  # the weight's N(x)
    psi = _rotation(shape, x)
    moment = shape.bending_moment(x)
    shear = shape.shear_force(x) if timoshenko else None
    for i, seg in enumerate(beam.segments):
        inside = seg_index == i
        wt = weight[inside]
        ei = seg.bending_stiffness
        curvature = float(np.sum(wt * (moment[inside] / ei) ** 2))
        deflection = float(np.sum(wt * w[inside] ** 2))
        grad[f"segment {i + 1} E I"] = curvature
        grad[f"segment {i + 1} rho A"] = -omega2 * deflection
        strain += ei * curvature
        kinetic += seg.mass_per_length * deflection
        if rotary:
            rotation = float(np.sum(wt * psi[inside] ** 2))
            grad[f"segment {i + 1} rho I"] = -omega2 * rotation
            kinetic += seg.rotary_inertia_per_length * rotation
        slope2 = float(np.sum(wt * slope[inside] ** 2))
        grad[f"segment {i + 1} axial_force"] = slope2
        grad[f"segment {i + 1} foundation"] = deflection
        grad[f"segment {i + 1} foundation_shear"] = slope2
        strain += (seg.axial_force + seg.foundation_shear) * slope2 + seg.foundation * deflection
        if shear is not None:
            kga = seg.shear_stiffness
            strain_s = float(np.sum(wt * (shear[inside] / kga) ** 2))
            grad[f"segment {i + 1} kappa G A"] = strain_s
            strain += kga * strain_s
    weighted = float(np.sum(weight * weight_force * slope**2))  # the weight's work, at g
    strain += weighted
    if beam.gravity > 0.0:
        grad["gravity"] = weighted / beam.gravity  # N(x) of the weight is linear in g
    points = [("left support", 0.0, beam.left.translational, beam.left.rotational),
              ("right support", beam.length, beam.right.translational, beam.right.rotational)]
    points += [(f"spring {i}", s.position, s.translational, s.rotational)
               for i, s in enumerate(beam.springs, start=1)]
    for label, at, k_t, k_r in points:
        w2 = float(shape.deflection(at)) ** 2
        psi2 = float(_rotation(shape, np.asarray(at))) ** 2
        for kind, k, value in (("k_t", k_t, w2), ("k_r", k_r, psi2)):
            if math.isfinite(k):  # a rigid one holds the shape at 0: no work, no change
                grad[f"{label} {kind}"] = value
                strain += k * value
    for i, pm in enumerate(beam.masses, start=1):
        w2 = float(shape.deflection(pm.position)) ** 2
        psi2 = float(_rotation(shape, np.asarray(pm.position))) ** 2
        grad[f"mass {i} m"] = -omega2 * w2
        grad[f"mass {i} J"] = -omega2 * psi2
        kinetic += pm.mass * w2 + pm.rotary_inertia * psi2
    if beam.gravity > 0.0:  # rho A and m also weigh: N(x) changes with them
        _add_weight_terms(beam, grad, x, weight * slope**2)
    return np.array([grad[label] for label in layout.labels]), strain, kinetic


def _add_weight_terms(
    beam: Beam, grad: dict[str, float], x: np.ndarray, work: np.ndarray
) -> None:
    """Add the weight's N(x) w'^2 to the gradient of each segment's rho A and mass's m.

    Under gravity the mass beyond x (seen from the end that carries the weight) loads
    the beam: N(x) = sign g W(x) (`Beam.axial_force`), so a segment's rho A and a point
    mass's m change the axial force, and their derivatives of omega^2 gain
    sign g int (dW/dp) w'^2 over the part of the beam that carries them.

    Parameters
    ----------
    beam : Beam
        The beam, gravity > 0.
    grad : dict
        The gradient by `_Layout` label, changed in place.
    x, work : ndarray
        The quadrature points [m] and weight * w'^2 there.
    """
    carried_left = beam.weight_carried_at == "left"
    towards_carrier = (beam.gravity_direction == "to_left") == carried_left
    load = (-1.0 if towards_carrier else 1.0) * beam.gravity
    start = 0.0
    for i, seg in enumerate(beam.segments, start=1):
        end = start + seg.length
        # the length of segment i beyond x, seen from the carrying end
        beyond = (np.clip(end - np.maximum(x, start), 0.0, seg.length) if carried_left
                  else np.clip(np.minimum(x, end) - start, 0.0, seg.length))
        grad[f"segment {i} rho A"] += load * float(np.sum(work * beyond))
        start = end
    for i, pm in enumerate(beam.masses, start=1):
        carried = x < pm.position if carried_left else x > pm.position
        grad[f"mass {i} m"] += load * float(np.sum(work[carried]))


def _relative(value: float, omega2: float) -> float:
    """|value / omega^2 - 1|, 0 for a rigid-body mode."""
    return abs(value / omega2 - 1.0) if omega2 > 0 else 0.0


class _ModeEnergies:
    """The energy derivative of a mode, by the route its shape's method needs.

    Exact (and rigid-body or soft-restraint) shapes: `_continuous_gradient` times the
    property derivatives. FEM: phi^T (dK - omega^2 dM) phi with the matrices of
    `discrete_model` (K summed element by element, `_fem_stiffness`). RMB: the same in
    joint coordinates, where K is diagonal (the joint springs, plus the attachments) and
    M = J^T m J with J fixed by the geometry, so phi^T dM phi = sum dm w^2 + dJ theta^2
    over the particles. The models and their differences are made once per parameter and
    serve every mode.
    """

    def __init__(self, result: ModalResult, beam: Beam) -> None:
        self.options = dict(result.info.options)
        self.beam = beam
        self._gradients: dict[int, tuple[np.ndarray, float, float]] = {}
        self._differences: dict[int, Any] = {}
        self._base: Any = None

    def _gradient(self, shape: ModeShape) -> tuple[np.ndarray, float, float]:
        if shape.number not in self._gradients:
            self._gradients[shape.number] = _continuous_gradient(self.beam, shape)
        return self._gradients[shape.number]

    def _rmb_stiffness(
        self, chain: ParticleChain
    ) -> tuple[ParticleChain, AddedStiffness | None]:
        """The chain with its loads' joint terms, and what the loads add through the motion.

        `stepbeam.methods.rmb.method.loaded_chain`; the chain itself and None unloaded.
        """
        if chain.loads is None:
            return chain, None
        return loaded_chain(chain, self.options["geometric"])

    def _fem(self, beam: Beam) -> Any:
        return discrete_model(beam, self.options["elements"], self.options["mass"])

    def _fem_base(self) -> tuple[Any, _FemStiffness]:
        if self._base is None:
            model = self._fem(self.beam)
            self._base = (model, _fem_stiffness(model, self.beam))
        return self._base  # type: ignore[no-any-return]

    def _difference(self, stencil: _Stencil, fem: bool) -> Any:
        """d(model)/dp of ``stencil``'s parameter: FEM (dK parts, dM), or an RMB chain."""
        key = id(stencil)
        if key in self._differences:
            return self._differences[key]
        if fem:
            models = [self._fem(b) for b in stencil.beams]
            base = self._fem_base()[0]
            if any(not np.array_equal(m.free, base.free) or m.mesh.n_elements
                   != base.mesh.n_elements for m in models):  # pragma: no cover - a soft spring
                raise BeamError(f"parameter {stencil.name!r}: the finite-element models at "
                                "p0 +- h differ in their unknowns (a spring at the soft limit)")
            parts = [_fem_stiffness(m, b) for m, b in zip(models, stencil.beams, strict=True)]
            out: Any = (tuple(stencil.combine([k[i] for k in parts]) for i in range(3)),
                        stencil.combine([m.mass for m in models]))
        else:
            options = self.options
            chains = [discrete_chain(b, options["divisions"], options["disposition"])
                      for b in stencil.beams]
            keys = [[(a.node, a.kind) for a in c.attachments] + [len(c.x)] for c in chains]
            if any(k != keys[0] for k in keys):  # pragma: no cover - a soft spring
                raise BeamError(f"parameter {stencil.name!r}: the RMB chains at p0 +- h differ "
                                "in their attachments (a spring at the soft limit)")
            under = [self._rmb_stiffness(c) for c in chains]
            out = (_chain_difference([c for c, _ in under], stencil), [a for _, a in under])
        self._differences[key] = out
        return out

    def residual(self, shape: ModeShape) -> float:
        """|Rayleigh quotient / omega^2 - 1| of the unit-modal-mass ``shape``."""
        omega2 = shape.omega**2
        if isinstance(shape, FEMModeShape):
            model, stiffness = self._fem_base()
            v = _fem_vector(shape, model)
            return _relative(_fem_strain(stiffness, shape) / float(v @ (model.mass @ v)), omega2)
        if isinstance(shape, RmbModeShape):
            springs, added = self._rmb_stiffness(shape.chain)
            strain, kinetic = _chain_energies(springs, shape)
            return _relative((strain + _added_energy(added, shape)) / kinetic, omega2)
        _, strain, kinetic = self._gradient(shape)
        return _relative(strain / kinetic, omega2)

    def derivative(self, shape: ModeShape, stencil: _Stencil) -> float:
        """d(omega^2)/dp of the unit-modal-mass ``shape`` [rad^2/s^2 per unit of p]."""
        omega2 = shape.omega**2
        if isinstance(shape, FEMModeShape):
            d_k, d_m = self._difference(stencil, fem=True)
            model = self._fem_base()[0]
            v = _fem_vector(shape, model)
            mass = float(v @ (model.mass @ v))
            return (_fem_strain(d_k, shape) - omega2 * float(v @ (d_m @ v))) / mass
        if isinstance(shape, RmbModeShape):
            springs, added = self._difference(stencil, fem=False)
            strain, kinetic = _chain_energies(springs, shape)
            if any(a is not None for a in added):  # the loads' links, joints, foundation
                strain += float(stencil.combine([_added_energy(a, shape) for a in added]))
            _, mass = _chain_energies(shape.chain, shape)
            return (strain - omega2 * kinetic) / mass
        gradient, _, _ = self._gradient(shape)
        return float(gradient @ stencil.properties())


def _fem_vector(shape: FEMModeShape, model: Any) -> np.ndarray:
    """The mode on the model's free unknowns (w, s theta), scaled as the shape."""
    full = np.zeros(2 * len(model.mesh.nodes))
    full[0::2] = shape.scale * shape.nodal_deflection
    full[1::2] = shape.scale * shape.nodal_slope * model.mesh.slope_scale
    return np.asarray(full[model.free])


#: Element unknowns (w1, h psi1, w2, h psi2) from (w1, c, a, b): c = w2 - w1 is the
#: chord, a and b the end rotations from it (times h); K acts on (a, b) alone.
_CHORD = np.array([[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 1.0, 0.0],
                   [1.0, 1.0, 0.0, 0.0], [0.0, 1.0, 0.0, 1.0]])


_FemStiffness = tuple[np.ndarray, np.ndarray, np.ndarray]


def _fem_stiffness(model: Any, beam: Beam) -> _FemStiffness:
    """K of a finite-element model of ``beam``, element by element in chord coordinates.

    Returns the (a, b) block of T^T K_e T for every element, shape (n_e, 2, 2) [N/m];
    T^T (K_g + K_f) T of the axial forces and foundations (zero without them), shape
    (n_e, 4, 4) on (w1, c, a, b); and the finite ground springs (k_t [N/m],
    k_r [N*m/rad]) on every node, shape (n_nodes, 2). phi^T K phi summed this way has
    none of the cancellation of the assembled K, whose entries E I / h^3 exceed the
    energy of a smooth mode by ~(beta h)^-4: (w2 - w1) and h theta are subtracted once,
    from the nodal values, and K_e acts on the end rotations (a, b) alone.
    """
    mesh = model.mesh
    k_e = mesh.element_matrices()[0]
    chord = np.einsum("ai,eab,bj->eij", _CHORD, k_e, _CHORD)[:, 2:, 2:]
    loads = np.zeros((mesh.n_elements, 4, 4))
    if beam.has_axial_force:
        loads += geometric_matrices(beam, mesh)
    if beam.has_foundation:
        loads += foundation_matrices(beam, mesh)
    loads = np.einsum("ai,eab,bj->eij", _CHORD, loads, _CHORD)
    springs = np.asarray(model.springs).reshape(-1, 2).copy()
    springs[:, 1] *= mesh.slope_scale**2  # k_r / s^2 on the unknown s theta
    return np.asarray(chord), np.asarray(loads), springs


def _fem_strain(stiffness: _FemStiffness, shape: FEMModeShape) -> float:
    """phi^T K phi of the FEM ``shape`` (scaled) with the `_fem_stiffness` parts given."""
    chord, loads, springs = stiffness
    w = shape.scale * shape.nodal_deflection
    theta = shape.scale * shape.nodal_slope
    h = np.diff(shape.nodes)
    c = w[1:] - w[:-1]
    a, b = h * theta[:-1] - c, h * theta[1:] - c  # the end rotations from the chord
    ends = np.stack([a, b], axis=1)
    strain = float(np.einsum("ei,eij,ej->", ends, chord, ends))
    if np.any(loads):
        q = np.stack([w[:-1], c, a, b], axis=1)
        strain += float(np.einsum("ei,eij,ej->", q, loads, q))
    return strain + float(np.sum(springs[:, 0] * w**2) + np.sum(springs[:, 1] * theta**2))


def _chain_difference(chains: Sequence[ParticleChain], stencil: _Stencil) -> ParticleChain:
    """d(chain)/dp: the chain's springs and masses differenced (a rigid attachment's 0)."""
    def combined(name: str) -> np.ndarray:
        return np.asarray(stencil.combine([getattr(c, name) for c in chains]))

    attachments = []
    for i, a in enumerate(chains[0].attachments):
        if math.isinf(a.stiffness):
            continue
        k = stencil.combine([c.attachments[i].stiffness for c in chains])
        attachments.append(type(a)(a.node, a.kind, float(k)))
    base = chains[0]
    return ParticleChain(
        x=base.x, mass=combined("mass"), inertia=combined("inertia"), half=base.half,
        c_t=combined("c_t"), c_r=combined("c_r"), attachments=tuple(attachments),
        length=base.length,
    )


def _added_energy(added: AddedStiffness | None, shape: RmbModeShape) -> float:
    """q^T K_added q of the RMB ``shape`` (scaled), 0 without loads.

    The loads' rigid links, their first moments and the foundation's springs
    (`stepbeam.methods.rmb.loads.AddedStiffness`).
    """
    if added is None:
        return 0.0
    w = shape.deflection(shape.chain.x)
    q_t, q_r = shape.scale * shape.q_t, shape.scale * shape.q_r
    return added.energy2(w, w, q_t, q_t, q_r, q_r)


def _chain_energies(springs: ParticleChain, shape: RmbModeShape) -> tuple[float, float]:
    """(q^T K q, q^T M q) of the RMB ``shape`` with the springs and masses of ``springs``.

    K: sum c_t q_t^2 + c_r q_r^2 over the joints plus k (w or theta)^2 over the finite
    attachments; M: sum m w^2 + J theta^2 over the nodes (the shape's own chain's).
    """
    x = shape.chain.x
    w = shape.deflection(x)
    theta = shape.slope(x)
    q_t, q_r = shape.scale * shape.q_t, shape.scale * shape.q_r
    strain = float(np.sum(springs.c_t * q_t**2) + np.sum(springs.c_r * q_r**2))
    for a in springs.attachments:
        if math.isfinite(a.stiffness):
            strain += a.stiffness * float((w if a.kind == "w" else theta)[a.node]) ** 2
    kinetic = float(np.sum(springs.mass * w**2) + np.sum(springs.inertia * theta**2))
    return strain, kinetic
