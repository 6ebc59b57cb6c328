"""Pieces every method shares: rigid-body modes and option checks."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import BeamError
from ..model import Beam
from ..results import Normalization, RigidModeShape

__all__ = ["check_choice", "check_count", "rigid_mass_matrix", "rigid_modes"]


def rigid_mass_matrix(beam: Beam) -> np.ndarray:
    """Kinetic-energy matrix of w = a + b x in (a [m], b [rad]) [kg, kg*m, kg*m^2].

    Exact for the continuous beam; Routh's equimomental particles and consistent
    finite-element masses reproduce it exactly (same mass, centre and second moment).
    """
    m = np.zeros((2, 2))
    for seg, x0 in zip(beam.segments, beam.boundaries[:-1], strict=True):
        x1 = x0 + seg.length
        mu = seg.mass_per_length
        m += mu * np.array(
            [[x1 - x0, (x1**2 - x0**2) / 2], [(x1**2 - x0**2) / 2, (x1**3 - x0**3) / 3]]
        )
    for pm in beam.masses:
        x = pm.position
        m += pm.mass * np.array([[1.0, x], [x, x * x]]) + pm.rotary_inertia * np.array(
            [[0.0, 0.0], [0.0, 1.0]]
        )
    return m


def rigid_modes(beam: Beam, normalization: Normalization) -> list[RigidModeShape]:
    """The beam's rigid-body modes, mass-orthogonal, translation first where there is one."""
    basis = beam.rigid_body_modes()
    if len(basis) == 0:
        return []
    mass = rigid_mass_matrix(beam)
    # Euclidean projector onto the span, in coordinates (a, b L) of equal weight.
    scale = np.array([1.0, beam.length])
    span = basis * scale
    q, _ = np.linalg.qr(span.T)
    vectors: list[np.ndarray] = []
    for candidate in np.eye(2):
        v = q @ (q.T @ candidate) / scale
        for u in vectors:
            v = v - (u @ mass @ v) * u
        norm = math.sqrt(max(float(v @ mass @ v), 0.0))
        if norm > 1e-9 * math.sqrt(float(np.trace(mass))) * max(1.0, float(np.abs(v).max())):
            vectors.append(v / norm)
        if len(vectors) == len(basis):
            break
    frozen = tuple(tuple(float(x) for x in row) for row in mass)
    shapes = [
        RigidModeShape(
            number=k + 1,
            omega=0.0,
            a=float(v[0]),
            b=float(v[1]),
            length=beam.length,
            mass_matrix=frozen,  # type: ignore[arg-type]
        ).normalized(normalization)
        for k, v in enumerate(vectors)
    ]
    return shapes  # type: ignore[return-value]


def check_count(name: str, value: Any, *, minimum: int = 1) -> int:
    """An integer option >= ``minimum``, or a `BeamError` naming it."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < minimum:
        raise BeamError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def check_choice(name: str, value: Any, choices: tuple[str, ...]) -> str:
    """A string option among ``choices``, or a `BeamError` naming them."""
    if value not in choices:
        raise BeamError(f"{name} must be one of {', '.join(map(repr, choices))}, got {value!r}")
    return str(value)
