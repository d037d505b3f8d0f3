"""The report's renderer: the jinja2 templates of ``templates/`` (prose and
tables, in the Markdown subset ``document`` reads) filled with the study's
numbers, read back as a ``Document`` that writes report.md and report.html.

The templates compute nothing: they choose words and format numbers with the
filters below.
"""

from __future__ import annotations

from pathlib import Path

import jinja2

from .agreement import Spread
from .document import Document

TEMPLATES = Path(__file__).resolve().parent / "templates"
REPORT_TEMPLATE = "report.md.j2"


def number(x, digits: int = 3) -> str:
    """A number for the report: ``digits`` significant figures; n/a for None."""
    if x is None:
        return "n/a"
    return f"{x:.{digits}g}"


def formatted(x, spec: str) -> str:
    """``x`` in a format specification (``".0%"``, ``"+.0%"``, ``"g"``, ...); n/a for None."""
    return "n/a" if x is None else format(x, spec)


def spread_text(s: Spread) -> str:
    """A spread over cases: "low to high (median m, n cases)", or "none"."""
    if s.count == 0:
        return "none"
    return f"{number(s.low)} to {number(s.high)} (median {number(s.median)}, {s.count} cases)"


def cell(text) -> str:
    """A table cell: on one line (a cell cannot span lines), its bars escaped."""
    return " ".join(str(text).split()).replace("|", "\\|")


def environment() -> jinja2.Environment:
    """The templates' environment: Markdown, so nothing is HTML-escaped; an
    undefined name is an error rather than an empty string."""
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(TEMPLATES), undefined=jinja2.StrictUndefined,
                             autoescape=False, trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True)
    env.filters.update(g=number, fmt=formatted, spread=spread_text, cell=cell)
    return env


def render_markdown(context: dict, template: str = REPORT_TEMPLATE) -> str:
    """The report's Markdown source: ``template`` filled with ``context``."""
    return environment().get_template(template).render(**context)


def render_document(context: dict, template: str = REPORT_TEMPLATE) -> Document:
    """The report as a Document (``Document.parse`` of ``render_markdown``)."""
    return Document.parse(render_markdown(context, template))
