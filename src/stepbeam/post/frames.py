"""Results as pandas DataFrames: one row per mode (and method, or refinement), units in the names.

pandas is an optional extra (``pip install 'stepbeam[dataframe]'``), imported only
when a frame is built; without it every ``to_dataframe()`` raises ImportError with
`MISSING_PANDAS`, the same way the figures do without matplotlib.

Column names carry their units: ``frequency_hz`` [Hz] (always the first column),
``omega_rad_s`` [rad/s], ``lambda`` [-] (the frequency coefficient
(omega^2 rho_1 A_1 L^4 / (E_1 I_1))^(1/4)), ``error_percent`` [%] (eq. 16 of
Salinic & Nikolic 2013), ``time_s`` [s]; the same units are listed in
``frame.attrs["units"]``.
"""

from __future__ import annotations

import importlib
import math
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

    from ..results import ModalResult
    from ..study.compare import Comparison
    from ..study.convergence import ConvergenceStudy

__all__ = [
    "MISSING_PANDAS",
    "UNITS",
    "comparison_frame",
    "require_pandas",
    "result_frame",
    "study_frame",
]

#: The message every ``to_dataframe()`` gives when pandas is not installed.
MISSING_PANDAS = "to_dataframe needs pandas: pip install 'stepbeam[dataframe]'"

#: Unit of every column (and index level) a frame may have.
UNITS: dict[str, str] = {
    "mode": "-",
    "method": "-",
    "divisions": "-",
    "elements": "-",
    "frequency_hz": "Hz",
    "omega_rad_s": "rad/s",
    "lambda": "-",
    "rigid": "-",
    "error_percent": "%",
    "order": "-",
    "degrees_of_freedom": "-",
    "time_s": "s",
}


def require_pandas() -> Any:
    """Import and return pandas, or raise ImportError with `MISSING_PANDAS`."""
    try:
        return importlib.import_module("pandas")
    except ImportError:
        raise ImportError(MISSING_PANDAS) from None


def _finish(frame: pd.DataFrame, **attrs: Any) -> pd.DataFrame:
    names = [n for n in (*frame.index.names, *frame.columns) if n is not None]
    frame.attrs["units"] = {n: UNITS[n] for n in names if n in UNITS}
    frame.attrs.update(attrs)
    return frame


def result_frame(result: ModalResult) -> pd.DataFrame:
    """One row per mode, indexed by ``mode`` (from 1): frequency_hz, omega_rad_s, lambda, rigid."""
    pd = require_pandas()
    frame = pd.DataFrame(
        {
            "frequency_hz": np.asarray(result.frequency, dtype=float),
            "omega_rad_s": np.asarray(result.omega, dtype=float),
            "lambda": np.asarray(result.lam, dtype=float),
            "rigid": np.asarray(result.rigid, dtype=bool),
        },
        index=pd.Index(np.arange(1, result.n_modes + 1), name="mode"),
    )
    return _finish(frame, method=result.method, beam=result.beam.title,
                   options=dict(result.info.options))


def comparison_frame(comparison: Comparison) -> pd.DataFrame:
    """One row per (mode, method), the reference ``exact`` first in each mode.

    Columns frequency_hz, omega_rad_s, lambda, error_percent (against the exact
    lambda, eq. 16; 0 for the exact rows and rigid-body modes), rigid.
    """
    pd = require_pandas()
    methods = comparison.methods
    errors = {m: np.asarray(comparison.error_percent(m), dtype=float) for m in methods}
    rows = []
    keys = []
    for k in range(comparison.n_modes):
        for m in methods:
            r = comparison.results[m]
            keys.append((k + 1, m))
            rows.append({
                "frequency_hz": float(r.frequency[k]),
                "omega_rad_s": float(r.omega[k]),
                "lambda": float(r.lam[k]),
                "error_percent": float(errors[m][k]),
                "rigid": bool(comparison.rigid[k]),
            })
    index = pd.MultiIndex.from_tuples(keys, names=["mode", "method"])
    frame = pd.DataFrame(rows, index=index)
    return _finish(frame, beam=comparison.beam.title, reference="exact")


def study_frame(study: ConvergenceStudy) -> pd.DataFrame:
    """One row per (refinement, mode), indexed by ``divisions`` (RMB) or ``elements`` (FEM).

    Columns frequency_hz, omega_rad_s, lambda, error_percent (None-free: NaN without
    the exact reference), order (observed order against the previous row, NaN for
    the first), degrees_of_freedom, time_s. The exact and Richardson values are in
    ``frame.attrs`` (``"exact_lambda"``, ``"richardson_lambda"``,
    ``"richardson_flags"``).
    """
    pd = require_pandas()
    from ..study.convergence import _DISCRETIZATION

    key = _DISCRETIZATION.get(study.method, "divisions")
    lam = np.asarray(study.lam, dtype=float)
    omega = np.asarray(study.beam.omega_from_coefficient(lam), dtype=float)
    errors = study.error_percent
    order = np.asarray(study.local_order, dtype=float)
    rows = []
    keys = []
    for i, p in enumerate(np.asarray(study.divisions)):
        for k in range(study.n_modes):
            keys.append((int(p), k + 1))
            rows.append({
                "frequency_hz": float(omega[i, k] / (2.0 * math.pi)),
                "omega_rad_s": float(omega[i, k]),
                "lambda": float(lam[i, k]),
                "error_percent": float(errors[i, k]) if errors is not None else math.nan,
                "order": float(order[i, k]),
                "degrees_of_freedom": int(study.degrees_of_freedom[i]),
                "time_s": float(study.times[i]),
            })
    index = pd.MultiIndex.from_tuples(keys, names=[key, "mode"])
    frame = pd.DataFrame(rows, index=index)
    rich = study.richardson
    flags = study.richardson_flags
    return _finish(
        frame, method=study.method, beam=study.beam.title,
        exact_lambda=None if study.exact is None else [float(v) for v in study.exact],
        richardson_lambda=None if rich is None else [float(v) for v in rich],
        richardson_flags=None if flags is None else list(flags),
    )
