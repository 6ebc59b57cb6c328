"""A tiny document model and its two renderings: one self-contained HTML page, or Markdown.

A report is a list of blocks (headings, paragraphs, lists, tables, figures,
notes). The content is written once, in `stepbeam.post.report`; this module
only knows how to print it. Text is plain Unicode: it is escaped for HTML and
for Markdown, never interpreted.
"""

from __future__ import annotations

import html
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any
from urllib.parse import quote

__all__ = [
    "Block",
    "Figure",
    "Heading",
    "Items",
    "Note",
    "Paragraph",
    "Table",
    "render_html",
    "render_markdown",
]


@dataclass(frozen=True)
class Heading:
    text: str
    level: int = 2


@dataclass(frozen=True)
class Paragraph:
    text: str


@dataclass(frozen=True)
class Items:
    """A bulleted list."""

    items: Sequence[str]


@dataclass(frozen=True)
class Note:
    """A remark that stands out: a failed method, an accuracy warning, a missing figure."""

    text: str


@dataclass(frozen=True)
class Table:
    """A table; ``align`` holds '<' or '>' per column (default: first left, others right)."""

    header: Sequence[str]
    rows: Sequence[Sequence[str]]
    caption: str = ""
    align: str = ""

    def aligns(self) -> list[str]:
        given = list(self.align) or ["<"]
        return given + [">"] * (len(self.header) - len(given))


@dataclass(frozen=True)
class Figure:
    """A figure: ``draw()`` returns a matplotlib Figure (called once, when rendered)."""

    name: str
    caption: str
    draw: Callable[[], Any] = field(repr=False)


Block = Heading | Paragraph | Items | Note | Table | Figure

_CSS = """
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif;
       color: #1f2a36; line-height: 1.45; margin: 0; background: #fbfbfc; }
main { max-width: 980px; margin: 0 auto; padding: 1.5em 1.5em 4em; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { font-size: 1.25em; border-bottom: 1px solid #d5dbe3; padding-bottom: 0.2em; margin-top: 2em; }
h3 { font-size: 1.05em; margin-top: 1.5em; }
table { border-collapse: collapse; margin: 0.8em 0 1.2em; font-size: 0.9em; }
caption { caption-side: top; text-align: left; font-weight: 600; padding-bottom: 0.3em; }
th, td { border-bottom: 1px solid #dde3ea; padding: 0.25em 0.7em; }
th { background: #eef2f7; font-weight: 600; }
td.r, th.r { text-align: right; font-variant-numeric: tabular-nums; }
td.l, th.l { text-align: left; }
figure { margin: 1em 0 1.5em; }
figure svg { max-width: 100%; height: auto; }
figcaption { font-size: 0.9em; color: #4a5563; margin-top: 0.3em; }
.note { background: #fff6e5; border-left: 4px solid #e0a030; padding: 0.4em 0.8em; }
footer { font-size: 0.85em; color: #6b7480; margin-top: 3em; }
@page { size: A4; margin: 18mm 15mm 18mm 15mm; }
@media print {
  body { background: white; font-size: 10pt; }
  main { max-width: none; padding: 0; }
  table, figure, .note { break-inside: avoid; page-break-inside: avoid; }
  thead { display: table-header-group; }
  tr { break-inside: avoid; }
  h1, h2, h3 { break-after: avoid; page-break-after: avoid; }
  figure svg { max-height: 24cm; }
}
"""


def render_html(title: str, blocks: Sequence[Block], svg: Callable[[Figure], str | None],
                footer: str = "") -> str:
    """The whole page; ``svg(figure)`` gives a figure's inline ``<svg>`` (or None to skip it).

    ``title`` is the page's <title>; the blocks start with their own level-1 heading.
    """
    esc = html.escape
    out = [
        "<!DOCTYPE html>",
        '<html lang="en">',
        "<head>",
        '<meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{esc(title)}</title>",
        f"<style>{_CSS}</style>",
        "</head>",
        "<body>",
        "<main>",
    ]
    for block in blocks:
        if isinstance(block, Heading):
            out.append(f"<h{block.level}>{esc(block.text)}</h{block.level}>")
        elif isinstance(block, Paragraph):
            out.append(f"<p>{esc(block.text)}</p>")
        elif isinstance(block, Items):
            out.append("<ul>" + "".join(f"<li>{esc(t)}</li>" for t in block.items) + "</ul>")
        elif isinstance(block, Note):
            out.append(f'<p class="note">{esc(block.text)}</p>')
        elif isinstance(block, Table):
            cls = ["l" if a == "<" else "r" for a in block.aligns()]
            rows = ["<table>"]
            if block.caption:
                rows.append(f"<caption>{esc(block.caption)}</caption>")
            rows.append("<thead><tr>" + "".join(
                f'<th class="{c}">{esc(h)}</th>' for h, c in zip(block.header, cls, strict=True)
            ) + "</tr></thead>")
            rows.append("<tbody>")
            for row in block.rows:
                rows.append("<tr>" + "".join(
                    f'<td class="{c}">{esc(v)}</td>' for v, c in zip(row, cls, strict=True)
                ) + "</tr>")
            rows.append("</tbody></table>")
            out.append("\n".join(rows))
        elif isinstance(block, Figure):
            image = svg(block)
            if image is not None:
                out.append(f'<figure id="figure-{esc(block.name)}">\n{image}\n'
                           f"<figcaption>{esc(block.caption)}</figcaption></figure>")
    if footer:
        out.append(f"<footer>{esc(footer)}</footer>")
    out += ["</main>", "</body>", "</html>"]
    return "\n".join(out) + "\n"


_MD_SPECIAL = re.compile(r"([\\`*_\[\]<>|#])")


def md_escape(text: str) -> str:
    """Text safe in a Markdown paragraph or table cell."""
    return _MD_SPECIAL.sub(r"\\\1", text).replace("\n", " ")


def render_markdown(title: str, blocks: Sequence[Block],
                    image: Callable[[Figure], Path | None], footer: str = "") -> str:
    """The report in Markdown; ``image(figure)`` writes the figure and gives its file (or None).

    ``title`` is not printed (the blocks start with their own level-1 heading).
    """
    out: list[str] = []
    for block in blocks:
        if isinstance(block, Heading):
            out += ["#" * block.level + " " + md_escape(block.text), ""]
        elif isinstance(block, Paragraph):
            out += [md_escape(block.text), ""]
        elif isinstance(block, Items):
            out += [f"- {md_escape(t)}" for t in block.items] + [""]
        elif isinstance(block, Note):
            out += [f"> **Note.** {md_escape(block.text)}", ""]
        elif isinstance(block, Table):
            if block.caption:
                out += [f"**{md_escape(block.caption)}**", ""]
            marks = [":---" if a == "<" else "---:" for a in block.aligns()]
            out.append("| " + " | ".join(md_escape(h) for h in block.header) + " |")
            out.append("| " + " | ".join(marks) + " |")
            out += ["| " + " | ".join(md_escape(v) for v in row) + " |" for row in block.rows]
            out.append("")
        elif isinstance(block, Figure):
            path = image(block)
            if path is not None:
                target = quote(path.as_posix())  # spaces and the like, percent-encoded
                out += [f"![{md_escape(block.caption)}]({target})", "",
                        f"*{md_escape(block.caption)}*", ""]
    if footer:
        out += ["---", "", md_escape(footer), ""]
    return "\n".join(out)
