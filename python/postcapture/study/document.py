"""A minimal report document rendered both as Markdown and as a standalone HTML page.

The report's templates write a small subset of Markdown, which ``Document.parse``
reads into blocks:

- ``# Title`` (once, first) and ``## Heading`` (``###`` and below for sub-headings);
- paragraphs: lines up to a blank line, joined and with every run of spaces
  made one, so that prose may wrap anywhere in a template;
- lists: ``- item`` lines, an item continued on the following lines that do not
  start a new item;
- tables: ``| a | b |`` rows, the second row the ``|---|`` rule; ``\\|`` is a
  literal bar inside a cell;
- images: a line ``![caption](path)`` (an italic line of the same caption
  right after it, as ``markdown()`` writes, is that caption again).

``markdown()`` writes the blocks back in one canonical layout (an image also
gets its caption as an italic line), ``html()`` as a page; both understand
`code` spans and **bold** inside text.
"""

from __future__ import annotations

import base64
import html
import re
from pathlib import Path

_MIME = {".png": "image/png", ".gif": "image/gif", ".jpg": "image/jpeg", ".svg": "image/svg+xml"}
_IMAGE = re.compile(r"!\[(?P<caption>.*)\]\((?P<path>[^)]*)\)")
_CELL_BAR = re.compile(r"(?<!\\)\|")  # a bar that separates cells, not an escaped one


class Document:
    """Blocks (headings, paragraphs, tables, images, lists) kept once, written twice."""

    def __init__(self, title: str):
        self.title = title
        self.blocks: list[tuple] = []

    def heading(self, text: str, level: int = 2):
        """Section heading (level 2 and below; the title is level 1)."""
        self.blocks.append(("h", level, text))

    def paragraph(self, text: str):
        """A paragraph; `code` spans and **bold** are understood by both renderers."""
        self.blocks.append(("p", text))

    def bullets(self, items):
        """An unordered list of short paragraphs."""
        self.blocks.append(("ul", list(items)))

    def table(self, header, rows):
        """A table of strings (cells may use the paragraph markup)."""
        self.blocks.append(("table", list(header), [list(map(str, r)) for r in rows]))

    def image(self, path: str, caption: str):
        """An image by path relative to the report, with a caption."""
        self.blocks.append(("img", path, caption))

    @classmethod
    def parse(cls, text: str) -> "Document":
        """The document written in the Markdown subset of this module's docstring."""
        lines = text.splitlines()
        first = next((k for k, line in enumerate(lines) if line.strip()), None)
        if first is None or not lines[first].startswith("# "):
            raise ValueError("a document starts with its title, '# Title'")
        doc = cls(lines[first][2:].strip())
        for block in _paragraphs(lines[first + 1:]):
            doc._add(block)
        return doc

    def _add(self, lines: list[str]) -> None:
        """Add the block that ``lines`` (no blank one among them) write."""
        head = lines[0]
        heading = re.match(r"(#{2,6}) (.*)", head)
        image = _IMAGE.fullmatch(head)
        if (heading or image) and len(lines) > 1:
            raise ValueError(f"a heading or an image stands alone between blank lines: {head!r}")
        if heading:
            self.heading(heading.group(2).strip(), len(heading.group(1)))
        elif image:
            self.image(image.group("path"), image.group("caption"))
        elif head.startswith("|"):
            header, rule, *rows = [_cells(line) for line in lines]
            if not all(re.fullmatch(r"-{3,}", c) for c in rule):
                raise ValueError(f"a table's second row is its |---| rule, not {lines[1]!r}")
            for row in rows:
                if len(row) != len(header):
                    raise ValueError(f"a table row has {len(row)} cells, its header {len(header)}: {row}")
            self.table(header, rows)
        elif head.startswith("- "):
            items = []
            for line in lines:
                if line.startswith("- "):
                    items.append(line[2:])
                else:
                    items[-1] += " " + line
            self.bullets(_collapse(item) for item in items)
        elif self.blocks and self.blocks[-1][0] == "img" and lines == [f"*{self.blocks[-1][2]}*"]:
            pass  # the caption line markdown() writes under an image: already the image's
        else:
            self.paragraph(_collapse(" ".join(lines)))

    def markdown(self) -> str:
        """The document as Markdown."""
        out = [f"# {self.title}", ""]
        for b in self.blocks:
            kind = b[0]
            if kind == "h":
                out += ["#" * b[1] + " " + b[2], ""]
            elif kind == "p":
                out += [b[1], ""]
            elif kind == "ul":
                out += [f"- {item}" for item in b[1]] + [""]
            elif kind == "table":
                out.append("| " + " | ".join(h.replace("|", "\\|") for h in b[1]) + " |")
                out.append("|" + "---|" * len(b[1]))
                out += ["| " + " | ".join(c.replace("|", "\\|") for c in row) + " |" for row in b[2]]
                out.append("")
            elif kind == "img":
                out += [f"![{b[2]}]({b[1]})", "", f"*{b[2]}*", ""]
        return "\n".join(out)

    def html(self, base=None) -> str:
        """The document as a standalone HTML page. With ``base`` (the folder image
        paths are relative to) the images are embedded as data, so that the page
        needs no other file; without it they are linked by relative path."""
        body = [f"<h1>{_inline(self.title)}</h1>"]
        for b in self.blocks:
            kind = b[0]
            if kind == "h":
                body.append(f"<h{b[1]}>{_inline(b[2])}</h{b[1]}>")
            elif kind == "p":
                body.append(f"<p>{_inline(b[1])}</p>")
            elif kind == "ul":
                body.append("<ul>" + "".join(f"<li>{_inline(i)}</li>" for i in b[1]) + "</ul>")
            elif kind == "table":
                head = "".join(f"<th>{_inline(h)}</th>" for h in b[1])
                rows = "".join("<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in r) + "</tr>" for r in b[2])
                body.append(f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>")
            elif kind == "img":
                body.append(f'<figure><img src="{_source(b[1], base)}" alt="{html.escape(b[2])}">'
                            f"<figcaption>{_inline(b[2])}</figcaption></figure>")
        style = ("body{font-family:sans-serif;max-width:1100px;margin:2em auto;line-height:1.45;padding:0 1em}"
                 "table{border-collapse:collapse;margin:1em 0;font-size:90%}"
                 "td,th{border:1px solid #bbb;padding:3px 6px;vertical-align:top}th{background:#eee}"
                 "img{max-width:100%}figcaption{font-style:italic;font-size:90%}code{background:#f4f4f4}")
        return ("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">"
                f"<title>{html.escape(self.title)}</title><style>{style}</style></head>\n<body>\n"
                + "\n".join(body) + "\n</body></html>\n")


def _paragraphs(lines):
    """The runs of non-blank lines (stripped), one list each."""
    block = []
    for line in lines + [""]:
        if line.strip():
            block.append(line.strip())
        elif block:
            yield block
            block = []


def _collapse(text: str) -> str:
    """Runs of spaces as one space: a template's line breaks and the space around
    a part left out do not show."""
    return " ".join(text.split())


def _cells(row: str) -> list[str]:
    """The cells of a table row ``| a | b |``, escaped bars made literal again."""
    inner = row.strip()
    if not (inner.startswith("|") and inner.endswith("|") and len(inner) > 1):
        raise ValueError(f"a table row starts and ends with '|': {row!r}")
    return [c.strip().replace("\\|", "|") for c in _CELL_BAR.split(inner[1:-1])]


def _inline(text: str) -> str:
    text = html.escape(text)
    text = re.sub(r"`([^`]+)`", r"<code>\1</code>", text)
    return re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", text)


def _source(path: str, base) -> str:
    if base is None:
        return html.escape(path)
    data = (Path(base) / path).read_bytes()
    return f"data:{_MIME[Path(path).suffix.lower()]};base64,{base64.b64encode(data).decode()}"
