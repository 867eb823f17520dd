"""A report document written as one self-contained HTML file and as a PDF.

HTML: inline CSS, every figure a base64 PNG data URI, no script, font or link from outside.
PDF (matplotlib's PdfPages, nothing beyond matplotlib): landscape title pages with the
notes and the tables as text, then one landscape page per figure with its caption beneath.
"""

from __future__ import annotations

import base64
import html
import io
import re
import textwrap
from dataclasses import dataclass, field
from pathlib import Path

from fsae_mbs.figures import pyplot

FIGURE_DPI = 110
A4_LANDSCAPE_IN = (11.69, 8.27)

CSS = """
body { font-family: sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em;
       color: #222; line-height: 1.4; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; } h2 { font-size: 1.25em; margin-top: 1.6em; }
p.subtitle { color: #555; margin-top: 0; }
table { border-collapse: collapse; margin: 0.6em 0 1.2em; font-size: 0.92em; }
caption { caption-side: top; text-align: left; font-weight: bold; padding-bottom: 0.3em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; }
th { background: #eee; } td.number { text-align: right; white-space: nowrap; }
figure { margin: 1.5em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.92em; color: #333; margin-top: 0.3em; }
ul.notes li { margin-bottom: 0.3em; }
"""


@dataclass(frozen=True)
class Table:
    """A table: its caption, column heads and rows of already formatted cells."""

    caption: str
    header: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]


@dataclass(frozen=True)
class Figure:
    """A figure as PNG bytes, its file stem and its caption."""

    name: str
    png: bytes
    caption: str


@dataclass
class Document:
    """What a report holds, in order: title, subtitle, notes, tables, figures."""

    title: str
    subtitle: str = ""
    notes: list[str] = field(default_factory=list)
    tables: list[Table] = field(default_factory=list)
    figures: list[Figure] = field(default_factory=list)


def png_bytes(figure) -> bytes:
    """A matplotlib figure as PNG bytes (the figure is closed)."""
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=FIGURE_DPI)
    pyplot().close(figure)
    return buffer.getvalue()


def html_text(document: Document) -> str:
    """The document as one self-contained HTML page."""
    escape = html.escape
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{escape(document.title)}</title><style>{CSS}</style></head><body>",
        f"<h1>{escape(document.title)}</h1>",
        f'<p class="subtitle">{escape(document.subtitle)}</p>',
    ]
    if document.notes:
        items = "".join(f"<li>{escape(note)}</li>" for note in document.notes)
        parts.append(f'<ul class="notes">{items}</ul>')
    for table in document.tables:
        head = "".join(f"<th>{escape(cell)}</th>" for cell in table.header)
        body = "".join("<tr>" + "".join(map(_cell, row)) + "</tr>" for row in table.rows)
        parts.append(
            f"<table><caption>{escape(table.caption)}</caption>"
            f"<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"
        )
    parts.append("<h2>Figures</h2>")
    for number, figure in enumerate(document.figures, 1):
        data = base64.b64encode(figure.png).decode("ascii")
        parts.append(
            f'<figure id="{escape(figure.name)}"><img alt="{escape(figure.name)}" '
            f'src="data:image/png;base64,{data}">'
            f"<figcaption><b>Figure {number}.</b> {escape(figure.caption)}</figcaption></figure>"
        )
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


NUMBER = re.compile(r"^[+-]?(\d|\.\d)[\d.eE+-]*( \[.*\]| \(.*\))?$|^-$")


def _cell(text: str) -> str:
    """A table cell; numbers (with an interval or a note in brackets) right-aligned."""
    css = ' class="number"' if NUMBER.match(text) else ""
    return f"<td{css}>{html.escape(text)}</td>"


def write_html(document: Document, path) -> Path:
    """Write :func:`html_text` to ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(html_text(document), encoding="utf-8")
    return path


def table_lines(table: Table) -> list[str]:
    """A table as fixed-width text lines (for the PDF's text pages)."""
    columns = list(zip(table.header, *table.rows, strict=True))
    widths = [max(len(cell) for cell in column) for column in columns]

    def line(cells) -> str:
        first = cells[0].ljust(widths[0])
        rest = (cell.rjust(width) for cell, width in zip(cells[1:], widths[1:], strict=True))
        return "  ".join([first, *rest])

    rule = "-" * len(line(table.header))
    return [table.caption, rule, line(table.header), rule, *map(line, table.rows), ""]


def text_pages(document: Document, lines_per_page: int = 64) -> list[list[str]]:
    """The PDF's text pages: the notes (wrapped) and each table as lines; a table starts
    a new page when it does not fit on the current one (only a table longer than a page
    is split)."""
    notes = [document.subtitle, ""]
    for note in document.notes:
        wrapped = textwrap.wrap(note, 150)
        notes += ["- " + wrapped[0], *("  " + more for more in wrapped[1:])]
    blocks = [[*notes, ""], *(table_lines(table) for table in document.tables)]
    pages: list[list[str]] = [[]]
    for block in blocks:
        if pages[-1] and len(pages[-1]) + len(block) > lines_per_page:
            pages.append([])
        for line in block:
            if len(pages[-1]) >= lines_per_page:
                pages.append([])
            pages[-1].append(line)
    return pages


def write_pdf(document: Document, path) -> Path:
    """Write the document as a PDF: text pages (title, notes, tables), then one page per
    figure (the PNG with its numbered caption beneath). Returns the path."""
    from matplotlib import image as images  # lazy: matplotlib
    from matplotlib.backends.backend_pdf import PdfPages  # lazy: matplotlib

    plt = pyplot()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with PdfPages(path, metadata={"Title": document.title}) as pdf:
        for number, lines in enumerate(text_pages(document)):
            page = plt.figure(figsize=A4_LANDSCAPE_IN)
            top = 0.95
            if number == 0:
                page.text(0.04, top, document.title, fontsize=15, weight="bold", va="top")
                top -= 0.04
            page.text(0.04, top, "\n".join(lines), family="monospace", fontsize=6.6, va="top")
            pdf.savefig(page)
            plt.close(page)
        for number, figure in enumerate(document.figures, 1):
            page = plt.figure(figsize=A4_LANDSCAPE_IN)
            image = images.imread(io.BytesIO(figure.png), format="png")
            height, width = image.shape[:2]
            page_w, page_h = A4_LANDSCAPE_IN
            axis_w = min(0.92, 0.78 * page_h * width / height / page_w)  # room for the caption
            axis_h = axis_w * height / width * page_w / page_h
            axis = page.add_axes(((1.0 - axis_w) / 2, 0.96 - axis_h, axis_w, axis_h))
            axis.imshow(image)
            axis.axis("off")
            caption = "\n".join(textwrap.wrap(f"Figure {number}. {figure.caption}", 150))
            page.text(0.04, 0.94 - axis_h, caption, fontsize=8.5, va="top")
            pdf.savefig(page)
            plt.close(page)
    return path
