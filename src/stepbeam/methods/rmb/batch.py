"""The rigid multibody method for many designs of one topology at once (frequencies only).

The fast formulation (`.fast`, the default) for designs that share a topology
(`design_row`: the theory, the divisions and disposition, the pieces after the split at
the attachments, what every boundary holds and carries, the rigid-body modes), stacked
as arrays (designs, ...), every step of `.method.solve` taken for all of them together:

- the chain of `.chain.build_chain` (particle positions, masses and inertias, joint
  springs, attachments) as arrays, and its checks (`.method._check_finite`);
- the static compliance on the supports by the force method of `.fast._Rooted` and
  `.fast._saddle_inverse`: the cantilever fields of the attachments
  (`.chain.joint_forces`, `.chain.node_motion`, the sweeps of the per-design model),
  the primary pair of every design, the redundants' flexibility and its condition;
- the compliance m^(1/2) G m^(1/2) on the unit loads (the dense operator of
  `.fast._solve_chain`, with the inertia relief of the rigid-body modes), and its
  largest eigenvalues (`.._batch.largest_compliances`), the dense branch of
  `.._eigen.largest_eigenpairs`.

Chains of more than `.fast.DENSE_LIMIT` mass degrees of freedom (Rayleigh and Timoshenko
beams at the default 3 divisions: 72), which the per-design solver hands to Lanczos
with a tolerance of zero, are solved densely here up to `MAX_DOF`: both give the
eigenvalues to rounding (measured agreement 2e-14 on the layouts of
tests/test_batch_fem_rmb.py).

The paper's singular mass matrix is never formed: the fast formulation's operator has
only the mass-carrying degrees of freedom (the massless ones are condensed by the
compliance itself), so the stacked problems are the small symmetric ones of the
per-design solver. The literal formulation (``formulation="paper"``) is solved one
design at a time.

A design is reported not solved, for the per-design `.method.solve`, wherever that
solver takes another path or says more than the frequencies: a chain that is not
finite, heavy degrees of freedom (`.fast._heavy_dofs`, deflated per design), supports
whose force method is singular or conditioned worse than `.fast._REROOT_CONDITION`
(the per-design solver then roots the chain at its other end), a compliance that is
not finite or not positive, and any mode whose rounding estimate (`.fast._solve_chain`:
50 eps mu_1 / mu plus the support rounding, bounded here by `_support_bound`) could
reach the warning level `.method._WARN_ROUNDING`.

`design_row` sends to the per-design path: beams that are not `.._batch.plain`, soft
springs, options the fast formulation does not take here (``formulation="paper"``), more
modes than the chain has, and chains of more than `MAX_DOF` mass degrees of freedom.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, get_args

import numpy as np

from ...errors import BeamError
from ...model import Beam
from ...results import Normalization
from .._batch import (
    Row,
    StackedPieces,
    largest_compliances,
    mass_orthonormal_stack,
    pieces,
    plain,
    solve_in_chunks,
)
from .._common import check_choice, check_count, has_soft_springs
from .chain import _DISPOSITIONS, COINCIDENT, Disposition, joint_forces, node_motion
from .fast import _HEAVY_RATIO, _MAX_HEAVY, _REROOT_CONDITION
from .loads import Geometric
from .method import _WARN_ROUNDING, FORMULATIONS

__all__ = ["MAX_DOF", "Settings", "design_row", "settings", "solve_rows"]

#: chains with more mass degrees of freedom than this are solved one by one: the dense
#: stacked problem costs n^3 per design, the per-design Lanczos about n (measured on the
#: paper's beam, 3 modes, batch against loop per design: 9.9x at 36 degrees of freedom,
#: 3.6x at 60, 2.8x at 96, 1.3x at 144, 1.0x at 192; Rayleigh 5.2x at 72, 1.4x at 192,
#: 0.7x at 288)
MAX_DOF = 150
_EPS = float(np.finfo(float).eps)
#: a bound must clear its limit by this factor
_MARGIN = 0.5


@dataclass(frozen=True)
class Settings:
    """The options of `.method.solve` that the batch path takes."""

    divisions: int
    disposition: Disposition


def settings(options: dict[str, Any]) -> Settings | None:
    """The options as `Settings`; None if they are invalid or ask for the paper's form."""
    try:
        divisions = check_count("divisions", options.get("divisions", 3))
        disposition = check_choice(
            "disposition", options.get("disposition", "paper"), get_args(Disposition)
        )
        formulation = check_choice(
            "formulation", options.get("formulation", "auto"), FORMULATIONS
        )
        check_choice(
            "normalization", options.get("normalization", "max"), get_args(Normalization)
        )
        check_choice("geometric", options.get("geometric", "consistent"), get_args(Geometric))
    except BeamError:
        return None
    if formulation == "paper":
        return None
    return Settings(divisions, disposition)


def _layout(settings: Settings, n_pieces: int) -> tuple[int, int]:
    """Particles per piece and the nodes of the chain (after merging coincident points)."""
    per = 3 * settings.divisions if settings.disposition == "paper" else 2 * settings.divisions
    return per, n_pieces * per + 1


def design_row(beam: Beam, settings: Settings, n_modes: int) -> Row | None:
    """The topology key and `.._batch.Pieces` of ``beam``, or None (per-design path).

    The key is (theory, divisions, disposition, `.._batch.Pieces.pattern`, rigid-body
    modes); see the module doc for the beams that have none.
    """
    if not plain(beam) or has_soft_springs(beam):
        return None
    p = pieces(beam)
    pattern = p.pattern
    n_rigid = len(p.rigid)
    _, n_nodes = _layout(settings, len(p.props))
    # mass degrees of freedom: every particle, and node 0 if something sits there
    first = settings.disposition == "simpson" or pattern[0][4]
    n_w = n_nodes - 1 + int(first)
    if beam.theory != "euler-bernoulli":
        n_t = n_nodes - 1 + int(settings.disposition == "simpson" or pattern[0][5])
    else:
        n_t = sum(int(row[5]) for row in pattern)
    n_dof = n_w + n_t
    if n_modes - n_rigid > n_dof - n_rigid or n_dof > MAX_DOF:
        return None
    key = (beam.theory, settings.divisions, settings.disposition, pattern, n_rigid)
    return key, p


def solve_rows(
    rows: Sequence[Row], n_modes: int, settings: Settings
) -> tuple[np.ndarray, np.ndarray]:
    """The ``n_modes`` lowest circular frequencies of designs of one key [rad/s].

    As `.._batch.solve_in_chunks` returns them: NaN rows where not solved (those designs
    are for `.method.solve`).
    """
    key = rows[0][0]
    assert isinstance(key, tuple)
    theory, _, _, pattern, n_rigid = key
    _, n_nodes = _layout(settings, len(pattern) - 1)

    def solve(st: StackedPieces) -> tuple[np.ndarray, np.ndarray]:
        chain = _Chains.build(st, str(theory), settings, np.array(pattern))
        return _solve(chain, int(n_rigid), n_modes)

    return solve_in_chunks(rows, n_modes, 4 * n_nodes * n_nodes, solve)


@dataclass(frozen=True, eq=False)
class _Chains:
    """The `.chain.ParticleChain` of D designs of one topology, arrays (D, ...).

    ``kinds`` and ``nodes`` are the attachments' (0 = w, 1 = theta), sorted as
    `.chain.build_chain` sorts them; ``stiffness`` their values (D, n_att) [N/m, N m/rad,
    inf = rigid]; ``rigid`` the rigid-body modes (D, n_rigid, 2); ``ok`` the designs
    whose chain is what `.chain.build_chain` builds (their coincident points merge alike).
    """

    x: np.ndarray
    mass: np.ndarray
    inertia: np.ndarray
    half: np.ndarray
    c_t: np.ndarray
    c_r: np.ndarray
    nodes: np.ndarray
    kinds: np.ndarray
    stiffness: np.ndarray
    length: np.ndarray
    rigid: np.ndarray
    ok: np.ndarray

    @staticmethod
    def build(
        st: StackedPieces, theory: str, settings: Settings, pattern: np.ndarray
    ) -> _Chains:
        """`.chain.build_chain` of every design (the pieces are the split beam's)."""
        divisions = settings.divisions
        offsets, fractions = (np.array(v) for v in _DISPOSITIONS[settings.disposition])
        props = st.props
        n_designs, n_pieces = props.shape[:2]
        t = (np.arange(divisions)[:, None] + offsets[None, :]).ravel() / divisions
        x0, x1 = st.boundaries[:, :-1, None], st.boundaries[:, 1:, None]
        xs = x0 + (x1 - x0) * t
        xs[..., t == 1.0] = np.broadcast_to(x1, xs[..., t == 1.0].shape)
        x_all = np.concatenate([np.zeros((n_designs, 1)), xs.reshape(n_designs, -1)], axis=1)
        seg_mass = props[:, :, 2] * props[:, :, 0]  # Segment.mass
        masses = np.tile(fractions * seg_mass[..., None] / divisions, divisions)
        m_all = np.concatenate([np.zeros((n_designs, 1)), masses.reshape(n_designs, -1)], 1)
        rotary = theory != "euler-bernoulli"
        if rotary:  # each particle carries rho I times the length its mass stands for
            share = props[:, :, 4] * props[:, :, 0] / divisions
            inertias = np.tile(fractions * share[..., None], divisions)
            j_all = np.concatenate(
                [np.zeros((n_designs, 1)), inertias.reshape(n_designs, -1)], axis=1
            )
        length = st.boundaries[:, -1]
        # merge coincident points (Simpson's shared division ends, x = 0)
        new = np.concatenate(
            [np.ones((n_designs, 1), dtype=bool),
             np.diff(x_all, axis=1) > COINCIDENT * length[:, None]], axis=1
        )
        ok = np.all(new == new[:1], axis=1)
        starts = np.flatnonzero(new[0])
        x = np.ascontiguousarray(x_all[:, starts])
        mass = np.add.reduceat(m_all, starts, axis=1)
        inertia = np.add.reduceat(j_all, starts, axis=1) if rotary else np.zeros_like(mass)
        # the boundaries' nodes, and what sits on them (`.._common.attachments_on_nodes`)
        group = np.cumsum(new[0]) - 1
        per = len(t)
        at = group[np.arange(n_pieces + 1) * per]
        mass[:, at] += st.attached[:, :, 0]
        inertia[:, at] += st.attached[:, :, 1]
        entries = [  # (node, kind), sorted: "theta" < "w" at one node
            (q, dof) for q in range(n_pieces + 1) for dof in (1, 0)
            if pattern[q, dof] or pattern[q, 2 + dof]
        ]
        where_b = np.array([q for q, _ in entries], dtype=int)
        kinds = np.array([dof for _, dof in entries], dtype=int)
        held = pattern[where_b, kinds] if len(entries) else np.zeros(0, dtype=bool)
        stiffness = np.where(held, np.inf, st.attached[:, where_b, 2 + kinds])

        a = np.diff(x, axis=1)
        piece = np.searchsorted(at, np.arange(len(starts) - 1), side="right") - 1
        by_joint = np.ascontiguousarray(np.moveaxis(props[:, piece, 1:4], 2, 0))
        ei, kga = by_joint[0], by_joint[2]
        if theory == "timoshenko":  # the piece's shear flexibility in series with bending
            c_t = 1.0 / (a**3 / (12.0 * ei) + a / kga)
        else:
            c_t = 12.0 * ei / a**3
        return _Chains(
            x=x, mass=mass, inertia=inertia, half=a / 2, c_t=c_t, c_r=ei / a,
            nodes=at[where_b], kinds=kinds, stiffness=stiffness, length=length,
            rigid=st.rigid, ok=ok,
        )

    def cantilever(
        self, force: np.ndarray, moment: np.ndarray | None
    ) -> tuple[np.ndarray, np.ndarray]:
        """The chains clamped at node 0 (`.chain.ParticleChain.cantilever`).

        Node loads (D, n + 1, m) in; w [m] and theta [rad] (D, n + 1, m) out.
        """
        with np.errstate(all="ignore"):
            inv_t, inv_r = 1.0 / self.c_t, 1.0 / self.c_r
        shear, bending = joint_forces(
            self.half, self.half[:, :-1] + self.half[:, 1:], force, moment
        )
        return node_motion(self.half, shear * inv_t[:, :, None], bending * inv_r[:, :, None])


def _finite(chain: _Chains) -> np.ndarray:
    """`.method._check_finite` of every design (True: finite and positive)."""
    with np.errstate(all="ignore"):
        out = np.ones(chain.x.shape[0], dtype=bool)
        for a in (chain.x, chain.mass, chain.inertia, chain.c_t, chain.c_r, chain.half):
            out &= np.isfinite(a).all(axis=1)
        for a in (chain.c_t, chain.c_r, chain.half):
            out &= (a > 0).all(axis=1)
    return out


def _light(chain: _Chains) -> np.ndarray:
    """No degree of freedom that `.fast._heavy_dofs` could call heavy (with a margin)."""
    weights = np.concatenate([chain.mass, chain.inertia / chain.length[:, None] ** 2], axis=1)
    n_top = min(_MAX_HEAVY + 1, weights.shape[1])
    ordered = -np.sort(-weights, axis=1)
    light = ordered[:, n_top:].sum(axis=1)
    top = ordered[:, :n_top]
    rest = light[:, None] + np.cumsum(top[:, ::-1], axis=1)[:, ::-1]  # all but the k heaviest
    rest = np.concatenate([rest, light[:, None]], axis=1)
    heavy = np.zeros(weights.shape[0], dtype=bool)
    for k in range(1, n_top):
        heavy |= top[:, k - 1] > _MARGIN * _HEAVY_RATIO * rest[:, k]
    return ~heavy


@dataclass(frozen=True, eq=False)
class _Supports:
    """`.fast._Rooted` of every design: the force method on the chains' attachments."""

    loaded: np.ndarray
    phi_w: np.ndarray
    phi_t: np.ndarray
    solution_map: np.ndarray
    magnitude_map: np.ndarray
    ok: np.ndarray


def _supports(chain: _Chains) -> _Supports:
    """The force method of `.fast._Rooted` and `.fast._saddle_inverse`, stacked.

    ``ok`` is False where the per-design solver raises or roots the chain at its other
    end (condition above `.fast._REROOT_CONDITION`).
    """
    n_designs, n_nodes = chain.x.shape
    nodes, kinds = chain.nodes, chain.kinds
    n_real = len(nodes)
    rigid = chain.rigid
    n_att = n_real + rigid.shape[1]
    e = np.zeros((n_designs, 2, n_att))
    e[:, 0, :n_real] = np.where(kinds == 0, 1.0, 0.0)
    e[:, 1, :n_real] = np.where(kinds == 0, chain.x[:, nodes], 1.0)
    e[:, :, n_real:] = np.swapaxes(rigid, 1, 2)
    loaded = np.flatnonzero(nodes > 0)
    force = np.zeros((n_designs, n_nodes, len(loaded)))
    moment = np.zeros_like(force)
    cols = np.arange(len(loaded))
    force[:, nodes[loaded][kinds[loaded] == 0], cols[kinds[loaded] == 0]] = 1.0
    moment[:, nodes[loaded][kinds[loaded] == 1], cols[kinds[loaded] == 1]] = 1.0
    phi_w, phi_t = chain.cantilever(force, moment)
    flex = np.zeros((n_designs, n_att, n_att))
    flex[:, :n_real, loaded] = _at_attachments(chain, phi_w, phi_t)
    with np.errstate(divide="ignore"):
        comp = np.concatenate([1.0 / chain.stiffness, np.zeros((n_designs, rigid.shape[1]))], 1)
    flex[:, np.arange(n_att), np.arange(n_att)] += comp
    solution, magnitude, condition, ok = _saddle_inverse(e, flex, chain.length)
    ok &= condition <= _REROOT_CONDITION
    return _Supports(loaded, phi_w, phi_t, solution, magnitude, ok)


def _at_attachments(chain: _Chains, w: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Each real attachment's functional (w or theta at its node) of fields (D, n + 1, m)."""
    return np.where(
        chain.kinds[None, :, None] == 0, w[:, chain.nodes, :], theta[:, chain.nodes, :]
    )


def _saddle_inverse(
    e_matrix: np.ndarray, flex: np.ndarray, length: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """`.fast._saddle_inverse` of every design: solution and magnitude maps, condition, ok.

    The primary pair (`.fast._primary_pair`) may differ between designs: the designs of
    each pair are solved together (a loop over the pairs, not the designs).
    """
    n_designs, _, n = e_matrix.shape
    s_z = np.stack([np.ones(n_designs), 1.0 / length], axis=1)
    e_z = s_z[:, :, None] * e_matrix
    norms = np.linalg.norm(e_z, axis=1)
    ok = np.all(norms > 0, axis=1) & np.isfinite(flex).all(axis=(1, 2))
    s_r = 1.0 / np.where(norms > 0, norms, 1.0)
    e_s = e_z * s_r[:, None, :]
    h_s = s_r[:, :, None] * np.where(ok[:, None, None], flex, 0.0) * s_r[:, None, :]
    solution = np.zeros((n_designs, 2 + n, 2 + n))
    magnitude = np.zeros_like(solution)
    condition = np.full(n_designs, np.inf)
    if n < 2:
        return solution, magnitude, condition, np.zeros(n_designs, dtype=bool)
    sing = np.linalg.svd(e_s, compute_uv=False)
    ok &= sing[:, -1] >= 1e-9 * sing[:, 0]
    # the primary pair of every design
    i, j = np.triu_indices(n, 1)
    det = np.abs(e_s[:, 0, i] * e_s[:, 1, j] - e_s[:, 1, i] * e_s[:, 0, j])
    h = np.abs(np.diagonal(h_s, axis1=1, axis2=2))
    peak = h.max(axis=1)
    floor = _EPS * np.where(peak > 0, peak, 1.0)
    with np.errstate(divide="ignore"):
        score = (np.maximum(h[:, i], h[:, j]) + floor[:, None]) / det
    best = np.argmin(score, axis=1)
    for pair in np.unique(best[ok]):
        sel = np.flatnonzero(ok & (best == pair))
        out = _pair_inverse(e_s[sel], h_s[sel], np.array([i[pair], j[pair]]), s_z[sel], s_r[sel])
        solution[sel], magnitude[sel], condition[sel], ok[sel] = out
    return solution, magnitude, condition, ok


def _pair_inverse(
    e_s: np.ndarray, h_s: np.ndarray, basis: np.ndarray, s_z: np.ndarray, s_r: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The null-space inverse of `.fast._saddle_inverse` for designs of one primary pair."""
    n_designs, _, n = e_s.shape
    free = np.setdiff1d(np.arange(n), basis)
    e_inv = np.linalg.inv(e_s[:, :, basis])
    particular = np.zeros((n_designs, n, 2))  # reactions of the primary pair alone
    particular[:, basis] = e_inv
    null = np.zeros((n_designs, n, n - 2))  # the redundants, each balanced by the pair
    null[:, basis] = -e_inv @ e_s[:, :, free]
    null[:, free, np.arange(n - 2)] = 1.0
    null_t = np.swapaxes(null, 1, 2)
    ok = np.ones(n_designs, dtype=bool)
    if n > 2:
        reduced = null_t @ h_s @ null
        reduced = 0.5 * (reduced + np.swapaxes(reduced, 1, 2))
        d = np.sqrt(np.abs(np.diagonal(reduced, axis1=1, axis2=2)))
        ok &= np.all(d > 0, axis=1)
        d = np.where(d > 0, d, 1.0)
        values = np.linalg.eigvalsh(reduced / d[:, :, None] / d[:, None, :])
        with np.errstate(divide="ignore", invalid="ignore"):
            condition = np.where(values[:, 0] > 0, values[:, -1] / values[:, 0], np.inf)
        ok &= condition * 1e3 * n * _EPS < 1.0
        safe = np.where(ok[:, None, None], reduced, np.eye(n - 2))
        inverse = np.linalg.solve(safe, np.broadcast_to(np.eye(n - 2), safe.shape))
        k_map = null @ inverse @ null_t
        k_abs = np.abs(null) @ np.abs(inverse) @ np.abs(null_t)
    else:
        k_map = k_abs = np.zeros((n_designs, n, n))
        condition = np.ones(n_designs)
    part_t = np.swapaxes(particular, 1, 2)
    r_b = particular - k_map @ (h_s @ particular)
    r_d = k_map
    z_b = part_t @ (h_s @ r_b)
    z_d = part_t @ (h_s @ r_d) - part_t
    p_abs, h_abs = np.abs(particular), np.abs(h_s)
    p_abs_t = np.swapaxes(p_abs, 1, 2)
    rb_abs = p_abs + k_abs @ (h_abs @ p_abs)
    zb_abs = p_abs_t @ (h_abs @ rb_abs)
    zd_abs = p_abs_t @ (h_abs @ k_abs) + p_abs_t
    maps = []
    for zb, zd, rb, rd, sign in ((z_b, z_d, r_b, r_d, -1.0), (zb_abs, zd_abs, rb_abs, k_abs, 1.0)):
        out = np.zeros((n_designs, 2 + n, 2 + n))
        # back to physical units; the right-hand side is [b; -d], so d-columns change sign
        out[:, :2, :2] = s_z[:, :, None] * zb * s_z[:, None, :]
        out[:, :2, 2:] = sign * (s_z[:, :, None] * zd * s_r[:, None, :])
        out[:, 2:, :2] = s_r[:, :, None] * rb * s_z[:, None, :]
        out[:, 2:, 2:] = sign * (s_r[:, :, None] * rd * s_r[:, None, :])
        maps.append(out)
    return maps[0], maps[1], condition, ok


def _solve(chain: _Chains, n_rigid: int, n_modes: int) -> tuple[np.ndarray, np.ndarray]:
    """`solve_rows` for one chunk of designs."""
    n_designs, n_nodes = chain.x.shape
    omega = np.full((n_designs, n_modes), np.nan)
    ok = chain.ok & _finite(chain)
    omega[:, : min(n_rigid, n_modes)] = 0.0
    n_elastic = n_modes - n_rigid
    if n_elastic <= 0:
        return omega, ok
    if not n_rigid:
        ok &= _light(chain)
    with np.errstate(all="ignore"):  # designs outside the range are masked out
        supports = _supports(chain)
    ok &= supports.ok
    # the mass degrees of freedom (the same in every design of the key)
    i_w = np.flatnonzero(chain.mass[0] > 0)
    i_t = np.flatnonzero(chain.inertia[0] > 0)
    ok &= np.all((chain.mass > 0) == (chain.mass[:1] > 0), axis=1)
    ok &= np.all((chain.inertia > 0) == (chain.inertia[:1] > 0), axis=1)
    s_w, s_t = np.sqrt(np.abs(chain.mass[:, i_w])), np.sqrt(np.abs(chain.inertia[:, i_t]))
    n_w, n_dof = len(i_w), len(i_w) + len(i_t)
    psi = np.zeros((n_designs, n_dof, n_rigid))
    if n_rigid:  # the rigid-body modes in the mass-weighted space, orthonormal
        a, b = chain.rigid[:, None, :, 0], chain.rigid[:, None, :, 1]
        psi[:, :n_w] = s_w[:, :, None] * (a + chain.x[:, i_w, None] * b)
        psi[:, n_w:] = s_t[:, :, None] * b
        psi, independent = mass_orthonormal_stack(psi)
        ok &= independent
    with np.errstate(all="ignore"):
        units = np.broadcast_to(np.eye(n_dof), (n_designs, n_dof, n_dof))
        u = units - psi @ (np.swapaxes(psi, 1, 2) @ units) if n_rigid else units
        force, moment = _loads(chain, i_w, i_t, s_w, s_t, u)
        w, theta = _respond(chain, supports, force, moment)
        c = np.concatenate([s_w[:, :, None] * w[:, i_w], s_t[:, :, None] * theta[:, i_t]], 1)
        if n_rigid:
            c = c - psi @ (np.swapaxes(psi, 1, 2) @ c)
        ok &= np.isfinite(c).all(axis=(1, 2))
        c[~ok] = 0.0
        mu, _, good = largest_compliances(c, n_elastic)
        ok &= good
        omega2 = 1.0 / mu
        ok &= np.isfinite(omega2).all(axis=1)
        omega[:, n_rigid:] = np.sqrt(omega2)
        support = np.zeros(n_designs)
        if len(supports.loaded):
            free_loads = _loads(chain, i_w, i_t, s_w, s_t, units) if n_rigid else (force, moment)
            support = _support_bound(chain, supports, i_w, i_t, s_w, s_t, *free_loads)
        rounding = 50 * _EPS * (mu[:, :1] / mu) + support[:, None] / mu
        ok &= np.all(rounding <= _MARGIN * _WARN_ROUNDING, axis=1)
    omega[~ok] = np.nan
    return omega, ok


def _loads(
    chain: _Chains, i_w: np.ndarray, i_t: np.ndarray, s_w: np.ndarray, s_t: np.ndarray,
    u: np.ndarray,
) -> tuple[np.ndarray, np.ndarray | None]:
    """Node forces and moments (D, n + 1, m) of mass-weighted loads ``u`` (D, n_dof, m)."""
    n_designs, n_nodes = chain.x.shape
    force = np.zeros((n_designs, n_nodes, u.shape[2]))
    force[:, i_w] = s_w[:, :, None] * u[:, : len(i_w)]
    if not len(i_t):
        return force, None
    moment = np.zeros_like(force)
    moment[:, i_t] = s_t[:, :, None] * u[:, len(i_w) :]
    return force, moment


def _respond(
    chain: _Chains, supports: _Supports, force: np.ndarray, moment: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray]:
    """`.fast._Rooted.solve` of loads (D, n + 1, m): node deflections and slopes."""
    w, theta = chain.cantilever(force, moment)
    n_att = supports.solution_map.shape[1] - 2
    rhs = np.zeros((force.shape[0], 2 + n_att, force.shape[2]))
    rhs[:, 0] = force.sum(axis=1)
    rhs[:, 1] = np.einsum("dn,dnm->dm", chain.x, force)
    if moment is not None:
        rhs[:, 1] += moment.sum(axis=1)
    rhs[:, 2 : 2 + len(chain.nodes)] = -_at_attachments(chain, w, theta)
    sol = supports.solution_map @ rhs
    w0, theta0 = sol[:, :1], sol[:, 1:2]
    if len(supports.loaded):
        reactions = sol[:, 2 + supports.loaded]
        w, theta = w - supports.phi_w @ reactions, theta - supports.phi_t @ reactions
    return w + w0 + chain.x[:, :, None] * theta0, theta + theta0


def _support_bound(
    chain: _Chains,
    supports: _Supports,
    i_w: np.ndarray,
    i_t: np.ndarray,
    s_w: np.ndarray,
    s_t: np.ndarray,
    force: np.ndarray,
    moment: np.ndarray | None,
) -> np.ndarray:
    """A bound on `.fast._solve_chain`'s support rounding times mu, every design (D,).

    ``force`` and ``moment`` are the unit mass-weighted loads (`_loads` of the identity).
    The per-design bound of a mode u (|u| = 1) is |eps (n_att + 2) P A R |u||, with R the
    absolute right-hand side of each unit load (load sums, moments, the attachments'
    cantilever fields), A the absolute maps of `.fast._saddle_inverse` and P the absolute
    fields that carry the rigid motion and the reactions to the particles
    (`.fast._Rooted.rounding`); it is at most eps (n_att + 2) (|Q|_1 |Q|_inf)^(1/2),
    Q = P A R, which needs only products with vectors of ones.
    """
    n_designs = force.shape[0]
    n_att = supports.solution_map.shape[1] - 2
    n_w = len(i_w)
    w, theta = chain.cantilever(force, moment)
    r = np.zeros((n_designs, 2 + n_att, force.shape[2]))
    r[:, 0] = np.abs(force).sum(axis=1)
    r[:, 1] = np.einsum("dn,dnm->dm", np.abs(chain.x), np.abs(force))
    if moment is not None:
        r[:, 1] += np.abs(moment).sum(axis=1)
    r[:, 2 : 2 + len(chain.nodes)] = np.abs(_at_attachments(chain, w, theta))
    a = supports.magnitude_map + np.abs(supports.solution_map)
    n_dof = force.shape[2]
    p = np.zeros((n_designs, n_dof, 2 + n_att))
    p[:, :n_w, 0] = 1.0
    p[:, :n_w, 1] = np.abs(chain.x[:, i_w])
    p[:, n_w:, 1] = 1.0
    p[:, :n_w, 2 + supports.loaded] = np.abs(supports.phi_w[:, i_w])
    p[:, n_w:, 2 + supports.loaded] = np.abs(supports.phi_t[:, i_t])
    p *= np.concatenate([s_w, s_t], axis=1)[:, :, None]
    ones = np.ones((n_designs, n_dof, 1))
    rows = p @ (a @ (r @ ones))  # Q 1: the row sums
    columns = np.swapaxes(ones, 1, 2) @ p @ a @ r  # 1^T Q: the column sums
    norm = np.sqrt(rows.max(axis=(1, 2)) * columns.max(axis=(1, 2)))
    return np.asarray((n_att + 2) * _EPS * norm * (1.0 + 1e-6))
