"""The exact method's root refinement in rounds (`roots.refine`) against Brent's method."""

from __future__ import annotations

import numpy as np
import pytest

from stepbeam import STEEL, Beam, Circle, Segment, modal_analysis, paper_beam
from stepbeam.methods.exact import roots, shoot
from stepbeam.methods.exact.sweep import build_chain

from reference import assert_same_roots

BEAMS = {
    "paper": paper_beam(),
    "pinned-pinned": paper_beam().with_supports("pinned", "pinned"),
    "free-free": paper_beam().with_supports("free", "free"),
    "20 segments": Beam([Segment(0.05, Circle(0.02 if i % 2 else 0.025), STEEL)
                         for i in range(20)]),
}


@pytest.mark.parametrize("name", sorted(BEAMS))
def test_rounds_find_brents_roots(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """Both refinements end on the secant of a final bracket at most 2 tol1 wide, so
    they agree to a few ulps (each is within 8 eps of the 60-digit root:
    test_exact_regressions.py::test_roots_to_the_last_digits)."""
    beam = BEAMS[name]
    rounds = modal_analysis(beam, "exact", 12)
    monkeypatch.setattr(roots, "ROUNDS_BRACKETS", 0)  # Brent for every bracket
    brent = modal_analysis(beam, "exact", 12)
    assert_same_roots(rounds.omega, brent.omega)
    assert rounds.info.details["max_bracket_width"] <= 4e-12
    assert not rounds.info.warnings and not brent.info.warnings


def test_three_determinant_calls_for_a_few_modes(monkeypatch: pytest.MonkeyPatch) -> None:
    """The ends with round 1, then rounds 2 and 3: three calls, 16 trials per mode."""
    calls: list[int] = []
    log_det = roots.log_det

    def counted(chain, omega, short, keep=None):  # type: ignore[no-untyped-def]
        calls.append(len(omega))
        return log_det(chain, omega, short, keep)

    monkeypatch.setattr(roots, "log_det", counted)
    result = modal_analysis(paper_beam(), "exact", 3)
    assert calls == [3 * (roots.DEGREE + 1), 3 * 3, 3 * 2]
    assert result.info.details["determinant_evaluations"] == sum(calls)


def test_a_step_the_rounds_cannot_resolve_goes_to_brent() -> None:
    """A determinant that is a sharp step (tanh of width 1e-9 of the bracket): the
    interpolants miss its root, and Brent finishes it from the first sub-bracket."""
    root = np.array([1.2345678901234, 3.0000000001, 7.5])

    def evaluate(x: np.ndarray, index: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        v = np.tanh((x - root[index]) / (1e-9 * root[index])) + 1e-3 * (x - root[index])
        return np.log(np.abs(v)), np.sign(v)

    a, b = root * 0.8, root * 1.3
    la, sa = evaluate(a, np.arange(3))
    lb, sb = evaluate(b, np.arange(3))
    ref, fa, fb, changes = roots.bracket_values(la, sa, lb, sb)
    found, lower, upper, used = roots.refine(a, b, fa, fb, ref, changes, 1e-12, evaluate)
    np.testing.assert_allclose(found, root, rtol=1e-13)
    assert np.all((lower <= found) & (found <= upper))
    assert np.all((upper - lower) / found <= 4e-12)
    assert used > 3 * (roots.DEGREE - 1 + 5)  # Brent took over


def test_interpolant_root_of_a_known_polynomial() -> None:
    """Newton's method on the Chebyshev interpolant at the Lobatto points: the degree-8
    polynomial (s - 0.3)(s + 0.7)(s + 3)(s - 4)(s^2 + 1)(s^2 + 2) has the root 0.3
    between two neighbouring nodes, and none between the next two."""
    s = roots._NODES
    poly = (s - 0.3) * (s + 0.7) * (s + 3.0) * (s - 4.0) * (s**2 + 1) * (s**2 + 2)
    assert roots.DEGREE == 8
    values = poly[None, :]
    j = int(np.searchsorted(s, 0.3)) - 1
    found = roots._interpolant_root(values, s[[j]], s[[j + 1]])
    np.testing.assert_allclose(found, [0.3], rtol=1e-14)
    none = roots._interpolant_root(values, s[[j + 1]], s[[j + 2]])
    assert np.isnan(none).all()


def test_shooting_determinant_changes_sign_once_per_isolated_bracket() -> None:
    """What the rounds rely on: on a bracket the count isolates, the shooting
    determinant has one sign change (checked on a fine grid of the paper's beam)."""
    chain = build_chain(paper_beam())
    omega = modal_analysis(paper_beam(), "exact", 3).omega
    edges = np.concatenate([[omega[0] * 0.5], 0.5 * (omega[:-1] + omega[1:]), [omega[-1] * 1.2]])
    for lo, hi in zip(edges[:-1], edges[1:], strict=True):
        x = np.linspace(lo, hi, 401)
        short = shoot.short_mask(chain, np.full(len(x), 0.5 * (lo + hi)))
        _, sign = shoot.log_det(chain, x, short)
        assert np.count_nonzero(sign[1:] != sign[:-1]) == 1


def test_shapes_from_the_final_brackets_matrices(monkeypatch: pytest.MonkeyPatch) -> None:
    """The null vectors come from the final round's full matrices interpolated to the
    root (no new assembly), in the refinement's basis; the shapes equal those of a new
    assembly at the root to rounding (mode 1 of the paper's beam: its first member is in
    the transfer basis at the bracket's middle, not at the root)."""
    beam = paper_beam()
    assembled: list[int] = []
    assemble = shoot._assemble

    def counted(chain, omega, short):  # type: ignore[no-untyped-def]
        assembled.append(len(omega))
        return assemble(chain, omega, short)

    monkeypatch.setattr(shoot, "_assemble", counted)
    result = modal_analysis(beam, "exact", 6, normalization="mass")
    # every shape from the final brackets' matrices (those singular to LU with their
    # diagonal moved by a rounding error)
    found = roots.find_roots(build_chain(beam), 0, 1, 6, 1e-12)
    assert found.systems is not None and all(a is not None for a in found.systems)
    assert assembled == []
    assembled.clear()
    monkeypatch.setattr(roots, "_systems_at_roots", lambda *args: None)
    again = modal_analysis(beam, "exact", 6, normalization="mass")
    assert assembled == [6]
    x = np.linspace(0.0, beam.length, 41)
    for shape, other in zip(result.shapes, again.shapes, strict=True):
        w, v = shape.deflection(x), other.deflection(x)
        np.testing.assert_allclose(w * np.sign(w @ v), v, rtol=0, atol=1e-12 * np.abs(v).max())
        assert shape.modal_mass == pytest.approx(1.0, rel=1e-12)


def test_one_basis_per_member_kind_in_a_refinement(monkeypatch: pytest.MonkeyPatch) -> None:
    """The paper's beam: mode 1's bracket would take the transfer basis (nu 0.43..1.0 on
    its members) and modes 2, 3 the exponential one; with `shoot.NU_ONE_BASIS` every
    member kind takes the exponential one in all three, and the frequencies stay those
    of the per-bracket bases to a few ulps (and within 8 eps of a 60-digit determinant:
    test_exact_regressions.py::test_roots_to_the_last_digits)."""
    chain = build_chain(paper_beam())
    found = roots.find_roots(chain, 0, 1, 3, 1e-12)
    assert found.bases is not None
    assert not found.bases.any()  # (kinds, modes): the exponential basis everywhere
    at_roots = shoot.short_mask(chain, found.omega)  # (each root's own choice mixes)
    assert at_roots[:, 0].any() and not at_roots[:, 1:].any()
    one = modal_analysis(paper_beam(), "exact", 3)
    monkeypatch.setattr(shoot, "NU_ONE_BASIS", np.inf)  # each bracket's own basis
    each = modal_analysis(paper_beam(), "exact", 3)
    assert_same_roots(one.omega, each.omega)
    for x, y in zip(one.shapes, each.shapes, strict=True):
        grid = np.linspace(0.0, paper_beam().length, 201)
        assert np.max(np.abs(x.deflection(grid) - y.deflection(grid))) <= 1e-14


def test_the_peak_search_in_batches_finds_what_one_search_finds(monkeypatch) -> None:
    """Many shapes are searched in batches of `PEAK_BATCH` samples (the search of 5000
    modes of the paper's beam wanted 9 GB at once): batches of a few shapes give every
    shape the same peak, bit for bit."""
    from stepbeam.methods.exact import shape as shape_module

    beam = paper_beam()
    whole = modal_analysis(beam, "exact", 12)
    monkeypatch.setattr(shape_module, "PEAK_BATCH", 60)
    monkeypatch.setattr(shape_module, "PEAK_SHAPES", 2)
    shapes = list(modal_analysis(beam, "exact", 12, normalization="mass").shapes)
    assert len(shape_module._peak_batches(shapes)) > 3
    batched = modal_analysis(beam, "exact", 12)
    assert [s.scale for s in batched.shapes] == [s.scale for s in whole.shapes]
