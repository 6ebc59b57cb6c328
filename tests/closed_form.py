"""Closed-form frequency equations of uniform Euler-Bernoulli beams, solved with mpmath.

lambda = beta L with beta^4 = omega^2 rho A / (E I). Each equation is written in a form
without poles or overflow (divided by cosh), so its sign changes are its roots; they are
refined to 30 digits. Sources: Blevins, Formulas for Natural Frequency and Mode Shape
(1979), Table 8-1; Meirovitch, Fundamentals of Vibrations (2001), sec. 8.
"""

from __future__ import annotations

import mpmath as mp

mp.mp.dps = 30

#: frequency equation f(lambda) = 0 per (left, right) support pair
EQUATIONS = {
    ("clamped", "free"): lambda x: mp.cos(x) + 1 / mp.cosh(x),  # 1 + cos cosh = 0
    ("clamped", "clamped"): lambda x: mp.cos(x) - 1 / mp.cosh(x),  # 1 - cos cosh = 0
    ("free", "free"): lambda x: mp.cos(x) - 1 / mp.cosh(x),
    ("clamped", "pinned"): lambda x: mp.sin(x) - mp.cos(x) * mp.tanh(x),  # tan = tanh
    ("pinned", "free"): lambda x: mp.sin(x) - mp.cos(x) * mp.tanh(x),
    ("pinned", "pinned"): lambda x: mp.sin(x),
    ("clamped", "sliding"): lambda x: mp.sin(x) + mp.cos(x) * mp.tanh(x),  # tan + tanh = 0
    ("sliding", "free"): lambda x: mp.sin(x) + mp.cos(x) * mp.tanh(x),
    ("sliding", "sliding"): lambda x: mp.sin(x),
    ("pinned", "sliding"): lambda x: mp.cos(x),
}
#: rigid-body modes of each pair (not roots of the equation)
RIGID = {("free", "free"): 2, ("pinned", "free"): 1, ("sliding", "free"): 1, ("sliding", "sliding"): 1}


def sign_change_roots(f, n: int, start: float = 0.01, step: float = 0.05) -> list[float]:
    """First ``n`` sign changes of ``f`` on a grid from ``start``, refined to 30 digits."""
    mp.mp.dps = 30
    out: list[float] = []
    x = mp.mpf(start)
    fx = f(x)
    while len(out) < n:
        y = x + step
        fy = f(y)
        if fx * fy < 0:
            out.append(float(mp.findroot(f, (x, y), solver="anderson")))
        x, fx = y, fy
    return out


def equation(left: str, right: str):
    """The frequency equation of a support pair, in either order."""
    return EQUATIONS[(left, right)] if (left, right) in EQUATIONS else EQUATIONS[(right, left)]


def rigid_count(left: str, right: str) -> int:
    """Rigid-body modes of a support pair, in either order."""
    return RIGID.get((left, right), RIGID.get((right, left), 0))


def roots(left: str, right: str, n: int) -> list[float]:
    """First ``n`` positive roots lambda of the pair's frequency equation."""
    return sign_change_roots(equation(left, right), n)
