"""A study's output on disk: a folder of part files, one per chunk, and a manifest.

``results.parquet/`` (or ``results.csv/``) holds ``_manifest.json`` (the study, its
hash and its base beam's, the chunk size) and ``part-00000.parquet``,
``part-00001.parquet`` ... (or ``.csv``), chunk ``c`` holding designs
``c * chunk_size`` to ``(c + 1) * chunk_size - 1``. A part file is written to a
hidden temporary name and renamed, so a part file that exists is complete: the
chunks done are the part files present. The folder is a Parquet dataset
(``pandas.read_parquet("results.parquet")`` reads it: names starting with ``_`` or
``.`` are not data).

Columns: ``index``, each parameter under its path, ``f1_hz`` ... ``fK_hz``, with
``sensitivities = true`` ``df1_hz__PATH`` ... ``dfK_hz__PATH`` (`sensitivity_columns`),
``status`` (``"ok"`` or ``"failed"``), ``message``. CSV numbers are written as
Python's ``repr`` (they read back bit for bit; NaN as ``nan``).
"""

from __future__ import annotations

import csv
import json
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ... import __version__
from ..._plain import csv_cell
from ...errors import BeamError

__all__ = [
    "MANIFEST",
    "MISSING_PYARROW",
    "Chunk",
    "Store",
    "frequency_columns",
    "sensitivity_columns",
]

#: The manifest's file name inside the output folder.
MANIFEST = "_manifest.json"
#: What a Parquet output says when pyarrow is not installed.
MISSING_PYARROW = "Parquet output needs pyarrow: pip install 'stepbeam[parquet]' (or use .csv)"
_FORMAT = "stepbeam-study"
_PART = re.compile(r"part-([0-9]+)\.(parquet|csv)")


def frequency_columns(modes: int) -> list[str]:
    """``["f1_hz", ..., "fK_hz"]``."""
    return [f"f{k}_hz" for k in range(1, modes + 1)]


def sensitivity_columns(modes: int, names: Sequence[str]) -> list[str]:
    """``df{k}_hz__{path}``: df_k/dp [Hz per unit of p], mode by mode, each parameter.

    >>> sensitivity_columns(2, ["segments[0].length", "masses[0].mass"])[1:3]
    ['df1_hz__masses[0].mass', 'df2_hz__segments[0].length']
    """
    return [f"df{k}_hz__{name}" for k in range(1, modes + 1) for name in names]


@dataclass(frozen=True)
class Chunk:
    """The rows of one chunk of designs.

    Attributes
    ----------
    number : int
        The chunk's number (its designs start at ``number * chunk_size``).
    index : numpy.ndarray
        (m,) the designs' numbers.
    values : numpy.ndarray
        (m, n_parameters) parameter values.
    frequency : numpy.ndarray
        (m, n_modes) natural frequencies [Hz], NaN where a design failed.
    failed : numpy.ndarray
        (m,) bool.
    messages : tuple of str
        Per design: the failure's text, accuracy warnings, or ``""``.
    sensitivity : numpy.ndarray or None
        (m, n_modes, n_parameters) df/dp [Hz per unit of p], NaN where not computed;
        None for a study without sensitivities.
    """

    number: int
    index: np.ndarray
    values: np.ndarray
    frequency: np.ndarray
    failed: np.ndarray
    messages: tuple[str, ...]
    sensitivity: np.ndarray | None = None


def require_pyarrow() -> Any:
    """Import pyarrow.parquet, or raise ImportError with `MISSING_PYARROW`."""
    try:
        import pyarrow.parquet as pq
    except ImportError:
        raise ImportError(MISSING_PYARROW) from None
    return pq


class Store:
    """The output folder of one study, opened for writing or reading."""

    def __init__(self, path: Path, manifest: Mapping[str, Any]) -> None:
        self.path = path
        self.manifest = dict(manifest)
        self.suffix = path.suffix.lower()

    # ---- opening -------------------------------------------------------------------
    @classmethod
    def create(
        cls, path: Path, manifest: Mapping[str, Any], *, chunk_size: int | None,
        overwrite: bool,
    ) -> Store:
        """Open ``path`` for the study of ``manifest``: new, resumed or overwritten.

        ``manifest`` holds the study's hashes; its ``chunk_size`` is filled in here
        (``chunk_size``, else the existing output's when resuming, else
        ``manifest["default_chunk_size"]``).

        Raises
        ------
        BeamError
            ``path`` is a file or a folder that is not a study output; it holds a
            different study (or another chunk size) and ``overwrite`` is False; its
            parent folder does not exist.
        """
        if path.suffix.lower() == ".parquet":
            require_pyarrow()
        fresh = dict(manifest)
        default = fresh.pop("default_chunk_size")
        if path.exists() and not path.is_dir():
            raise BeamError(f"{path}: exists and is not a study output folder")
        # (a corrupt manifest of ours is replaced with overwrite, else refused)
        old = cls._manifest(path, check=not overwrite) if path.is_dir() else None
        if path.is_dir() and old is None and any(path.iterdir()):
            raise BeamError(
                f"{path}: a folder that is not a study output (no {MANIFEST}); not writing "
                "into it"
            )
        if old is not None and not overwrite:
            if old.get("study_hash") != fresh["study_hash"]:
                raise BeamError(
                    f"{path}: holds the results of another study (study hash "
                    f"{str(old.get('study_hash'))[:12]}, this one {fresh['study_hash'][:12]}); "
                    "overwrite it (overwrite=True, --overwrite) or choose another output"
                )
            if chunk_size is not None and chunk_size != old.get("chunk_size"):
                raise BeamError(
                    f"{path}: was written in chunks of {old.get('chunk_size')} designs, "
                    f"got chunk_size {chunk_size}; resume with the same, or overwrite"
                )
            store = cls(path, old)
            store._remove(temporary_only=True)
            return store
        if old is not None:
            cls(path, old)._remove(temporary_only=False)
        if not path.parent.is_dir():
            raise BeamError(f"{path}: cannot write the results: no folder {str(path.parent)!r}")
        try:
            path.mkdir(exist_ok=True)
        except OSError as err:
            raise BeamError(f"{path}: cannot write the results ({err.strerror or err})") from None
        fresh["chunk_size"] = chunk_size if chunk_size is not None else default
        store = cls(path, fresh)
        store._write_text(MANIFEST, json.dumps(fresh, indent=1, allow_nan=True) + "\n")
        return store

    @classmethod
    def open(cls, path: str | Path) -> Store:
        """Open a study output for reading.

        Raises
        ------
        BeamError
            ``path`` is not a study output.
        """
        path = Path(path)
        old = cls._manifest(path) if path.is_dir() else None
        if old is None:
            raise BeamError(f"{path}: not a study output (no folder with a {MANIFEST})")
        if path.suffix.lower() == ".parquet":
            require_pyarrow()
        return cls(path, old)

    @staticmethod
    def _manifest(path: Path, check: bool = True) -> dict[str, Any] | None:
        file = path / MANIFEST
        if not file.is_file():
            return None
        try:
            data = json.loads(file.read_text("utf-8"))
        except (OSError, ValueError) as err:
            raise BeamError(f"{file}: unreadable manifest ({err})") from None
        if not isinstance(data, dict) or data.get("format") != _FORMAT:
            raise BeamError(f"{file}: not the manifest of a stepbeam study")
        if check:
            _check_manifest(file, data)
        return data

    def _remove(self, *, temporary_only: bool) -> None:
        for item in self.path.iterdir():
            ours = item.name.startswith(".part-") or (
                not temporary_only and (_PART.fullmatch(item.name) or item.name == MANIFEST)
            )
            if ours and item.is_file():
                item.unlink()

    # ---- chunks --------------------------------------------------------------------
    @property
    def chunk_size(self) -> int:
        """Designs per chunk."""
        return int(self.manifest["chunk_size"])

    @property
    def sensitivities(self) -> bool:
        """The output holds sensitivity columns."""
        return bool(self.manifest.get("sensitivities", False))

    @property
    def columns(self) -> list[str]:
        """The column names, in order."""
        modes, names = int(self.manifest["modes"]), self.manifest["parameters"]
        extra = sensitivity_columns(modes, names) if self.sensitivities else []
        return ["index", *names, *frequency_columns(modes), *extra, "status", "message"]

    def part(self, number: int) -> Path:
        """The part file of chunk ``number``."""
        return self.path / f"part-{number:05d}{self.suffix}"

    def done(self) -> set[int]:
        """The chunks whose part file exists."""
        out = set()
        for item in self.path.iterdir():
            match = _PART.fullmatch(item.name)
            if match and "." + match.group(2) == self.suffix:
                out.add(int(match.group(1)))
        return out

    def write(self, chunk: Chunk) -> None:
        """Write a chunk's part file (atomically: a temporary file, then renamed)."""
        final = self.part(chunk.number)
        temp = self.path / f".{final.name}.{os.getpid()}.tmp"
        try:
            if self.suffix == ".parquet":
                self._write_parquet(temp, chunk)
            else:
                self._write_csv(temp, chunk)
            os.replace(temp, final)
        except BaseException:
            temp.unlink(missing_ok=True)
            raise

    def _write_text(self, name: str, text: str) -> None:
        temp = self.path / f".part-{name}.{os.getpid()}.tmp"
        temp.write_text(text, "utf-8")
        os.replace(temp, self.path / name)

    def _data(self, chunk: Chunk) -> dict[str, Any]:
        names = self.manifest["parameters"]
        modes = int(self.manifest["modes"])
        data: dict[str, Any] = {"index": np.asarray(chunk.index, dtype=np.int64)}
        for j, name in enumerate(names):
            data[name] = np.asarray(chunk.values[:, j], dtype=float)
        for k, name in enumerate(frequency_columns(modes)):
            data[name] = np.asarray(chunk.frequency[:, k], dtype=float)
        if self.sensitivities:
            assert chunk.sensitivity is not None
            flat = np.asarray(chunk.sensitivity, dtype=float).reshape(len(chunk.index), -1)
            for c, name in enumerate(sensitivity_columns(modes, names)):
                data[name] = flat[:, c]
        data["status"] = ["failed" if f else "ok" for f in chunk.failed]
        data["message"] = list(chunk.messages)
        return data

    def _write_parquet(self, temp: Path, chunk: Chunk) -> None:
        pq = require_pyarrow()
        import pyarrow as pa

        pq.write_table(pa.table(self._data(chunk)), temp)

    def _write_csv(self, temp: Path, chunk: Chunk) -> None:
        data = self._data(chunk)
        columns = self.columns
        with temp.open("w", newline="", encoding="utf-8") as handle:
            writer = csv.writer(handle, lineterminator="\n")
            writer.writerow(columns)
            for i in range(len(chunk.index)):
                writer.writerow([csv_cell(data[c][i]) for c in columns])

    def read(self, number: int) -> Chunk:
        """Read chunk ``number`` back from its part file.

        Raises
        ------
        BeamError
            The part file is unreadable or does not hold this study's columns.
        """
        file = self.part(number)
        try:
            columns = self._read_parquet(file) if self.suffix == ".parquet" else (
                self._read_csv(file))
        except (OSError, ValueError, KeyError) as err:
            raise BeamError(f"{file}: unreadable part file ({err})") from None
        names = self.manifest["parameters"]
        modes = int(self.manifest["modes"])
        freqs = frequency_columns(modes)
        n = len(columns["index"])
        values = np.column_stack([columns[c] for c in names]) if names else np.empty((n, 0))
        sensitivity = None
        if self.sensitivities:
            sensitivity = np.column_stack(
                [columns[c] for c in sensitivity_columns(modes, names)]
            ).astype(float).reshape(n, modes, len(names))
        return Chunk(
            number=number,
            index=np.asarray(columns["index"], dtype=np.int64),
            values=values.astype(float),
            frequency=np.column_stack([columns[c] for c in freqs]).astype(float),
            failed=np.array([s == "failed" for s in columns["status"]], dtype=bool),
            messages=tuple(str(m) for m in columns["message"]),
            sensitivity=sensitivity,
        )

    def _read_parquet(self, file: Path) -> dict[str, Any]:
        pq = require_pyarrow()
        table = pq.read_table(file)
        out: dict[str, Any] = {}
        for name in self.columns:
            column = table.column(name)
            out[name] = (column.to_pylist() if name in ("status", "message")
                         else column.to_numpy())
        return out

    def _read_csv(self, file: Path) -> dict[str, Any]:
        with file.open(newline="", encoding="utf-8") as handle:
            rows = list(csv.reader(handle))
        if not rows or rows[0] != self.columns:
            raise ValueError(f"columns {rows[0] if rows else []} are not {self.columns}")
        body = rows[1:]
        out: dict[str, Any] = {}
        for j, name in enumerate(self.columns):
            cells = [row[j] for row in body]
            if name == "index":
                out[name] = np.array([int(c) for c in cells], dtype=np.int64)
            elif name in ("status", "message"):
                out[name] = cells
            else:
                out[name] = np.array([float(c) for c in cells], dtype=float)
        return out


#: what each entry of a manifest must be (a hand-edited or corrupt one is refused)
_MANIFEST_ENTRIES: dict[str, tuple[str, Any]] = {
    "chunk_size": ("an integer >= 1", lambda v: _integer(v) and v >= 1),
    "n_designs": ("an integer >= 0", lambda v: _integer(v) and v >= 0),
    "modes": ("an integer >= 1", lambda v: _integer(v) and v >= 1),
    "parameters": ("a list of parameter paths",
                   lambda v: isinstance(v, list) and all(isinstance(x, str) for x in v)),
    "study": ("a table (the study)", lambda v: isinstance(v, dict)),
    "sensitivities": ("true or false", lambda v: isinstance(v, bool)),
}

#: entries a manifest may lack (chunk_size is filled in when the output is created;
#: sensitivities came later)
_MANIFEST_OPTIONAL = frozenset({"chunk_size", "sensitivities"})


def _integer(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _check_manifest(file: Path, data: Mapping[str, Any]) -> None:
    """Refuse a manifest whose entries are not what `manifest_for` writes."""
    for key, (wanted, ok) in _MANIFEST_ENTRIES.items():
        if key in _MANIFEST_OPTIONAL and key not in data:
            continue
        value = data.get(key)
        if not ok(value):
            raise BeamError(
                f"{file}: {key} must be {wanted}, got {value!r} (a hand-edited or corrupt "
                "manifest: remove the output, or run with --overwrite)"
            )


def manifest_for(study_dict: Mapping[str, Any], *, study_hash: str, beam_hash: str,
                 names: Sequence[str], modes: int, n_designs: int,
                 default_chunk_size: int, sensitivities: bool = False) -> dict[str, Any]:
    """The manifest of a study's output (`Store.create` fills in ``chunk_size``)."""
    return {
        "format": _FORMAT,
        "stepbeam": __version__,
        "study_hash": study_hash,
        "beam_hash": beam_hash,
        "n_designs": n_designs,
        "parameters": list(names),
        "modes": modes,
        "sensitivities": sensitivities,
        "sampling": study_dict["sampling"]["kind"],
        "default_chunk_size": default_chunk_size,
        "study": dict(study_dict),
    }
