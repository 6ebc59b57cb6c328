"""The results of a design study: one row per design."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..._plain import frozen_array
from ...errors import BeamError
from .store import Chunk, Store, frequency_columns, sensitivity_columns

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    from matplotlib.figure import Figure

__all__ = ["QUANTILES", "StudyResult"]

#: The quantiles of `StudyResult.summary`.
QUANTILES = (0.05, 0.5, 0.95)


@dataclass(frozen=True)
class StudyResult:
    """The frequencies of every design of a study, in design order.

    Attributes
    ----------
    parameters : tuple of str
        The parameters' paths (column names).
    values : numpy.ndarray
        (n_designs, n_parameters) parameter values, in the base beam file's units.
    frequency : numpy.ndarray
        (n_designs, n_modes) natural frequencies [Hz]; NaN rows for failed designs.
    failed : numpy.ndarray
        (n_designs,) bool.
    messages : tuple of str
        Per design: why it failed, the method's accuracy warnings, or ``""``.
    sampling : str
        The study's sampling kind (``"grid"``, ``"random"``, ``"sobol"``,
        ``"latin-hypercube"``).
    index : numpy.ndarray
        (n_designs,) the designs' numbers (0, 1, ...; fewer when read ``partial``).
    path : Path or None
        The output folder, if written to one.
    computed_chunks, skipped_chunks : tuple of int
        The chunks this run computed, and those it found done (a resumed study).
    title : str
        The base beam's title.
    sensitivity : numpy.ndarray or None
        (n_designs, n_modes, n_parameters) df_k/dp_j [Hz per unit of the parameter, in
        the base beam file's units] of a study with ``sensitivities = true`` (NaN where
        not computed: a failed design, a repeated root, a sensitivity that failed, as
        its message says); None otherwise.

    Examples
    --------
    >>> import numpy as np
    >>> r = StudyResult(("d",), np.array([[1.0], [2.0]]), np.array([[3.0], [np.nan]]),
    ...                 np.array([False, True]), ("", "bad"), "grid")
    >>> r.status, r.summary()["ok"]
    (('ok', 'failed'), 1)
    """

    parameters: tuple[str, ...]
    values: np.ndarray
    frequency: np.ndarray
    failed: np.ndarray
    messages: tuple[str, ...]
    sampling: str
    index: np.ndarray | None = None
    path: Path | None = None
    computed_chunks: tuple[int, ...] = ()
    skipped_chunks: tuple[int, ...] = ()
    title: str = ""
    sensitivity: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.sensitivity is not None:
            object.__setattr__(self, "sensitivity", frozen_array(self.sensitivity))
        object.__setattr__(self, "values", frozen_array(self.values))
        object.__setattr__(self, "frequency", frozen_array(self.frequency))
        object.__setattr__(self, "failed", frozen_array(self.failed, bool))
        index = np.arange(len(self.failed)) if self.index is None else self.index
        object.__setattr__(self, "index", frozen_array(index, np.int64))

    # ---- building ------------------------------------------------------------------
    @classmethod
    def from_chunks(cls, chunks: Sequence[Chunk], parameters: Sequence[str], modes: int,
                    sampling: str, path: Path | None = None, title: str = "",
                    sensitivities: bool = False) -> StudyResult:
        """The result of chunks in order (with their sensitivities if ``sensitivities``)."""
        d = len(parameters)
        sensitivity = None
        if sensitivities:
            parts = [c.sensitivity for c in chunks if c.sensitivity is not None]
            if len(parts) != len(chunks):
                raise BeamError("a chunk of a study with sensitivities has none")
            sensitivity = np.concatenate(parts) if parts else np.empty((0, modes, d))
        return cls(
            parameters=tuple(parameters),
            values=np.concatenate([c.values for c in chunks]) if chunks else np.empty((0, d)),
            frequency=(np.concatenate([c.frequency for c in chunks]) if chunks
                       else np.empty((0, modes))),
            failed=np.concatenate([c.failed for c in chunks]) if chunks else np.empty(0, bool),
            messages=tuple(m for c in chunks for m in c.messages),
            sampling=sampling,
            index=(np.concatenate([c.index for c in chunks]) if chunks
                   else np.empty(0, np.int64)),
            path=path,
            title=title,
            sensitivity=sensitivity,
        )

    @classmethod
    def from_store(cls, store: Store, *, partial: bool = False) -> StudyResult:
        """The result held by an output folder (see `read`)."""
        manifest = store.manifest
        n = int(manifest["n_designs"])
        total = math.ceil(n / store.chunk_size)
        done = sorted(store.done())
        missing = total - len([c for c in done if c < total])
        if missing and not partial:
            raise BeamError(
                f"{store.path}: {missing} of {total} chunks are missing (an interrupted "
                "study: run it again to finish it, or read it with partial=True)"
            )
        chunks = [store.read(c) for c in done if c < total]
        title = manifest.get("study", {}).get("beam", {}).get("title", "")
        return cls.from_chunks(chunks, manifest["parameters"], int(manifest["modes"]),
                               str(manifest["sampling"]), store.path,
                               title if isinstance(title, str) else "",
                               sensitivities=store.sensitivities)

    @classmethod
    def read(cls, path: str | Path, *, partial: bool = False) -> StudyResult:
        """Read the output of a study (a ``.parquet`` or ``.csv`` folder).

        Parameters
        ----------
        path : str or Path
            The output folder `stepbeam.study.sweep` wrote.
        partial : bool
            Read the chunks written so far of an unfinished study (default: refuse).

        Raises
        ------
        BeamError
            Not a study output, an unreadable part file, or chunks missing (unless
            ``partial``).
        """
        return cls.from_store(Store.open(path), partial=partial)

    def with_run(self, computed: tuple[int, ...], skipped: tuple[int, ...]) -> StudyResult:
        """A copy recording which chunks a run computed and skipped."""
        return replace(self, computed_chunks=computed, skipped_chunks=skipped)

    # ---- views ---------------------------------------------------------------------
    @property
    def n_designs(self) -> int:
        """Number of designs (rows)."""
        return len(self.failed)

    @property
    def n_modes(self) -> int:
        """Number of frequencies per design."""
        return int(self.frequency.shape[1])

    @property
    def status(self) -> tuple[str, ...]:
        """Per design ``"ok"`` or ``"failed"``."""
        return tuple("failed" if f else "ok" for f in self.failed)

    @property
    def sensitivity_columns(self) -> list[str]:
        """``df1_hz__PATH`` ... ``dfK_hz__PATH`` (mode by mode, each parameter), or []."""
        if self.sensitivity is None:
            return []
        return sensitivity_columns(self.n_modes, self.parameters)

    @property
    def columns(self) -> list[str]:
        """The column names: index, parameters, f1_hz ..., df1_hz__PATH ..., status, message.

        The sensitivities' ``df1_hz__PATH`` ... are there only if they were computed.
        """
        return ["index", *self.parameters, *frequency_columns(self.n_modes),
                *self.sensitivity_columns, "status", "message"]

    def column(self, name: str) -> np.ndarray:
        """A parameter's values, a frequency [Hz] or a sensitivity, per design.

        ``name``: a parameter's path, ``"f1"`` or ``"f1_hz"`` (a frequency [Hz]), or
        ``"df1_hz__PATH"`` (df1/dp [Hz per unit of p]).

        Raises
        ------
        BeamError
            Neither a parameter, a frequency nor a sensitivity of this study.
        """
        if name in self.parameters:
            return self.values[:, self.parameters.index(name)]
        derivatives = self.sensitivity_columns
        if name in derivatives:
            assert self.sensitivity is not None
            k, j = divmod(derivatives.index(name), len(self.parameters))
            return self.sensitivity[:, k, j]
        freq = name if name.endswith("_hz") else f"{name}_hz"
        names = frequency_columns(self.n_modes)
        if freq in names:
            return self.frequency[:, names.index(freq)]
        extra = f", nor a sensitivity (df1_hz__{self.parameters[0]} ...)" if derivatives else ""
        raise BeamError(
            f"{name!r} is neither a parameter ({', '.join(self.parameters)}) nor a frequency "
            f"(f1 to f{self.n_modes}){extra}"
        )

    def to_dataframe(self) -> pd.DataFrame:
        """One row per design: the columns of `columns` (needs pandas)."""
        from ...post.frames import require_pandas

        pd = require_pandas()
        data: dict[str, Any] = {"index": self.index}
        for j, name in enumerate(self.parameters):
            data[name] = self.values[:, j]
        for k, name in enumerate(frequency_columns(self.n_modes)):
            data[name] = self.frequency[:, k]
        for name in self.sensitivity_columns:
            data[name] = self.column(name)
        data["status"] = list(self.status)
        data["message"] = list(self.messages)
        return pd.DataFrame(data)

    def summary(self) -> dict[str, Any]:
        """Statistics of each frequency (and sensitivity) over the designs that were solved.

        Returns
        -------
        dict
            ``designs``, ``ok``, ``failed`` (counts) and ``frequencies``: per column
            ``f1_hz`` ... the ``mean``, ``std`` (sample, ddof = 1), ``min``, ``q05``,
            ``q50``, ``q95`` (`numpy.quantile`, linear) and ``max`` [Hz], NaN where no
            design (or one, for ``std``) was solved. For random sampling these
            estimate the frequencies' law; for a grid they describe its range.

            With sensitivities, also ``sensitivities``: per column ``df1_hz__PATH`` ...
            (`sensitivity_summary`).
        """
        ok = self.frequency[~self.failed]
        stats: dict[str, dict[str, float]] = {}
        for k, name in enumerate(frequency_columns(self.n_modes)):
            column = ok[:, k]
            column = column[np.isfinite(column)]
            moments = _moments(column)
            q05, q50, q95 = ((float(v) for v in np.quantile(column, QUANTILES))
                             if column.size else (math.nan,) * 3)
            stats[name] = {"mean": moments["mean"], "std": moments["std"],
                           "min": moments["min"], "q05": q05, "q50": q50, "q95": q95,
                           "max": moments["max"]}
        out: dict[str, Any] = {"designs": self.n_designs, "ok": int((~self.failed).sum()),
                               "failed": int(self.failed.sum()), "frequencies": stats}
        if self.sensitivity is not None:
            out["sensitivities"] = self.sensitivity_summary()
        return out

    def elasticity(self) -> np.ndarray:
        """(n_designs, n_modes, n_parameters) (p_j / f_k) df_k/dp_j per design [-].

        The normalised sensitivity: the % change of f_k per % change of p_j, comparable
        across parameters of different units (1 for a uniform cantilever's f1 and its
        circle's diameter, -2 for its length). NaN where df/dp is, and where f_k = 0
        (a rigid-body mode).

        Raises
        ------
        BeamError
            A study without sensitivities.
        """
        if self.sensitivity is None:
            raise BeamError("this study has no sensitivities (sensitivities = true)")
        f = self.frequency[:, :, None]
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = self.values[:, None, :] * self.sensitivity / f
        return np.where(np.isfinite(ratio) & (f != 0), ratio, np.nan)

    def sensitivity_summary(self) -> dict[str, dict[str, Any]]:
        """Statistics of each sensitivity column over the solved designs that have it.

        Returns
        -------
        dict
            Per column ``df1_hz__PATH`` ... (`sensitivity_columns`): ``mode`` (1, 2, ...),
            ``parameter`` (its path), ``designs`` (the solved designs with a finite df/dp);
            ``mean``, ``std`` (ddof = 1), ``min``, ``max`` of df/dp [Hz per unit of p, in
            the beam file's units]; ``elasticity_mean``, ``elasticity_std``,
            ``elasticity_min``, ``elasticity_max`` of (p/f) df/dp [-] (`elasticity`); and
            ``variance_share``, for the random sampling kinds, the first-order share of the
            variance of f_k that comes from p_j: (mean df/dp_j * std p_j)^2 over its sum
            over the parameters (the linearised law of f_k for independent parameters,
            as the random kinds draw them), NaN for a grid (whose values are no law).
            NaN where no design (or one, for ``std``) has the value.
            {} for a study without sensitivities.
        """
        if self.sensitivity is None:
            return {}
        ok = ~self.failed
        derivative = self.sensitivity[ok]
        elasticity = self.elasticity()[ok]
        values = self.values[ok]
        d = len(self.parameters)
        out: dict[str, dict[str, Any]] = {}
        for c, name in enumerate(self.sensitivity_columns):
            k, j = divmod(c, d)
            entry: dict[str, Any] = {"mode": k + 1, "parameter": self.parameters[j]}
            column = derivative[:, k, j]
            column = column[np.isfinite(column)]
            entry["designs"] = int(column.size)
            entry.update(_moments(column))
            entry.update({f"elasticity_{key}": value for key, value in _moments(
                elasticity[:, k, j][np.isfinite(elasticity[:, k, j])]).items()})
            out[name] = entry
        for k in range(self.n_modes):
            names = self.sensitivity_columns[k * d:(k + 1) * d]
            if self.sampling == "grid":
                share = np.full(d, math.nan)
            else:
                spread = np.array([float(np.std(values[:, j], ddof=1)) if len(values) > 1
                                   else math.nan for j in range(d)])
                part = (np.array([out[n]["mean"] for n in names]) * spread) ** 2
                with np.errstate(divide="ignore", invalid="ignore"):
                    share = part / part.sum()
            for name, value in zip(names, share, strict=True):
                out[name]["variance_share"] = float(value)
        return out

    def plot(self, y: str = "f1", *, x: str | None = None, kind: str | None = None,
             ax: Any = None) -> Figure:
        """A figure of the study (see `stepbeam.post.sweep_plots.sweep_plot`)."""
        from ...post.sweep_plots import sweep_plot

        fig: Figure = sweep_plot(self, y, x=x, kind=kind, ax=ax)
        return fig


def _moments(column: np.ndarray) -> dict[str, float]:
    """``mean``, ``std`` (ddof = 1), ``min``, ``max`` of finite values, NaN where too few."""
    if column.size == 0:
        return dict.fromkeys(("mean", "std", "min", "max"), math.nan)
    return {"mean": float(column.mean()),
            "std": float(column.std(ddof=1)) if column.size > 1 else math.nan,
            "min": float(column.min()), "max": float(column.max())}
