"""Mode shapes of the exact method: member-local exact solutions, evaluable at any x.

Each member keeps the four coefficients of its solution in the basis of
`.shoot`: for nu <= `NU_TRANSFER` its scaled left-end state (w0, theta0 s,
M0 s^2/EI, V0 s^3/EI) with s = min(1 / beta, L), carried to any x by the Krylov-Duncan
series; above it the coefficients of cos(beta x), sin(beta x), exp(-beta x),
exp(-beta (l - x)). Both are free of overflow and cancellation at any nu. The modal
mass is integrated by composite Gauss-Legendre quadrature (10 points per panel of at most
beta h = 2, exact to rounding) plus the point masses and rotary inertias.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ...results import ModeShape
from .member import transfer_phi
from .shoot import member_states
from .sweep import MemberChain

__all__ = ["ExactModeShape", "find_peaks", "mass_gram", "prime_peaks"]

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(10)
_SAMPLES_PER_RADIAN = 4.0 / np.pi  # 8 samples per half wave when looking for the peak
#: Newton steps on w' = 0 at most, and the step (relative to the member) that ends them
_NEWTON_STEPS = 5
_CONVERGED = 1e-9


@dataclass(frozen=True, kw_only=True)
class ExactModeShape(ModeShape):
    """A mode of the exact method.

    Held as four coefficients per member of the exact solution of E I w'''' =
    omega^2 rho A w (see the module docstring); deflection, slope, bending moment and
    shear force are exact at every x. ``points`` are the nodes (segment ends and
    attachment points) and their deflections.

    Rayleigh and Timoshenko beams: the members' exact solutions of
    `stepbeam.methods._timoshenko` (`.shoot.member_states`); `rotation` is the section
    rotation psi, ``slope`` w' = psi + Q / kappa G A, ``bending_moment`` E I psi',
    ``shear_force`` V = -Q = -kappa G A (w' - psi).
    """

    chain: MemberChain = field(repr=False, compare=False)
    coefficients: np.ndarray = field(repr=False, compare=False)  # (N, 4)
    short: np.ndarray = field(repr=False, compare=False)  # (N,) bool: transfer basis
    reference: np.ndarray = field(repr=False, compare=False)  # (N,) its scale s [m]
    #: the chain's trial value the coefficients solve at, if not omega: the load factor
    #: of a buckled shape (chain in buckling form, omega = 0)
    trial: float | None = field(default=None, repr=False, compare=False)

    @property
    def _trial(self) -> float:
        return self.omega if self.trial is None else self.trial

    # ------------------------------------------------------------------ evaluation
    @cached_property
    def _beta4(self) -> np.ndarray:
        m = self.chain.members
        return np.asarray(m.mass / m.stiffness * self.omega**2)

    def _states(self, x: np.ndarray) -> tuple[np.ndarray, ...]:
        """(w, theta, M, V) of the raw shape at x [m] (Rayleigh, Timoshenko: theta is
        the section rotation psi and V = -Q = -kappa G A (w' - psi))."""
        x = np.asarray(x, dtype=float)
        chain = self.chain
        if chain.kind_members.timoshenko:
            return self._timoshenko_states(x)
        m = self._member_of(x)
        xi = np.clip(x - chain.x[m], 0.0, chain.members.length[m])
        return _euler_states(chain, m, xi, self._beta4[m], self.coefficients[m],
                             self.short[m], self.reference[m])

    def _timoshenko_states(self, x: np.ndarray) -> tuple[np.ndarray, ...]:
        chain = self.chain
        members = chain.members
        shape = x.shape
        x = x.ravel()
        m = np.clip(np.searchsorted(chain.x, x, side="left") - 1, 0, members.n - 1)
        le = members.length[m]
        xi = np.clip((x - chain.x[m]) / le, 0.0, 1.0)
        if chain.kind_members.loaded:
            return self._loaded_states(m, le, xi, shape)
        g, h, lam = (v[m] for v in self._parameters)
        z = member_states(g, h, lam, le, members.stiffness[m], self.reference[m], self.short[m],
                          xi)
        values = np.einsum("pij,pj->pi", z, self.coefficients[m])
        return tuple(values[:, i].reshape(shape) for i in range(4))

    @cached_property
    def _loaded(self) -> tuple[tuple[np.ndarray, ...], np.ndarray]:
        """`.loaded` g, h, lam, p, kap of every member at the trial, and P = N + k_G [N]."""
        members = self.chain.members
        par = tuple(v[:, 0] for v in members.loaded_parameters(np.array([self._trial])))
        return par, par[3] * members.stiffness / members.length**2

    def _loaded_states(
        self, m: np.ndarray, le: np.ndarray, xi: np.ndarray, shape: tuple[int, ...]
    ) -> tuple[np.ndarray, ...]:
        """(w, psi, M, V = -Q) of a loaded chain: the basis carries V_t = -(Q + P w'); the
        section's shear force is V = V_t + P w', w' = (kGA psi - V_t) / (kGA + P)."""
        from .loaded import member_states as loaded_member_states

        members = self.chain.members
        par, tension = self._loaded
        here = tuple(v[m] for v in par)
        z = loaded_member_states((here[0], here[1], here[2], here[3], here[4]), le,
                                 members.stiffness[m], self.reference[m], xi)
        w, psi, mo, vt = np.einsum("pij,pj->pi", z, self.coefficients[m]).T
        assert members.shear is not None
        kga, p = members.shear[m], tension[m]
        sheared = np.isfinite(kga)
        with np.errstate(divide="ignore", invalid="ignore"):
            slope = np.where(sheared, (np.where(sheared, kga, 0.0) * psi - vt) / (kga + p), psi)
        v = vt + p * slope
        return tuple(q.reshape(shape) for q in (w, psi, mo, v))

    @cached_property
    def _parameters(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Timoshenko g, h, lam of every member at this omega, each (N,)."""
        g, h, lam = self.chain.members.parameters(np.array([self._trial]))
        return g[:, 0], h[:, 0], lam[:, 0]

    def _deflection(self, x: np.ndarray) -> np.ndarray:
        return self._states(x)[0]

    def _slope(self, x: np.ndarray) -> np.ndarray:
        states = self._states(x)
        if self.chain.kind_members.timoshenko:  # w' = psi + Q / (kappa G A)
            return self._shear_slope(x, states)
        return states[1]

    def _shear_slope(self, x: np.ndarray, states: tuple[np.ndarray, ...]) -> np.ndarray:
        shear = self.chain.members.shear
        assert shear is not None
        m = self._member_of(x)
        return np.asarray(states[1] - states[3] / shear[m])

    def _member_of(self, x: np.ndarray) -> np.ndarray:
        chain = self.chain
        return np.clip(np.searchsorted(chain.x, x, side="left") - 1, 0, chain.members.n - 1)

    def rotation(self, x: float | np.ndarray) -> np.ndarray:
        """Section rotation psi(x) [rad per unit of w] at ``x`` [m], scaled like
        `deflection` (the slope w' for Euler-Bernoulli beams)."""
        at = self._at(x)
        return np.asarray(self.scale * self._states(at)[1])

    def _bending_moment(self, x: np.ndarray) -> np.ndarray:
        return self._states(x)[2]

    def _shear_force(self, x: np.ndarray) -> np.ndarray:
        return self._states(x)[3]

    # ------------------------------------------------------------------ mass, peak
    def _modal_mass(self) -> float:
        return float(mass_gram([self])[0, 0])

    @cached_property
    def _peaks(self) -> tuple[np.ndarray, np.ndarray]:
        """Sample points plus the extrema of w found from them (Newton on w' = 0), and
        the raw deflection at all of them (`find_peaks`)."""
        return find_peaks([self])[0]

    def _loaded_curvature(
        self, m: np.ndarray, w: np.ndarray, bending: np.ndarray
    ) -> np.ndarray:
        """w'' of a loaded member from w and M / E I (``bending``)."""
        members = self.chain.members
        assert members.shear is not None and members.winkler is not None
        kga, p = members.shear[m], self._loaded[1][m]
        load = (members.winkler[m] - members.mass[m] * self.omega**2) * w
        with np.errstate(divide="ignore", invalid="ignore"):
            out = np.where(np.isfinite(kga), (kga * bending + load) / (kga + p), bending)
        return np.asarray(out)

    def _sample_points(self) -> np.ndarray:
        return self._peaks[0]

    def _samples(self) -> np.ndarray:
        """What ``"max"`` normalizes: the deflection at the sample points, or, for a mode
        without deflection (|w| below 1e-8 of L max |psi|: the w = 0, psi = const mode of
        a pinned-pinned Timoshenko member at its cut-off frequency), the rotation psi."""
        if not self.chain.kind_members.timoshenko:
            return self._peaks[1]
        states = self._states(self._sample_points())
        span = self.chain.x[-1] - self.chain.x[0]
        if np.abs(states[0]).max() <= 1e-8 * span * np.abs(states[1]).max():
            return np.asarray(states[1])
        return np.asarray(states[0])

    @property
    def points(self) -> tuple[np.ndarray, np.ndarray]:
        """Node positions [m] (segment ends and attachments) and their deflections."""
        x = self.chain.x
        return x, self.scale * self._deflection(x)


def find_peaks(shapes: list[ExactModeShape]) -> list[tuple[np.ndarray, np.ndarray]]:
    """`ExactModeShape._peaks` of shapes of one chain, found together.

    Per shape: the deflection at 8 samples per half wave (at least 3 per member), then
    Newton's method on w' = 0 from both sides of its 4 largest sampled extrema, each
    shape stopping when its own steps are below `_CONVERGED` of the member (or after
    `_NEWTON_STEPS`). The points of every shape are evaluated in one call per step.

    Returns
    -------
    list of (ndarray, ndarray)
        Per shape: the sample points and extrema [m], and the raw deflection there.
    """
    chain = shapes[0].chain
    members = chain.members
    timoshenko = chain.kind_members.timoshenko
    evaluate = _Evaluation(shapes)
    out: list[tuple[np.ndarray, np.ndarray] | None] = [None] * len(shapes)
    samples: list[np.ndarray] = []
    for shape in shapes:
        if timoshenko:
            nu = members.waves(np.array([shape._trial]))[:, 0]
        else:
            nu = members.length * np.sqrt(np.sqrt(shape._beta4))
        counts = np.maximum(3, np.ceil(nu * _SAMPLES_PER_RADIAN).astype(int) + 2)
        samples.append(_spread(chain.x[:-1], members.length, counts, np.linspace(0.0, 1.0, 1)))
    owner = np.repeat(np.arange(len(shapes)), [len(xs) for xs in samples])
    w_all = evaluate.states(owner, np.concatenate(samples))[0]
    sampled = np.split(w_all, np.cumsum([len(xs) for xs in samples])[:-1])
    starts: list[np.ndarray] = []
    for i, (xs, w) in enumerate(zip(samples, sampled, strict=True)):
        size = np.abs(w)
        interior = np.flatnonzero((size[1:-1] >= size[:-2]) & (size[1:-1] >= size[2:])) + 1
        if len(interior) == 0:
            out[i] = (xs, w)
            starts.append(np.zeros(0))
            continue
        top = interior[np.argsort(size[interior])[-4:]]
        # Newton from both sides of each sampled peak: a peak sampled at a node may lie
        # in either member next to it
        starts.append(np.concatenate([(xs[top] + xs[top - 1]) / 2, (xs[top] + xs[top + 1]) / 2]))
    owner = np.repeat(np.arange(len(shapes)), [len(x) for x in starts])
    x = np.concatenate(starts)
    m = np.clip(np.searchsorted(chain.x, x, side="right") - 1, 0, members.n - 1)
    lo, hi = chain.x[m], chain.x[m + 1]
    open_ = np.array([o is None for o in out])
    for _ in range(_NEWTON_STEPS):
        here = open_[owner]
        if not here.any():
            break
        o, xh, mh = owner[here], x[here], m[here]
        w_, th, mo, v_ = evaluate.states(o, xh)
        curvature = mo / members.stiffness[mh]
        if timoshenko:  # w' = psi + Q / kGA, w'' = M / EI - rho A omega^2 w / kGA
            shear = members.shear
            assert shear is not None
            th = th - v_ / shear[mh]
            curvature = evaluate.shear_curvature(o, mh, w_, curvature)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(curvature != 0.0, th / curvature, 0.0)
        moved = np.clip(xh - step, lo[here], hi[here])
        still = np.abs(moved - xh) > _CONVERGED * (hi[here] - lo[here])
        for j in map(int, np.flatnonzero(open_)):
            mine = o == j
            if not still[mine].any():
                # converged (or held at a member's end): w there is w at the extremum to
                # (_CONVERGED nu)^2, relative
                out[j] = (np.concatenate([samples[j], xh[mine]]),
                          np.concatenate([sampled[j], w_[mine]]))
                open_[j] = False
        x[here] = moved
    for j in map(int, np.flatnonzero(open_)):
        xj = x[owner == j]
        out[j] = (np.concatenate([samples[j], xj]),
                  np.concatenate([sampled[j], shapes[j]._deflection(xj)]))
    return [o for o in out if o is not None]


def prime_peaks(shapes: list[ExactModeShape]) -> None:
    """Fill the ``_peaks`` cache of shapes of one chain from one `find_peaks` call."""
    for shape, peaks in zip(shapes, find_peaks(shapes), strict=True):
        shape.__dict__["_peaks"] = peaks  # where the cached_property keeps its value


class _Evaluation:
    """The states of several shapes of one chain at points that each belong to one."""

    def __init__(self, shapes: list[ExactModeShape]) -> None:
        self.shapes = shapes
        chain = shapes[0].chain
        self.batched = len(shapes) > 1 and not chain.kind_members.timoshenko
        if self.batched:
            self.b4 = np.array([s._beta4 for s in shapes])
            self.coef = np.array([s.coefficients for s in shapes])
            self.short = np.array([s.short for s in shapes])
            self.ref = np.array([s.reference for s in shapes])

    def states(self, owner: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, ...]:
        """(w, theta, M, V) of ``shapes[owner[p]]`` at ``x[p]`` [m]."""
        if not self.batched:
            parts = [np.empty_like(x) for _ in range(4)]
            for i in np.unique(owner):
                mine = owner == i
                for q, value in enumerate(self.shapes[i]._states(x[mine])):
                    parts[q][mine] = value
            return tuple(parts)
        chain = self.shapes[0].chain
        m = np.clip(np.searchsorted(chain.x, x, side="left") - 1, 0, chain.members.n - 1)
        xi = np.clip(x - chain.x[m], 0.0, chain.members.length[m])
        return _euler_states(chain, m, xi, self.b4[owner, m], self.coef[owner, m],
                             self.short[owner, m], self.ref[owner, m])

    def shear_curvature(
        self, owner: np.ndarray, m: np.ndarray, w: np.ndarray, bending: np.ndarray
    ) -> np.ndarray:
        """w'' of Rayleigh / Timoshenko shapes from w and M / E I (``bending``)."""
        members = self.shapes[0].chain.members
        out = np.empty_like(w)
        for i in np.unique(owner):
            mine = owner == i
            shape = self.shapes[i]
            if shape.chain.kind_members.loaded:  # w'' = c M / EI + (k - rho A w^2) w / (kGA + P)
                out[mine] = shape._loaded_curvature(m[mine], w[mine], bending[mine])
            else:
                shear = members.shear
                assert shear is not None
                out[mine] = bending[mine] - members.mass[m[mine]] * shape.omega**2 * w[
                    mine] / shear[m[mine]]
        return out


def _euler_states(
    chain: MemberChain,
    m: np.ndarray,
    xi: np.ndarray,
    b4: np.ndarray,
    coef: np.ndarray,
    short: np.ndarray,
    ref: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(w, theta, M, V) at points ``xi`` [m] from the left end of members ``m``, each
    point with its own beta^4 [1/m^4], coefficients (P, 4), basis and scale s [m]
    (`ExactModeShape`; points of several shapes of one chain can be evaluated at once)."""
    members = chain.members
    ei = members.stiffness[m]
    w = np.zeros_like(xi)
    th = np.zeros_like(xi)
    mo = np.zeros_like(xi)
    v = np.zeros_like(xi)
    if short.any():
        s = short
        r_s = ref[s]
        e_s, b_s, xs = ei[s], b4[s], xi[s]
        w0 = coef[s, 0]
        t0 = coef[s, 1] / r_s
        m0 = coef[s, 2] * e_s / r_s**2
        v0 = coef[s, 3] * e_s / r_s**3
        p0, p1, p2, p3 = transfer_phi(b_s * xs**4)
        x2, x3 = xs * xs, xs**3
        w[s] = p0 * w0 + xs * p1 * t0 + x2 * p2 / (2 * e_s) * m0 + x3 * p3 / (6 * e_s) * v0
        th[s] = b_s * x3 * p3 / 6 * w0 + p0 * t0 + xs * p1 / e_s * m0 + x2 * p2 / (2 * e_s) * v0
        mo[s] = e_s * b_s * (x2 * p2 / 2 * w0 + x3 * p3 / 6 * t0) + p0 * m0 + xs * p1 * v0
        v[s] = e_s * b_s * (xs * p1 * w0 + x2 * p2 / 2 * t0) + b_s * x3 * p3 / 6 * m0 + p0 * v0
    long_ = ~short
    if long_.any():
        s = long_
        beta = np.sqrt(np.sqrt(b4[s]))
        bx = beta * xi[s]
        rest = beta * (members.length[m][s] - xi[s])
        c, sn = np.cos(bx), np.sin(bx)
        em, ep = np.exp(-bx), np.exp(-rest)
        a_, b_, c_, e_ = coef[s, 0], coef[s, 1], coef[s, 2], coef[s, 3]
        e_s = ei[s]
        w[s] = a_ * c + b_ * sn + c_ * em + e_ * ep
        th[s] = beta * (-a_ * sn + b_ * c - c_ * em + e_ * ep)
        mo[s] = e_s * beta**2 * (-a_ * c - b_ * sn + c_ * em + e_ * ep)
        v[s] = e_s * beta**3 * (a_ * sn - b_ * c - c_ * em + e_ * ep)
    return w, th, mo, v


def _spread(
    start: np.ndarray, length: np.ndarray, counts: np.ndarray, unit: np.ndarray
) -> np.ndarray:
    """``counts[m]`` equal pieces of member m, each holding the points ``unit`` (in [0, 1])
    scaled to it; with one point at 0 and ``counts - 1`` pieces: evenly spaced points."""
    if len(unit) == 1:  # evenly spaced points, both ends included
        pieces = counts - 1
        member = np.repeat(np.arange(len(start)), counts)
        index = np.arange(member.size) - np.repeat(np.cumsum(counts) - counts, counts)
        return np.asarray(start[member] + length[member] * index / pieces[member])
    member = np.repeat(np.arange(len(start)), counts)
    piece = np.arange(member.size) - np.repeat(np.cumsum(counts) - counts, counts)
    left = start[member] + length[member] * piece / counts[member]
    h = (length / counts)[member]
    return np.asarray((left[:, None] + h[:, None] * unit[None, :]).ravel())


def _quadrature(chain: MemberChain, omega: float) -> tuple[np.ndarray, np.ndarray]:
    """Composite Gauss-Legendre points [m] and weights [kg] for int rho A f dx."""
    members = chain.members
    if members.timoshenko:
        nu = members.waves(np.array([omega]))[:, 0]
    else:
        nu = members.length * (members.mass / members.stiffness * omega**2) ** 0.25
    panels = np.maximum(1, np.ceil(nu / 2.0).astype(int))
    x = _spread(chain.x[:-1], members.length, panels, 0.5 * (_GAUSS_X + 1.0))
    h = np.repeat(members.length / panels * members.mass, panels)
    w = (0.5 * h[:, None] * _GAUSS_W[None, :]).ravel()
    return x, w


def mass_gram(shapes: list[ExactModeShape]) -> np.ndarray:
    """Kinetic-energy inner products of raw shapes (same chain, close omegas) [kg]."""
    chain = shapes[0].chain
    omega = max(s._trial for s in shapes)
    x, weight = _quadrature(chain, omega)
    nodes = chain.x
    along = [s._states(x) for s in shapes]
    w = np.array([st[0] for st in along])
    states = [s._states(nodes) for s in shapes]
    wn = np.array([st[0] for st in states])
    tn = np.array([st[1] for st in states])
    gram = (w * weight) @ w.T
    gram += (wn * chain.mass) @ wn.T + (tn * chain.inertia) @ tn.T
    if chain.members.rotary is not None:  # rho I psi^2 (Rayleigh, Timoshenko)
        rotary = chain.members.rotary / chain.members.mass
        member = np.clip(np.searchsorted(chain.x, x, side="left") - 1, 0, chain.members.n - 1)
        psi = np.array([st[1] for st in along])
        gram += (psi * weight * rotary[member]) @ psi.T
    return np.asarray(gram)
