"""Many designs at once: the natural frequencies of a batch of beams.

`evaluate_designs` is the front door of design studies (sweeps, Monte Carlo): it takes
a sequence of beams and returns one row of frequencies per design, a design that fails
being a row of NaN with its message, never the end of the batch.

Designs that share a topology are solved together, with array operations across
designs, by their method's batch path (`stepbeam.methods.exact.batch`,
`stepbeam.methods.fem.batch`, `stepbeam.methods.rmb.batch`; the entries they share are
in `stepbeam.methods._batch`); the designs a batch path does not take, or does not
solve, are solved one by one by `stepbeam.modal_analysis`. `_together` holds the one
grouping of designs for every method.

>>> from stepbeam import paper_beam
>>> from stepbeam.batch import evaluate_designs
>>> beam = paper_beam()
>>> designs = [beam, beam.with_segment(0, length=0.6)]
>>> result = evaluate_designs(designs, "exact", 2)
>>> result.omega.shape, result.ok.tolist()
((2, 2), [True, True])
>>> fem = evaluate_designs(designs, "fem", 2)  # the same two designs, stacked
>>> bool(abs(fem.omega[0, 0] / result.omega[0, 0] - 1) < 1e-7)
True
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Hashable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from ._plain import frozen_array
from .analysis import DEFAULT_METHOD, DEFAULT_MODES, checked_call, modal_analysis
from .errors import AccuracyWarning, BeamError, SolverError
from .methods._batch import Row
from .methods.exact import batch as exact_batch
from .methods.fem import batch as fem_batch
from .methods.rmb import batch as rmb_batch
from .model import Beam

__all__ = ["DesignResults", "evaluate_designs"]


@dataclass(frozen=True)
class DesignResults:
    """The frequencies of a batch of designs.

    Attributes
    ----------
    omega : numpy.ndarray
        (n_designs, n_modes) circular frequencies [rad/s], lowest first; a row of NaN
        where the design failed.
    messages : tuple of str
        Per design: ``""`` when it was solved cleanly, the error's text when it failed,
        or the method's accuracy warnings (joined by ``"; "``) when it was solved with
        them.
    failed : numpy.ndarray
        (n_designs,) bool: the design could not be solved.
    """

    omega: np.ndarray
    messages: tuple[str, ...]
    failed: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "omega", frozen_array(self.omega))
        object.__setattr__(self, "failed", frozen_array(self.failed, bool))

    @property
    def frequency(self) -> np.ndarray:
        """(n_designs, n_modes) natural frequencies [Hz]."""
        return np.asarray(self.omega / (2.0 * math.pi))

    @property
    def ok(self) -> np.ndarray:
        """(n_designs,) bool: the design was solved."""
        return ~self.failed

    def __len__(self) -> int:
        return int(self.omega.shape[0])


def evaluate_designs(
    beams: Sequence[Beam],
    method: str = DEFAULT_METHOD,
    n_modes: int = DEFAULT_MODES,
    **options: Any,
) -> DesignResults:
    """Natural frequencies of many beams, one row per beam.

    Parameters
    ----------
    beams : sequence of Beam
        The designs.
    method : {"exact", "rmb", "fem"}
        As for `stepbeam.modal_analysis` (default ``"exact"``).
    n_modes : int
        Number of modes per design, lowest first (rigid-body modes count).
    **options
        The method's keyword options, as for `stepbeam.modal_analysis`.

    Returns
    -------
    DesignResults
        omega [rad/s] (NaN rows for failed designs), messages, failed.

    Notes
    -----
    Designs of one topology are solved together, with array operations across designs,
    frequencies only; a design the method's batch path cannot take, or whose solution
    needs a step of the per-design method that it does not take, or would give a
    warning, is solved by `stepbeam.modal_analysis` alone (its message is then the
    per-design one). Loads, soft springs and physics the batch paths do not model always
    go one by one.

    ``method="exact"`` (`stepbeam.methods.exact.batch`): the topology is the theory, the
    members after the split at the attachments, the rigidly held DOFs and the rigid-body
    modes; repeated roots, a count near a member's pole and more than ``MAX_MEMBERS``
    members go one by one.

    ``method="fem"`` (`stepbeam.methods.fem.batch`): the topology is the theory, the
    mass, the elements of every piece and what each boundary holds and carries; the
    stacked problem is the per-design compliance L^T K^-1 L (K^-1 by the same sweep),
    dense, so models the per-design solver gives to Lanczos (more than ``DENSE_LIMIT``
    unknowns with mass, ``eigensolver="sparse"``) go one by one.

    ``method="rmb"`` (`stepbeam.methods.rmb.batch`): the fast formulation (the default;
    ``formulation="paper"`` goes one by one), the topology as for FEM with the divisions
    and disposition; heavy degrees of freedom, supports that need the chain rooted at
    its right end and chains above ``MAX_DOF`` mass degrees of freedom go one by one.

    The frequencies solved together equal the per-design ones to 1e-12 relative for the
    lowest modes (within the per-design rounding estimate, eps omega_i^2 / omega_1^2,
    for high ones).

    Raises
    ------
    BeamError
        A method, an option or ``n_modes`` that is invalid for every design (checked
        once, before any design is solved).
    """
    _, count = checked_call(method, n_modes, options)
    designs = list(beams)
    for i, beam in enumerate(designs):
        if not isinstance(beam, Beam):
            raise BeamError(f"design {i}: must be a Beam, got {type(beam).__name__}")
    omega = np.full((len(designs), count), np.nan)
    messages = [""] * len(designs)
    failed = np.zeros(len(designs), dtype=bool)
    for i in _together(method, designs, count, options, omega):
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", AccuracyWarning)
                result = modal_analysis(designs[i], method, count, **options)
        except (BeamError, SolverError) as err:
            failed[i] = True
            messages[i] = str(err)
            continue
        omega[i] = result.omega
        messages[i] = "; ".join(result.info.warnings)
    return DesignResults(omega=omega, messages=tuple(messages), failed=failed)


#: more modes than this per design are solved one design at a time
_MAX_MODES_TOGETHER = 64


class _Together(Protocol):
    """A method's batch path (`stepbeam.methods._batch`: the three entries)."""

    def settings(self, options: dict[str, Any]) -> Any | None: ...

    def design_row(self, beam: Beam, settings: Any, n_modes: int) -> Row | None: ...

    def solve_rows(
        self, rows: Sequence[Row], n_modes: int, settings: Any
    ) -> tuple[np.ndarray, np.ndarray]: ...


#: the methods' batch paths
_TOGETHER: dict[str, _Together] = {"exact": exact_batch, "fem": fem_batch, "rmb": rmb_batch}


def _together(
    method: str, designs: list[Beam], n_modes: int, options: dict[str, Any], omega: np.ndarray
) -> list[int]:
    """Solve the designs of each topology together, filling their rows of ``omega``.

    Returns the designs left to the per-design path, in order: those the method's batch
    path does not take (``design_row`` is None, or raises: numbers the model's checks
    refuse, in a beam built around them) or did not solve.

    Options the batch path does not take (or invalid ones), or more than
    ``_MAX_MODES_TOGETHER`` modes, leave every design to the per-design path (which
    reports an invalid option's error on every row).
    """
    together = _TOGETHER[method]
    settings = together.settings(options)
    if settings is None or n_modes > _MAX_MODES_TOGETHER:
        return list(range(len(designs)))
    groups: dict[Hashable, list[tuple[int, Row]]] = {}
    rest: list[int] = []
    for i, beam in enumerate(designs):
        try:
            row = together.design_row(beam, settings, n_modes)
        except (BeamError, SolverError, ValueError, ArithmeticError):
            # numbers the model's checks would refuse (a beam built around them): the
            # per-design path gives the design's error
            row = None
        if row is None:
            rest.append(i)
        else:
            groups.setdefault(row[0], []).append((i, row))
    for members in groups.values():
        index = np.array([i for i, _ in members])
        found, solved = together.solve_rows([row for _, row in members], n_modes, settings)
        omega[index[solved]] = found[solved]
        rest += index[~solved].tolist()
    return sorted(rest)
