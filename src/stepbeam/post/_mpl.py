"""The one place that imports matplotlib: lazily, with a clear message when it is missing.

Figures are made with `matplotlib.figure.Figure` directly (no pyplot, no global
state, no interactive backend), so plotting works the same in scripts, tests,
servers and notebooks.
"""

from __future__ import annotations

import importlib
import io
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar, cast

from ..errors import BeamError

T = TypeVar("T")

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "FIGURE_FORMATS",
    "MISSING_MATPLOTLIB",
    "figure_format",
    "new_axes",
    "new_figure",
    "require_matplotlib",
    "root_figure",
    "save_figure",
    "svg_text",
]

#: The message every plotting entry point gives when matplotlib is not installed.
MISSING_MATPLOTLIB = "plotting needs matplotlib: pip install 'stepbeam[plot]'"

#: File extensions the plot functions write, and matplotlib's name for each format.
FIGURE_FORMATS = {".png": "png", ".svg": "svg", ".pdf": "pdf"}


def require_matplotlib() -> Any:
    """Import and return matplotlib, or raise ImportError with `MISSING_MATPLOTLIB`."""
    try:
        return importlib.import_module("matplotlib")
    except ImportError:
        raise ImportError(MISSING_MATPLOTLIB) from None


def new_axes(ax: Axes | None, figsize: tuple[float, float]) -> tuple[Figure, Axes]:
    """The figure and axes to draw on: ``ax``'s, or a new figure of ``figsize`` [in]."""
    require_matplotlib()
    if ax is not None:
        return root_figure(ax), ax
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, layout="constrained")
    return fig, fig.add_subplot()


def new_figure(ax: Any, figsize: tuple[float, float]) -> Figure:
    """The figure to draw on: that of ``ax`` (an Axes or a sequence of them), or a new one."""
    require_matplotlib()
    if ax is not None:
        first = ax if hasattr(ax, "plot") else next(iter(getattr(ax, "flat", ax)))
        return root_figure(first)
    from matplotlib.figure import Figure

    return Figure(figsize=figsize, layout="constrained")


def root_figure(ax: Axes) -> Figure:
    """The top-level figure holding ``ax`` (the one to save), also inside subfigures."""
    fig: Any = ax.figure
    while getattr(fig, "figure", fig) is not fig:  # a SubFigure's .figure is its parent
        fig = fig.figure
    return cast("Figure", fig)


def figure_format(path: str | Path) -> str:
    """matplotlib's format name for ``path``'s extension (.png, .svg or .pdf).

    Raises
    ------
    ValueError
        For any other extension; the message lists the known ones.
    """
    return format_by_suffix(path, FIGURE_FORMATS, "figure")


def format_by_suffix(path: str | Path, formats: dict[str, T], what: str) -> T:
    """``formats[suffix of path]``, else a `BeamError` (a ValueError) naming the path.

    The message gives the known suffixes; a path that is not a str or Path is refused too.
    """
    from ..beamfile import as_path

    suffix = as_path(path, f"the {what}'s path").suffix.lower()
    try:
        return formats[suffix]
    except KeyError:
        known = ", ".join(formats)
        raise BeamError(
            f"cannot tell the {what} format of {str(path)!r}: the file name must end in {known}"
        ) from None


# Metadata fixed so that the same figure gives the same bytes (no dates, no versions).
_METADATA: dict[str, dict[str, Any]] = {
    "png": {"Software": None},
    "svg": {"Date": None, "Creator": None},
    "pdf": {"CreationDate": None, "Creator": None, "Producer": None},
}


def save_figure(fig: Figure, path: str | Path, *, dpi: float = 150.0) -> Path:
    """Write ``fig`` to ``path`` in the format its extension names; returns the path."""
    path = Path(path)
    form = figure_format(path)
    matplotlib = require_matplotlib()
    with matplotlib.rc_context({"svg.hashsalt": "stepbeam", "svg.fonttype": "path"}):
        fig.savefig(path, format=form, dpi=dpi, metadata=_METADATA[form])
    return path


_XML_PROLOGUE = re.compile(r"^\s*(<\?xml[^>]*\?>\s*)?(<!DOCTYPE[^>]*>\s*)?", re.DOTALL)


def svg_text(fig: Figure, *, prefix: str) -> str:
    """The figure as an ``<svg>`` element to inline in HTML.

    No XML prologue; every ``id`` (and reference to it) starts with ``prefix``
    so that several figures can share one page; text is kept as text.
    """
    matplotlib = require_matplotlib()
    buffer = io.StringIO()
    with matplotlib.rc_context({"svg.hashsalt": prefix, "svg.fonttype": "none"}):
        fig.savefig(buffer, format="svg", metadata=_METADATA["svg"])
    text = _XML_PROLOGUE.sub("", buffer.getvalue(), count=1)
    text = re.sub(r"\s*<metadata>.*?</metadata>", "", text, count=1, flags=re.DOTALL)
    text = re.sub(r'\bid="([^"]+)"', lambda m: f'id="{prefix}-{m.group(1)}"', text)
    text = re.sub(r"url\(#([^)]+)\)", lambda m: f"url(#{prefix}-{m.group(1)})", text)
    text = re.sub(r'href="#([^"]+)"', lambda m: f'href="#{prefix}-{m.group(1)}"', text)
    return text.strip()
