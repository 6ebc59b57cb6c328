"""The root search's less usual paths (`roots.refine` on some brackets, `roots._groups`)."""

from __future__ import annotations

import numpy as np

from stepbeam.methods.exact import roots

#: the roots of the test determinant, one per bracket
ROOT = np.array([1.2345678901234, 3.0000000001, 7.5])


def _evaluate(x: np.ndarray, index: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """log |v| and sign v of v = (x - root) (1 + x / 10) (a simple root in each bracket)."""
    v = (x - ROOT[index]) * (1.0 + 0.1 * x)
    with np.errstate(divide="ignore"):
        return np.log(np.abs(v)), np.sign(v)


def _brackets() -> tuple[np.ndarray, ...]:
    a, b = ROOT * (1 - 1e-3), ROOT * (1 + 2e-3)
    every = np.arange(len(ROOT))
    ref, fa, fb, changes = roots.bracket_values(*_evaluate(a, every), *_evaluate(b, every))
    return a, b, fa, fb, ref, changes


def test_refine_some_brackets_with_known_points() -> None:
    """A bracket left out (``changes`` False) is returned as given; the others' roots are
    the determinant's to rounding, with the inner points known (one row unknown, NaN) or
    evaluated, and the Lobatto points passed or not."""
    a, b, fa, fb, ref, changes = _brackets()
    assert changes.all()
    changes[1] = False
    x = roots.lobatto_points(a, b)
    every = np.repeat(np.arange(len(ROOT)), roots.DEGREE - 1)
    lx, sx = _evaluate(x[:, 1:-1].ravel(), every)
    lx, sx = lx.reshape(len(ROOT), -1), sx.reshape(len(ROOT), -1)
    lx[2] = np.nan  # not known: evaluated by refine
    runs = [
        roots.refine(a, b, fa, fb, ref, changes, 1e-13, _evaluate),
        roots.refine(a, b, fa, fb, ref, changes, 1e-13, _evaluate, (lx, sx)),
        roots.refine(a, b, fa, fb, ref, changes, 1e-13, _evaluate, (lx, sx), x),
    ]
    for root, lower, upper, _ in runs:
        np.testing.assert_allclose(root[[0, 2]], ROOT[[0, 2]], rtol=4 * roots._EPS)
        assert root[1] == b[1] and lower[1] == a[1] and upper[1] == b[1]
        assert np.all(lower[[0, 2]] <= root[[0, 2]]) and np.all(root[[0, 2]] <= upper[[0, 2]])
    # the same trials, the same doubles, whichever way the first round's values came
    for run in runs[1:]:
        for got, want in zip(run[:3], runs[0][:3], strict=True):
            assert np.array_equal(got, want)


def test_groups_of_equal_roots_and_gaps() -> None:
    """Roots within 1e-9 of each other form a group; the gap is relative to the group's
    lowest root, inf beyond the ends (and where it divides by a zero root)."""
    k = np.arange(3, 7)
    first, last, gap = roots._groups(np.array([1.0, 1.0 + 1e-12, 2.0, 4.0]), k)
    assert first.tolist() == [3, 3, 5, 6] and last.tolist() == [4, 4, 5, 6]
    np.testing.assert_allclose(gap, [1.0, 1.0, 0.5, 0.5], rtol=1e-11)
    first, last, gap = roots._groups(np.array([0.0, 0.0, 1.0]), k[:3])
    assert first.tolist() == [3, 3, 5] and last.tolist() == [4, 4, 5]
    assert gap.tolist() == [np.inf, np.inf, 1.0]
