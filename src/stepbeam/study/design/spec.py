"""The study file: a base beam, a method, parameters and how to sample them.

A study file (TOML)::

    beam = "shaft.toml"                  # the base beam file, relative to the study file
    method = "exact"                     # exact | rmb | fem (default exact)
    modes = 3                            # default 3
    options = { tolerance = 1e-12 }      # the method's keyword options (optional)
    sensitivities = true                 # add df/dp per mode and parameter (default false)

    [[parameters]]
    path = "segments[1].section.diameter"            # a number of the beam file
    range = { start = 0.02, stop = 0.04, num = 50 }  # or values = [...], or
    # distribution = { kind = "lognormal", median = 1e7, sigma = 0.2 }

    [sampling]                           # optional: default kind = "grid"
    kind = "grid"                        # grid | random | sobol | latin-hypercube
    samples = 1000                       # random kinds: the number of designs
    seed = 0                             # random kinds: default 0

    [output]                             # optional
    path = "results.parquet"             # .parquet or .csv, relative to the study file
    chunk_size = 500                     # designs per part file (default: see sweep)

Every value is in the base beam file's units. See docs/studies.md.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import numbers
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from ...analysis import DEFAULT_METHOD, DEFAULT_MODES, checked_call, option_specs
from ...beamfile import _read_toml, as_path, beam_and_units_from_dict
from ...errors import BeamError, PlausibilityWarning
from ...methods._common import check_count
from ...methods.exact.method import check_options as check_exact_options
from ...model._checks import to_float
from ...model.plausibility import beam_warnings
from .paths import ParameterPath, parse_path

__all__ = [
    "DEFAULT_SEED",
    "DISTRIBUTIONS",
    "MAX_DESIGNS",
    "SAMPLING_KINDS",
    "Distribution",
    "Parameter",
    "Sampling",
    "Study",
]

#: The laws a parameter may follow, with their keys (scipy.stats: norm, lognorm with
#: s = sigma and scale = median, uniform on [low, high], truncnorm on [low, high]).
DISTRIBUTIONS: dict[str, tuple[str, ...]] = {
    "normal": ("mean", "std"),
    "lognormal": ("median", "sigma"),
    "uniform": ("low", "high"),
    "truncnormal": ("mean", "std", "low", "high"),
}
#: ``[sampling] kind``: the product of the parameters' values, or samples drawn from
#: pseudo-random numbers, a scrambled Sobol' sequence or a Latin hypercube.
SAMPLING_KINDS = ("grid", "random", "sobol", "latin-hypercube")
#: The seed of the random kinds when the study gives none: a study file always
#: describes the same designs, which is what resuming it needs.
DEFAULT_SEED = 0
#: Most designs a study may hold (its table of values is made in memory).
MAX_DESIGNS = 10_000_000

_STUDY_KEYS = ("beam", "method", "modes", "options", "sensitivities", "parameters",
               "sampling", "output")
_PARAMETER_KEYS = ("path", "values", "range", "distribution")
_SAMPLING_KEYS = ("kind", "samples", "seed")
_OUTPUT_KEYS = ("path", "chunk_size")
#: The smallest and largest uniform number fed to a law's inverse CDF (a quantile of
#: exactly 0 or 1 would be an infinite value of a normal law).
_U_MIN = 2.0**-53


def _check_keys(table: Mapping[str, Any], where: str, allowed: tuple[str, ...]) -> None:
    unknown = sorted(set(map(str, table)) - set(allowed))
    if unknown:
        raise BeamError(
            f"{where}: unknown key {unknown[0]!r} (known keys: {', '.join(allowed)})"
        )


def _table(value: Any, where: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise BeamError(f"{where}: must be a table, got {value!r}")
    return value


def _number(value: Any, where: str) -> float:
    number = to_float(value)
    if number is None or not math.isfinite(number):
        raise BeamError(f"{where}: must be a finite number, got {value!r}")
    return number


def _integer(value: Any, where: str, lowest: int) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < lowest:
        raise BeamError(f"{where}: must be an integer >= {lowest}, got {value!r}")
    return int(value)


@dataclass(frozen=True)
class Distribution:
    """The law of a randomly sampled parameter.

    Attributes
    ----------
    kind : {"normal", "lognormal", "uniform", "truncnormal"}
        The law (`DISTRIBUTIONS`).
    parameters : tuple of (str, float)
        Its parameters, in the order of `DISTRIBUTIONS` (in the beam file's units;
        ``sigma`` of a lognormal law is that of the value's logarithm).

    Examples
    --------
    >>> law = Distribution.from_dict({"kind": "normal", "mean": 2.0, "std": 0.5})
    >>> float(law.ppf(np.array([0.5]))[0])
    2.0
    """

    kind: str
    parameters: tuple[tuple[str, float], ...]

    @classmethod
    def from_dict(cls, value: Any, where: str = "distribution") -> Distribution:
        """The law of a ``distribution = {kind = .., ...}`` table.

        Raises
        ------
        BeamError
            An unknown kind, a missing or unknown key, or parameters no law has
            (std, sigma or median <= 0, low >= high).
        """
        table = dict(_table(value, where))
        kind = table.pop("kind", None)
        if kind not in DISTRIBUTIONS:
            raise BeamError(
                f"{where}.kind: must be one of {', '.join(DISTRIBUTIONS)}, got {kind!r}"
            )
        keys = DISTRIBUTIONS[kind]
        _check_keys(table, f"{where} ({kind})", ("kind", *keys))
        for key in keys:
            if key not in table:
                raise BeamError(f"{where}: a {kind} law needs {', '.join(keys)}; missing {key!r}")
        values = {key: _number(table[key], f"{where}.{key}") for key in keys}
        for key in ("std", "sigma", "median"):
            if key in values and values[key] <= 0:
                raise BeamError(f"{where}.{key}: must be > 0, got {table[key]!r}")
        if "low" in values and not values["low"] < values["high"]:
            raise BeamError(
                f"{where}: low must be < high, got low = {table['low']!r}, "
                f"high = {table['high']!r}"
            )
        if kind == "truncnormal":
            a, b = ((values[k] - values["mean"]) / values["std"] for k in ("low", "high"))
            if b < -30 or a > 30:  # no probability left between low and high
                raise BeamError(
                    f"{where}: [low, high] = [{table['low']!r}, {table['high']!r}] lies more "
                    "than 30 std from the mean"
                )
        return cls(kind, tuple(values.items()))

    def law(self) -> Any:
        """The law as a frozen `scipy.stats` distribution."""
        from scipy import stats

        p = dict(self.parameters)
        if self.kind == "normal":
            return stats.norm(loc=p["mean"], scale=p["std"])
        if self.kind == "lognormal":
            return stats.lognorm(s=p["sigma"], scale=p["median"])
        if self.kind == "uniform":
            return stats.uniform(loc=p["low"], scale=p["high"] - p["low"])
        a, b = ((p[k] - p["mean"]) / p["std"] for k in ("low", "high"))
        return stats.truncnorm(a, b, loc=p["mean"], scale=p["std"])

    def ppf(self, u: np.ndarray) -> np.ndarray:
        """The values of quantiles ``u`` in (0, 1) (inverse transform sampling)."""
        return np.asarray(self.law().ppf(u), dtype=float)

    def to_dict(self) -> dict[str, Any]:
        """The ``distribution`` table."""
        return {"kind": self.kind, **dict(self.parameters)}


@dataclass(frozen=True)
class Parameter:
    """One varied number of the beam file and the values it takes.

    Exactly one of ``values``, ``range``, ``distribution`` is given.

    Attributes
    ----------
    path : ParameterPath
        Where the number is in the beam file (`stepbeam.study.design.paths`).
    values : tuple of float or None
        The values of a grid; in a random study, one of them is drawn with equal
        probability.
    range : tuple or None
        ``(start, stop, num)``: in a grid, ``num`` values evenly spaced from start to
        stop (both included); in a random study (``num`` None), uniform on [start, stop].
    distribution : Distribution or None
        The law the values follow (random studies only).
    """

    path: ParameterPath
    values: tuple[float, ...] | None = None
    range: tuple[float, float, int | None] | None = None
    distribution: Distribution | None = None

    @property
    def name(self) -> str:
        """The path as written: the parameter's column name."""
        return self.path.text

    def grid(self) -> np.ndarray:
        """The values of a grid study."""
        if self.values is not None:
            return np.array(self.values, dtype=float)
        assert self.range is not None
        start, stop, num = self.range
        assert num is not None
        return np.linspace(start, stop, num)

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        """The values of uniform numbers ``u`` in [0, 1) (random studies)."""
        if self.values is not None:
            picks = np.minimum((u * len(self.values)).astype(int), len(self.values) - 1)
            chosen: np.ndarray = np.array(self.values, dtype=float)[picks]
            return chosen
        if self.range is not None:
            start, stop, _ = self.range
            return np.asarray(start + u * (stop - start), dtype=float)
        assert self.distribution is not None
        return self.distribution.ppf(np.clip(u, _U_MIN, 1.0 - _U_MIN))

    def to_dict(self) -> dict[str, Any]:
        """The ``[[parameters]]`` table."""
        out: dict[str, Any] = {"path": self.name}
        if self.values is not None:
            out["values"] = list(self.values)
        elif self.range is not None:
            start, stop, num = self.range
            out["range"] = {"start": start, "stop": stop}
            if num is not None:
                out["range"]["num"] = num
        else:
            assert self.distribution is not None
            out["distribution"] = self.distribution.to_dict()
        return out


@dataclass(frozen=True)
class Sampling:
    """How the designs are made from the parameters.

    Attributes
    ----------
    kind : {"grid", "random", "sobol", "latin-hypercube"}
        ``grid``: every combination of the parameters' values, the last parameter
        varying fastest. The others draw ``samples`` points of the unit hypercube
        (``numpy.random.default_rng(seed)``, a scrambled ``scipy.stats.qmc.Sobol`` or
        ``scipy.stats.qmc.LatinHypercube`` with ``rng=default_rng(seed)``), one coordinate per
        parameter, mapped to its range, values or law.
    samples : int or None
        Number of designs of the random kinds (a power of 2 for ``sobol``).
    seed : int
        Seed of the random kinds (default `DEFAULT_SEED`).
    """

    kind: str = "grid"
    samples: int | None = None
    seed: int = DEFAULT_SEED

    @classmethod
    def from_dict(cls, value: Any) -> Sampling:
        """The ``[sampling]`` table.

        Raises
        ------
        BeamError
            An unknown kind or key, samples missing from a random study or given to a
            grid, samples not a power of 2 for ``sobol``.
        """
        table = _table(value, "sampling")
        _check_keys(table, "sampling", _SAMPLING_KEYS)
        kind = table.get("kind", "grid")
        if kind not in SAMPLING_KINDS:
            raise BeamError(
                f"sampling.kind: must be one of {', '.join(SAMPLING_KINDS)}, got {kind!r}"
            )
        if kind == "grid":
            for key in ("samples", "seed"):
                if key in table:
                    raise BeamError(
                        f"sampling.{key}: a grid study takes every combination of the "
                        f"parameters' values, it has no {key} (got {table[key]!r})"
                    )
            return cls()
        if "samples" not in table:
            raise BeamError(f"sampling.samples: a {kind} study needs samples = N (designs)")
        samples = _integer(table["samples"], "sampling.samples", 1)
        if samples > MAX_DESIGNS:
            raise BeamError(f"sampling.samples: at most {MAX_DESIGNS}, got {samples}")
        if kind == "sobol" and samples & (samples - 1):
            raise BeamError(
                f"sampling.samples: a Sobol' sequence keeps its balance only for a power "
                f"of 2 samples, got {samples} (e.g. {1 << samples.bit_length()})"
            )
        seed = _integer(table.get("seed", DEFAULT_SEED), "sampling.seed", 0)
        return cls(kind, samples, seed)

    def to_dict(self) -> dict[str, Any]:
        """The ``[sampling]`` table."""
        if self.kind == "grid":
            return {"kind": "grid"}
        return {"kind": self.kind, "samples": self.samples, "seed": self.seed}


def _parameter(value: Any, where: str, data: Mapping[str, Any], grid: bool) -> Parameter:
    table = _table(value, where)
    _check_keys(table, where, _PARAMETER_KEYS)
    if "path" not in table:
        raise BeamError(f"{where}: missing key 'path' (a number of the beam file)")
    try:
        path = parse_path(table["path"], data)
    except BeamError as err:
        raise BeamError(f"{where}: {err}") from None
    given = [k for k in ("values", "range", "distribution") if k in table]
    if len(given) != 1:
        raise BeamError(
            f"{where} ({path.text}): give exactly one of values, range, distribution, "
            f"got {', '.join(given) or 'none'}"
        )
    if "distribution" in table:
        if grid:
            raise BeamError(
                f"{where} ({path.text}): a distribution needs a random sampling kind "
                f"(random, sobol, latin-hypercube), not a grid"
            )
        return Parameter(path, distribution=Distribution.from_dict(
            table["distribution"], f"{where}.distribution"))
    if "values" in table:
        items = table["values"]
        if not isinstance(items, list) or not items:
            raise BeamError(f"{where}.values: must be a non-empty array of numbers, got {items!r}")
        if len(items) > MAX_DESIGNS:
            raise BeamError(f"{where}.values: at most {MAX_DESIGNS} values, got {len(items)}")
        values = tuple(_number(v, f"{where}.values[{n}]") for n, v in enumerate(items))
        return Parameter(path, values=values)
    rng = _table(table["range"], f"{where}.range")
    keys = ("start", "stop", "num") if grid else ("start", "stop")
    if not grid and "num" in rng:
        raise BeamError(
            f"{where}.range.num: a random study draws the range uniformly; num applies "
            f"to grids only (got {rng['num']!r})"
        )
    _check_keys(rng, f"{where}.range", keys)
    for key in keys:
        if key not in rng:
            raise BeamError(f"{where}.range: missing key {key!r} (range = {{{', '.join(keys)}}})")
    start, stop = (_number(rng[k], f"{where}.range.{k}") for k in ("start", "stop"))
    if start == stop:
        raise BeamError(f"{where}.range: start and stop must differ, both are {rng['start']!r}")
    num = _integer(rng["num"], f"{where}.range.num", 2) if grid else None
    if num is not None and num > MAX_DESIGNS:
        raise BeamError(f"{where}.range.num: at most {MAX_DESIGNS}, got {num}")
    return Parameter(path, range=(start, stop, num))


def _options(value: Any, method: str) -> dict[str, Any]:
    options = dict(_table(value, "options"))
    specs = option_specs()
    for name, item in options.items():
        spec = specs.get(name)
        if spec is None:
            continue  # checked_call names the options the method takes
        if spec.choices is not None:
            ok = item in spec.choices
        elif spec.kind is int:
            ok = not isinstance(item, bool) and isinstance(item, numbers.Integral)
        else:
            ok = to_float(item) is not None
        if not ok:
            wanted = ("one of " + ", ".join(map(repr, spec.choices)) if spec.choices
                      else f"a {spec.kind.__name__}")
            raise BeamError(f"options.{name}: must be {wanted}, got {item!r}")
        try:  # the methods' own range checks: counts >= 1, the exact tolerance's range
            if spec.kind is int:
                check_count(name, item)
            elif name == "tolerance":
                check_exact_options("max", item)
        except BeamError as err:
            raise BeamError(f"options.{name}: {err}") from None
    return options


def _flag(value: Any, where: str) -> bool:
    if not isinstance(value, bool):
        raise BeamError(f"{where}: must be true or false, got {value!r}")
    return value


def _canonical(data: Any) -> str:
    return json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=True)


def _digest(data: Any) -> str:
    return hashlib.sha256(_canonical(data).encode()).hexdigest()


@dataclass(frozen=True)
class Study:
    """A design study: a base beam, a method and the parameters varied.

    Build one with `Study.from_file` (a study file) or `Study.from_dict`; run it with
    `stepbeam.study.sweep`.

    Attributes
    ----------
    beam_data : Mapping
        The base beam file's contents, as read from TOML (in the file's units); not
        to be changed.
    parameters : tuple of Parameter
        The varied numbers.
    method : str
        ``"exact"``, ``"rmb"`` or ``"fem"``.
    modes : int
        Number of frequencies per design.
    options : Mapping
        The method's keyword options.
    sampling : Sampling
        How designs are made.
    output : Path or None
        Where results are written (``.parquet`` or ``.csv``), or None (kept in memory).
    chunk_size : int or None
        Designs per chunk (part file); None: the output's, else the default of `sweep`.
    beam_file : Path or None
        The base beam file, where it came from one.
    sensitivities : bool
        Also compute each design's df/dp for every mode and parameter
        (`stepbeam.study.sensitivity.frequency_sensitivities`, in Hz per unit of the
        parameter in the beam file's units); default False.

    Examples
    --------
    >>> from stepbeam.beamfile import beam_to_dict
    >>> from stepbeam import paper_beam
    >>> study = Study.from_dict({
    ...     "beam": beam_to_dict(paper_beam()),
    ...     "parameters": [{"path": "segments[0].length", "values": [0.4, 0.5, 0.6]},
    ...                    {"path": "segments[1].section.diameter",
    ...                     "range": {"start": 0.02, "stop": 0.026, "num": 4}}],
    ... })
    >>> study.n_designs, study.designs()[1].tolist()
    (12, [0.4, 0.022])
    """

    beam_data: Mapping[str, Any]
    parameters: tuple[Parameter, ...]
    method: str = DEFAULT_METHOD
    modes: int = DEFAULT_MODES
    options: Mapping[str, Any] = field(default_factory=dict)
    sampling: Sampling = field(default_factory=Sampling)
    output: Path | None = None
    chunk_size: int | None = None
    beam_file: Path | None = None
    sensitivities: bool = False

    def __post_init__(self) -> None:
        _flag(self.sensitivities, "sensitivities")

    @classmethod
    def from_file(cls, path: str | Path) -> Study:
        """Read a study file (TOML); its ``beam`` and output path are relative to it.

        Raises
        ------
        BeamError
            The file cannot be read or is not TOML, or any entry is invalid; the
            message starts with the file name and names the field and value.

        Warns
        -----
        PlausibilityWarning
            For the base beam, as `stepbeam.load_beam_file` does.
        """
        path = as_path(path, "study file")
        data = _read_toml(path, "study")
        try:
            return cls.from_dict(data, base=path.parent)
        except BeamError as err:
            raise BeamError(f"{path}: {err}") from None

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, base: str | Path | None = None) -> Study:
        """A study from the contents of a study file.

        Parameters
        ----------
        data : Mapping
            As `tomllib` reads a study file; ``beam`` may also be the beam file's
            contents (a table) instead of its path.
        base : str or Path, optional
            The folder relative paths (``beam``, ``output.path``) start from (default:
            the current folder).

        Raises
        ------
        BeamError
            Naming the field and the value: an unknown key, a base beam that is
            invalid, a path not in the beam file or not a number there, a bad range,
            values or law, a distribution in a grid, an unknown method, option or
            sampling kind, an option's value of the wrong type or out of the method's
            range (``elements = 0``), too many designs, a ``sensitivities`` that is not
            a bool.
        """
        data = _table(data, "study")
        _check_keys(data, "study", _STUDY_KEYS)
        folder = Path(base) if base is not None else Path()
        if "beam" not in data:
            raise BeamError("beam: missing key 'beam' (the base beam file)")
        beam_file, beam_data = cls._beam(data["beam"], folder)
        method = data.get("method", DEFAULT_METHOD)
        if not isinstance(method, str):
            raise BeamError(f"method: must be a string, got {method!r}")
        modes = data.get("modes", DEFAULT_MODES)
        options = _options(data.get("options", {}), method)
        try:
            checked_call(method, modes, options)
        except BeamError as err:
            field_name = "modes" if str(err).startswith("n_modes") else (
                "options" if str(err).startswith("unknown option") else "method")
            raise BeamError(f"{field_name}: {err}") from None
        sensitivities = _flag(data.get("sensitivities", False), "sensitivities")
        sampling = Sampling.from_dict(data.get("sampling", {}))
        items = data.get("parameters")
        if not isinstance(items, list) or not items:
            raise BeamError(
                "parameters: a study needs at least one [[parameters]] table, got "
                f"{items!r}"
            )
        grid = sampling.kind == "grid"
        parameters = tuple(
            _parameter(item, f"parameters[{n}]", beam_data, grid) for n, item in enumerate(items)
        )
        seen: set[str] = set()
        for p in parameters:
            if p.name in seen:
                raise BeamError(f"parameters: path {p.name!r} is given twice")
            seen.add(p.name)
        if grid:
            count = math.prod(len(p.grid()) for p in parameters)
            if count > MAX_DESIGNS:
                raise BeamError(
                    f"parameters: the grid has {count} designs, at most {MAX_DESIGNS}"
                )
        out = _table(data.get("output", {}), "output")
        _check_keys(out, "output", _OUTPUT_KEYS)
        output = None
        if "path" in out:
            if not isinstance(out["path"], str) or not out["path"]:
                raise BeamError(f"output.path: must be a file name, got {out['path']!r}")
            output = folder / out["path"]
        chunk = None
        if "chunk_size" in out:
            chunk = _integer(out["chunk_size"], "output.chunk_size", 1)
        study = cls(
            beam_data=beam_data, parameters=parameters, method=method, modes=int(modes),
            options=options, sampling=sampling, chunk_size=chunk, beam_file=beam_file,
            sensitivities=sensitivities,
        )
        return study.with_output(output) if output is not None else study

    @staticmethod
    def _beam(value: Any, folder: Path) -> tuple[Path | None, dict[str, Any]]:
        """The base beam file's path (or None) and contents, checked to build a beam."""
        if isinstance(value, str):
            path = folder / value
            try:
                data = _read_toml(path)
            except BeamError as err:
                raise BeamError(f"beam: {err}") from None
            where = f"beam: {value}"
        elif isinstance(value, Mapping):
            path, data, where = None, copy.deepcopy(dict(value)), "beam"
        else:
            raise BeamError(f"beam: must be a beam file name or a table, got {value!r}")
        try:
            beam, units = beam_and_units_from_dict(data)
        except BeamError as err:
            raise BeamError(f"{where}: {err}") from None
        for text in beam_warnings(beam, units):
            warnings.warn(f"{where}: {text}", PlausibilityWarning, stacklevel=4)
        return path, data

    def with_output(self, path: str | Path | None) -> Study:
        """A copy writing to ``path`` (``.parquet`` or ``.csv``; None: in memory only).

        Raises
        ------
        BeamError
            A name that ends in neither ``.parquet`` nor ``.csv``.
        """
        if path is not None:
            path = Path(path)
            if path.suffix.lower() not in (".parquet", ".csv"):
                raise BeamError(f"output.path: must end in .parquet or .csv, got {str(path)!r}")
        return replace(self, output=path)

    @property
    def names(self) -> tuple[str, ...]:
        """The parameters' paths, in order: their column names."""
        return tuple(p.name for p in self.parameters)

    @property
    def n_designs(self) -> int:
        """Number of designs."""
        if self.sampling.kind == "grid":
            return math.prod(len(p.grid()) for p in self.parameters)
        assert self.sampling.samples is not None
        return self.sampling.samples

    def designs(self) -> np.ndarray:
        """(n_designs, n_parameters) parameter values, one row per design."""
        from .sampling import design_values

        return design_values(self)

    def to_dict(self) -> dict[str, Any]:
        """What determines the results: beam contents, method, parameters, sampling.

        The output path and chunk size are left out (they do not change a design's
        frequencies); ``sensitivities`` is there only when true (so a study without
        them keeps the hash it had before the key existed); `Study.from_dict` reads
        this back to an equal study.
        """
        out: dict[str, Any] = {
            "beam": copy.deepcopy(dict(self.beam_data)),
            "method": self.method,
            "modes": self.modes,
            "options": dict(self.options),
            "parameters": [p.to_dict() for p in self.parameters],
            "sampling": self.sampling.to_dict(),
        }
        if self.sensitivities:
            out["sensitivities"] = True
        return out

    @property
    def beam_hash(self) -> str:
        """SHA-256 of the base beam file's contents (canonical JSON; comments do not count)."""
        return _digest(self.beam_data)

    @property
    def study_hash(self) -> str:
        """SHA-256 of `to_dict` (canonical JSON): equal for studies of equal results."""
        return _digest(self.to_dict())
