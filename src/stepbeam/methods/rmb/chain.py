"""The rigid multibody (RMB) model of a stepped beam, shared by both formulations.

Each segment is cut into ``divisions`` equal parts of length l; each part is replaced by
three of Routh's equimomental particles (Salinic & Nikolic 2013, eqs. 1 and 3)

============  ==========================  =======================================
disposition   positions in the division   masses (m = rho A l)
============  ==========================  =======================================
``paper``     l/4, 3l/4, l                5m/9, m/3, m/9
``simpson``   0, l/2, l                   m/6, 2m/3, m/6 (the paper's ref. [6])
============  ==========================  =======================================

Between consecutive mass points (and between x = 0 and the first one) lies a massless
flexible piece of length a, replaced by two rigid bodies joined at its midpoint by a
prismatic joint (spring 12 E I / a^3) and a revolute joint (spring E I / a); these two
springs reproduce the piece's end-load flexibility exactly. For the paper's disposition
the pieces are l/4, l/2, l/4 and the springs are the paper's eqs. (4)-(5).

Rayleigh and Timoshenko beams (a rigid-finite-element model): every particle also carries
rho I times the length its mass stands for (its mass fraction of the division times
rho I l, so the rotary inertia of the beam, rho I L, is reproduced exactly) on the slope
of its body, which is then the rotation of the sections; for Timoshenko the prismatic
spring takes the shear flexibility of the piece in series, 1 / c_t = a^3/(12 E I) +
a/(kappa G A), again exact for end loads. The revolute spring stays E I / a.

The chain is stored as *nodes* 0..n (mass points, x_0 = 0 the left end) alternating with
*joints* 0..n-1 (joint j at the middle of the piece between nodes j and j+1). Node k sits
on rigid body k, which carries its deflection w_k and slope theta_k. Point masses and
springs sit on nodes (segments are split at attachments first). Springs to the ground,
end supports included, are *attachments* on a node's deflection or slope.

The two sweeps below apply the cantilever (clamped at x = 0) compliance of the chain
without forming a matrix: tip to root for the joint forces (shear and moment), root to
tip for slope and deflection. Both are running sums of local products; no large numbers
are subtracted, so their rounding error does not grow with the size of the model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import numpy as np

from ...errors import BeamError
from ...model import Beam
from ...results import ModeShape
from .._common import attachments_on_nodes
from .loads import ChainLoads

__all__ = [
    "Attachment", "Disposition", "ParticleChain", "RmbModeShape", "Workspace", "build_chain",
    "joint_forces", "node_motion",
]

#: particles closer than this (relative to the beam) are one point (Simpson's shared
#: division ends, x = 0): equal to rounding, so that the particles of a segment as short
#: as the model allows (`NODE_TOLERANCE` of the beam) stay apart and the node at its end
#: stays a node of its own
COINCIDENT = 64.0 * float(np.finfo(float).eps)

Disposition = Literal["paper", "simpson"]

#: (offsets in units of l, masses in units of the division's mass)
_DISPOSITIONS: dict[str, tuple[tuple[float, ...], tuple[float, ...]]] = {
    "paper": ((0.25, 0.75, 1.0), (5.0 / 9.0, 1.0 / 3.0, 1.0 / 9.0)),
    "simpson": ((0.0, 0.5, 1.0), (1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0)),
}


@dataclass(frozen=True)
class Attachment:
    """A spring to the ground on one node: ``kind`` "w" (deflection) or "theta" (slope)."""

    node: int
    kind: Literal["w", "theta"]
    stiffness: float  # N/m or N*m/rad, > 0, inf = rigid


@dataclass(frozen=True, eq=False)
class ParticleChain:
    """Nodes, joints and attachments of the rigid multibody model.

    Attributes
    ----------
    x : ndarray, shape (n + 1,)
        Node positions [m]; x[0] = 0 is the left end, x[n] = L.
    mass, inertia : ndarray, shape (n + 1,)
        Particle mass [kg] and rotary inertia [kg*m^2] on each node (point masses', plus
        the particles' share of rho I for Rayleigh and Timoshenko beams).
    half : ndarray, shape (n,)
        Half-length a/2 of the piece between nodes j and j+1 [m]; joint j is at x[j] + half[j].
    c_t, c_r : ndarray, shape (n,)
        Prismatic (12 E I / a^3 [N/m]; Timoshenko: 1 / (a^3/(12 E I) + a/(kappa G A)))
        and revolute (E I / a [N*m/rad]) joint springs.
    attachments : tuple of Attachment
        Springs to the ground (supports, intermediate springs), merged per node and kind.
    length : float
        Beam length L [m].
    loads : ChainLoads or None
        Axial force and foundation on the pieces and nodes (`rmb.loads`), or None.
    """

    x: np.ndarray
    mass: np.ndarray
    inertia: np.ndarray
    half: np.ndarray
    c_t: np.ndarray
    c_r: np.ndarray
    attachments: tuple[Attachment, ...]
    length: float
    loads: ChainLoads | None = None

    @property
    def n_joints(self) -> int:
        return len(self.half)

    @property
    def joints(self) -> np.ndarray:
        """Joint positions s_j [m]."""
        return np.asarray(self.x[:-1] + self.half)

    @property
    def clamped_left(self) -> bool:
        """True if node 0 is rigidly held in deflection and slope (the paper's clamp)."""
        fixed = {a.kind for a in self.attachments if a.node == 0 and math.isinf(a.stiffness)}
        return fixed == {"w", "theta"}

    # ------------------------------------------------------------------ sweeps
    @cached_property
    def _weights(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """1/c_t, 1/c_r and the joint spacing half[j] + half[j+1], computed once."""
        return 1.0 / self.c_t, 1.0 / self.c_r, self.half[:-1] + self.half[1:]

    def workspace(self) -> Workspace:
        """Arrays one sweep writes into; reusing them avoids fresh memory on every call."""
        n = self.n_joints
        return Workspace(np.empty(n), np.empty(n), np.empty(n), np.empty(n + 1), np.empty(n + 1))

    def joint_forces(
        self, force: np.ndarray, moment: np.ndarray | None, work: Workspace | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Shear and moment in every joint of the cantilever under node loads.

        Parameters
        ----------
        force, moment : ndarray, shape (n + 1,) or (n + 1, batch)
            Transverse force [N] and moment [N*m] (or None) on each node.
        work : Workspace, optional
            Arrays to write the result into (1-D loads only).

        Returns
        -------
        shear, bending : ndarray, shape (n, ...)
            ``shear[j]`` = sum of the forces on nodes beyond joint j [N] and
            ``bending[j]`` = their moment about joint j, plus the moments [N*m].
        """
        if force.ndim > 1:
            return joint_forces(self.half, self._weights[2], force, moment)
        work = work or self.workspace()
        shear, bending, step = work.shear, work.bending, work.step
        f = force[1:]
        np.cumsum(f[::-1], out=shear[::-1])
        np.multiply(f, self.half, out=step)
        if moment is not None:
            step += moment[1:]
        # moment carried from joint j+1 to joint j by the shear beyond it
        carried = bending[:-1]  # scratch until the last sum overwrites it
        np.multiply(shear[1:], self._weights[2], out=carried)
        step[:-1] += carried
        np.cumsum(step[::-1], out=bending[::-1])
        return shear, bending

    def node_motion(
        self, q_t: np.ndarray, q_r: np.ndarray, work: Workspace | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """Deflection and slope of every node for joint coordinates, with node 0 held.

        Parameters
        ----------
        q_t, q_r : ndarray, shape (n,) or (n, batch)
            Prismatic [m] and revolute [rad] joint coordinates.
        work : Workspace, optional
            Arrays to write the result into (1-D coordinates only); ``q_t`` and ``q_r``
            must not be its ``step``.

        Returns
        -------
        w, theta : ndarray, shape (n + 1,) or (n + 1, batch)
            Node deflections [m] and slopes [rad].
        """
        if q_t.ndim > 1:
            return node_motion(self.half, q_t, q_r)
        work = work or self.workspace()
        w, theta, step = work.w, work.theta, work.step
        theta[0] = 0.0
        np.cumsum(q_r, out=theta[1:])
        np.add(theta[:-1], theta[1:], out=step)
        step *= self.half
        step += q_t
        w[0] = 0.0
        np.cumsum(step, out=w[1:])
        return w, theta

    def cantilever(
        self, force: np.ndarray, moment: np.ndarray | None, work: Workspace | None = None
    ) -> tuple[np.ndarray, ...]:
        """Static response of the chain clamped at node 0: (w, theta, q_t, q_r).

        ``force`` and ``moment`` have shape (n + 1,) or (n + 1, batch); ``moment`` may be
        None (no moments). Batches are swept by `joint_forces` and `node_motion`, all
        columns at once. With a ``work`` space (1-D loads) the results are its arrays,
        overwritten by the next sweep that uses it.
        """
        inv_t, inv_r, _ = self._weights
        if force.ndim > 1:
            shear, bending = self.joint_forces(force, moment)
            q_t, q_r = shear * inv_t[:, None], bending * inv_r[:, None]
            return (*self.node_motion(q_t, q_r), q_t, q_r)
        work = work or self.workspace()
        q_t, q_r = self.joint_forces(force, moment, work)
        q_t *= inv_t  # the shear and moment arrays become the joint coordinates
        q_r *= inv_r
        w, theta = self.node_motion(q_t, q_r, work)
        return w, theta, q_t, q_r


def joint_forces(
    half: np.ndarray, spacing: np.ndarray, force: np.ndarray, moment: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray]:
    """`ParticleChain.joint_forces` of columns of loads, for one chain or a stack.

    Parameters
    ----------
    half : ndarray, shape (..., n)
        Half-lengths of the pieces [m].
    spacing : ndarray, shape (..., n - 1)
        The joint spacing half[j] + half[j + 1] [m].
    force, moment : ndarray, shape (..., n + 1, m)
        Node forces [N] and moments [N m] (or None), m columns of loads.

    Returns
    -------
    shear, bending : ndarray, shape (..., n, m)
        Shear [N] and moment [N m] in every joint, summed from the tip (the same
        additions, in the same order, as the 1-D sweep).
    """
    f = force[..., 1:, :]
    shear = np.cumsum(f[..., ::-1, :], axis=-2)[..., ::-1, :]
    step = f * half[..., :, None]
    if moment is not None:
        step += moment[..., 1:, :]
    # moment carried from joint j+1 to joint j by the shear beyond it
    step[..., :-1, :] += shear[..., 1:, :] * spacing[..., :, None]
    return shear, np.cumsum(step[..., ::-1, :], axis=-2)[..., ::-1, :]


def node_motion(
    half: np.ndarray, q_t: np.ndarray, q_r: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """`ParticleChain.node_motion` of columns of joint coordinates, one chain or a stack.

    ``half`` has shape (..., n), ``q_t`` [m] and ``q_r`` [rad] (..., n, m); returns the
    node deflections [m] and slopes [rad], (..., n + 1, m), with node 0 held.
    """
    shape = q_t.shape[:-2] + (q_t.shape[-2] + 1, q_t.shape[-1])
    theta = np.zeros(shape)
    theta[..., 1:, :] = np.cumsum(q_r, axis=-2)
    step = (theta[..., :-1, :] + theta[..., 1:, :]) * half[..., :, None] + q_t
    w = np.zeros(shape)
    w[..., 1:, :] = np.cumsum(step, axis=-2)
    return w, theta


@dataclass(frozen=True, eq=False)
class Workspace:
    """Scratch arrays of one chain: joint-sized ``shear``, ``bending``, ``step`` and
    node-sized ``w``, ``theta``."""

    shear: np.ndarray
    bending: np.ndarray
    step: np.ndarray
    w: np.ndarray
    theta: np.ndarray


def build_chain(beam: Beam, divisions: int, disposition: Disposition = "paper") -> ParticleChain:
    """The RMB chain of ``beam`` with ``divisions`` equal divisions per segment.

    Segments are first split at point masses and springs, so that every attachment
    falls on a division end, where both dispositions have a particle. ``beam.theory``
    decides the rotary inertia of the particles (Rayleigh, Timoshenko) and the shear
    flexibility of the prismatic springs (Timoshenko); see the module notes.
    """
    if disposition not in _DISPOSITIONS:
        raise BeamError(
            f"disposition must be one of {', '.join(map(repr, _DISPOSITIONS))}, got {disposition!r}"
        )
    beam = beam.split_at_attachments()
    offsets, fractions = (np.array(v) for v in _DISPOSITIONS[disposition])
    length = beam.length
    rotary = beam.theory != "euler-bernoulli"
    positions = [np.zeros(1)]
    masses = [np.zeros(1)]
    inertias = [np.zeros(1)]
    for seg, x0, x1 in zip(beam.segments, beam.boundaries[:-1], beam.boundaries[1:], strict=True):
        t = (np.arange(divisions)[:, None] + offsets[None, :]).ravel() / divisions
        xs = x0 + (x1 - x0) * t
        xs[t == 1.0] = x1
        positions.append(xs)
        masses.append(np.tile(fractions * seg.mass / divisions, divisions))
        if rotary:  # each particle carries rho I times the length its mass stands for
            share = seg.rotary_inertia_per_length * seg.length / divisions
            inertias.append(np.tile(fractions * share, divisions))
    x_all = np.concatenate(positions)
    m_all = np.concatenate(masses)
    j_all = np.concatenate(inertias) if rotary else None
    if np.any(x_all[1:] < x_all[:-1]):  # pragma: no cover - laid out in order already
        order = np.argsort(x_all, kind="stable")
        x_all, m_all = x_all[order], m_all[order]
        j_all = None if j_all is None else j_all[order]
    # merge coincident points (Simpson's shared division ends, x = 0)
    tol = COINCIDENT * length
    new = np.concatenate([[True], np.diff(x_all) > tol])
    group = np.cumsum(new) - 1
    x = x_all[new]
    mass = np.bincount(group, weights=m_all)
    inertia = np.zeros_like(mass) if j_all is None else np.bincount(group, weights=j_all)

    on = attachments_on_nodes(beam, x)
    mass += on.mass
    inertia += on.inertia
    stiff: dict[tuple[int, str], float] = {}
    for kind, finite, held in (("w", on.k_t, on.held_t), ("theta", on.k_r, on.held_r)):
        for k in np.flatnonzero(held | (finite > 0)):
            stiff[(int(k), kind)] = math.inf if held[k] else float(finite[k])
    attachments = tuple(
        Attachment(node, kind, value)  # type: ignore[arg-type]
        for (node, kind), value in sorted(stiff.items())
    )

    a = np.diff(x)
    mid = x[:-1] + a / 2
    segment = beam.segment_index(mid)
    ei = np.array([s.bending_stiffness for s in beam.segments])[segment]
    if beam.theory == "timoshenko":  # the piece's shear flexibility in series with bending
        kga = np.array([s.shear_stiffness for s in beam.segments])[segment]
        c_t = 1.0 / (a**3 / (12.0 * ei) + a / kga)
    else:
        c_t = 12.0 * ei / a**3
    loads = None
    if beam.loadings:
        # Winkler springs: k times the length each particle's mass stands for
        ground = [np.zeros(1)] + [
            np.tile(fractions * seg.foundation * seg.length / divisions, divisions)
            for seg in beam.segments
        ]
        g_all = np.concatenate(ground)
        if np.any(x_all[1:] < x_all[:-1]):  # pragma: no cover - laid out in order already
            g_all = g_all[np.argsort(np.concatenate(positions), kind="stable")]
        loads = ChainLoads(
            axial=np.asarray(beam.axial_force(mid), dtype=float),
            # N is linear on a piece (no point mass or segment end inside it)
            axial_change=2.0 * np.asarray(
                beam.axial_force(mid + a / 4) - beam.axial_force(mid - a / 4), dtype=float
            ),
            shear_layer=np.array([s.foundation_shear for s in beam.segments])[segment],
            ground=np.bincount(group, weights=g_all, minlength=len(x)),
            bending_share=c_t * a**3 / (12.0 * ei),
        )
    return ParticleChain(
        x=x,
        mass=mass,
        inertia=inertia,
        half=a / 2,
        c_t=c_t,
        c_r=ei / a,
        attachments=attachments,
        length=length,
        loads=loads,
    )


@dataclass(frozen=True, kw_only=True, eq=False)
class RmbModeShape(ModeShape):
    """A mode of the rigid multibody model.

    Held as joint coordinates (``q_t``, ``q_r``) plus the rigid motion (``w0``, ``theta0``)
    of the first body. The deflection is piecewise linear (rigid bodies between joints),
    the slope piecewise constant; the bending moment and shear force are those carried
    by the joint springs (M = c_r q_r, shear = c_t q_t), linear and constant between a
    joint and the next particle, as the statics of massless rigid bodies require.
    ``points`` are the particles (nodes with mass) and their deflections.
    """

    chain: ParticleChain
    q_t: np.ndarray
    q_r: np.ndarray
    w0: float = 0.0
    theta0: float = 0.0

    @cached_property
    def _motion(self) -> tuple[np.ndarray, np.ndarray]:
        w, theta = self.chain.node_motion(self.q_t, self.q_r)
        return w + self.w0 + self.theta0 * self.chain.x, theta + self.theta0

    def _body(self, x: np.ndarray) -> np.ndarray:
        return np.searchsorted(self.chain.joints, x, side="left")

    def _deflection(self, x: np.ndarray) -> np.ndarray:
        w, theta = self._motion
        k = self._body(x)
        return np.asarray(w[k] + theta[k] * (x - self.chain.x[k]))

    def _slope(self, x: np.ndarray) -> np.ndarray:
        return np.asarray(self._motion[1][self._body(x)])

    def _bending_moment(self, x: np.ndarray) -> np.ndarray:
        chain = self.chain
        s = chain.joints
        shear = chain.c_t * self.q_t
        moment = chain.c_r * self.q_r
        k = self._body(x)
        n = chain.n_joints
        left = np.clip(k - 1, 0, n - 1)  # the joint left of body k
        right = np.clip(k, 0, n - 1)  # the joint right of body k
        from_left = moment[left] - shear[left] * (x - s[left])
        from_right = moment[right] + shear[right] * (s[right] - x)
        out = np.where(x < chain.x[k], from_left, from_right)
        out = np.where((k == 0) & (x < chain.x[0]), 0.0, out)
        return np.where(k >= n, np.where(x < chain.x[-1], from_left, 0.0), out)

    def _shear_force(self, x: np.ndarray) -> np.ndarray:
        chain = self.chain
        shear = chain.c_t * self.q_t
        k = self._body(x)
        n = chain.n_joints
        left = np.clip(k - 1, 0, n - 1)
        right = np.clip(k, 0, n - 1)
        beyond = np.where(x < chain.x[k], shear[left], np.where(k >= n, 0.0, shear[right]))
        return -beyond  # V = dM/dx = -(sum of the forces beyond x)

    def _modal_mass(self) -> float:
        w, theta = self._motion
        return float(np.sum(self.chain.mass * w**2) + np.sum(self.chain.inertia * theta**2))

    def _sample_points(self) -> np.ndarray:
        return np.concatenate([self.chain.x, self.chain.joints])

    def _samples(self) -> np.ndarray:
        # the deflection is linear on each body: its extremes are at the body ends (joints)
        w, theta = self._motion
        half = self.chain.half
        return np.concatenate([w, w[:-1] + theta[:-1] * half, w[1:] - theta[1:] * half])

    @property
    def points(self) -> tuple[np.ndarray, np.ndarray]:
        """Particle positions [m] and their (scaled) deflections."""
        w, _ = self._motion
        has_mass = self.chain.mass > 0
        return self.chain.x[has_mass], self.scale * w[has_mass]
