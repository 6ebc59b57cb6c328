"""Finite-element mode shapes: Hermite interpolation of the nodal values, or the
interdependent (Timoshenko) shape functions."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...errors import BeamError
from ...results import ModeShape
from .._timoshenko import _shapes as timoshenko_shapes

__all__ = ["FEMModeShape"]


@dataclass(frozen=True, kw_only=True)
class FEMModeShape(ModeShape):
    """A finite-element mode: nodal deflections and slopes, cubic in each element.

    ``deflection`` and ``slope`` interpolate the nodal values with the element's
    Hermite cubic; ``bending_moment`` E I w'' and ``shear_force`` (E I w'')' come
    from the same cubic (linear and constant in each element). At a node between
    two elements the left element is used. ``points`` are the nodes.

    Attributes
    ----------
    nodes : ndarray, shape (n_nodes,)
        Node positions [m].
    nodal_deflection, nodal_slope : ndarray, shape (n_nodes,)
        Raw w [m] and w' [rad] at the nodes.
    bending_stiffness : ndarray, shape (n_nodes - 1,)
        E I of each element [N*m^2].
    raw_modal_mass : float
        x^T M x of the raw nodal vector with the model's mass matrix [kg].
    shear_parameter : ndarray, shape (n_nodes - 1,), or None
        Timoshenko elements: Phi = 12 E I / (kappa G A h^2) of each element; the nodal
        slopes are then the section rotations psi, w and psi are interpolated with the
        interdependent shapes, ``slope`` is w' and `rotation` is psi (w' - psi is the
        shear strain), ``bending_moment`` is E I psi' and ``shear_force`` (E I psi')'
        (constant in an element, = -kappa G A (w' - psi) there). None: Hermite
        (Euler-Bernoulli and Rayleigh), where the rotation is the slope.
    """

    nodes: np.ndarray = field(repr=False, compare=False)
    nodal_deflection: np.ndarray = field(repr=False, compare=False)
    nodal_slope: np.ndarray = field(repr=False, compare=False)
    bending_stiffness: np.ndarray = field(repr=False, compare=False)
    raw_modal_mass: float = 1.0
    shear_parameter: np.ndarray | None = field(default=None, repr=False, compare=False)

    def rotation(self, x: float | np.ndarray) -> np.ndarray:
        """Section rotation psi(x) [rad] (the slope w' where there is no shear), scaled
        like `deflection`."""
        values = np.atleast_1d(np.asarray(x, dtype=float))
        if self.shear_parameter is None:
            out = self.slope(values)
        else:
            out = self.scale * self._timoshenko(values)[2]
        return out if np.ndim(x) else out[0]

    def _timoshenko(self, x: np.ndarray) -> tuple[np.ndarray, ...]:
        """Raw w, w', psi, psi' of the interdependent shapes at x."""
        assert self.shear_parameter is not None
        e, s, h = self._locate(x)
        d = np.stack([self.nodal_deflection[e], self.nodal_slope[e],
                      self.nodal_deflection[e + 1], self.nodal_slope[e + 1]], axis=-1)
        nw, dnw, npsi, dnpsi = timoshenko_shapes(self.shear_parameter[e], h, s)
        return tuple(np.sum(n * d, axis=-1) for n in (nw, dnw, npsi, dnpsi))

    def _locate(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Element index, local coordinate xi in [0, 1] and element length h [m] of each x."""
        nodes = self.nodes
        length = nodes[-1] - nodes[0]
        tol = 1e-9 * length
        if np.any(x < nodes[0] - tol) or np.any(x > nodes[-1] + tol):
            raise BeamError(
                f"x must lie on the beam, 0 <= x <= {nodes[-1]:g} m, "
                f"got values in [{float(np.min(x)):g}, {float(np.max(x)):g}]"
            )
        e = np.clip(np.searchsorted(nodes, x, side="left") - 1, 0, len(nodes) - 2)
        h = nodes[e + 1] - nodes[e]
        return e, (x - nodes[e]) / h, h

    def _ends(self, e: np.ndarray, h: np.ndarray) -> tuple[np.ndarray, ...]:
        w, t = self.nodal_deflection, self.nodal_slope
        return w[e], h * t[e], w[e + 1], h * t[e + 1]

    def _deflection(self, x: np.ndarray) -> np.ndarray:
        if self.shear_parameter is not None:
            return self._timoshenko(x)[0]
        e, s, h = self._locate(x)
        w1, p1, w2, p2 = self._ends(e, h)
        s2, s3 = s * s, s * s * s
        return np.asarray(
            (1 - 3 * s2 + 2 * s3) * w1
            + (s - 2 * s2 + s3) * p1
            + (3 * s2 - 2 * s3) * w2
            + (s3 - s2) * p2
        )

    def _slope(self, x: np.ndarray) -> np.ndarray:
        if self.shear_parameter is not None:
            return self._timoshenko(x)[1]
        e, s, h = self._locate(x)
        w1, p1, w2, p2 = self._ends(e, h)
        s2 = s * s
        return np.asarray(
            ((6 * s2 - 6 * s) * (w1 - w2) + (1 - 4 * s + 3 * s2) * p1 + (3 * s2 - 2 * s) * p2)
            / h
        )

    def _bending_moment(self, x: np.ndarray) -> np.ndarray:
        if self.shear_parameter is not None:
            return np.asarray(self.bending_stiffness[self._locate(x)[0]] * self._timoshenko(x)[3])
        e, s, h = self._locate(x)
        w1, p1, w2, p2 = self._ends(e, h)
        curvature = ((12 * s - 6) * (w1 - w2) + (6 * s - 4) * p1 + (6 * s - 2) * p2) / h**2
        return np.asarray(self.bending_stiffness[e] * curvature)

    def _shear_force(self, x: np.ndarray) -> np.ndarray:
        if self.shear_parameter is not None:  # (E I psi')': psi'' = 12 mu (w1 - w2 ...) / h^3
            e, _, h = self._locate(x)
            mu = 1.0 / (1.0 + self.shear_parameter[e])
            w1, p1, w2, p2 = self._ends(e, h)
            shear = mu * (12 * (w1 - w2) + 6 * (p1 + p2)) / h**3
            return np.asarray(self.bending_stiffness[e] * shear)
        e, _, h = self._locate(x)
        w1, p1, w2, p2 = self._ends(e, h)
        return np.asarray(self.bending_stiffness[e] * (12 * (w1 - w2) + 6 * (p1 + p2)) / h**3)

    def _modal_mass(self) -> float:
        return self.raw_modal_mass

    def _sample_points(self) -> np.ndarray:
        """The nodes and every element's interior extrema (roots of the quadratic w')."""
        nodes = self.nodes
        e = np.arange(len(nodes) - 1)
        h = nodes[1:] - nodes[:-1]
        w1, p1, w2, p2 = self._ends(e, h)
        a = 6 * (w1 - w2) + 3 * (p1 + p2)  # h w'(s) = a s^2 + b s + c
        b = -6 * (w1 - w2) - 4 * p1 - 2 * p2
        c = p1
        if self.shear_parameter is not None:  # the quadratic h w' through s = 0, 1/2, 1
            d = np.stack([w1, p1 / h, w2, p2 / h], axis=-1)
            f0, fm, f1 = (
                h * np.sum(timoshenko_shapes(self.shear_parameter, h, np.full(len(h), t))[1] * d,
                           axis=-1)
                for t in (0.0, 0.5, 1.0)
            )
            a, b, c = 2 * f1 + 2 * f0 - 4 * fm, 4 * fm - 3 * f0 - f1, f0
        disc = np.maximum(b * b - 4 * a * c, 0.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            roots = np.stack([(-b + np.sqrt(disc)) / (2 * a), (-b - np.sqrt(disc)) / (2 * a)])
            roots = np.where(a == 0, -c / b, roots)
        inside = np.isfinite(roots) & (roots > 0) & (roots < 1)
        x = (nodes[:-1] + h * roots)[inside]
        return np.concatenate([nodes, x])

    @property
    def points(self) -> tuple[np.ndarray, np.ndarray]:
        """The nodes: (x [m], w scaled as the shape)."""
        return self.nodes, self.scale * self.nodal_deflection
