"""Drawing the beam: supports, springs and masses with the usual symbols.

Everything is drawn in data coordinates with an equal aspect: x along the beam
[m] and y in the same units, the section depth magnified by a chosen factor.
Symbol sizes are fractions of the beam's length, so a drawing looks the same
for a 2 m shaft and a 20 m girder.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..model import Beam, Circle, Rectangle, Section, Tube

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

__all__ = ["Drawing", "fmt_quantity", "section_label", "stiffness_label", "support_label"]

INK = "#1f2a36"
STEEL_FILL = "#b9c9db"
SPRING_INK = "#8a3b12"
MASS_FILL = "#2f4b7c"


def fmt_quantity(value: float, unit: str, digits: int = 3) -> str:
    """``value`` with ``digits`` significant digits and its unit ("inf" spelled out)."""
    if math.isinf(value):
        return "rigid"
    return f"{value:.{digits}g} {unit}"


def stiffness_label(k_t: float, k_r: float) -> str:
    """The finite non-zero springs of a support, e.g. "k_t = 1e+05 N/m"."""
    parts = []
    if 0 < k_t < math.inf:
        parts.append(f"k_t = {k_t:.3g} N/m")
    if 0 < k_r < math.inf:
        parts.append(f"k_r = {k_r:.3g} N·m/rad")
    return "\n".join(parts)


def support_label(k_t: float, k_r: float) -> str:
    """A support's kind, with its springs when it is elastic."""
    for kind, pair in (("clamped", (math.inf, math.inf)), ("pinned", (math.inf, 0.0)),
                       ("free", (0.0, 0.0)), ("sliding", (0.0, math.inf))):
        if (k_t, k_r) == pair:
            return kind
    return (f"elastic (k_t = {fmt_quantity(k_t, 'N/m')}, "
            f"k_r = {fmt_quantity(k_r, 'N·m/rad')})")


def section_label(section: Section) -> str:
    """A short description of a section in mm, e.g. "⌀30 mm"."""
    if isinstance(section, Circle):
        return f"⌀{section.diameter * 1e3:.4g} mm"
    if isinstance(section, Tube):
        return f"⌀{section.outer_diameter * 1e3:.4g}/{section.inner_diameter * 1e3:.4g} mm"
    if isinstance(section, Rectangle):
        return f"{section.width * 1e3:.4g}×{section.height * 1e3:.4g} mm"
    return f"A = {section.area:.3g} m², I = {section.second_moment:.3g} m⁴"


@dataclass
class Drawing:
    """A beam drawing in progress on ``ax``; tracks the extent of what it drew.

    Parameters
    ----------
    ax : Axes
        Where to draw.
    beam : Beam
        The beam.
    depth_scale : float
        Drawn depth per real depth [-].
    """

    ax: Axes
    beam: Beam
    depth_scale: float
    size: float = field(init=False)
    ground: float = field(init=False)
    ymin: float = field(init=False, default=0.0)
    ymax: float = field(init=False, default=0.0)

    def __post_init__(self) -> None:
        self.size = 0.045 * self.beam.length
        half = 0.5 * self.depth_scale * max(s.section.depth for s in self.beam.segments)
        self.ground = -half - 1.3 * self.size

    # ------------------------------------------------------------------ primitives
    def _extent(self, ys: Any) -> None:
        ys = np.asarray(ys, dtype=float)
        self.ymin = min(self.ymin, float(ys.min()))
        self.ymax = max(self.ymax, float(ys.max()))

    def line(self, xs: Any, ys: Any, *, color: str = INK, lw: float = 1.2, **kw: Any) -> None:
        self.ax.plot(xs, ys, color=color, lw=lw, solid_capstyle="butt", **kw)
        self._extent(ys)

    def text(self, x: float, y: float, label: str, **kw: Any) -> None:
        kw.setdefault("fontsize", 8)
        kw.setdefault("color", INK)
        self.ax.text(x, y, label, **kw)
        self._extent([y])

    def half_depth(self, x: float) -> float:
        """Half the drawn depth of the beam at x (the larger one at a step)."""
        tol = 1e-9 * self.beam.length
        b = self.beam.boundaries
        depths = [
            seg.section.depth
            for seg, x0, x1 in zip(self.beam.segments, b[:-1], b[1:], strict=True)
            if x0 - tol <= x <= x1 + tol
        ]
        return 0.5 * self.depth_scale * max(depths)

    def hatch_ground(self, x0: float, x1: float, y: float) -> None:
        """A ground line at height y from x0 to x1, hatched below."""
        self.line([x0, x1], [y, y], lw=1.4)
        step = 0.18 * self.size
        depth = 0.3 * self.size
        for xh in np.arange(x0 + step, x1 + 1e-12, step):
            self.line([xh, xh - depth], [y, y - depth], lw=0.7)

    def hatch_wall(self, x: float, y0: float, y1: float, outward: int) -> None:
        """A wall at x from y0 to y1, hatched on the ``outward`` side (-1 left, +1 right)."""
        self.line([x, x], [y0, y1], lw=1.6)
        step = 0.18 * self.size
        depth = 0.3 * self.size
        for yh in np.arange(y0, y1 - step + 1e-12, step):
            self.line([x, x + outward * depth], [yh + step, yh], lw=0.7)

    def triangle(self, x: float, top: float) -> None:
        """A pin: hinge at (x, top), triangle down to the ground, hatched ground."""
        w = 0.45 * self.size
        self.ax.fill(
            [x, x - w, x + w], [top, self.ground, self.ground],
            facecolor="white", edgecolor=INK, lw=1.2, zorder=3,
        )
        self.ax.add_patch(_circle(x, top, 0.1 * self.size))
        self.hatch_ground(x - 1.3 * w, x + 1.3 * w, self.ground)

    def zigzag(self, x: float, top: float, label: str) -> None:
        """A translational spring from the beam at (x, top) to the hatched ground."""
        w = 0.22 * self.size
        lead = 0.15 * (top - self.ground)
        y = np.linspace(top - lead, self.ground + lead, 10)
        xs = x + w * np.array([0, 1, -1, 1, -1, 1, -1, 1, -1, 0])
        self.line(
            [x, *xs, x], [top, *y, self.ground], color=SPRING_INK, lw=1.1
        )
        self.hatch_ground(x - 1.5 * w, x + 1.5 * w, self.ground)
        if label:
            self.text(x + 1.6 * w, 0.5 * (top + self.ground), label, va="center",
                      color=SPRING_INK, fontsize=7)

    def spiral(self, xc: float, yc: float, label: str) -> None:
        """A rotational spring centred at (xc, yc), grounded at its centre."""
        r = 0.4 * self.size
        t = np.linspace(0.0, 2.5 * 2 * math.pi, 200)
        rad = r * (0.12 + 0.88 * t / t[-1])
        self.line(xc + rad * np.cos(t), yc + rad * np.sin(t), color=SPRING_INK, lw=1.0)
        self.ax.add_patch(_circle(xc, yc, 0.08 * self.size, fill=INK))
        if label:
            self.text(xc, yc + 1.25 * r, label, ha="center", va="bottom",
                      color=SPRING_INK, fontsize=7)

    def guide(self, x: float, outward: int, half: float) -> None:
        """A sliding (guided) end: end plate, two rollers, and a wall outside."""
        r = 0.16 * self.size
        plate = max(half, 0.35 * self.size) + 0.1 * self.size
        self.line([x, x], [-plate, plate], lw=2.0)
        for y in (-plate + r, plate - r):
            self.ax.add_patch(_circle(x + outward * r, y, r))
        self.hatch_wall(x + outward * 2 * r, -plate - 0.2 * self.size, plate + 0.2 * self.size,
                        outward)

    def clamp(self, x: float, outward: int) -> None:
        """A clamped end: a hatched wall."""
        half = 0.5 * self.depth_scale * max(s.section.depth for s in self.beam.segments)
        extent = half + 0.8 * self.size
        self.hatch_wall(x, -extent, extent, outward)

    def mass(self, x: float, mass: float, rotary_inertia: float) -> None:
        """A point mass: a block on top of the beam with its value."""
        side = 0.55 * self.size
        base = self.half_depth(x)
        self.ax.add_patch(_rectangle(x - side / 2, base, side, side))
        self._extent([base + side])
        label = f"{mass:.3g} kg"
        if rotary_inertia > 0:
            label += f"\nJ = {rotary_inertia:.3g} kg·m²"
        self.text(x, base + side + 0.15 * self.size, label, ha="center", va="bottom")

    # ------------------------------------------------------------------ composites
    def restraint(self, x: float, k_t: float, k_r: float, outward: int) -> None:
        """The symbol of a pair of springs to ground at x (an end when ``outward`` != 0)."""
        top = -self.half_depth(x)
        if outward and math.isinf(k_t) and math.isinf(k_r):
            self.clamp(x, outward)
            return
        # At an end the values are in the drawing's header; there the label is the name only.
        if math.isinf(k_t):
            self.triangle(x, top)
        elif k_t > 0:
            self.zigzag(x, top, "k_t" if outward else stiffness_label(k_t, 0.0))
        if math.isinf(k_r):
            if outward:
                self.guide(x, outward, self.half_depth(x))
            else:
                side = 0.3 * self.size
                self.ax.add_patch(_rectangle(x - side / 2, -side / 2, side, side, fill=INK))
                self.text(x, self.half_depth(x) + 0.15 * self.size, "slope held",
                          ha="center", va="bottom", fontsize=7)
        elif k_r > 0:
            xc = x + outward * 0.7 * self.size
            if outward:
                self.line([x, xc], [0.0, 0.0], color=SPRING_INK, lw=1.0)
            self.spiral(xc, 0.0, "k_r" if outward else stiffness_label(0.0, k_r))

    def dimensions(self) -> None:
        """Segment lengths and sections below the drawing, then the total length."""
        beam, s = self.beam, self.size
        y1 = self.ground - 1.0 * s
        y2 = y1 - 1.25 * s
        b = beam.boundaries
        for x in b:
            self.line([x, x], [y1 + 0.35 * s, y1 - 0.2 * s], lw=0.6, color="0.35")
        for number, (seg, x0, x1) in enumerate(zip(beam.segments, b[:-1], b[1:], strict=True), 1):
            self._arrow(x0, x1, y1)
            mid = 0.5 * (x0 + x1)
            self.text(mid, y1 + 0.06 * s, f"{seg.length:.4g} m", ha="center", va="bottom")
            self.text(mid, y1 - 0.1 * s, f"({number}) {section_label(seg.section)}",
                      ha="center", va="top", fontsize=7, color="0.25")
        if beam.n_segments == 1:
            self._extent([y1 - 0.45 * s])
            return
        for x in (b[0], b[-1]):
            self.line([x, x], [y1 - 0.2 * s, y2 - 0.2 * s], lw=0.6, color="0.35")
        self._arrow(b[0], b[-1], y2)
        self.text(0.5 * beam.length, y2 - 0.08 * s, f"L = {beam.length:.4g} m",
                  ha="center", va="top")
        self._extent([y2 - 0.45 * s])

    def _arrow(self, x0: float, x1: float, y: float) -> None:
        self.ax.annotate(
            "", xy=(x0, y), xytext=(x1, y),
            arrowprops={"arrowstyle": "<|-|>", "color": "0.35", "lw": 0.6,
                        "shrinkA": 0, "shrinkB": 0, "mutation_scale": 7},
        )


def _circle(x: float, y: float, r: float, fill: str = "white") -> Any:
    from matplotlib.patches import Circle as CirclePatch

    return CirclePatch((x, y), r, facecolor=fill, edgecolor=INK, lw=1.0, zorder=4)


def _rectangle(x: float, y: float, w: float, h: float, fill: str = MASS_FILL) -> Any:
    from matplotlib.patches import Rectangle as RectanglePatch

    return RectanglePatch((x, y), w, h, facecolor=fill, edgecolor=INK, lw=1.0, zorder=4)
