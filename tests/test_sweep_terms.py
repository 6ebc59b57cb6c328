"""The exact method's stacked member terms and elimination compute, bit for bit, what the
formulas compute one quantity and one trial at a time.

References: the formulas of `stepbeam.methods.exact.member` (module docstring: k1..k6
closed forms and series in u = nu^4, J0 = j - (1 - (-1)^j sgn D) / 2, the Krylov-Duncan
transfer entries) and of `stepbeam.methods.exact.sweep` (the block pivots D = S + K11,
S' = K22 - K21 D^-1 K12 or S' = H W Z^-1 with [Z; W] = C0 + C S, the rounding factors),
written out below entry by entry, trial by trial; the clamped-clamped frequencies by
Newton's method on cos(nu) cosh(nu) = 1.
"""

from __future__ import annotations

import numpy as np
import pytest

from stepbeam import FREE, STEEL, Beam, Circle, PointMass, Segment, Spring, paper_beam
from stepbeam.methods.exact import member
from stepbeam.methods.exact import sweep as sw


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal bit patterns (NaN and the sign of zero included)."""
    a, b = np.ascontiguousarray(a, dtype=float), np.ascontiguousarray(b, dtype=float)
    return a.shape == b.shape and bool(np.array_equal(a.view(np.uint64), b.view(np.uint64)))


# --------------------------------------------------------------------------- members
def _one_series(coefficients: np.ndarray, u: np.ndarray) -> np.ndarray:
    out = np.full_like(u, coefficients[-1])
    for c in coefficients[-2::-1]:
        out = out * u + c
    return out


def _coefficients_one_at_a_time(nu: np.ndarray) -> list[np.ndarray]:
    """k1..k6 and D / cosh(nu): closed forms above NU_SERIES, series at or below."""
    small = nu <= member.NU_SERIES
    x = np.where(small, 2.0, nu)
    e = np.exp(-x)
    e2 = e * e
    sech = 2.0 * e / (1.0 + e2)
    tanh = (1.0 - e2) / (1.0 + e2)
    c, s = np.cos(x), np.sin(x)
    d = sech - c
    x2 = x * x
    closed = [
        x2 * x * (c * tanh + s) / d,
        x2 * s * tanh / d,
        x * (s - c * tanh) / d,
        x2 * x * (tanh + s * sech) / d,
        x2 * (1.0 - c * sech) / d,
        x * (tanh - s * sech) / d,
    ]
    u = np.where(small, nu, 0.0) ** 4
    series = [_one_series(member._K_SERIES[j], u) for j in range(6)]
    d_series = u * _one_series(member._Q_SERIES, u) / np.cosh(np.minimum(nu, 1e3))
    out = [np.where(small, series[j], closed[j]) for j in range(6)]
    return [*out, np.where(small, d_series, d)]


def _random_members(rng: np.random.Generator, shape: tuple[int, int], top: float):
    length = rng.uniform(0.01, 2.0, shape)
    ei = rng.uniform(1.0, 1e4, shape)
    nu = rng.uniform(0.0, top, shape)
    if nu.size > 2:
        nu[..., 0] = 0.0  # omega = 0
        nu.flat[1] = 1.0  # the limits of the transfer form and of the series, exactly
        nu.flat[2] = member.NU_SERIES
    return length, ei, (nu / length) ** 4


@pytest.mark.parametrize("top", [0.9, 1.4, 3.0, 40.0, 800.0])
@pytest.mark.parametrize("shape", [(1, 1), (4, 7), (12, 60)])  # the last above _EXPAND
def test_member_rows_are_the_formulas_one_at_a_time(top: float, shape: tuple[int, int]) -> None:
    rng = np.random.default_rng(int(top * 10) + shape[1])
    length, ei, b4 = _random_members(rng, shape, top)
    with np.errstate(all="ignore"):
        rows = member.member_rows(length, ei, b4)
        nu = length * np.sqrt(np.sqrt(b4))
        k1, k2, k3, k4, k5, k6, d = _coefficients_one_at_a_time(nu)
        scale = ei / length**3
        expected = {
            "a": scale * k1, "b": scale * k2 * length, "c": scale * k3 * length**2,
            "pww": -scale * k4, "pwt": scale * k5 * length, "ptt": scale * k6 * length**2,
        }
        j = np.floor(nu / np.pi)
        parity = 1.0 - 2.0 * (j % 2)
        sign = np.where(d >= 0, 1.0, -1.0)
        j0 = (j - (1.0 - parity * sign) / 2.0).astype(np.int64)
        blocks = member.stiffness_blocks(length, ei, b4)
        coefficients = member.stiffness_coefficients(nu)
    for name, value in expected.items():
        assert _same(getattr(blocks, name), value), name
    assert _same(rows.nu, nu)
    assert np.array_equal(rows.j0, j0) and np.array_equal(blocks.j0, j0)
    for got, want in zip(coefficients, (k1, k2, k3, k4, k5, k6, d), strict=True):
        assert _same(got, want)
    # the transfer series of the short members, in the same Horner loop
    short = nu <= member.NU_TRANSFER
    assert np.array_equal(rows.short, short)
    if short.any():
        assert rows.phi is not None
        u = np.where(short, nu, 0.0) ** 4
        for k in range(4):
            assert _same(rows.phi[k], _one_series(member._PHI_SERIES[k], u))
    else:
        assert rows.phi is None


def test_transfer_terms_are_the_formulas() -> None:
    rng = np.random.default_rng(7)
    length, ei, b4 = _random_members(rng, (5, 9), 1.0)
    nu = length * np.sqrt(np.sqrt(b4))
    u = nu**4
    p0, p1, p2, p3 = (_one_series(member._PHI_SERIES[k], u) for k in range(4))
    t = member.transfer_terms(length, ei, b4, u)
    # the factor form of `member.transfer_rows`, one quantity at a time
    l2 = length * length
    nu4 = b4 * (l2 * l2)
    assert _same(t.tp, p0)
    assert _same(t.tq, p1 * length)
    assert _same(t.tr, p3 * (1.0 / (6.0 * length)) * nu4)
    assert _same(t.te, p2 * (l2 / (2.0 * ei)))
    assert _same(t.tf, p3 * (l2 * length / (6.0 * ei)))
    assert _same(t.tg, p1 * (length / ei))
    assert _same(t.th, (ei / l2) * (ei / l2) * nu4)
    assert _same(t.th_te, p2 * (ei / l2 / 2.0) * nu4)
    assert _same(t.th_tf, p3 * (ei / (6.0 * length)) * nu4)
    assert _same(t.th_tg, p1 * (ei / (l2 * length)) * nu4)
    # ... which are the Krylov-Duncan entries l^k phi_k / (k! EI^..) to rounding
    close = {"rtol": 8 * np.finfo(float).eps, "atol": 0.0}
    np.testing.assert_allclose(t.tr, b4 * length**3 * p3 / 6.0, **close)
    np.testing.assert_allclose(t.te, length**2 * p2 / (2.0 * ei), **close)
    np.testing.assert_allclose(t.tf, length**3 * p3 / (6.0 * ei), **close)
    np.testing.assert_allclose(t.tg, length * p1 / ei, **close)
    np.testing.assert_allclose(t.th, ei * ei * b4, **close)
    for product, entry in ((t.th_te, t.te), (t.th_tf, t.tf), (t.th_tg, t.tg)):
        np.testing.assert_allclose(product, t.th * entry, **close)


def _newton_distance(nu: np.ndarray) -> np.ndarray:
    j = np.maximum(np.round(nu / np.pi - 0.5), 1.0)
    pole = (j + 0.5) * np.pi
    for _ in range(4):
        e = np.exp(-pole)
        sech = 2.0 * e / (1.0 + e * e)
        tanh = (1.0 - e * e) / (1.0 + e * e)
        pole = pole - (np.cos(pole) - sech) / (-np.sin(pole) + sech * tanh)
    return np.abs(nu / pole - 1.0)


@pytest.mark.parametrize("top", [10.0, 5e3, 2e4])  # the last beyond the table of poles
def test_pole_distance_looked_up_is_newtons(top: float) -> None:
    rng = np.random.default_rng(int(top))
    nu = rng.uniform(0.0, top, (6, 50))
    nu[0, :3] = [4.730040744862704, 7.853204624095838, 0.0]
    assert _same(sw.nu_pole_distance(nu), _newton_distance(nu))


# --------------------------------------------------------------------------- elimination
def _chains() -> list[tuple[str, Beam]]:
    thin, thick = Circle(0.02), Circle(0.03)
    stepped = [Segment(0.3, thin, STEEL), Segment(0.2, thick, STEEL), Segment(0.4, thin, STEEL)]
    free_free = Beam(stepped, left=FREE, right=FREE, masses=[PointMass(0.3, 1.5, 1e-3)],
                     springs=[Spring(0.5, 2e4, 3e2)])
    return [("paper", paper_beam()), ("free-free", free_free)]


def _reference(chain: sw.MemberChain, omega: np.ndarray):  # type: ignore[no-untyped-def]
    """S (n_nodes, 3, n) (ww, wt, tt), neg, bad, count, rating of the left elimination,
    one trial and one entry at a time (nodes fully free or fully held)."""
    m = chain.members
    length, ei, rho = (np.repeat(v[:, None], len(omega), axis=1)
                       for v in (m.length, m.stiffness, m.mass))
    b4 = rho / ei * (omega * omega)[None, :]
    blocks = member.stiffness_blocks(length, ei, b4)
    nu = blocks.nu
    short = nu <= member.NU_TRANSFER
    terms = member.transfer_terms(length, ei, b4, np.where(short, nu, 0.0) ** 4)
    at = chain.k_t[:, None] - chain.mass[:, None] * (omega * omega)[None, :]
    ar = chain.k_r[:, None] - chain.inertia[:, None] * (omega * omega)[None, :]
    n_nodes, n = at.shape
    f = np.float64
    history = np.zeros((n_nodes, 3, n))
    neg = np.zeros((n_nodes, n), dtype=np.int64)
    bad = np.ones((n_nodes, n))
    count = np.zeros(n, dtype=np.int64)
    rating = np.zeros(n)
    for t in range(n):
        sa, sb, sc = f(at[0, t]), f(0.0), f(ar[0, t])
        history[0, :, t] = sa, sb, sc
        for i in range(n_nodes - 1):
            a, b, c = (f(getattr(blocks, x)[i, t]) for x in "abc")
            pww, pwt, ptt = (f(getattr(blocks, x)[i, t]) for x in ("pww", "pwt", "ptt"))
            ptw = -pwt
            if not chain.free[i].any():
                na, nb, nc = a + 0.0 * sa, -b + 0.0 * sa, c + 0.0 * sa
            else:
                assert chain.free[i].all()
                da, db, dc = sa + a, sb + b, sc + c
                det = da * dc - db * db
                det = f(1e-300) if det == 0.0 else det
                neg[i, t] = 1 if det < 0.0 else (2 if da < 0.0 else 0)
                inv_l, inv_l2 = 1.0 / f(length[i, t]), 1.0 / f(length[i, t]) ** 2
                summands = abs(sa) + abs(a) + (abs(sc) + abs(c)) * inv_l2
                summands = summands + 2.0 * (abs(sb) + abs(b)) * inv_l
                coupling = abs(pww) + (abs(pwt) + abs(ptw)) * inv_l + abs(ptt) * inv_l2
                coupling = coupling * coupling
                coupling = coupling / (abs(a) + 2.0 * abs(b) * inv_l + abs(c) * inv_l2)
                pivot = abs(da) + 2.0 * abs(db) * inv_l + abs(dc) * inv_l2
                bad[i, t] = np.maximum(summands, coupling) * pivot / (abs(det) * inv_l2)
                if short[i, t]:
                    p, q, r, e, ff, g, _, he, hf, hg = (f(x[i, t]) for x in terms)
                    c0 = np.array([[p, q], [r, p], [he, hf], [hg, he]])
                    cm = np.array([[-ff, e], [-e, g], [-q, p], [-p, r]])
                    (z00, z01), (z10, z11), (w00, w01), (w10, w11) = c0 + np.matmul(
                        cm, np.array([[sa, sb], [sb, sc]])
                    )
                    dz = z00 * z11 - z01 * z10
                    dz = f(1e-300) if dz == 0.0 else dz
                    na = (w11 * z10 - w10 * z11) / dz
                    nb = 0.5 * ((w10 * z01 - w11 * z00) / dz + (w00 * z11 - w01 * z10) / dz)
                    nc = (w01 * z00 - w00 * z01) / dz
                else:
                    ia, ib, ic = dc / det, -db / det, da / det
                    xww, xwt = ia * pww + ib * ptw, ia * pwt + ib * ptt
                    xtw, xtt = ib * pww + ic * ptw, ib * pwt + ic * ptt
                    na = a - (pww * xww + ptw * xtw)
                    nc = c - (pwt * xwt + ptt * xtt)
                    nb = -b - 0.5 * (pww * xwt + ptw * xtt + pwt * xww + ptt * xtw)
            sa, sb, sc = na + at[i + 1, t], nb, nc + ar[i + 1, t]
            history[i + 1, :, t] = sa, sb, sc
        # gamma at the last node: S^L + S^R - N with S^R = N
        ta, tr = f(at[-1, t]), f(ar[-1, t])
        ga, gb, gc = sa + ta - ta, sb + 0.0, sc + tr - tr
        size_a, size_b = abs(sa) + abs(ta) + abs(ta), abs(sb) + 0.0
        size_c = abs(sc) + abs(tr) + abs(tr)
        det = ga * gc - gb * gb
        error = size_a * abs(gc) + abs(ga) * size_c
        error = error + 2.0 * abs(gb) * size_b
        sign_a = size_a / abs(ga) if det > 0.0 else f(1.0)
        gamma_bad = np.maximum(np.maximum(error / abs(det), sign_a), 1.0)
        dl = sa * sc - sb * sb
        gamma_neg = 1 if dl < 0.0 else (2 if (dl > 0.0 and sa < 0.0) else 0)
        count[t] = blocks.j0[:, t].sum() + neg[:-1, t].sum() + gamma_neg
        worst = np.maximum(max(bad[:-1, t].max(), 1.0), gamma_bad)
        rating[t] = np.inf if np.isnan(worst) else worst
    return history, neg, bad, count, rating


@pytest.mark.parametrize("name, beam", _chains())
def test_elimination_is_the_scalar_recurrence(name: str, beam: Beam) -> None:
    chain = sw.build_chain(beam)
    # trials from far below to well above the first modes: members short, long, both
    omega = np.geomspace(1.0, 2e4, 23)
    with np.errstate(all="ignore"):
        history, neg, bad, count, rating = _reference(chain, omega)
        m = chain.members
        length = np.repeat(m.length[:, None], len(omega), axis=1)
        values = sw._Values.of_members(
            length, np.repeat(m.stiffness[:, None], len(omega), axis=1),
            np.repeat(m.mass[:, None], len(omega), axis=1), omega,
        )
        at = chain.k_t[:, None] - chain.mass[:, None] * (omega * omega)[None, :]
        ar = chain.k_r[:, None] - chain.inertia[:, None] * (omega * omega)[None, :]
        side = sw.eliminate(chain.free, np.arange(m.n), length, at, ar, values)
        got_count, got_rating, _ = sw.left_count(chain.free, length, at, ar, values)
        lean = sw.count_trials(chain, omega)
    assert values.short.any() and not values.short.all()
    assert _same(side.s.transpose(1, 0, 2), history)
    assert np.array_equal(side.neg[:-1], neg[:-1])
    assert _same(side.bad, bad)
    assert np.array_equal(got_count, count)
    assert _same(got_rating, rating)
    kept = lean.twist == len(chain.x) - 1  # the trials counted on this one path
    assert kept.any()
    assert np.array_equal(lean.count[kept], count[kept])
    assert lean.rating is not None and _same(lean.rating[kept], rating[kept])


def test_series_tables_per_entry_and_broadcast_agree() -> None:
    """`member._series_rows` on its cached per-entry table and on the broadcast one."""
    rng = np.random.default_rng(11)
    for size in (3, member._EXPAND, member._EXPAND + 1):
        u = rng.uniform(0.0, 5.0, (11, size)) ** 4
        got = member._series_rows("k+phi", u)
        table = member._TABLES["k+phi"]
        for row in range(11):
            assert _same(got[row], _one_series(table[row], u[row]))


def test_trials_in_chunks_count_as_all_at_once(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every operation of the sweep is per trial: chunks of trials change no bit."""
    beam = Beam([Segment(0.05, Circle(0.02 if i % 2 else 0.025), STEEL) for i in range(20)])
    chain = sw.build_chain(beam)
    omega = np.geomspace(10.0, 3e5, 41)
    whole = sw.sweep(chain, omega)
    monkeypatch.setattr(sw, "_CHUNK", 3 * (len(chain.x) + chain.kind_members.n))
    assert sw._chunk(chain) == 3
    parts = sw.sweep(chain, omega)
    for name in ("count", "j0", "twist"):
        assert np.array_equal(getattr(parts, name), getattr(whole, name)), name
    assert whole.rating is not None and parts.rating is not None
    assert _same(parts.rating, whole.rating)
