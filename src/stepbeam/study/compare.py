"""The three methods side by side on one beam.

The exact solution is the reference; the error of a method is that of eq. (16) of
Salinic & Nikolic (2013) on the frequency coefficient,

    error = (lambda_method / lambda_exact - 1) * 100 %

(f and omega go as lambda^2, so their relative error is about twice this one).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .._plain import error_percent, plain
from ..analysis import method_options, modal_analysis
from ..errors import BeamError
from ..methods import METHOD_THEORIES
from ..model import Beam
from ..results import ModalResult

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    from matplotlib.figure import Figure

__all__ = ["METHOD_ORDER", "Comparison", "compare_methods"]

#: The methods compared, the reference first.
METHOD_ORDER = ("exact", "rmb", "fem")


@dataclass(frozen=True)
class Comparison:
    """Results of the exact, RMB and FEM methods for the same modes of one beam.

    Attributes
    ----------
    beam : Beam
        The beam.
    results : Mapping[str, ModalResult]
        One result per method, keyed ``"exact"``, ``"rmb"``, ``"fem"``; a method that
        does not model the beam's theory is left out.
    skipped : Mapping[str, str]
        The methods left out, with the reason.

    Examples
    --------
    >>> from stepbeam import paper_beam
    >>> from stepbeam.study import compare_methods
    >>> c = compare_methods(paper_beam(), 3, divisions=3, elements=10)
    >>> [round(float(e), 3) for e in c.error_percent("rmb")]
    [-0.002, -0.017, -0.029]
    """

    beam: Beam
    results: Mapping[str, ModalResult]
    skipped: Mapping[str, str] = field(default_factory=dict)

    @property
    def n_modes(self) -> int:
        """Number of modes compared."""
        return self.results["exact"].n_modes

    @property
    def methods(self) -> tuple[str, ...]:
        """The methods compared, exact first."""
        return tuple(m for m in METHOD_ORDER if m in self.results)

    @property
    def rigid(self) -> np.ndarray:
        """True for rigid-body modes (omega = 0, no error)."""
        return self.results["exact"].rigid

    def error_percent(self, method: str) -> np.ndarray:
        """(lambda / lambda_exact - 1) * 100 per mode [%] (eq. 16; 0 for rigid-body modes)."""
        exact = self.results["exact"].lam
        lam = self.results[method].lam
        return error_percent(lam, exact)

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON: per method its facts, per mode every method's values."""
        methods = {}
        for name in self.methods:
            info = self.results[name].info
            methods[name] = {
                "options": plain(dict(info.options)),
                "degrees_of_freedom": int(info.degrees_of_freedom),
                "time": float(info.time),
                "warnings": list(info.warnings),
            }
        errors = {name: self.error_percent(name) for name in self.methods}
        modes = []
        for k in range(self.n_modes):
            row: dict[str, Any] = {"number": k + 1, "rigid": bool(self.rigid[k])}
            for name in self.methods:
                result = self.results[name]
                error = float(errors[name][k])
                row[name] = {
                    "lambda": float(result.lam[k]),
                    "omega": float(result.omega[k]),
                    "frequency": float(result.frequency[k]),
                    "error_percent": error,
                }
            modes.append(row)
        return {
            "beam": self.beam.title,
            "n_modes": self.n_modes,
            "reference": "exact",
            "methods": methods,
            "skipped": dict(self.skipped),
            "modes": modes,
        }

    def to_dataframe(self) -> pd.DataFrame:
        """One row per (mode, method), the exact reference first; units in the column names.

        Columns ``frequency_hz`` [Hz], ``omega_rad_s`` [rad/s], ``lambda`` [-],
        ``error_percent`` [%] (eq. 16 on lambda), ``rigid``. Needs pandas
        (``pip install 'stepbeam[dataframe]'``; without it ImportError says so).
        """
        from ..post.frames import comparison_frame

        return comparison_frame(self)

    def _repr_html_(self) -> str:
        """A notebook's view: each method's f [Hz] and its error against the exact one."""
        from ..post.notebook import comparison_html

        return comparison_html(self)

    def plot(self, modes: Any = None, ax: Any = None, **options: Any) -> Figure:
        """Exact mode shapes with the RMB particles and FEM nodes on them (needs matplotlib).

        ``options`` are those of `stepbeam.post.plots.mode_shapes_plot` (``panels`` ...).
        """
        from ..post.plots import mode_shapes_plot

        others = [self.results[m] for m in self.methods if m != "exact"]
        return mode_shapes_plot(self.results["exact"], modes=modes, ax=ax, others=others,
                                **options)


def compare_methods(
    beam: Beam, n_modes: int = 3, *, divisions: int = 3, elements: int = 10, **options: Any
) -> Comparison:
    """Run the exact, RMB and FEM methods on ``beam`` for the same ``n_modes`` modes.

    Parameters
    ----------
    beam : Beam
        The beam.
    n_modes : int
        Number of modes, rigid-body modes first.
    divisions : int
        RMB divisions p per segment (default 3, the paper's finest).
    elements : int
        FEM elements per segment (default 10).
    **options
        Further method options, each passed to the methods that take it
        (e.g. ``disposition="simpson"`` to RMB, ``mass="lumped"`` to FEM,
        ``normalization`` to all).

    Returns
    -------
    Comparison

    Raises
    ------
    BeamError
        For an option no method takes, or an invalid value.
    SolverError
        If a method fails.
    """
    per_method: dict[str, dict[str, Any]] = {m: {} for m in METHOD_ORDER}
    per_method["rmb"]["divisions"] = divisions
    per_method["fem"]["elements"] = elements
    accepted = {m: method_options(m) for m in METHOD_ORDER}
    for name, value in options.items():
        takers = [m for m in METHOD_ORDER if name in accepted[m]]
        if not takers:
            known = sorted({o for m in METHOD_ORDER for o in accepted[m]})
            raise BeamError(f"unknown option {name!r} for compare (options: {', '.join(known)})")
        for m in takers:
            per_method[m][name] = value
    skipped = {
        m: f"does not model theory {beam.theory!r}"
        for m in METHOD_ORDER
        if beam.theory not in METHOD_THEORIES[m]
    }
    # The approximate methods first: a bad option fails before the reference is computed.
    results = {
        m: modal_analysis(beam, m, n_modes, **per_method[m])
        for m in ("rmb", "fem")
        if m not in skipped
    }
    results["exact"] = modal_analysis(beam, "exact", n_modes, **per_method["exact"])
    return Comparison(
        beam=beam, results={m: results[m] for m in METHOD_ORDER if m in results}, skipped=skipped
    )
